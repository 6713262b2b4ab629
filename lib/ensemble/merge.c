/* SPDX-License-Identifier: MIT */
/* The merge of partials (ensemble.h): one at a time in block order
 * (fd_ensemble_merge_begin, _add, _end), each read (partial_read.c) and
 * checked as data (partial_check.c) before its nodes join the tree. A
 * merge holds the results, the tree's open nodes (O(log blocks)) and the
 * partial being added, never the set: a caller reads, adds and frees them
 * one by one. fd_ensemble_merge_partials is that merge over a set in
 * memory, in any order: checked whole first, then added in block order. */
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "partial.h"
#include "../core/error.h"

struct fd_merge {
    char *tag;
    size_t tag_len;
    size_t first_row; /* the window's (fd__ensemble_first_row) */
    size_t added;     /* partials taken: the next is "parts[added]" */
    int started;      /* the results exist, ranged by the first partial */
    void *mem;        /* acc's arrays: one node as it is read */
    fd_accum acc;
};

typedef fd_partial_config config;

void fd__merge_free(fd_ensemble *e)
{
    struct fd_merge *m = e->merge;
    if (!m)
        return;
    fd__free(&e->alloc, m->mem);
    fd__free(&e->alloc, m->tag);
    fd__free(&e->alloc, m);
    e->merge = NULL;
}

/* A new merge of e (earlier results dropped); FD_ENOMEM. */
static fd_status merge_open(fd_ensemble *e, const char *tag, size_t tag_len)
{
    fd__ensemble_release_results(e);
    struct fd_merge *m = fd__alloc_array(&e->alloc, 1, sizeof *m);
    char *copy = fd__alloc_array(&e->alloc, tag_len + 1, 1);
    if (!m || !copy) {
        fd__free(&e->alloc, copy);
        fd__free(&e->alloc, m);
        return FD_ENOMEM;
    }
    memcpy(copy, tag, tag_len + 1);
    *m = (struct fd_merge){.tag = copy, .tag_len = tag_len, .first_row = fd__ensemble_first_row(e)};
    e->merge = m;
    return FD_OK;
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

/* Partial p (named parts[i]) against e: its configuration, tag and
 * barriers (FD_EMISMATCH), its data as a run of e writes it (FD_EFORMAT),
 * its ranges against the first partial's lo, hi (FD_EMISMATCH). Read-only;
 * fn: the public caller, for the message. */
static fd_status check_one(const fd_ensemble *e, const struct fd_merge *m, const fd_partial *p,
                           const unsigned char *lo, const unsigned char *hi, size_t i,
                           const char *fn)
{
    const config mine = fd__partial_config(e);
    if (!same_config(&p->g, &mine))
        return fd__fail(FD_EMISMATCH, fn, "parts[%zu] has another configuration", i);
    if (p->tag_len != m->tag_len || memcmp(p->tag, m->tag, m->tag_len) != 0)
        return fd__fail(FD_EMISMATCH, fn, "parts[%zu] has another tag", i);
    for (size_t j = 0; j < e->barriers; ++j) {
        uint64_t q;
        double b;
        memcpy(&q, p->barriers + 16 * j, 8);
        memcpy(&b, p->barriers + 16 * j + 8, 8);
        if (q != e->barrier_q[j] || b != e->barrier_b[j])
            return fd__fail(FD_EMISMATCH, fn, "parts[%zu] has other barriers", i);
    }
    const fd_status st = fd__partial_check(e, m->first_row, p, i, fn);
    if (st != FD_OK)
        return st;
    if (memcmp(p->lo, lo, e->quantities * 8) != 0 || memcmp(p->hi, hi, e->quantities * 8) != 0)
        return fd__fail(FD_EMISMATCH, fn, "parts[%zu]'s histogram ranges are not parts[0]'s", i);
    return FD_OK;
}

/* The first block after those merged. */
static uint64_t merged_end(const fd_ensemble *e)
{
    return e->tree ? fd__accum_tree_end(e->tree) : 0;
}

/* Partial p (checked, the next in block order) into the merge: the first
 * one makes the results, with its ranges; its nodes join the tree, its
 * peaks and rates their samples' places. FD_ENOMEM (the caller then
 * ends the merge). */
static fd_status push_one(fd_ensemble *e, struct fd_merge *m, const fd_partial *p, size_t i,
                          const char *fn)
{
    if (!m->started) {
        memcpy(e->lo, p->lo, e->quantities * 8);
        memcpy(e->hi, p->hi, e->quantities * 8);
        fd_status st = fd__ensemble_alloc_results(e);
        if (st == FD_OK)
            st = fd__ensemble_tree_new(e);
        const size_t bytes = st == FD_OK ? fd__accum_bytes(&e->tree->shape) : 0;
        m->mem = st == FD_OK ? fd__alloc_array(&e->alloc, 1, bytes) : NULL;
        if (!m->mem)
            return FD_ENOMEM;
        fd__accum_attach(&m->acc, &e->tree->shape, m->mem);
        m->started = 1;
    }
    const size_t acc_bytes = fd__accum_bytes(&e->tree->shape);
    for (uint64_t k = 0; k < p->nodes; ++k) {
        const unsigned char *at = p->node + k * p->node_bytes;
        uint64_t level, index;
        memcpy(&level, at, 8);
        memcpy(&index, at + 8, 8);
        memcpy(&m->acc.samples, at + 16, 8);
        memcpy(m->acc.row, at + 24, acc_bytes);
        const fd_status st = fd__accum_tree_push(e->tree, (unsigned)level, index, &m->acc);
        if (st == FD_ESTATE) /* the order checked before rules it out */
            return fd__fail(st, fn, "parts[%zu]'s nodes do not fit the tree", i);
        if (st != FD_OK)
            return st;
    }
    /* Its samples are its nodes' (checked): each peak and rate once. */
    const size_t n = (size_t)(p->s1 - p->s0);
    for (size_t j = 0; j < e->barriers; ++j) {
        memcpy(e->peaks + j * e->samples + p->s0, p->values + 16 * j * n, n * 8);
        memcpy(e->rates + j * e->samples + p->s0, p->values + (16 * j + 8) * n, n * 8);
    }
    return FD_OK;
}

/* After the last partial: the results, or FD_EMISMATCH naming the first
 * block no partial held (the merge stays open); FD_ENOMEM. */
static fd_status merge_close(fd_ensemble *e, const char *fn)
{
    const uint64_t blocks = fd__ensemble_blocks(e), end = merged_end(e);
    if (end != blocks)
        return fd__fail(FD_EMISMATCH, fn, "no part holds block %llu (of %llu)",
                        (unsigned long long)end, (unsigned long long)blocks);
    const fd_status st = fd__ensemble_finish(e);
    if (st != FD_OK)
        return st;
    /* Each partial passed its checks; their sum must still be a run's:
     * means of +1e308 and -1e308, each finite, combine into inf and NaN. */
    const size_t nw = e->rows * e->quantities;
    for (size_t k = 0; k < nw + e->quantities + 2 * e->barriers; ++k) {
        const fd_welford *w = k < nw                    ? &e->row[k]
                              : k < nw + e->quantities ? &e->win[k - nw]
                              : k < nw + e->quantities + e->barriers
                                  ? &e->rate_w[k - nw - e->quantities]
                                  : &e->dot_w[k - nw - e->quantities - e->barriers];
        if (!isfinite(w->mean) || !isfinite(w->m2)) {
            fd__merge_free(e);
            fd__ensemble_release_results(e);
            return fd__fail(FD_EFORMAT, fn, "the partials' statistics are not finite once "
                                            "combined (%s %zu): no run writes such partials",
                            k < nw ? "row statistic" : "window or rate statistic", k);
        }
    }
    fd__merge_free(e);
    e->have_results = 1;
    return FD_OK;
}

fd_status fd_ensemble_merge_begin(fd_ensemble *e, const char *tag)
{
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (!tag)
        return FD_FAIL_NULLS(tag);
    if (e->running) /* the run is filling the results this would replace */
        return fd__ensemble_busy(__func__);
    return merge_open(e, tag, strlen(tag)) == FD_OK ? FD_OK : FD_FAIL_NOMEM();
}

fd_status fd_ensemble_merge_add(fd_ensemble *e, const void *part, size_t size)
{
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (!part)
        return FD_FAIL_NULLS(part);
    if (e->running)
        return fd__ensemble_busy(__func__);
    struct fd_merge *m = e->merge;
    if (!m)
        return FD_FAIL(FD_ESTATE, "no merge under way: call fd_ensemble_merge_begin first (a "
                                  "change of the configuration, a run or a failure ends one)");
    const size_t i = m->added;
    fd_partial p;
    const char *why = NULL;
    fd_status st = fd__partial_parse(part, size, &p, &why);
    if (st != FD_OK)
        return FD_FAIL(st, "parts[%zu] is not a partial: %s", i, why);
    /* Until the first partial ranges the results, it is its own
     * reference. */
    const unsigned char *lo = m->started ? (const unsigned char *)e->lo : p.lo,
                        *hi = m->started ? (const unsigned char *)e->hi : p.hi;
    st = check_one(e, m, &p, lo, hi, i, __func__);
    if (st != FD_OK)
        return st;
    /* In block order: an empty shard holds no block and fits anywhere. */
    const uint64_t next = merged_end(e), first = p.s0 / FD_ENSEMBLE_BLOCK;
    if (p.nodes > 0 && first != next)
        return FD_FAIL(FD_EMISMATCH,
                       first < next ? "parts[%zu] starts at sample %llu: it repeats a block of "
                                      "the partials before it (they end at sample %llu)"
                                    : "parts[%zu] starts at sample %llu: the samples from %llu "
                                      "are missing before it (add the partials in block order)",
                       i, (unsigned long long)p.s0,
                       (unsigned long long)(next * FD_ENSEMBLE_BLOCK));
    st = push_one(e, m, &p, i, __func__);
    if (st != FD_OK) { /* memory: the tree is half-built, the merge ends */
        fd__ensemble_release_results(e);
        return st == FD_ENOMEM ? FD_FAIL_NOMEM() : st;
    }
    ++m->added;
    return FD_OK;
}

fd_status fd_ensemble_merge_end(fd_ensemble *e)
{
    if (!e)
        return FD_FAIL(FD_ENULL, "ensemble is NULL");
    if (e->running)
        return fd__ensemble_busy(__func__);
    if (!e->merge)
        return FD_FAIL(FD_ESTATE, "no merge under way: call fd_ensemble_merge_begin first (a "
                                  "change of the configuration, a run or a failure ends one)");
    const fd_status st = merge_close(e, __func__);
    if (st == FD_ENOMEM) {
        fd__ensemble_release_results(e);
        return FD_FAIL_NOMEM();
    }
    return st;
}

/* ---- A set in memory ---- */

typedef struct span {
    uint64_t b0, b1; /* blocks [b0, b1) */
    size_t part;
} span;

static int by_start(const void *a, const void *b)
{
    const span *x = a, *y = b;
    return x->b0 < y->b0 ? -1 : x->b0 > y->b0 ? 1 : x->part < y->part ? -1 : x->part > y->part;
}

/* The partials holding blocks (checked: each tiles its own) in block
 * order into order[0 .. *n), which must tile [0, blocks) once; *bad at
 * fault. A block twice is found past a gap too: "blocks missing" (*bad =
 * count) says the set can be completed, which --resume relies on. */
static fd_status tile(const fd_ensemble *e, const fd_partial *p, size_t count, span *order,
                      size_t *n, size_t *bad, const char *fn)
{
    *n = 0;
    for (size_t i = 0; i < count; ++i)
        if (p[i].nodes > 0)
            order[(*n)++] = (span){p[i].s0 / FD_ENSEMBLE_BLOCK,
                                   (p[i].s1 + FD_ENSEMBLE_BLOCK - 1) / FD_ENSEMBLE_BLOCK, i};
    qsort(order, *n, sizeof *order, by_start);
    const uint64_t blocks = fd__ensemble_blocks(e);
    uint64_t next = 0, missing = UINT64_MAX; /* the first block no partial holds */
    for (size_t r = 0; r < *n; ++r) {
        *bad = order[r].part;
        if (order[r].b0 < next) /* a block twice */
            return fd__fail(FD_EMISMATCH, fn,
                            "parts[%zu] repeats a block or is past the %llu blocks", order[r].part,
                            (unsigned long long)blocks);
        if (order[r].b0 > next && missing == UINT64_MAX)
            missing = next;
        next = order[r].b1;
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
    fd_status st = merge_open(e, tag, strlen(tag));
    fd_partial *p = st == FD_OK ? fd__alloc_array(&e->alloc, count, sizeof *p) : NULL;
    span *order = p ? fd__alloc_array(&e->alloc, count, sizeof *order) : NULL;
    if (!order)
        st = FD_ENOMEM;
    /* Every partial read, then checked, in the caller's order (the first
     * at fault is named); then the tiling; then the merge in block order. */
    for (size_t i = 0; i < count && st == FD_OK; ++i) {
        *bad = i;
        const char *why = NULL;
        st = parts[i] ? fd__partial_parse(parts[i], sizes[i], &p[i], &why) : FD_ENULL;
        if (st == FD_ENULL)
            (void)FD_FAIL(st, "parts[%zu] is NULL", i);
        else if (st != FD_OK)
            (void)FD_FAIL(st, "parts[%zu] is not a partial: %s", i, why);
    }
    for (size_t i = 0; i < count && st == FD_OK; ++i) {
        *bad = i;
        st = check_one(e, e->merge, &p[i], p[0].lo, p[0].hi, i, __func__);
    }
    size_t n = 0;
    if (st == FD_OK)
        st = tile(e, p, count, order, &n, bad, __func__);
    for (size_t r = 0; r < n && st == FD_OK; ++r) {
        *bad = order[r].part;
        st = push_one(e, e->merge, &p[order[r].part], order[r].part, __func__);
    }
    if (st == FD_OK) {
        *bad = count; /* no one partial at fault for the sum */
        st = merge_close(e, __func__);
    }
    fd__free(&e->alloc, order);
    fd__free(&e->alloc, p);
    if (st != FD_OK) {
        fd__ensemble_release_results(e);
        return st == FD_ENOMEM ? FD_FAIL_NOMEM() : st;
    }
    return FD_OK;
}
