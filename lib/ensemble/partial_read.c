/* SPDX-License-Identifier: MIT */
/* The partial reader (partial.h): the format of a buffer of any bytes -
 * magic, version, byte order, checksum, and a layout that fills it
 * exactly. Every size a header names is checked against the bytes left
 * before it is multiplied out (saturating arithmetic: a crafted count
 * cannot wrap around to a small one), so no read leaves the buffer. */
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

fd_status fd__partial_parse(const void *buf, size_t size, fd_partial *p, const char **why)
{
    static const char magic[8] = FD_PARTIAL_MAGIC;
    static const char *const corrupt = "its checksum holds but its layout is corrupt";
    const unsigned char *b = buf;
    if (size < sizeof magic + 8 || memcmp(b, magic, sizeof magic) != 0)
        return bad_format(why, "too short or no FDPARTL magic");
    /* Whole words only: a reader's size is a multiple of 8 from here. */
    reader r = {b, 0, size - size % 8, 0};
    take_words(&r, 1);
    if (take_u64(&r) != FD_PARTIAL_VERSION || take_u64(&r) != FD_PARTIAL_BYTE_ORDER ||
        take_u64(&r) != FD_ENSEMBLE_BLOCK)
        return bad_format(why, "another version, byte order or block size");
    /* The checksum first: nothing below trusts an unchecked byte. It
     * follows the 4 words read. */
    uint64_t sum = 0;
    memcpy(&sum, b + size - 8, 8);
    if (size % 8 != 0 || size < 5 * 8 || fd__partial_fnv1a(b, size - 8) != sum)
        return bad_format(why, "checksum mismatch (damaged or truncated)");
    r.size = size - 8;
    for (size_t k = 0; k < FD_PC_COUNTS; ++k)
        p->g.u[k] = take_u64(&r);
    for (size_t k = 0; k < FD_PC_REALS; ++k)
        p->g.f[k] = take_f64(&r);
    const uint64_t Q = p->g.u[FD_PC_QUANTITIES], B = p->g.u[FD_PC_BARRIERS],
                   rows = p->g.u[FD_PC_ROWS], bins = p->g.u[FD_PC_BINS];
    p->lo = take_words(&r, Q);
    p->hi = take_words(&r, Q);
    p->barriers = take_words(&r, sat_mul(2, B));
    p->shard_index = take_u64(&r);
    p->shard_count = take_u64(&r);
    p->s0 = take_u64(&r);
    p->s1 = take_u64(&r);
    p->nodes = take_u64(&r);
    p->tag_len = take_u64(&r);
    /* No run writes these: at least one quantity, row and bin. */
    if (r.bad || Q == 0 || rows == 0 || bins == 0 || p->s0 > p->s1 ||
        p->s1 > p->g.u[FD_PC_SAMPLES] || p->nodes > FD_ACCUM_DEPTH)
        return bad_format(why, corrupt);
    const uint64_t pad = (8 - p->tag_len % 8) % 8;
    const unsigned char *tag = take_words(&r, p->tag_len / 8 + (pad != 0));
    if (!tag)
        return bad_format(why, corrupt);
    for (uint64_t k = 0; k < pad; ++k) /* the writer's zeros */
        if (tag[(size_t)p->tag_len + k] != 0)
            return bad_format(why, corrupt);
    p->tag = (const char *)tag;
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
