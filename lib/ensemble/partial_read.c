/* SPDX-License-Identifier: MIT */
/* The partial reader (partial.h): the format of a buffer of any bytes -
 * magic, version, byte order, checksum, and a layout that fills it
 * exactly; and its header alone, from a prefix of the file (a merge plans
 * with the headers before it reads any partial whole). Every size a header
 * names is checked against the bytes left before it is multiplied out
 * (saturating arithmetic: a crafted count cannot wrap around to a small
 * one), so no read leaves the buffer. */
#include <string.h>

#include "partial.h"

uint64_t fd__partial_fnv1a(const unsigned char *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

/* Saturating: UINT64_MAX stands for "too large", which no buffer holds
 * (its words number below 2^61). */
static uint64_t sat_add(uint64_t a, uint64_t b)
{
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

static uint64_t sat_mul(uint64_t a, uint64_t b)
{
    return a != 0 && b > UINT64_MAX / a ? UINT64_MAX : a * b;
}

typedef struct reader {
    const unsigned char *r;
    size_t at, size; /* at <= size, both multiples of 8 */
    int bad;
} reader;

/* The next `words` words, or NULL (and r->bad) past the end. */
static const unsigned char *take_words(reader *r, uint64_t words)
{
    if (r->bad || words > (r->size - r->at) / 8) {
        r->bad = 1;
        return NULL;
    }
    const unsigned char *p = r->r + r->at;
    r->at += (size_t)words * 8;
    return p;
}

static uint64_t take_u64(reader *r)
{
    uint64_t v = 0;
    const unsigned char *p = take_words(r, 1);
    if (p)
        memcpy(&v, p, sizeof v);
    return v;
}

/* A double's 8 bytes, as the writer stored them. */
static double take_f64(reader *r)
{
    const uint64_t bits = take_u64(r);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

/* FD_EFORMAT, with what is wrong in *why. */
static fd_status bad_format(const char **why, const char *what)
{
    *why = what;
    return FD_EFORMAT;
}

/* The four fixed words, as far as `size` bytes hold them. */
static fd_status check_fixed(const unsigned char *b, size_t size, const char **why)
{
    static const char magic[8] = FD_PARTIAL_MAGIC;
    const uint64_t fixed[3] = {FD_PARTIAL_VERSION, FD_PARTIAL_BYTE_ORDER, FD_ENSEMBLE_BLOCK};
    unsigned char want[32];
    memcpy(want, magic, 8);
    memcpy(want + 8, fixed, sizeof fixed);
    if (memcmp(b, want, size < 8 ? size : 8) != 0)
        return bad_format(why, "no FDPARTL magic");
    if (size > 8 && memcmp(b + 8, want + 8, size < 32 ? size - 8 : 24) != 0)
        return bad_format(why, "another version, byte order or block size");
    return FD_OK;
}

/* The longest tag a writer stores (fd_ensemble_partial_size). */
#define TAG_MAX ((uint64_t)1 << 30)

fd_status fd__partial_head(const void *buf, size_t size, fd_partial *p, size_t *need,
                           const char **why)
{
    /* Unchecked bytes (the checksum is the file's last word): said so. */
    static const char *const corrupt = "sizes in its header that no run writes";
    const unsigned char *b = buf;
    fd_status st = check_fixed(b, size, why);
    if (st != FD_OK)
        return st;
    /* Each size is read before the words it sizes are asked for. */
    enum { FIXED = 4 + FD_PC_COUNTS + FD_PC_REALS, SHARD = 6 };
    reader r = {b, 4 * 8, size - size % 8, 0};
    if (size < 8 * FIXED) {
        *need = 8 * FIXED;
        return FD_ESIZE;
    }
    for (size_t k = 0; k < FD_PC_COUNTS; ++k)
        p->g.u[k] = take_u64(&r);
    for (size_t k = 0; k < FD_PC_REALS; ++k)
        p->g.f[k] = take_f64(&r);
    const uint64_t Q = p->g.u[FD_PC_QUANTITIES], B = p->g.u[FD_PC_BARRIERS];
    /* No run writes these: at least one quantity, row and bin. */
    if (Q == 0 || p->g.u[FD_PC_ROWS] == 0 || p->g.u[FD_PC_BINS] == 0)
        return bad_format(why, corrupt);
    uint64_t words = sat_add(FIXED + SHARD, sat_add(sat_mul(2, Q), sat_mul(2, B)));
    if (words > SIZE_MAX / 8) /* no buffer holds it */
        return bad_format(why, corrupt);
    if (words > r.size / 8) {
        *need = (size_t)words * 8;
        return FD_ESIZE;
    }
    p->lo = take_words(&r, Q);
    p->hi = take_words(&r, Q);
    p->barriers = take_words(&r, 2 * B);
    p->shard_index = take_u64(&r);
    p->shard_count = take_u64(&r);
    p->s0 = take_u64(&r);
    p->s1 = take_u64(&r);
    p->nodes = take_u64(&r);
    p->tag_len = take_u64(&r);
    if (p->s0 > p->s1 || p->s1 > p->g.u[FD_PC_SAMPLES] || p->nodes > FD_ACCUM_DEPTH ||
        p->tag_len > TAG_MAX)
        return bad_format(why, corrupt);
    const uint64_t pad = (8 - p->tag_len % 8) % 8, tag_words = (p->tag_len + pad) / 8;
    if (tag_words > (r.size - r.at) / 8) {
        *need = r.at + (size_t)tag_words * 8;
        return FD_ESIZE;
    }
    const unsigned char *tag = take_words(&r, tag_words);
    for (uint64_t k = 0; k < pad; ++k) /* the writer's zeros */
        if (tag[(size_t)p->tag_len + k] != 0)
            return bad_format(why, corrupt);
    p->tag = (const char *)tag;
    *need = r.at;
    return FD_OK;
}

fd_status fd__partial_parse(const void *buf, size_t size, fd_partial *p, const char **why)
{
    static const char *const corrupt = "its checksum holds but its layout is corrupt";
    const unsigned char *b = buf;
    if (size < 16 || check_fixed(b, 8, why) != FD_OK)
        return bad_format(why, "too short or no FDPARTL magic");
    if (size < 32 || check_fixed(b, 32, why) != FD_OK)
        return bad_format(why, "another version, byte order or block size");
    /* The checksum first: nothing below trusts an unchecked byte. */
    uint64_t sum = 0;
    memcpy(&sum, b + size - 8, 8);
    if (size % 8 != 0 || size < 5 * 8 || fd__partial_fnv1a(b, size - 8) != sum)
        return bad_format(why, "checksum mismatch (damaged or truncated)");
    /* The header as fd_ensemble_partial_span reads it, in the bytes
     * before the checksum; then the nodes and values fill the rest. */
    size_t at = 0;
    if (fd__partial_head(b, size - 8, p, &at, why) != FD_OK)
        return bad_format(why, corrupt);
    reader r = {b, at, size - 8, 0};
    const uint64_t Q = p->g.u[FD_PC_QUANTITIES], B = p->g.u[FD_PC_BARRIERS],
                   rows = p->g.u[FD_PC_ROWS], bins = p->g.u[FD_PC_BINS];
    /* A node: level, index, samples, then the accumulators (accum.h):
     * 3 (rows Q + Q + B) doubles and Q bins + Q + B rows counts. */
    const uint64_t welfords = sat_add(sat_add(sat_mul(rows, Q), Q), B);
    const uint64_t counts = sat_add(sat_add(sat_mul(Q, bins), Q), sat_mul(B, rows));
    const uint64_t node_words = sat_add(3, sat_add(sat_mul(3, welfords), counts));
    p->node = take_words(&r, sat_mul(p->nodes, node_words));
    /* An empty shard's nodes may be larger than its buffer: 0 then (no
     * node is read); any node taken fits it. */
    p->node_bytes = node_words <= r.size / 8 ? (size_t)node_words * 8 : 0;
    p->values = take_words(&r, sat_mul(sat_mul(2, B), p->s1 - p->s0));
    if (r.bad || r.at != r.size)
        return bad_format(why, corrupt);
    return FD_OK;
}
