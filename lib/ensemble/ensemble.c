/* SPDX-License-Identifier: MIT */
/*
 * Monte Carlo ensembles with results independent of the thread count: the
 * API of ensemble.h (the runs themselves: run.c, over the ordered parallel
 * loop of engine.h and the accumulators of stats.h).
 *
 * A sample is a run of the model (a Duffing oscillator or a system) under
 * the load reseeded to (seed, i), by its own driver on its worker's own
 * load copy. Its output rows hold Q quantities (every DOF's x, every DOF's
 * v, every observed x_a - x_b: Q = 2 for a Duffing model). Per row and
 * quantity the engine merges the samples, in sample order, into Welford
 * accumulators; over the stationary window each sample's pooled moments and
 * histogram counts are computed on its worker and merged in order by Chan's
 * formula and by addition. Memory: two result buffers per worker plus the
 * per-row accumulators, independent of the sample count.
 */
#include <math.h>
#include <string.h>

#include "../model/system_impl.h"
#include "../step/step_internal.h"
#include "ensemble_impl.h"
#include "../core/error.h"


static fd_status ensemble_new(fd_ensemble **out, const fd_duffing *model, const fd_system *system,
                              const fd_forcing *load, double dt, double t_end,
                              const fd_allocator *alloc)
{
    if (!isfinite(dt) || !isfinite(t_end))
        return FD_ENOTFINITE;
    if (!(dt > 0.0) || t_end < 0.0)
        return FD_EDOMAIN;
    if (!(round(t_end / dt) <= FD_MAX_STEPS))
        return FD_ESIZE;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    const size_t n = system ? system->n : 1;
    const size_t quantities = 2 * n + (system ? system->observed_count : 0);
    fd_ensemble *e = fns.malloc_fn(sizeof *e, fns.user);
    double *range = fd__alloc_array(&fns, quantities, 2 * sizeof(double));
    if (!e || !range) {
        if (e)
            fns.free_fn(e, fns.user);
        fd__free(&fns, range);
        return FD_ENOMEM;
    }
    *e = (fd_ensemble){
        .alloc = fns,
        .model = model,
        .system = system,
        .load = load,
        .n = n,
        .quantities = quantities,
        .dt = dt,
        .t_end = t_end,
        .t_stat = 0.5 * t_end,
        .bound = 1e10,
        .samples = 1000,
        .every = 1,
        .bins = 100,
        .seed = 1,
        .newton_tol = 1e-12,
        .lo = range,
        .hi = range + quantities,
    };
    *out = e;
    return FD_OK;
}

fd_status fd_ensemble_create(fd_ensemble **out, const fd_duffing *model, const fd_forcing *load,
                             double dt, double t_end, const fd_allocator *alloc)
{
    if (!out || !model || !load)
        return FD_FAIL_NULLS(out, model, load);
    return ensemble_new(out, model, NULL, load, dt, t_end, alloc);
}

fd_status fd_ensemble_create_system(fd_ensemble **out, const fd_system *system,
                                    const fd_forcing *load, double dt, double t_end,
                                    const fd_allocator *alloc)
{
    if (!out || !system || !load)
        return FD_FAIL_NULLS(out, system, load);
    fd_frac_backend backend;
    const fd_status st = fd_system_backend(system, &backend);
    if (st != FD_OK)
        return st;
    return ensemble_new(out, NULL, system, load, dt, t_end, alloc);
}

void fd__ensemble_release_results(fd_ensemble *e)
{
    fd__free(&e->alloc, e->row);
    fd__free(&e->alloc, e->win);
    if (e->hist)
        fd__free(&e->alloc, e->hist[0].count);
    fd__free(&e->alloc, e->hist);
    e->row = e->win = NULL;
    e->hist = NULL;
    fd__reliability_release(e);
    fd__ensemble_tree_free(e);
    e->have_results = 0;
}

/* A setter that changes what a run computes makes the last run's results
 * describe another configuration: they are dropped (the getters then return
 * FD_ESTATE) rather than handed out reshaped. */
static void invalidate(fd_ensemble *e)
{
    fd__ensemble_release_results(e);
    e->ranges_ready = 0; /* the pilot's ranges too */
}

void fd_ensemble_free(fd_ensemble **ensemble)
{
    if (!ensemble || !*ensemble)
        return;
    fd_ensemble *e = *ensemble;
    const fd_alloc_fns fns = e->alloc;
    fd__ensemble_release_results(e);
    fd__reliability_clear(e);
    fd__free(&fns, e->lo);
    fns.free_fn(e, fns.user);
    *ensemble = NULL;
}

fd_status fd_ensemble_set_samples(fd_ensemble *e, size_t samples)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (samples == 0 || (double)samples > ENSEMBLE_MAX_SAMPLES)
        return FD_ESIZE;
    invalidate(e);
    e->samples = samples;
    return FD_OK;
}

fd_status fd_ensemble_set_seed(fd_ensemble *e, uint64_t seed)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    invalidate(e);
    e->seed = seed;
    return FD_OK;
}

fd_status fd_ensemble_set_threads(fd_ensemble *e, size_t threads)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (threads > ENSEMBLE_MAX_THREADS)
        return FD_ESIZE;
    e->threads = threads;
    return FD_OK;
}

fd_status fd_ensemble_set_every(fd_ensemble *e, size_t every)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (every == 0)
        return FD_ESIZE;
    invalidate(e);
    e->every = every;
    return FD_OK;
}

fd_status fd_ensemble_set_window(fd_ensemble *e, double t_stat)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (!isfinite(t_stat))
        return FD_ENOTFINITE;
    if (t_stat < 0.0 || t_stat > e->t_end)
        return FD_EDOMAIN;
    invalidate(e);
    e->t_stat = t_stat;
    return FD_OK;
}

fd_status fd_ensemble_set_bins(fd_ensemble *e, size_t bins)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (bins == 0 || bins > ENSEMBLE_MAX_BINS)
        return FD_ESIZE;
    invalidate(e);
    e->bins = bins;
    return FD_OK;
}

fd_status fd_ensemble_set_range(fd_ensemble *e, double x_lo, double x_hi, double v_lo,
                                double v_hi)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (!isfinite(x_lo) || !isfinite(x_hi) || !isfinite(v_lo) || !isfinite(v_hi))
        return FD_ENOTFINITE;
    if (!(x_hi > x_lo) || !(v_hi > v_lo) || !isfinite(x_hi - x_lo) || !isfinite(v_hi - v_lo))
        return FD_EDOMAIN;
    invalidate(e);
    e->fixed_range = 1;
    e->x_lo = x_lo;
    e->x_hi = x_hi;
    e->v_lo = v_lo;
    e->v_hi = v_hi;
    return FD_OK;
}

fd_status fd_ensemble_set_bound(fd_ensemble *e, double bound)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    fd_status st = fd__bound_status(bound);
    if (st != FD_OK)
        return st;
    invalidate(e);
    e->bound = bound;
    return FD_OK;
}

fd_status fd_ensemble_set_newton(fd_ensemble *e, unsigned max_iter, double tol)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    fd_status st = fd__newton_status(max_iter, tol);
    if (st != FD_OK)
        return st;
    /* As fd_driver_set_newton: only GL-Newmark has a Newton correction. */
    fd_frac_backend backend = FD_FRAC_MAXWELL;
    if (e->model) {
        const fd_frac *op = NULL;
        fd_duffing_operator(e->model, &op);
        fd_frac_get_backend(op, &backend);
    } else {
        fd_system_backend(e->system, &backend);
    }
    if (backend != FD_FRAC_GL)
        return FD_EBACKEND;
    invalidate(e);
    e->newton_iter = max_iter;
    e->newton_tol = tol;
    return FD_OK;
}

fd_status fd_ensemble_set_progress(fd_ensemble *e, fd_progress_fn fn, void *user)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    e->progress = fn;
    e->progress_user = user;
    return FD_OK;
}

/* ---- Results ---- */

fd_status fd_ensemble_rows(const fd_ensemble *e, size_t *rows)
{
    if (!e || !rows)
        return FD_FAIL_NULLS(e, rows);
    *rows = fd__ensemble_rows(e);
    return FD_OK;
}

fd_status fd_ensemble_quantities(const fd_ensemble *e, size_t *count)
{
    if (!e || !count)
        return FD_FAIL_NULLS(e, count);
    *count = e->quantities;
    return FD_OK;
}

fd_status fd_ensemble_quantity_moments(const fd_ensemble *e, size_t q, size_t rows, double *t,
                                       double *mean, double *var)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (q >= e->quantities)
        return FD_ESIZE;
    if (e->have_results != 1)
        return FD_ESTATE;
    if (rows != e->rows)
        return FD_ESIZE;
    for (size_t r = 0; r < rows; ++r) {
        const fd_welford *m = &e->row[r * e->quantities + q];
        if (t)
            t[r] = (double)(r * e->every) * e->dt;
        if (mean)
            mean[r] = m->mean;
        if (var)
            var[r] = fd__welford_var(m);
    }
    return FD_OK;
}

fd_status fd_ensemble_moments(const fd_ensemble *e, size_t rows, double *t, double *mean_x,
                              double *var_x, double *mean_v, double *var_v)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    fd_status st = fd_ensemble_quantity_moments(e, 0, rows, t, mean_x, var_x);
    if (st == FD_OK)
        st = fd_ensemble_quantity_moments(e, e->n, rows, NULL, mean_v, var_v);
    return st;
}

fd_status fd_ensemble_quantity_stationary(const fd_ensemble *e, size_t q, double *mean,
                                          double *var)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (q >= e->quantities)
        return FD_ESIZE;
    if (e->have_results != 1)
        return FD_ESTATE;
    if (mean)
        *mean = e->win[q].mean;
    if (var)
        *var = fd__welford_var(&e->win[q]);
    return FD_OK;
}

fd_status fd_ensemble_stationary(const fd_ensemble *e, double *mean_x, double *var_x,
                                 double *mean_v, double *var_v)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    fd_status st = fd_ensemble_quantity_stationary(e, 0, mean_x, var_x);
    if (st == FD_OK)
        st = fd_ensemble_quantity_stationary(e, e->n, mean_v, var_v);
    return st;
}

fd_status fd_ensemble_quantity_pdf(const fd_ensemble *e, size_t q, size_t bins, double *centre,
                                   double *pdf, double *gauss)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    if (q >= e->quantities)
        return FD_ESIZE;
    if (e->have_results != 1)
        return FD_ESTATE;
    if (bins != e->bins)
        return FD_ESIZE;
    fd__histogram_pdf(&e->hist[q], &e->win[q], bins, centre, pdf, gauss);
    return FD_OK;
}

fd_status fd_ensemble_pdf(const fd_ensemble *e, size_t bins, double *x, double *pdf_x,
                          double *gauss_x, double *v, double *pdf_v, double *gauss_v)
{
    if (!e)
        return FD_FAIL_NULLS(e);
    fd_status st = fd_ensemble_quantity_pdf(e, 0, bins, x, pdf_x, gauss_x);
    if (st == FD_OK)
        st = fd_ensemble_quantity_pdf(e, e->n, bins, v, pdf_v, gauss_v);
    return st;
}

fd_status fd_ensemble_quantity_outside(const fd_ensemble *e, size_t q, uint64_t *outside)
{
    if (!e || !outside)
        return FD_FAIL_NULLS(e, outside);
    if (q >= e->quantities)
        return FD_ESIZE;
    if (e->have_results != 1)
        return FD_ESTATE;
    *outside = e->hist[q].outside;
    return FD_OK;
}

fd_status fd_ensemble_outside(const fd_ensemble *e, uint64_t *x_outside, uint64_t *v_outside)
{
    if (!e || !x_outside || !v_outside)
        return FD_FAIL_NULLS(e, x_outside, v_outside);
    fd_status st = fd_ensemble_quantity_outside(e, 0, x_outside);
    if (st == FD_OK)
        st = fd_ensemble_quantity_outside(e, e->n, v_outside);
    return st;
}

fd_status fd_ensemble_failed_sample(const fd_ensemble *e, size_t *sample)
{
    if (!e || !sample)
        return FD_FAIL_NULLS(e, sample);
    if (e->have_results != -1)
        return FD_ESTATE;
    *sample = e->failed_sample;
    return FD_OK;
}
