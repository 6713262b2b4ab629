/* SPDX-License-Identifier: MIT */
/* Shared helpers of the shard and merge tests (test_shards, test_merge_stream):
 * the rig (a Duffing oscillator on a fractional Maxwell bank under spectral
 * forcing), its configured ensembles, a shard's partial image, a snapshot of
 * every getter, crafting a partial (a word put, the checksum resealed) and a
 * progress callback that calls back into its own run. */
#ifndef FD_SHARD_RIG_H
#define FD_SHARD_RIG_H

#include "fd_test.h"

/* ---- The rig ---- */

typedef struct rig {
    fd_frac *op;
    fd_duffing *model;
    fd_forcing *load;
} rig;

static inline void rig_make(rig *r)
{
    assert_ok(fd_frac_create_maxwell_log(&r->op, 0.5, 16, 1e-3, 15.0, NULL));
    assert_ok(fd_duffing_create(&r->model, 1.0, 1.0, 1.0, r->op, NULL));
    assert_ok(fd_forcing_create_spectral(&r->load, 0.05, 0.2, 80, 0, 0, NULL));
}

static inline void rig_free(rig *r)
{
    fd_forcing_free(&r->load);
    fd_duffing_free(&r->model);
    fd_frac_free(&r->op);
}

/* An ensemble of the rig over [0, 10] in steps of 0.01 (`alloc` may be
 * NULL): `samples` samples under `seed`, a row every `every` steps, 20
 * bins, a barrier 0.3 on x and, where `barriers` is 2, one 0.5 on x'. */
static inline fd_ensemble *rig_ensemble(const rig *r, size_t samples, uint64_t seed,
                                        size_t every, size_t barriers,
                                        const fd_allocator *alloc)
{
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, r->model, r->load, 0.01, 10.0, alloc));
    assert_ok(fd_ensemble_set_samples(e, samples));
    assert_ok(fd_ensemble_set_seed(e, seed));
    assert_ok(fd_ensemble_set_every(e, every));
    assert_ok(fd_ensemble_set_bins(e, 20));
    assert_ok(fd_ensemble_add_barrier(e, 0, 0.3));
    if (barriers > 1)
        assert_ok(fd_ensemble_add_barrier(e, 1, 0.5));
    return e;
}

/* Run `e` as shard `index` of `count` on `threads` threads and return its
 * partial image tagged `tag` (its size in *size); `e` is freed. With
 * `strict`, also checks that the shard's run has no statistics of its own
 * and that a buffer one byte short is FD_ESIZE. */
static inline void *rig_partial(fd_ensemble *e, size_t index, size_t count, size_t threads,
                                const char *tag, int strict, size_t *size)
{
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_shard(e, index, count));
    assert_ok(fd_ensemble_run(e));
    if (strict) {
        double mean;
        assert_status(fd_ensemble_stationary(e, &mean, NULL, NULL, NULL), FD_ESTATE);
        assert_string_equal(fd_last_error_message(), "fd_ensemble_stationary: a shard's run: "
                                                     "see fd_ensemble_partial_write");
    }
    assert_ok(fd_ensemble_partial_size(e, strlen(tag), size));
    void *buf = malloc(*size);
    assert_non_null(buf);
    if (strict)
        assert_status(fd_ensemble_partial_write(e, tag, buf, *size - 1), FD_ESIZE);
    assert_ok(fd_ensemble_partial_write(e, tag, buf, *size));
    fd_ensemble_free(&e);
    return buf;
}

/* ---- Every getter's numbers, one after the other, as one block of doubles ---- */

typedef struct snapshot {
    double *v;
    size_t n;
} snapshot;

static inline double *grab(snapshot *s, size_t n)
{
    s->v = realloc(s->v, (s->n + n) * sizeof *s->v);
    assert_non_null(s->v);
    memset(s->v + s->n, 0, n * sizeof *s->v);
    s->n += n;
    return s->v + s->n - n;
}

/* The getters of an ensemble of `samples` samples and 20 bins: with
 * `totals`, fd_ensemble_moments and fd_ensemble_pdf first; then the
 * stationary statistics, each quantity's and each barrier's. */
static inline snapshot rig_snapshot(const fd_ensemble *e, size_t samples, int totals)
{
    snapshot s = {NULL, 0};
    size_t rows = 0, Q = 0, B = 0;
    const size_t bins = 20;
    assert_ok(fd_ensemble_rows(e, &rows));
    assert_ok(fd_ensemble_quantities(e, &Q));
    assert_ok(fd_ensemble_barriers(e, &B));
    if (totals) {
        double *m = grab(&s, 5 * rows);
        assert_ok(
            fd_ensemble_moments(e, rows, m, m + rows, m + 2 * rows, m + 3 * rows, m + 4 * rows));
        double *d = grab(&s, 6 * bins);
        assert_ok(fd_ensemble_pdf(e, bins, d, d + bins, d + 2 * bins, d + 3 * bins, d + 4 * bins,
                                  d + 5 * bins));
    }
    double *st = grab(&s, 4);
    assert_ok(fd_ensemble_stationary(e, st, st + 1, st + 2, st + 3));
    for (size_t q = 0; q < Q; ++q) {
        double *v = grab(&s, 3 * rows + 2 + 3 * bins + 1);
        assert_ok(fd_ensemble_quantity_moments(e, q, rows, v, v + rows, v + 2 * rows));
        v += 3 * rows;
        assert_ok(fd_ensemble_quantity_stationary(e, q, v, v + 1));
        assert_ok(fd_ensemble_quantity_pdf(e, q, bins, v + 2, v + 2 + bins, v + 2 + 2 * bins));
        uint64_t outside = 0;
        assert_ok(fd_ensemble_quantity_outside(e, q, &outside));
        v[2 + 3 * bins] = (double)outside;
    }
    for (size_t j = 0; j < B; ++j) {
        double *v = grab(&s, 3 * rows + samples + 5);
        assert_ok(fd_ensemble_passage(e, j, rows, v, v + rows, v + 2 * rows));
        v += 3 * rows;
        assert_ok(fd_ensemble_peaks(e, j, samples, v, v + samples, v + samples + 1));
        assert_ok(fd_ensemble_crossings(e, j, v + samples + 2, v + samples + 3, v + samples + 4));
    }
    return s;
}

/* ---- Crafting a partial ---- */

static inline void put_word(void *buf, size_t at, const void *v)
{
    memcpy((char *)buf + at, v, 8);
}

/* The checksum of a crafted partial, recomputed: FNV-1a 64 of every byte
 * before its last word. */
static inline void reseal(void *buf, size_t size)
{
    const unsigned char *p = buf;
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i + 8 < size; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    put_word(buf, size - 8, &h);
}

/* ---- Calling back into a run ---- */

/* What call_back_in (an fd_progress_fn) hands to `in_run` once, when 70
 * samples are done: the ensemble being run, a partial to merge into it,
 * and the count of the calls refused. */
typedef struct busy {
    fd_ensemble *e;
    const void *part;
    size_t size;
    int refused;
    void (*in_run)(struct busy *b);
} busy;

static inline int call_back_in(size_t done, size_t total, void *user)
{
    (void)total;
    busy *b = user;
    if (done == 70)
        b->in_run(b);
    return 0;
}

#endif /* FD_SHARD_RIG_H */
