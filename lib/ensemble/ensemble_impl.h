/* SPDX-License-Identifier: MIT */
/* Private: the ensemble handle, shared by its API (ensemble.c) and its runs
 * (run.c). */
#ifndef FD_ENSEMBLE_IMPL_H
#define FD_ENSEMBLE_IMPL_H

#include "../core/alloc_internal.h"
#include "fracdamp/ensemble.h"
#include "stats.h"

#define ENSEMBLE_MAX_THREADS 4096
#define ENSEMBLE_MAX_BINS 1000000
/* The statistics count samples in doubles, exact up to 2^53. */
#define ENSEMBLE_MAX_SAMPLES 9007199254740992.0

struct fd_ensemble {
    fd_alloc_fns alloc;
    const fd_duffing *model; /* one of model, system */
    const fd_system *system;
    const fd_forcing *load;
    size_t n, quantities; /* DOFs; Q = 2 n + observed */
    double dt, t_end, t_stat, bound;
    size_t samples, threads, every, bins, rows;
    uint64_t seed;
    unsigned newton_iter;
    double newton_tol;
    int fixed_range;
    double x_lo, x_hi, v_lo, v_hi;
    double *lo, *hi; /* per quantity: the histogram range of the run */
    fd_progress_fn progress;
    void *progress_user;
    /* Barriers (reliability.c): quantity index and level each. */
    size_t barriers, barrier_cap;
    size_t *barrier_q;
    double *barrier_b;
    int one_sided, peaks_whole_run;
    /* Results. */
    int have_results; /* 1 after a run, -1 after a divergence, 0 none */
    size_t failed_sample;
    fd_welford *row; /* rows x Q */
    fd_welford *win; /* Q */
    fd_histogram *hist; /* Q, counts in one block of Q x bins */
    /* Per barrier: samples first passing at each row (barriers x rows), the
     * samples' peaks (barriers x samples, in sample order) and their
     * moments, the per-sample up-crossing rates' moments, the window
     * moments of the barrier quantity's rate (Rice's sigma_v). */
    uint64_t *passage;
    double *peaks;
    fd_welford *peak_w, *rate_w, *dot_w;
    double window; /* length of the crossing window */
};

/* The reliability results' memory for a run (reliability.c); FD_ENOMEM. */
fd_status fd__reliability_alloc(fd_ensemble *e);
void fd__reliability_release(fd_ensemble *e);
void fd__reliability_clear(fd_ensemble *e); /* the barrier list itself */

/* Drop the results of the last run (the getters return FD_ESTATE). */
void fd__ensemble_release_results(fd_ensemble *e);

/* Output rows per sample: every K-th of round(t_end / dt) steps, and t = 0. */
size_t fd__ensemble_rows(const fd_ensemble *e);

#endif /* FD_ENSEMBLE_IMPL_H */
