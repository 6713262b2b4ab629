/* SPDX-License-Identifier: MIT */
/* Private: the estimators of an fd_subset (sus.c: subset simulation and
 * what both estimators share; moves.c: the chains' moves; mc.c: plain
 * Monte Carlo). */
#ifndef FD_RARE_SUS_H
#define FD_RARE_SUS_H

#include <stddef.h>
#include <stdint.h>

#include "rare_impl.h"

#define FD_SUBSET_MAX_DIM ((size_t)1 << 26)
#define FD_SUBSET_MAX_LEVEL_SAMPLES ((uint64_t)1 << 32)
#define FD_SUBSET_MAX_LEVELS 1000
#define FD_SUBSET_MAX_MC_SAMPLES ((uint64_t)1 << 53) /* counts exact in doubles */
#define FD_SUBSET_MAX_THREADS 4096
/* A level keeps two copies of N x dim doubles (this level's samples and
 * the next one's): N dim above 2^30 (8 GiB a copy) is refused. */
#define FD_SUBSET_MAX_LEVEL_DOUBLES ((uint64_t)1 << 30)
/* Level 0 and plain Monte Carlo evaluate at most this many samples a call
 * (fewer where dim is large: a batch holds at most 2^24 doubles). */
#define FD_SUBSET_BATCH 1024
#define FD_SUBSET_BATCH_DOUBLES ((size_t)1 << 24)
/* Plain Monte Carlo's CCDF: the points of the 2^20 largest responses (all
 * of them up to 2^20 samples), so its memory stays bounded. */
#define FD_SUBSET_MC_CCDF_MAX ((size_t)1 << 20)

/* One run: the handle, the model evaluations so far and the progress
 * callback's total. */
typedef struct fd_rare_run {
    fd_subset *s;
    size_t done, total;
    const char *fn; /* the public function running (for messages) */
} fd_rare_run;

/* Y of `count` vectors (row-major count x dim) into y: the user's
 * function or the model's; NaN and -inf refused (FD_ENOTFINITE); counts
 * them in r->done. */
fd_status fd__rare_respond(fd_rare_run *r, size_t count, const double *theta, double *y);

/* Level 0's theta of samples first .. first + count - 1. */
fd_status fd__rare_initial(fd_rare_run *r, size_t first, size_t count, double *theta);

/* The progress callback, if any, between batches: FD_ECANCELLED. */
fd_status fd__rare_progress(fd_rare_run *r);

/* Level 0 and plain Monte Carlo's batch for dimension dim (>= 1). */
size_t fd__rare_batch(size_t dim);

/* 1 / p0 and p0 N as the chains' length and count, checked: FD_EDOMAIN
 * (not integers, N < 10 / p0), FD_ESIZE (N dim too large). */
fd_status fd__sus_shape(const fd_subset *s, size_t *chains, size_t *length, const char *fn);

/* Subset simulation with the checked shape; fills the results. */
fd_status fd__sus_run(fd_subset *s, size_t chains, size_t length, const char *fn);

/* Plain Monte Carlo; fills the results. */
fd_status fd__mc_run(fd_subset *s, const char *fn);

/* ---- moves.c ---- */

/* The random numbers of chain `chain`'s step `step` at level `level`: a
 * pure function of those and the seed. */
uint64_t fd__sus_level_seed(uint64_t seed, size_t level);

/* A component-wise modified Metropolis candidate (Au & Beck 2001) of the
 * state u into v (dim components; v != u). */
void fd__sus_mma(const double *u, double *v, size_t dim, uint64_t level_seed, uint64_t stream);

/* An adaptive conditional sampling candidate v ~ N(rho u, sigma^2), each
 * component (rho = sqrt(1 - sigma^2)). */
void fd__sus_acs(const double *u, double *v, size_t dim, double sigma, double rho,
                 uint64_t level_seed, uint64_t stream);

/* The candidates of step `step` of all `chains` chains (state rows cur,
 * candidates into next; chain c's stream c len + step), by aCS or MMA, on
 * up to `threads` threads (>= 1): the same bits for any count. */
void fd__sus_propose(const double *cur, double *next, size_t chains, size_t dim, size_t len,
                     size_t step, int acs, double sigma, double rho, uint64_t level_seed,
                     size_t threads);

#endif /* FD_RARE_SUS_H */
