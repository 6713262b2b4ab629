/* SPDX-License-Identifier: MIT */
/* Private to `fracdamp bench`: its settings and the timing helpers its two
 * files share (bench.c: single samples, the noise, structures, the FMA peak;
 * bench_ensemble.c: ensemble throughput and barriers). */
#ifndef FD_CLI_BENCH_H
#define FD_CLI_BENCH_H

#include <stddef.h>

#include "fracdamp/fracdamp.h"

#define BENCH_MAX_REPS 1000

typedef struct bench_opts {
    size_t reps, ens_samples;
    double t_end, dt, dw;
    size_t M;
    int skip_gl;
} bench_opts;

/* The bench's models of the paper's set 1 (a = 0.3, e0 = 2). */
enum { BENCH_PAPER, BENCH_GL, BENCH_COMPACT, BENCH_SPLIT };

double bench_now(void);
/* Sorts v. */
double bench_median(double *v, size_t n);
fd_status bench_make_model(const bench_opts *o, double alpha, int kind, double t_end,
                           fd_duffing **model);
fd_status bench_make_noise(const bench_opts *o, fd_forcing **noise);
/* Median wall time of `reps` samples of t_end seconds (sample i: seed 1, i). */
fd_status bench_time_sample(const bench_opts *o, int kind, double t_end, size_t reps,
                            double *seconds);
/* Print the ensemble lines (throughput per method and thread count, the
 * paper's Monte Carlo at that rate, the barriers' overhead); an error is
 * reported on stderr. */
fd_status report_ensembles(const bench_opts *o);

#endif /* FD_CLI_BENCH_H */
