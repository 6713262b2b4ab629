/* SPDX-License-Identifier: MIT */
/**
 * @file ensemble.h
 * @brief Monte Carlo ensembles: N samples of a model (a Duffing oscillator
 *        or a structure) under a random load, with response statistics, on
 *        any number of threads.
 *
 * Sample i runs the model from its initial state under the load reseeded to
 * (seed, i) (fd_forcing_reseed), with the method fd_driver would choose
 * (Newmark for GL; RK4 for a Maxwell bank, ETD-RK4 where RK4 is unstable). The engine streams: its memory depends on the
 * number of output rows and threads, never on N. Statistics:
 *
 * - per output row t_r = r K dt (every K steps from t = 0): the mean and the
 *   variance (unbiased, divisor N - 1; 0 for N = 1) of x and x' over the
 *   samples, by Welford's update;
 * - over the stationary window [t_stat, t_end]: the pooled mean and variance
 *   of x and x' (all samples, all rows in the window) and their histograms,
 *   normalised as pdfs, with the Gaussian pdf of the same mean and variance.
 *
 * Samples are merged strictly in sample order, so every result is bitwise
 * identical for any thread count and any run. The histogram range is fixed
 * by fd_ensemble_set_range() or, by default, from a pilot run of the first
 * min(N, 8) samples (their window's range widened by 25 % on each side);
 * values outside it are counted (fd_ensemble_outside) and still enter the
 * moments.
 *
 * Structures (since 1.1, fd_ensemble_create_system): the statistics are
 * kept for Q = 2 n + m quantities, numbered q = 0 .. n-1 the DOFs'
 * displacements, n .. 2n-1 their velocities, 2n .. 2n+m-1 the observed
 * quantities x_a - x_b (fd_system_add_observed), and read per quantity
 * (fd_ensemble_quantity_*); a Duffing model has Q = 2 (x, x'). The getters
 * without "quantity" report the first DOF. A fixed histogram range
 * (fd_ensemble_set_range) applies its x range to every displacement and
 * observed quantity, its v range to every velocity.
 *
 * Results belong to the configuration they were computed with: a setter that
 * changes what a run computes (samples, seed, every, window, bins, range,
 * bound, Newton) discards them, and the result getters return FD_ESTATE
 * until the next run. fd_ensemble_set_threads() and
 * fd_ensemble_set_progress() keep them (the results do not depend on them).
 */
#ifndef FRACDAMP_ENSEMBLE_H
#define FRACDAMP_ENSEMBLE_H

#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "duffing.h"
#include "export.h"
#include "forcing.h"
#include "status.h"
#include "system.h"

FD_BEGIN_DECLS

/** Opaque ensemble. */
typedef struct fd_ensemble fd_ensemble;

/**
 * Progress: `done` of `total` samples merged. Called from worker threads,
 * one call at a time, with done = 1, 2, ..., total. Return 0 to go on;
 * non-zero cancels the run (FD_ECANCELLED) as soon as the running samples
 * notice.
 */
typedef int (*fd_progress_fn)(size_t done, size_t total, void *user);

/**
 * Ensemble of `model` (borrowed, read-only while running) under `load`
 * (borrowed; each thread works on its own copy) with step dt up to t_end.
 * Defaults: 1000 samples, seed 1, all online cores, every step written,
 * window from t_end / 2, 100 bins, divergence bound 1e10.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (dt <= 0, t_end < 0);
 *         FD_ESIZE (too many steps); FD_ENOMEM.
 */
FD_API fd_status fd_ensemble_create(fd_ensemble **out, const fd_duffing *model,
                                    const fd_forcing *load, double dt, double t_end,
                                    const fd_allocator *alloc);

/**
 * Ensemble of a structure (since 1.1; borrowed, read-only while running)
 * under `load`, each sample integrated as fd_driver_create_system would.
 * @return as fd_ensemble_create; FD_EBACKEND (springpots of both kinds).
 */
FD_API fd_status fd_ensemble_create_system(fd_ensemble **out, const fd_system *system,
                                           const fd_forcing *load, double dt, double t_end,
                                           const fd_allocator *alloc);

/** Free the ensemble and set `*ensemble` to NULL. NULL and `*ensemble == NULL` are no-ops. */
FD_API void fd_ensemble_free(fd_ensemble **ensemble);

/**
 * Number of samples, 1 .. 2^53 (the statistics count in doubles, exact up
 * to 2^53). @return FD_OK; FD_ENULL; FD_ESIZE.
 */
FD_API fd_status fd_ensemble_set_samples(fd_ensemble *ensemble, size_t samples);

/** Seed of the samples' loads. @return FD_OK; FD_ENULL. */
FD_API fd_status fd_ensemble_set_seed(fd_ensemble *ensemble, uint64_t seed);

/**
 * Worker threads; 0 means all online cores. The results do not depend on it.
 * @return FD_OK; FD_ENULL; FD_ESIZE (more than 4096).
 */
FD_API fd_status fd_ensemble_set_threads(fd_ensemble *ensemble, size_t threads);

/** Output every K-th step, K >= 1. @return FD_OK; FD_ENULL; FD_ESIZE. */
FD_API fd_status fd_ensemble_set_every(fd_ensemble *ensemble, size_t every);

/**
 * Start of the stationary window, 0 <= t_stat <= t_end.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN.
 */
FD_API fd_status fd_ensemble_set_window(fd_ensemble *ensemble, double t_stat);

/** Histogram bins, 1 .. 1e6. @return FD_OK; FD_ENULL; FD_ESIZE. */
FD_API fd_status fd_ensemble_set_bins(fd_ensemble *ensemble, size_t bins);

/**
 * Fixed histogram ranges [x_lo, x_hi] and [v_lo, v_hi] instead of the pilot's.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (empty range).
 */
FD_API fd_status fd_ensemble_set_range(fd_ensemble *ensemble, double x_lo, double x_hi,
                                       double v_lo, double v_hi);

/** Divergence bound, as fd_driver_set_bound. */
FD_API fd_status fd_ensemble_set_bound(fd_ensemble *ensemble, double bound);

/**
 * Newton correction for GL-Newmark, as fd_driver_set_newton.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN; FD_EBACKEND (the
 *         model's operator is a Maxwell bank, which has no Newmark step).
 */
FD_API fd_status fd_ensemble_set_newton(fd_ensemble *ensemble, unsigned max_iter, double tol);

/** Progress callback (NULL: none). @return FD_OK; FD_ENULL (ensemble). */
FD_API fd_status fd_ensemble_set_progress(fd_ensemble *ensemble, fd_progress_fn fn, void *user);

/**
 * Run all samples. Earlier results are discarded.
 * @return FD_OK; FD_ENULL; FD_EDIVERGED (a sample diverged: the smallest such
 *         index is in fd_ensemble_failed_sample, whatever the thread count);
 *         FD_ECANCELLED; FD_ENOMEM.
 */
FD_API fd_status fd_ensemble_run(fd_ensemble *ensemble);

/**
 * Output rows per sample (t = 0 included) that a run with the current
 * settings writes: the `rows` fd_ensemble_moments() expects after that run.
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_ensemble_rows(const fd_ensemble *ensemble, size_t *rows);

/**
 * Copy the per-row statistics; `rows` must equal fd_ensemble_rows(). Any
 * output array may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE (no successful run since the
 *         ensemble was created or last reconfigured).
 */
FD_API fd_status fd_ensemble_moments(const fd_ensemble *ensemble, size_t rows, double *t,
                                     double *mean_x, double *var_x, double *mean_v,
                                     double *var_v);

/**
 * Pooled mean and variance over the stationary window. Any output may be NULL.
 * @return FD_OK; FD_ENULL (ensemble); FD_ESTATE.
 */
FD_API fd_status fd_ensemble_stationary(const fd_ensemble *ensemble, double *mean_x,
                                        double *var_x, double *mean_v, double *var_v);

/**
 * The window's pdfs: bin centres x[b], v[b], histogram pdfs (count / (all
 * window values * bin width)) and the Gaussian pdfs of the pooled mean and
 * variance. `bins` must equal the configured count; any array may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE.
 */
FD_API fd_status fd_ensemble_pdf(const fd_ensemble *ensemble, size_t bins, double *x,
                                 double *pdf_x, double *gauss_x, double *v, double *pdf_v,
                                 double *gauss_v);

/** Window values of x and of x' outside the histogram ranges. @return FD_OK; FD_ENULL; FD_ESTATE. */
FD_API fd_status fd_ensemble_outside(const fd_ensemble *ensemble, uint64_t *x_outside,
                                     uint64_t *v_outside);

/** After FD_EDIVERGED: the smallest diverged sample index. @return FD_OK; FD_ENULL; FD_ESTATE. */
FD_API fd_status fd_ensemble_failed_sample(const fd_ensemble *ensemble, size_t *sample);

/** The number of quantities Q (since 1.1; see the file comment). @return FD_OK; FD_ENULL. */
FD_API fd_status fd_ensemble_quantities(const fd_ensemble *ensemble, size_t *count);

/**
 * Per-row mean and variance of quantity q (since 1.1); `rows` must equal
 * fd_ensemble_rows(). Any output array may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE (q >= Q, or rows); FD_ESTATE.
 */
FD_API fd_status fd_ensemble_quantity_moments(const fd_ensemble *ensemble, size_t q, size_t rows,
                                              double *t, double *mean, double *var);

/**
 * Pooled mean and variance of quantity q over the stationary window (since
 * 1.1). Either output may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE (q >= Q); FD_ESTATE.
 */
FD_API fd_status fd_ensemble_quantity_stationary(const fd_ensemble *ensemble, size_t q,
                                                 double *mean, double *var);

/**
 * Quantity q's window pdf (since 1.1): bin centres, histogram pdf, and the
 * Gaussian pdf of its pooled mean and variance; `bins` must be the
 * configured count; any array may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE.
 */
FD_API fd_status fd_ensemble_quantity_pdf(const fd_ensemble *ensemble, size_t q, size_t bins,
                                          double *centre, double *pdf, double *gauss);

/**
 * Window values of quantity q outside its histogram range (since 1.1).
 * @return FD_OK; FD_ENULL; FD_ESIZE (q >= Q); FD_ESTATE.
 */
FD_API fd_status fd_ensemble_quantity_outside(const fd_ensemble *ensemble, size_t q,
                                              uint64_t *outside);

/* ---- Reliability (since 1.1): barriers of any quantity q ---- */

/**
 * Add a barrier b > 0 on quantity q (numbered as above; q = 0 is x of a
 * Duffing model). Each run then tracks, at the output rows (every K steps:
 * K = 1 for every step): each sample's first passage, |q| >= b (or q >= b,
 * one-sided); its peak max |q| (or max q) over the window [t_stat, t_end]
 * (or [0, t_end], fd_ensemble_set_peak_window); its up-crossings of +b
 * between consecutive rows of the window. The peaks take one double per
 * sample and barrier. Barriers number 0, 1, ...
 * in the order added. Changes the configuration (the results are dropped).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (b <= 0); FD_ESIZE
 *         (q >= Q); FD_ENOMEM.
 */
FD_API fd_status fd_ensemble_add_barrier(fd_ensemble *ensemble, size_t q, double b);

/** Remove every barrier. @return FD_OK; FD_ENULL. */
FD_API fd_status fd_ensemble_clear_barriers(fd_ensemble *ensemble);

/** One-sided barriers (q >= b) instead of double ones (|q| >= b). @return FD_OK; FD_ENULL. */
FD_API fd_status fd_ensemble_set_one_sided(fd_ensemble *ensemble, int one_sided);

/** Peaks over the whole run [0, t_end] (1) or the window (0, default). @return FD_OK; FD_ENULL. */
FD_API fd_status fd_ensemble_set_peak_window(fd_ensemble *ensemble, int whole_run);

/** @return FD_OK and the number of barriers; FD_ENULL. */
FD_API fd_status fd_ensemble_barriers(const fd_ensemble *ensemble, size_t *count);

/**
 * First-passage probability of barrier `barrier` at each output row:
 * p[r] = the fraction of samples that reached it at a row <= r, with
 * the 95 % Wilson score interval [lo, hi]; any output may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE (no such barrier, rows mismatch);
 *         FD_ESTATE.
 */
FD_API fd_status fd_ensemble_passage(const fd_ensemble *ensemble, size_t barrier, size_t rows,
                                     double *p, double *lo, double *hi);

/**
 * The samples' peaks for barrier `barrier`, in sample order (`samples` must
 * equal the run's), and the Gumbel distribution fitted to them by moments
 * (scale = s sqrt(6) / pi, location = mean - 0.5772 scale: a fit, for
 * extrapolation); outputs may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE.
 */
FD_API fd_status fd_ensemble_peaks(const fd_ensemble *ensemble, size_t barrier, size_t samples,
                                   double *peaks, double *gumbel_location, double *gumbel_scale);

/**
 * Up-crossings of +b in the window [t_stat, t_end], counted between rows:
 * the mean rate over the samples and its standard error, and Rice's rate
 * sigma_r / (2 pi sigma) exp(-b^2 / (2 sigma^2)) from the window variances
 * of the quantity and of its rate (NAN for a velocity quantity, whose rate
 * is not recorded); outputs may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE.
 */
FD_API fd_status fd_ensemble_crossings(const fd_ensemble *ensemble, size_t barrier,
                                       double *rate, double *stderr_rate, double *rice_rate);

/**
 * @name Shards and partial results (since 1.1)
 * The statistics are combined in one fixed binary tree of blocks of 64
 * consecutive samples, so the results are the same bits however the
 * samples are split - among threads, processes or shards. A run limited
 * to a shard leaves its part of the tree as a partial; any complete set
 * of partials merges into the results of the whole run, byte for byte.
 * The format (versioned binary, with a checksum) is in docs/distributed.md.
 * @{
 */

/**
 * Limit fd_ensemble_run() to shard `index` of `count`: the blocks
 * [index B / count, (index + 1) B / count) of the B = ceil(samples / 64)
 * blocks (a shard may hold none). 0 of 1, the default, runs everything;
 * after a shard's run the getters return FD_ESTATE and the results are
 * read with fd_ensemble_partial_write().
 * @return FD_OK; FD_ENULL; FD_ESIZE (count 0, or index >= count).
 */
FD_API fd_status fd_ensemble_set_shard(fd_ensemble *ensemble, size_t index, size_t count);

/**
 * Bytes fd_ensemble_partial_write() needs after the last run (a shard's or
 * a whole run's) with a tag of `tag_length` bytes.
 * @return FD_OK; FD_ENULL; FD_ESTATE (no run, or it failed); FD_ESIZE.
 */
FD_API fd_status fd_ensemble_partial_size(const fd_ensemble *ensemble, size_t tag_length,
                                          size_t *bytes);

/**
 * Write the last run's partial into buf (`size` bytes, at least
 * fd_ensemble_partial_size()). `tag` (NUL-terminated, may be "") travels
 * with it: a caller's description of the configuration (the CLI's
 * options), which a merge requires to be equal in every partial.
 * @return FD_OK; FD_ENULL; FD_ESTATE; FD_ESIZE (buf too small).
 */
FD_API fd_status fd_ensemble_partial_write(const fd_ensemble *ensemble, const char *tag,
                                           void *buf, size_t size);

/**
 * The tag stored in a partial: a pointer into buf and its length (not
 * NUL-terminated there).
 * @return FD_OK; FD_ENULL; FD_EFORMAT (not a valid partial).
 */
FD_API fd_status fd_ensemble_partial_tag(const void *buf, size_t size, const char **tag,
                                         size_t *length);

/**
 * Merge `count` partials into the results of `ensemble`, configured as
 * the runs that wrote them (the same samples, seed, grid, bins, window
 * and barriers; nothing is run): afterwards the getters give the bytes a
 * whole fd_ensemble_run() gives. Every partial must carry `tag` and
 * together they must hold every block once. On failure *bad is the index
 * of the partial at fault, or `count` when blocks are missing.
 * @return FD_OK; FD_ENULL; FD_ESIZE (count 0); FD_EFORMAT (a partial is
 *         not valid: magic, version, byte order, size, checksum);
 *         FD_EMISMATCH (another configuration or tag, a block repeated,
 *         blocks missing); FD_ENOMEM.
 */
FD_API fd_status fd_ensemble_merge_partials(fd_ensemble *ensemble, const char *tag,
                                            const void *const *parts, const size_t *sizes,
                                            size_t count, size_t *bad);
/** @} */

FD_END_DECLS

#endif /* FRACDAMP_ENSEMBLE_H */
