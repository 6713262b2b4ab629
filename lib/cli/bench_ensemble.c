/* SPDX-License-Identifier: MIT */
/* fracdamp bench: ensemble throughput (samples per second per core, on 1
 * and 2 threads) for each method, and what barriers add to an ensemble. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "bench.h"
#include "cli.h"

/* A bench ensemble of `samples` samples of model `kind` (set 1) under the
 * bench noise, rows every 10 steps. */
static fd_status bench_ensemble(const bench_opts *o, int kind, fd_duffing **model,
                                fd_forcing **noise, fd_ensemble **ens)
{
    fd_status st = bench_make_model(o, 0.3, kind, o->t_end, model);
    if (st == FD_OK)
        st = bench_make_noise(o, noise);
    if (st == FD_OK)
        st = fd_ensemble_create(ens, *model, *noise, o->dt, o->t_end, NULL);
    if (st == FD_OK)
        st = fd_ensemble_set_samples(*ens, o->ens_samples);
    if (st == FD_OK)
        st = fd_ensemble_set_every(*ens, 10);
    return st;
}

/* Median time of a 1-thread ensemble of the split compact bank (the
 * cheapest sample, so the largest share for the barriers) with and
 * without three barriers on x (passage, peaks, crossings at every row). */
static fd_status time_barriers(const bench_opts *o, double *plain, double *tracked)
{
    fd_duffing *model = NULL;
    fd_forcing *noise = NULL;
    fd_ensemble *ens = NULL;
    double t[2][3];
    fd_status st = bench_ensemble(o, BENCH_SPLIT, &model, &noise, &ens);
    if (st == FD_OK)
        st = fd_ensemble_set_threads(ens, 1);
    /* Alternated, so that a loaded host slows both alike. */
    for (int rep = 0; rep < 3 && st == FD_OK; ++rep)
        for (int with = 0; with < 2 && st == FD_OK; ++with) {
            st = fd_ensemble_clear_barriers(ens);
            for (int k = 1; k <= 3 && with && st == FD_OK; ++k)
                st = fd_ensemble_add_barrier(ens, 0, 0.5 * k);
            const double t0 = bench_now();
            if (st == FD_OK)
                st = fd_ensemble_run(ens);
            t[with][rep] = bench_now() - t0;
        }
    if (st == FD_OK) {
        *plain = bench_median(t[0], 3);
        *tracked = bench_median(t[1], 3);
    }
    fd_ensemble_free(&ens);
    fd_forcing_free(&noise);
    fd_duffing_free(&model);
    return st;
}

/* Samples per second of an ensemble of `kind` samples on 1 and on 2
 * threads: the median of 3 runs each, alternating, so that a busy spell of
 * the host does not fall on one thread count only. */
static fd_status time_ensembles(const bench_opts *o, int kind, size_t samples, double *rate1,
                                double *rate2)
{
    fd_duffing *model = NULL;
    fd_forcing *noise = NULL;
    fd_ensemble *ens = NULL;
    double r[2][3];
    bench_opts mine = *o;
    mine.ens_samples = samples;
    fd_status st = bench_ensemble(&mine, kind, &model, &noise, &ens);
    for (int rep = 0; rep < 3 && st == FD_OK; ++rep)
        for (size_t threads = 1; threads <= 2 && st == FD_OK; ++threads) {
            st = fd_ensemble_set_threads(ens, threads);
            const double t0 = bench_now();
            if (st == FD_OK)
                st = fd_ensemble_run(ens);
            r[threads - 1][rep] = (double)samples / (bench_now() - t0);
        }
    if (st == FD_OK) {
        *rate1 = bench_median(r[0], 3);
        *rate2 = bench_median(r[1], 3);
    }
    fd_ensemble_free(&ens);
    fd_forcing_free(&noise);
    fd_duffing_free(&model);
    return st;
}

fd_status report_ensembles(const bench_opts *o)
{
    static const struct {
        int kind;
        const char *name;
    } methods[] = {
        {BENCH_PAPER, "paper-grid"},
        {BENCH_SPLIT, "compact (split)"},
        {BENCH_GL, "GL-Newmark"},
    };
    double paper2 = 0.0;
    fd_status st = FD_OK;
    for (size_t m = 0; m < sizeof methods / sizeof methods[0] && st == FD_OK; ++m) {
        if (methods[m].kind == BENCH_GL && o->skip_gl)
            continue;
        /* A GL sample costs ~2 paper-grid ones: a quarter as many. */
        const size_t samples =
            methods[m].kind == BENCH_GL && o->ens_samples >= 8 ? o->ens_samples / 4
                                                               : o->ens_samples;
        double r1 = 0.0, r2 = 0.0;
        st = time_ensembles(o, methods[m].kind, samples, &r1, &r2);
        if (st != FD_OK)
            break;
        if (methods[m].kind == BENCH_PAPER)
            paper2 = r2;
        printf("ensemble, %zu %s samples (median of 3): 1 thread %.1f samples/s, 2 threads "
               "%.1f samples/s (%.2fx): %.1f samples/s per core\n",
               samples, methods[m].name, r1, r2, r2 / r1, 0.5 * r2);
        fflush(stdout);
    }
    if (st == FD_OK)
        printf("2 sets x 1000 paper-grid samples (the paper's Monte Carlo at the default "
               "settings) at that rate: %.0f s on 2 threads\n",
               2000.0 / paper2);
    double t_plain = 0.0, t_tracked = 0.0;
    if (st == FD_OK)
        st = time_barriers(o, &t_plain, &t_tracked);
    if (st != FD_OK) {
        fprintf(stderr, "fracdamp bench: %s\n", cli_status_text(st));
        return st;
    }
    printf("barriers: 3 on x (first passage, peaks, crossings at every row) add %.1f %% to a "
           "1-thread compact-bank ensemble (%.2f -> %.2f s)\n",
           100.0 * (t_tracked / t_plain - 1.0), t_plain, t_tracked);
    return FD_OK;
}
