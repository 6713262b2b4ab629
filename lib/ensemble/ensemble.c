/* SPDX-License-Identifier: MIT */
/*
 * Threaded Monte Carlo with results independent of the thread count.
 *
 * Workers claim sample indices from a shared counter and integrate them
 * independently (each with its own load copy and driver). A finished sample
 * is merged into the statistics only when every smaller index has been:
 * the merge order is the sample order, whatever thread finished first, so
 * the floating-point sums are the same bits on 1 or 64 threads. Memory: one
 * row buffer per worker plus the per-row accumulators, independent of N.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <pthread.h>
#include <string.h>
#include <unistd.h>

#include "../core/alloc_internal.h"
#include "../core/constants.h"
#include "../step/step_internal.h"
#include "fracdamp/driver.h"
#include "fracdamp/ensemble.h"

#define ENSEMBLE_MAX_THREADS 4096
#define ENSEMBLE_MAX_BINS 1000000
#define PILOT_SAMPLES 8
#define PILOT_MARGIN 0.25
#define DRIVER_MAX_STEPS 9007199254740992.0

/* Running mean and sum of squared deviations (Welford / Chan). */
typedef struct moments {
    double n, mean, m2;
} moments;

static void moments_add(moments *m, double x)
{
    m->n += 1.0;
    const double d = x - m->mean;
    m->mean += d / m->n;
    m->m2 += d * (x - m->mean);
}

/* Chan et al.'s pairwise combination: exact in exact arithmetic, and
 * applied in sample order, so deterministic. */
static void moments_merge(moments *into, const moments *part)
{
    if (part->n == 0.0)
        return;
    const double n = into->n + part->n;
    const double d = part->mean - into->mean;
    into->mean += d * part->n / n;
    into->m2 += part->m2 + d * d * into->n * part->n / n;
    into->n = n;
}

static double moments_var(const moments *m) { return m->n > 1.0 ? m->m2 / (m->n - 1.0) : 0.0; }

typedef struct histogram {
    double lo, width;
    uint64_t *count;
    uint64_t outside;
} histogram;

static void histogram_add(histogram *h, size_t bins, double value)
{
    const double pos = (value - h->lo) / h->width;
    if (pos >= 0.0 && pos < (double)bins)
        ++h->count[(size_t)pos];
    else
        ++h->outside;
}

struct fd_ensemble {
    fd_alloc_fns alloc;
    const fd_duffing *model;
    const fd_forcing *load;
    double dt, t_end, t_stat, bound;
    size_t samples, threads, every, bins, rows;
    uint64_t seed;
    unsigned newton_iter;
    double newton_tol;
    int fixed_range;
    double x_lo, x_hi, v_lo, v_hi;
    fd_progress_fn progress;
    void *progress_user;
    /* Results. */
    int have_results;
    size_t failed_sample;
    moments *row_x, *row_v; /* rows each */
    moments win_x, win_v;
    histogram hist_x, hist_v;
};

fd_status fd_ensemble_create(fd_ensemble **out, const fd_duffing *model, const fd_forcing *load,
                             double dt, double t_end, const fd_allocator *alloc)
{
    if (!out || !model || !load)
        return FD_ENULL;
    if (!isfinite(dt) || !isfinite(t_end))
        return FD_ENOTFINITE;
    if (!(dt > 0.0) || t_end < 0.0)
        return FD_EDOMAIN;
    if (!(round(t_end / dt) <= DRIVER_MAX_STEPS))
        return FD_ESIZE;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_ensemble *e = fns.malloc_fn(sizeof *e, fns.user);
    if (!e)
        return FD_ENOMEM;
    *e = (fd_ensemble){
        .alloc = fns,
        .model = model,
        .load = load,
        .dt = dt,
        .t_end = t_end,
        .t_stat = 0.5 * t_end,
        .bound = 1e10,
        .samples = 1000,
        .every = 1,
        .bins = 100,
        .seed = 1,
        .newton_tol = 1e-12,
    };
    *out = e;
    return FD_OK;
}

static void release_results(fd_ensemble *e)
{
    fd__free(&e->alloc, e->row_x);
    fd__free(&e->alloc, e->hist_x.count);
    e->row_x = e->row_v = NULL;
    e->hist_x.count = e->hist_v.count = NULL;
    e->have_results = 0;
}

void fd_ensemble_free(fd_ensemble **ensemble)
{
    if (!ensemble || !*ensemble)
        return;
    fd_ensemble *e = *ensemble;
    const fd_alloc_fns fns = e->alloc;
    release_results(e);
    fns.free_fn(e, fns.user);
    *ensemble = NULL;
}

fd_status fd_ensemble_set_samples(fd_ensemble *e, size_t samples)
{
    if (!e)
        return FD_ENULL;
    if (samples == 0)
        return FD_ESIZE;
    e->samples = samples;
    return FD_OK;
}

fd_status fd_ensemble_set_seed(fd_ensemble *e, uint64_t seed)
{
    if (!e)
        return FD_ENULL;
    e->seed = seed;
    return FD_OK;
}

fd_status fd_ensemble_set_threads(fd_ensemble *e, size_t threads)
{
    if (!e)
        return FD_ENULL;
    if (threads > ENSEMBLE_MAX_THREADS)
        return FD_ESIZE;
    e->threads = threads;
    return FD_OK;
}

fd_status fd_ensemble_set_every(fd_ensemble *e, size_t every)
{
    if (!e)
        return FD_ENULL;
    if (every == 0)
        return FD_ESIZE;
    e->every = every;
    return FD_OK;
}

fd_status fd_ensemble_set_window(fd_ensemble *e, double t_stat)
{
    if (!e)
        return FD_ENULL;
    if (!isfinite(t_stat))
        return FD_ENOTFINITE;
    if (t_stat < 0.0 || t_stat > e->t_end)
        return FD_EDOMAIN;
    e->t_stat = t_stat;
    return FD_OK;
}

fd_status fd_ensemble_set_bins(fd_ensemble *e, size_t bins)
{
    if (!e)
        return FD_ENULL;
    if (bins == 0 || bins > ENSEMBLE_MAX_BINS)
        return FD_ESIZE;
    e->bins = bins;
    return FD_OK;
}

fd_status fd_ensemble_set_range(fd_ensemble *e, double x_lo, double x_hi, double v_lo,
                                double v_hi)
{
    if (!e)
        return FD_ENULL;
    if (!isfinite(x_lo) || !isfinite(x_hi) || !isfinite(v_lo) || !isfinite(v_hi))
        return FD_ENOTFINITE;
    if (!(x_hi > x_lo) || !(v_hi > v_lo) || !isfinite(x_hi - x_lo) || !isfinite(v_hi - v_lo))
        return FD_EDOMAIN;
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
        return FD_ENULL;
    if (!isfinite(bound))
        return FD_ENOTFINITE;
    if (!(bound > 0.0))
        return FD_EDOMAIN;
    e->bound = bound;
    return FD_OK;
}

fd_status fd_ensemble_set_newton(fd_ensemble *e, unsigned max_iter, double tol)
{
    if (!e)
        return FD_ENULL;
    fd_status st = fd__newton_status(max_iter, tol);
    if (st != FD_OK)
        return st;
    e->newton_iter = max_iter;
    e->newton_tol = tol;
    return FD_OK;
}

fd_status fd_ensemble_set_progress(fd_ensemble *e, fd_progress_fn fn, void *user)
{
    if (!e)
        return FD_ENULL;
    e->progress = fn;
    e->progress_user = user;
    return FD_OK;
}

/* ---- One pass over a range of samples ---- */

typedef enum pass_kind {
    PASS_PILOT, /* window min/max only; order does not matter */
    PASS_MAIN,  /* statistics, merged in sample order */
} pass_kind;

typedef struct pass {
    fd_ensemble *e;
    pass_kind kind;
    size_t end;       /* samples [0, end) */
    size_t first_row; /* first row in the window */
    pthread_mutex_t lock;
    pthread_cond_t merged;
    size_t next_claim, next_merge;
    size_t fail_at; /* smallest failed sample, or end */
    fd_status fail_status;
    int cancelled;
    double x_min, x_max, v_min, v_max; /* pilot */
} pass;

typedef struct worker {
    pass *p;
    fd_forcing *load;
    fd_driver *driver;
    double *xv; /* rows x 2 */
    size_t filled;
    histogram hx, hv;
    moments wx, wv;
    fd_status setup;
} worker;

static int worker_output(double t, double x, double v, void *user)
{
    (void)t;
    worker *w = user;
    w->xv[2 * w->filled] = x;
    w->xv[2 * w->filled + 1] = v;
    ++w->filled;
    return 0;
}

/* Everything a worker computes from its sample outside the lock. */
static void worker_summarise(worker *w)
{
    const fd_ensemble *e = w->p->e;
    const size_t first = w->p->first_row;
    w->wx = w->wv = (moments){0.0, 0.0, 0.0};
    if (w->p->kind == PASS_MAIN) {
        memset(w->hx.count, 0, 2 * e->bins * sizeof(uint64_t));
        w->hx.outside = w->hv.outside = 0;
    }
    for (size_t r = first; r < w->filled; ++r) {
        const double x = w->xv[2 * r], v = w->xv[2 * r + 1];
        moments_add(&w->wx, x);
        moments_add(&w->wv, v);
        if (w->p->kind == PASS_MAIN) {
            histogram_add(&w->hx, e->bins, x);
            histogram_add(&w->hv, e->bins, v);
        }
    }
}

/* Under the lock, in sample order. */
static void merge_sample(worker *w)
{
    fd_ensemble *e = w->p->e;
    for (size_t r = 0; r < e->rows; ++r) {
        moments_add(&e->row_x[r], w->xv[2 * r]);
        moments_add(&e->row_v[r], w->xv[2 * r + 1]);
    }
    moments_merge(&e->win_x, &w->wx);
    moments_merge(&e->win_v, &w->wv);
    for (size_t b = 0; b < e->bins; ++b) {
        e->hist_x.count[b] += w->hx.count[b];
        e->hist_v.count[b] += w->hv.count[b];
    }
    e->hist_x.outside += w->hx.outside;
    e->hist_v.outside += w->hv.outside;
}

static void merge_pilot(worker *w)
{
    pass *p = w->p;
    for (size_t r = p->first_row; r < w->filled; ++r) {
        p->x_min = fmin(p->x_min, w->xv[2 * r]);
        p->x_max = fmax(p->x_max, w->xv[2 * r]);
        p->v_min = fmin(p->v_min, w->xv[2 * r + 1]);
        p->v_max = fmax(p->v_max, w->xv[2 * r + 1]);
    }
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    pass *p = w->p;
    fd_ensemble *e = p->e;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        const size_t i = p->next_claim;
        if (p->cancelled || i >= p->fail_at) {
            pthread_mutex_unlock(&p->lock);
            break;
        }
        ++p->next_claim;
        pthread_mutex_unlock(&p->lock);

        fd_forcing_reseed(w->load, e->seed, i);
        w->filled = 0;
        fd_status st = fd_driver_run(w->driver, w->load, e->t_end);
        if (st == FD_OK)
            worker_summarise(w);

        pthread_mutex_lock(&p->lock);
        if (st != FD_OK) {
            if (i < p->fail_at) {
                p->fail_at = i;
                p->fail_status = st;
            }
            pthread_cond_broadcast(&p->merged);
            pthread_mutex_unlock(&p->lock);
            continue; /* smaller samples may still need this thread */
        }
        if (p->kind == PASS_PILOT) {
            merge_pilot(w);
            pthread_mutex_unlock(&p->lock);
            continue;
        }
        while (p->next_merge != i && i < p->fail_at && !p->cancelled)
            pthread_cond_wait(&p->merged, &p->lock);
        if (p->next_merge == i && i < p->fail_at && !p->cancelled) {
            merge_sample(w);
            ++p->next_merge;
            if (e->progress && e->progress(p->next_merge, e->samples, e->progress_user) != 0)
                p->cancelled = 1;
            pthread_cond_broadcast(&p->merged);
        }
        pthread_mutex_unlock(&p->lock);
    }
    return NULL;
}

static fd_status worker_setup(worker *w, pass *p, uint64_t *counts)
{
    fd_ensemble *e = p->e;
    const fd_allocator hook = {e->alloc};
    memset(w, 0, sizeof *w);
    w->p = p;
    w->hx.count = counts;
    w->hv.count = counts + e->bins;
    w->hx.lo = e->hist_x.lo;
    w->hx.width = e->hist_x.width;
    w->hv.lo = e->hist_v.lo;
    w->hv.width = e->hist_v.width;
    fd_status st = fd_forcing_clone(e->load, &w->load);
    if (st == FD_OK)
        st = fd_driver_create(&w->driver, e->model, e->dt, &hook);
    if (st == FD_OK)
        st = fd_driver_set_bound(w->driver, e->bound);
    if (st == FD_OK && e->newton_iter > 0)
        st = fd_driver_set_newton(w->driver, e->newton_iter, e->newton_tol);
    if (st == FD_OK)
        st = fd_driver_set_output(w->driver, e->every, worker_output, w);
    return st;
}

static void worker_release(worker *w)
{
    fd_driver_free(&w->driver);
    fd_forcing_free(&w->load);
}

static size_t thread_count(const fd_ensemble *e, size_t work)
{
    size_t n = e->threads;
    if (n == 0) {
        const long online = sysconf(_SC_NPROCESSORS_ONLN);
        n = online > 0 ? (size_t)online : 1;
    }
    return n < work ? n : work;
}

static fd_status run_pass(fd_ensemble *e, pass_kind kind, size_t end, size_t first_row)
{
    const size_t nthreads = thread_count(e, end);
    pass p = {
        .e = e, .kind = kind, .end = end, .first_row = first_row, .fail_at = end,
        .fail_status = FD_OK,
        .x_min = INFINITY, .x_max = -INFINITY, .v_min = INFINITY, .v_max = -INFINITY,
    };
    /* Per worker: the worker, its row buffer, its two histograms. */
    worker *workers = fd__alloc_array(&e->alloc, nthreads, sizeof(worker));
    if (workers)
        memset(workers, 0, nthreads * sizeof(worker));
    double *buffers = fd__alloc_array(&e->alloc, nthreads, 2 * e->rows * sizeof(double));
    uint64_t *counts = fd__alloc_array(&e->alloc, nthreads, 2 * e->bins * sizeof(uint64_t));
    pthread_t *tids = fd__alloc_array(&e->alloc, nthreads, sizeof(pthread_t));
    fd_status st = workers && buffers && counts && tids ? FD_OK : FD_ENOMEM;
    size_t ready = 0; /* workers set up, to be released */
    while (st == FD_OK && ready < nthreads) {
        worker *w = &workers[ready];
        st = worker_setup(w, &p, counts + 2 * e->bins * ready);
        w->xv = buffers + 2 * e->rows * ready;
        if (st != FD_OK)
            worker_release(w);
        else
            ++ready;
    }
    if (st == FD_OK) {
        pthread_mutex_init(&p.lock, NULL);
        pthread_cond_init(&p.merged, NULL);
        /* Worker 0 is this thread. A thread that cannot be started only
         * means fewer workers: the results do not depend on their number. */
        size_t started = 1;
        for (size_t k = 1; k < nthreads; ++k, ++started)
            if (pthread_create(&tids[k], NULL, worker_main, &workers[k]) != 0)
                break;
        worker_main(&workers[0]);
        for (size_t k = 1; k < started; ++k)
            pthread_join(tids[k], NULL);
        pthread_mutex_destroy(&p.lock);
        pthread_cond_destroy(&p.merged);
        if (p.fail_at < end) {
            e->failed_sample = p.fail_at;
            st = p.fail_status;
        } else if (p.cancelled) {
            st = FD_ECANCELLED;
        }
    }
    for (size_t k = 0; k < ready; ++k)
        worker_release(&workers[k]);
    if (st == FD_OK && kind == PASS_PILOT) {
        const double wx = p.x_max > p.x_min ? p.x_max - p.x_min : 1.0;
        const double wv = p.v_max > p.v_min ? p.v_max - p.v_min : 1.0;
        e->x_lo = p.x_min - PILOT_MARGIN * wx;
        e->x_hi = p.x_max + PILOT_MARGIN * wx;
        e->v_lo = p.v_min - PILOT_MARGIN * wv;
        e->v_hi = p.v_max + PILOT_MARGIN * wv;
    }
    fd__free(&e->alloc, tids);
    fd__free(&e->alloc, counts);
    fd__free(&e->alloc, buffers);
    fd__free(&e->alloc, workers);
    return st;
}

fd_status fd_ensemble_run(fd_ensemble *e)
{
    if (!e)
        return FD_ENULL;
    release_results(e);
    const size_t steps = (size_t)round(e->t_end / e->dt);
    e->rows = steps / e->every + 1;
    /* First row r with r K dt >= t_stat (up to rounding of the grid). */
    const double r_stat = ceil(e->t_stat / (e->dt * (double)e->every) - 1e-9);
    const size_t first_row = r_stat > 0.0 ? (size_t)r_stat : 0;

    e->row_x = fd__alloc_array(&e->alloc, e->rows, 2 * sizeof(moments));
    e->hist_x.count = fd__alloc_array(&e->alloc, e->bins, 2 * sizeof(uint64_t));
    if (!e->row_x || !e->hist_x.count) {
        release_results(e);
        return FD_ENOMEM;
    }
    e->row_v = e->row_x + e->rows;
    e->hist_v.count = e->hist_x.count + e->bins;
    memset(e->row_x, 0, 2 * e->rows * sizeof(moments));
    memset(e->hist_x.count, 0, 2 * e->bins * sizeof(uint64_t));
    e->hist_x.outside = e->hist_v.outside = 0;
    e->win_x = e->win_v = (moments){0.0, 0.0, 0.0};

    fd_status st = FD_OK;
    if (!e->fixed_range) {
        const size_t pilot = e->samples < PILOT_SAMPLES ? e->samples : PILOT_SAMPLES;
        st = run_pass(e, PASS_PILOT, pilot, first_row);
    }
    if (st == FD_OK) {
        e->hist_x.lo = e->x_lo;
        e->hist_x.width = (e->x_hi - e->x_lo) / (double)e->bins;
        e->hist_v.lo = e->v_lo;
        e->hist_v.width = (e->v_hi - e->v_lo) / (double)e->bins;
        st = run_pass(e, PASS_MAIN, e->samples, first_row);
    }
    if (st != FD_OK) {
        const size_t failed = e->failed_sample;
        release_results(e);
        e->failed_sample = failed;
        e->have_results = st == FD_EDIVERGED ? -1 : 0;
        return st;
    }
    e->have_results = 1;
    return FD_OK;
}

/* ---- Results ---- */

fd_status fd_ensemble_rows(const fd_ensemble *e, size_t *rows)
{
    if (!e || !rows)
        return FD_ENULL;
    const size_t steps = (size_t)round(e->t_end / e->dt);
    *rows = steps / e->every + 1;
    return FD_OK;
}

fd_status fd_ensemble_moments(const fd_ensemble *e, size_t rows, double *t, double *mean_x,
                              double *var_x, double *mean_v, double *var_v)
{
    if (!e)
        return FD_ENULL;
    if (e->have_results != 1)
        return FD_ESTATE;
    if (rows != e->rows)
        return FD_ESIZE;
    for (size_t r = 0; r < rows; ++r) {
        if (t)
            t[r] = (double)(r * e->every) * e->dt;
        if (mean_x)
            mean_x[r] = e->row_x[r].mean;
        if (var_x)
            var_x[r] = moments_var(&e->row_x[r]);
        if (mean_v)
            mean_v[r] = e->row_v[r].mean;
        if (var_v)
            var_v[r] = moments_var(&e->row_v[r]);
    }
    return FD_OK;
}

fd_status fd_ensemble_stationary(const fd_ensemble *e, double *mean_x, double *var_x,
                                 double *mean_v, double *var_v)
{
    if (!e)
        return FD_ENULL;
    if (e->have_results != 1)
        return FD_ESTATE;
    if (mean_x)
        *mean_x = e->win_x.mean;
    if (var_x)
        *var_x = moments_var(&e->win_x);
    if (mean_v)
        *mean_v = e->win_v.mean;
    if (var_v)
        *var_v = moments_var(&e->win_v);
    return FD_OK;
}

static void pdf_of(const histogram *h, const moments *m, size_t bins, double *centre,
                   double *pdf, double *gauss)
{
    const double total = m->n > 0.0 ? m->n : 1.0;
    const double var = moments_var(m);
    for (size_t b = 0; b < bins; ++b) {
        const double c = h->lo + ((double)b + 0.5) * h->width;
        if (centre)
            centre[b] = c;
        if (pdf)
            pdf[b] = (double)h->count[b] / (total * h->width);
        if (gauss)
            gauss[b] = var > 0.0 ? exp(-0.5 * (c - m->mean) * (c - m->mean) / var) /
                                       sqrt(2.0 * FD_PI * var)
                                 : 0.0;
    }
}

fd_status fd_ensemble_pdf(const fd_ensemble *e, size_t bins, double *x, double *pdf_x,
                          double *gauss_x, double *v, double *pdf_v, double *gauss_v)
{
    if (!e)
        return FD_ENULL;
    if (e->have_results != 1)
        return FD_ESTATE;
    if (bins != e->bins)
        return FD_ESIZE;
    pdf_of(&e->hist_x, &e->win_x, bins, x, pdf_x, gauss_x);
    pdf_of(&e->hist_v, &e->win_v, bins, v, pdf_v, gauss_v);
    return FD_OK;
}

fd_status fd_ensemble_outside(const fd_ensemble *e, uint64_t *x_outside, uint64_t *v_outside)
{
    if (!e || !x_outside || !v_outside)
        return FD_ENULL;
    if (e->have_results != 1)
        return FD_ESTATE;
    *x_outside = e->hist_x.outside;
    *v_outside = e->hist_v.outside;
    return FD_OK;
}

fd_status fd_ensemble_failed_sample(const fd_ensemble *e, size_t *sample)
{
    if (!e || !sample)
        return FD_ENULL;
    if (e->have_results != -1)
        return FD_ESTATE;
    *sample = e->failed_sample;
    return FD_OK;
}
