/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 9: an ensemble driven from the API - an allocator hook that
 * accounts for every byte, a progress callback, the moments and pdfs read
 * back, and the same ensemble computed as two shards and merged.
 *
 * The oscillator is the paper's first set (a = 0.3, e0 = 2) on a log
 * Maxwell bank, under its spectral noise, 200 samples of 40 s.
 */
#include <fracdamp/fracdamp.h>

#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define SAMPLES 200
#define DT 0.01
#define T_END 40.0
#define EVERY 100 /* a row per second */
#define ROWS 41
#define BINS 8

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "ensemble_api: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

/* The allocator hook: every allocation of the handles made with it goes
 * through these, with a size header so that free knows what it returns.
 * fd_ensemble_run calls it from its worker threads at the same time
 * (alloc.h), so the counts are atomic: a plain `live += size` from two
 * threads loses updates. */
typedef struct account {
    atomic_size_t live, calls;
} account;

static void *count_malloc(size_t size, void *user)
{
    account *a = user;
    size_t *p = malloc(sizeof(size_t) + size);
    if (!p)
        return NULL;
    *p = size;
    atomic_fetch_add(&a->live, size);
    atomic_fetch_add(&a->calls, 1);
    return p + 1;
}

static void *count_realloc(void *ptr, size_t size, void *user)
{
    account *a = user;
    size_t *old = ptr ? (size_t *)ptr - 1 : NULL;
    const size_t was = old ? *old : 0;
    size_t *p = realloc(old, sizeof(size_t) + size);
    if (!p)
        return NULL;
    *p = size;
    atomic_fetch_add(&a->live, size - was); /* modulo 2^N: a shrink subtracts */
    atomic_fetch_add(&a->calls, 1);
    return p + 1;
}

static void count_free(void *ptr, void *user)
{
    if (!ptr)
        return;
    account *a = user;
    size_t *p = (size_t *)ptr - 1;
    atomic_fetch_sub(&a->live, *p);
    free(p);
}

/* The progress callback: called in sample order; non-zero would cancel. */
static int report_progress(size_t done, size_t total, void *user)
{
    (void)user;
    if (done % (total / 4) == 0)
        printf("  progress: %zu of %zu samples\n", done, total);
    return 0;
}

static fd_ensemble *make(const fd_duffing *model, const fd_forcing *load,
                         const fd_allocator *hook)
{
    fd_ensemble *e = NULL;
    check(fd_ensemble_create(&e, model, load, DT, T_END, hook), "ensemble");
    check(fd_ensemble_set_samples(e, SAMPLES), "samples");
    check(fd_ensemble_set_every(e, EVERY), "every");
    check(fd_ensemble_set_bins(e, BINS), "bins");
    return e;
}

int main(void)
{
    account acc = {0, 0};
    fd_allocator *hook = NULL;
    check(fd_allocator_create(&hook, count_malloc, count_realloc, count_free, &acc), "hook");

    fd_frac *op = NULL;
    check(fd_frac_create_maxwell_log(&op, 0.3, 32, 1e-3, 20.0, hook), "bank");
    fd_duffing *model = NULL;
    check(fd_duffing_create(&model, 1.0, 1.0, 2.0, op, hook), "model");
    fd_forcing *load = NULL;
    check(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 500, 1, 0, hook), "load");

    /* One run, with progress. */
    fd_ensemble *e = make(model, load, hook);
    check(fd_ensemble_set_progress(e, report_progress, NULL), "progress");
    check(fd_ensemble_run(e), "run");

    double t[ROWS], mean_x[ROWS], var_x[ROWS], mean_v[ROWS], var_v[ROWS];
    check(fd_ensemble_moments(e, ROWS, t, mean_x, var_x, mean_v, var_v), "moments");
    printf("second moments over time (every 10 s):\n");
    for (size_t r = 0; r < ROWS; r += 10)
        printf("  t = %4.0f  E[x^2] = %.5f  E[v^2] = %.5f\n", t[r],
               var_x[r] + mean_x[r] * mean_x[r], var_v[r] + mean_v[r] * mean_v[r]);

    double x[BINS], pdf_x[BINS], gauss_x[BINS], v[BINS], pdf_v[BINS], gauss_v[BINS];
    check(fd_ensemble_pdf(e, BINS, x, pdf_x, gauss_x, v, pdf_v, gauss_v), "pdf");
    printf("pdf of x over [20, 40] s (histogram | Gaussian of the same variance):\n");
    for (size_t b = 0; b < BINS; ++b)
        printf("  x = %+.3f  %.4f | %.4f\n", x[b], pdf_x[b], gauss_x[b]);
    double var_whole = 0.0;
    check(fd_ensemble_stationary(e, NULL, &var_whole, NULL, NULL), "stationary");

    /* The same ensemble as two shards (two processes, or two jobs of an
     * array), their partials merged: the same bits. */
    void *part[2];
    size_t size[2];
    for (size_t s = 0; s < 2; ++s) {
        fd_ensemble *shard = make(model, load, hook);
        check(fd_ensemble_set_shard(shard, s, 2), "shard");
        check(fd_ensemble_run(shard), "shard run");
        check(fd_ensemble_partial_size(shard, strlen("tutorial"), &size[s]), "partial size");
        part[s] = malloc(size[s]);
        if (!part[s])
            check(FD_ENOMEM, "partial");
        check(fd_ensemble_partial_write(shard, "tutorial", part[s], size[s]), "partial");
        fd_ensemble_free(&shard);
    }
    fd_ensemble *merged = make(model, load, hook);
    check(fd_ensemble_merge_partials(merged, "tutorial", (const void *const *)part, size, 2, NULL),
          "merge");
    double var_merged = 0.0;
    check(fd_ensemble_stationary(merged, NULL, &var_merged, NULL, NULL), "stationary");
    printf("stationary var x: %.10f whole, %.10f from 2 shards: %s\n", var_whole, var_merged,
           memcmp(&var_whole, &var_merged, sizeof var_whole) == 0 ? "the same bits"
                                                                 : "DIFFERENT");
    free(part[0]);
    free(part[1]);

    fd_ensemble_free(&merged);
    fd_ensemble_free(&e);
    fd_forcing_free(&load);
    fd_duffing_free(&model);
    fd_frac_free(&op);
    fd_allocator_free(&hook); /* the hook's own handle is one of its allocations */
    const size_t live = atomic_load(&acc.live); /* every thread joined: final */
    printf("allocator hook: %s calls; %zu bytes live after every handle is freed\n",
           atomic_load(&acc.calls) > 0 ? "many" : "no", live);
    return live != 0;
}
