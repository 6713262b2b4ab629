/* SPDX-License-Identifier: MIT */
/* Shards and partial results (ensemble.h): a run's tree nodes and
 * per-sample values in a versioned binary image with a checksum (the
 * layout: partial.h, docs/distributed.md), and the merge of a complete
 * set of them, each read (partial_read.c) and checked as data
 * (partial_check.c) before any is used. */
#include <stdlib.h>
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

static config config_of(const fd_ensemble *e)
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

/* Equal words (the reals compared as numbers: the same bits here). */
static int same_config(const config *a, const config *b)
{
    for (size_t k = 0; k < FD_PC_COUNTS; ++k)
        if (a->u[k] != b->u[k])
            return 0;
    for (size_t k = 0; k < FD_PC_REALS; ++k)
        if (a->f[k] != b->f[k])
            return 0;
    return 1;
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
    const config g = config_of(e);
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

/* ---- Reading and merging ---- */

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

typedef struct node_ref {
    uint64_t start;
    unsigned level;
    uint64_t index;
    size_t part;
    const unsigned char *at;
} node_ref;

static int by_start(const void *a, const void *b)
{
    const node_ref *x = a, *y = b;
    return x->start < y->start ? -1 : x->start > y->start ? 1 : x->part < y->part ? -1 : x->part > y->part;
}

/* Every partial against e, in order: its configuration, tag and
 * barriers (FD_EMISMATCH), then its data as a run of e writes it
 * (FD_EFORMAT), then its ranges against the first one's; *bad at fault;
 * fn: the public caller, for the message. */
static fd_status check_all(fd_ensemble *e, size_t first_row, const char *tag,
                           const fd_partial *p, size_t count, size_t *bad, const char *fn)
{
    const config mine = config_of(e);
    const size_t tag_len = strlen(tag);
    for (size_t i = 0; i < count; ++i) {
        *bad = i;
        if (!same_config(&p[i].g, &mine))
            return fd__fail(FD_EMISMATCH, fn, "parts[%zu] has another configuration", i);
        if (p[i].tag_len != tag_len || memcmp(p[i].tag, tag, tag_len) != 0)
            return fd__fail(FD_EMISMATCH, fn, "parts[%zu] has another tag", i);
        for (size_t j = 0; j < e->barriers; ++j) {
            uint64_t q;
            double b;
            memcpy(&q, p[i].barriers + 16 * j, 8);
            memcpy(&b, p[i].barriers + 16 * j + 8, 8);
            if (q != e->barrier_q[j] || b != e->barrier_b[j])
                return fd__fail(FD_EMISMATCH, fn, "parts[%zu] has other barriers", i);
        }
        const fd_status st = fd__partial_check(e, first_row, &p[i], i, fn);
        if (st != FD_OK)
            return st;
        if (memcmp(p[i].lo, p[0].lo, e->quantities * 8) != 0 ||
            memcmp(p[i].hi, p[0].hi, e->quantities * 8) != 0)
            return fd__fail(FD_EMISMATCH, fn, "parts[%zu]'s histogram ranges are not parts[0]'s",
                            i);
    }
    return FD_OK;
}

/* The nodes of every partial (checked: each tiles its own blocks) in
 * block order, which must tile [0, blocks) once; *bad at fault. A block
 * twice is found past a gap too: "blocks missing" (*bad = count) says the
 * set can be completed, which --resume relies on. */
static fd_status tile(const fd_ensemble *e, const fd_partial *p, size_t count, node_ref *ref,
                      size_t nodes, size_t *bad, const char *fn)
{
    size_t k = 0;
    for (size_t i = 0; i < count; ++i)
        for (uint64_t m = 0; m < p[i].nodes; ++m, ++k) {
            const unsigned char *at = p[i].node + m * p[i].node_bytes;
            uint64_t level, index;
            memcpy(&level, at, 8);
            memcpy(&index, at + 8, 8);
            ref[k] = (node_ref){index << level, (unsigned)level, index, i, at};
        }
    qsort(ref, nodes, sizeof *ref, by_start);
    const uint64_t blocks = fd__ensemble_blocks(e);
    uint64_t next = 0, missing = UINT64_MAX; /* the first block no node holds */
    for (size_t r = 0; r < nodes; ++r) {
        *bad = ref[r].part;
        if (ref[r].start < next) /* a block twice */
            return fd__fail(FD_EMISMATCH, fn,
                            "parts[%zu] repeats a block or is past the %llu blocks", ref[r].part,
                            (unsigned long long)blocks);
        if (ref[r].start > next && missing == UINT64_MAX)
            missing = next;
        next = (ref[r].index + 1) << ref[r].level;
    }
    if (missing == UINT64_MAX && next != blocks)
        missing = next;
    if (missing != UINT64_MAX) {
        *bad = count;
        return fd__fail(FD_EMISMATCH, fn, "no part holds block %llu (of %llu)",
                        (unsigned long long)missing, (unsigned long long)blocks);
    }
    return FD_OK;
}

fd_status fd_ensemble_merge_partials(fd_ensemble *e, const char *tag, const void *const *parts,
                                     const size_t *sizes, size_t count, size_t *bad)
{
    size_t dummy;
    if (!bad)
        bad = &dummy;
    *bad = 0;
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (!tag || !parts || !sizes)
        return FD_FAIL_NULLS(tag, parts, sizes);
    if (count == 0)
        return FD_FAIL(FD_ESIZE, "count = 0 must be >= 1");
    if (e->running) /* the run is filling the results this would replace */
        return fd__ensemble_busy(__func__);
    fd__ensemble_release_results(e);
    const size_t first_row = fd__ensemble_first_row(e);
    fd_partial *p = fd__alloc_array(&e->alloc, count, sizeof *p);
    if (!p)
        return FD_FAIL_NOMEM();
    fd_status st = FD_OK;
    size_t nodes = 0;
    for (size_t i = 0; i < count && st == FD_OK; ++i) {
        *bad = i;
        const char *why = NULL;
        st = parts[i] ? fd__partial_parse(parts[i], sizes[i], &p[i], &why) : FD_ENULL;
        if (st == FD_ENULL)
            (void)FD_FAIL(st, "parts[%zu] is NULL", i);
        else if (st != FD_OK)
            (void)FD_FAIL(st, "parts[%zu] is not a partial: %s", i, why);
        nodes += st == FD_OK ? (size_t)p[i].nodes : 0;
    }
    if (st == FD_OK)
        st = check_all(e, first_row, tag, p, count, bad, __func__);
    node_ref *ref = st == FD_OK ? fd__alloc_array(&e->alloc, nodes ? nodes : 1, sizeof *ref) : NULL;
    if (st == FD_OK && !ref)
        st = FD_ENOMEM;
    if (st == FD_OK)
        st = tile(e, p, count, ref, nodes, bad, __func__);
    /* The ranges of the run, then its results. */
    if (st == FD_OK) {
        memcpy(e->lo, p[0].lo, e->quantities * 8);
        memcpy(e->hi, p[0].hi, e->quantities * 8);
        st = fd__ensemble_alloc_results(e);
    }
    if (st == FD_OK)
        st = fd__ensemble_tree_new(e);
    if (st == FD_OK) {
        const fd_accum_shape *shape = &e->tree->shape;
        void *mem = fd__alloc_array(&e->alloc, 1, fd__accum_bytes(shape));
        st = mem ? FD_OK : FD_ENOMEM;
        fd_accum acc;
        if (mem)
            fd__accum_attach(&acc, shape, mem);
        for (size_t r = 0; r < nodes && st == FD_OK; ++r) {
            memcpy(&acc.samples, ref[r].at + 16, 8);
            memcpy(acc.row, ref[r].at + 24, fd__accum_bytes(shape));
            st = fd__accum_tree_push(e->tree, ref[r].level, ref[r].index, &acc);
            if (st == FD_ESTATE) /* the tiling above rules it out */
                (void)FD_FAIL(st, "parts[%zu]'s nodes do not fit the tree", ref[r].part);
        }
        fd__free(&e->alloc, mem);
    }
    if (st == FD_OK) {
        /* Each partial's samples are its nodes' (checked): every peak and
         * rate is written once. */
        for (size_t i = 0; i < count; ++i) {
            const size_t n = (size_t)(p[i].s1 - p[i].s0);
            for (size_t j = 0; j < e->barriers; ++j) {
                memcpy(e->peaks + j * e->samples + p[i].s0, p[i].values + 16 * j * n, n * 8);
                memcpy(e->rates + j * e->samples + p[i].s0, p[i].values + (16 * j + 8) * n,
                       n * 8);
            }
        }
        st = fd__ensemble_finish(e);
    }
    fd__free(&e->alloc, ref);
    fd__free(&e->alloc, p);
    if (st != FD_OK) {
        fd__ensemble_release_results(e);
        return st == FD_ENOMEM ? FD_FAIL_NOMEM() : st;
    }
    e->have_results = 1;
    return FD_OK;
}
