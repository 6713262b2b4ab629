/* SPDX-License-Identifier: MIT */
/* Shards and partial results (ensemble.h): a run's tree nodes and
 * per-sample values in a versioned binary image with a checksum (the
 * layout: partial.h, docs/distributed.md), written here, read by
 * partial_read.c and merged by merge.c. */
#include <string.h>

#include "partial.h"
#include "../core/error.h"

fd_status fd_ensemble_set_shard(fd_ensemble *e, size_t index, size_t count)
{
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (e->running) /* the run is filling the results this would free */
        return fd__ensemble_busy(__func__);
    if (count == 0)
        return FD_FAIL(FD_ESIZE, "count = 0 must be >= 1");
    if (index >= count)
        return FD_FAIL(FD_ESIZE, "index = %zu must be < count = %zu", index, count);
    fd__ensemble_release_results(e);
    e->shard_index = index;
    e->shard_count = count;
    return FD_OK;
}

/* ---- The image, word by word ---- */

typedef struct cursor {
    unsigned char *w; /* NULL: only count the bytes */
    size_t at, size;
} cursor;

static void put(cursor *c, const void *src, size_t bytes)
{
    if (c->w && c->at + bytes <= c->size)
        memcpy(c->w + c->at, src, bytes);
    c->at += bytes;
}

static void put_u64(cursor *c, uint64_t v) { put(c, &v, sizeof v); }
static void put_f64(cursor *c, double v) { put(c, &v, sizeof v); }

typedef fd_partial_config config;

config fd__partial_config(const fd_ensemble *e)
{
    return (config){{e->samples, e->rows, e->quantities, e->bins, e->barriers, e->every,
                     e->seed, (uint64_t)e->one_sided, (uint64_t)e->peaks_whole_run},
                    {e->dt, e->t_end, e->t_stat, e->window}};
}

static void put_config(cursor *c, const config *g)
{
    for (size_t k = 0; k < FD_PC_COUNTS; ++k)
        put_u64(c, g->u[k]);
    for (size_t k = 0; k < FD_PC_REALS; ++k)
        put_f64(c, g->f[k]);
}

/* This run's samples [s0, s1): its shard's blocks. */
static void shard_samples(const fd_ensemble *e, size_t *s0, size_t *s1)
{
    const uint64_t blocks = fd__ensemble_blocks(e);
    const uint64_t n = e->shard_count ? e->shard_count : 1;
    const uint64_t b0 = (uint64_t)e->shard_index * blocks / n,
                   b1 = (uint64_t)(e->shard_index + 1) * blocks / n;
    *s0 = (size_t)(b0 * FD_ENSEMBLE_BLOCK);
    *s1 = b1 * FD_ENSEMBLE_BLOCK < e->samples ? (size_t)(b1 * FD_ENSEMBLE_BLOCK) : e->samples;
}

/* The whole image; with c->w NULL only its length. */
static void write_image(const fd_ensemble *e, const char *tag, size_t tag_len, cursor *c)
{
    const fd_accum_tree *t = e->tree;
    const size_t Q = e->quantities, B = e->barriers;
    size_t s0, s1;
    shard_samples(e, &s0, &s1);
    static const char magic[8] = FD_PARTIAL_MAGIC;
    put(c, magic, sizeof magic);
    put_u64(c, FD_PARTIAL_VERSION);
    put_u64(c, FD_PARTIAL_BYTE_ORDER);
    put_u64(c, FD_ENSEMBLE_BLOCK);
    const config g = fd__partial_config(e);
    put_config(c, &g);
    for (size_t q = 0; q < Q; ++q)
        put_f64(c, e->lo[q]);
    for (size_t q = 0; q < Q; ++q)
        put_f64(c, e->hi[q]);
    for (size_t j = 0; j < B; ++j) {
        put_u64(c, e->barrier_q[j]);
        put_f64(c, e->barrier_b[j]);
    }
    put_u64(c, e->shard_index);
    put_u64(c, e->shard_count);
    put_u64(c, s0);
    put_u64(c, s1);
    put_u64(c, t->depth);
    put_u64(c, tag_len);
    put(c, tag, tag_len);
    static const unsigned char zeros[8] = {0};
    put(c, zeros, (8 - tag_len % 8) % 8);
    const size_t acc_bytes = fd__accum_bytes(&t->shape);
    for (size_t k = 0; k < t->depth; ++k) {
        put_u64(c, t->node[k].level);
        put_u64(c, t->node[k].index);
        put_f64(c, t->node[k].acc.samples);
        put(c, t->node[k].acc.row, acc_bytes);
    }
    for (size_t j = 0; j < B; ++j) {
        put(c, e->peaks + j * e->samples + s0, (s1 - s0) * sizeof(double));
        put(c, e->rates + j * e->samples + s0, (s1 - s0) * sizeof(double));
    }
    /* The checksum of what is written: computed once the bytes exist. */
    put_u64(c, c->w && c->at <= c->size ? fd__partial_fnv1a(c->w, c->at) : 0);
}

fd_status fd_ensemble_partial_size(const fd_ensemble *e, size_t tag_length, size_t *bytes)
{
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (!bytes)
        return FD_FAIL_NULLS(bytes);
    if (e->running) /* its tree is being built */
        return fd__ensemble_busy(__func__);
    if (e->have_results <= 0 || !e->tree)
        return FD_FAIL(FD_ESTATE, "no partial: %s",
                       e->have_results == -1 ? "the last run diverged"
                       : e->have_results == 0 ? "call fd_ensemble_run first"
                                              : "call fd_ensemble_set_shard before the run");
    if (tag_length > ((size_t)1 << 30))
        return FD_FAIL(FD_ESIZE, "tag_length = %zu exceeds 2^30", tag_length);
    cursor c = {NULL, 0, 0};
    write_image(e, "", 0, &c);
    *bytes = c.at + tag_length + (8 - tag_length % 8) % 8;
    return FD_OK;
}

fd_status fd_ensemble_partial_write(const fd_ensemble *e, const char *tag, void *buf,
                                    size_t size)
{
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (!tag || !buf)
        return FD_FAIL_NULLS(tag, buf);
    size_t need = 0;
    const size_t tag_len = strlen(tag);
    fd_status st = fd_ensemble_partial_size(e, tag_len, &need);
    if (st != FD_OK)
        return fd__fail_as(st, __func__);
    if (size < need)
        return FD_FAIL(FD_ESIZE, "size = %zu below the %zu bytes needed", size, need);
    cursor c = {buf, 0, size};
    write_image(e, tag, tag_len, &c);
    return FD_OK;
}

/* ---- Reading ---- */

fd_status fd_ensemble_partial_tag(const void *buf, size_t size, const char **tag,
                                  size_t *length)
{
    if (!buf || !tag || !length)
        return FD_FAIL_NULLS(buf, tag, length);
    fd_partial p;
    const char *why = NULL;
    const fd_status st = fd__partial_parse(buf, size, &p, &why);
    if (st != FD_OK)
        return FD_FAIL(st, "buf is not a partial: %s", why);
    *tag = p.tag;
    *length = (size_t)p.tag_len;
    return FD_OK;
}

fd_status fd_ensemble_partial_span(const void *buf, size_t size, size_t *header_bytes,
                                   uint64_t *samples, uint64_t *first_sample,
                                   uint64_t *end_sample, const char **tag, size_t *tag_length)
{
    if (!buf || !header_bytes || !samples || !first_sample || !end_sample || !tag || !tag_length)
        return FD_FAIL_NULLS(buf, header_bytes, samples, first_sample, end_sample, tag,
                             tag_length);
    fd_partial p;
    const char *why = NULL;
    size_t need = 0;
    const fd_status st = fd__partial_head(buf, size, &p, &need, &why);
    if (st == FD_ESIZE) {
        *header_bytes = need;
        return FD_FAIL(st, "size = %zu: the header needs %zu bytes (read that many and call again)",
                       size, need);
    }
    if (st != FD_OK)
        return FD_FAIL(st, "buf is not a partial's header: %s", why);
    /* What a merge plans with must be a run's: whole blocks, samples iff
     * nodes (the checks the merge repeats on the whole partial). */
    const uint64_t B = FD_ENSEMBLE_BLOCK;
    if (p.shard_count == 0 || p.shard_index >= p.shard_count)
        return FD_FAIL(FD_EFORMAT, "buf is not a partial's header: shard %llu of %llu",
                       (unsigned long long)p.shard_index, (unsigned long long)p.shard_count);
    if (p.s0 % B != 0 || (p.s1 % B != 0 && p.s1 != p.g.u[FD_PC_SAMPLES]) ||
        (p.s0 == p.s1) != (p.nodes == 0))
        return FD_FAIL(FD_EFORMAT,
                       "buf is not a partial's header: samples [%llu, %llu) with %llu nodes are "
                       "not whole blocks",
                       (unsigned long long)p.s0, (unsigned long long)p.s1,
                       (unsigned long long)p.nodes);
    *header_bytes = need;
    *samples = p.g.u[FD_PC_SAMPLES];
    *first_sample = p.s0;
    *end_sample = p.s1;
    *tag = p.tag;
    *tag_length = (size_t)p.tag_len;
    return FD_OK;
}
