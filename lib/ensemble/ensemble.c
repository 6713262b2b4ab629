/* SPDX-License-Identifier: MIT */
/*
 * Threaded Monte Carlo with results independent of the thread count.
 *
 * Workers claim sample indices from a shared counter and integrate them
 * independently (each with its own load copy and driver). A finished sample
 * waits in a small reorder buffer and is merged into the statistics only
 * when every smaller index has been: the merge order is the sample order,
 * whatever thread finished first, so the floating-point sums are the same
 * bits on 1 or 64 threads, and no worker idles waiting for a slower one.
 * Memory: two row buffers per worker plus the per-row accumulators,
 * independent of N.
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
/* The statistics count samples in doubles, exact up to 2^53. */
#define ENSEMBLE_MAX_SAMPLES 9007199254740992.0
#define PILOT_SAMPLES 8
#define PILOT_MARGIN 0.25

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
    if (!(round(t_end / dt) <= FD_MAX_STEPS))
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

/* A setter that changes what a run computes makes the last run's results
 * describe another configuration: they are dropped (the getters then return
 * FD_ESTATE) rather than handed out reshaped. */
static void invalidate(fd_ensemble *e) { release_results(e); }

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
    if (samples == 0 || (double)samples > ENSEMBLE_MAX_SAMPLES)
        return FD_ESIZE;
    invalidate(e);
    e->samples = samples;
    return FD_OK;
}

fd_status fd_ensemble_set_seed(fd_ensemble *e, uint64_t seed)
{
    if (!e)
        return FD_ENULL;
    invalidate(e);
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
    invalidate(e);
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
    invalidate(e);
    e->t_stat = t_stat;
    return FD_OK;
}

fd_status fd_ensemble_set_bins(fd_ensemble *e, size_t bins)
{
    if (!e)
        return FD_ENULL;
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
        return FD_ENULL;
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
        return FD_ENULL;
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
        return FD_ENULL;
    fd_status st = fd__newton_status(max_iter, tol);
    if (st != FD_OK)
        return st;
    /* As fd_driver_set_newton: only GL-Newmark has a Newton correction. */
    const fd_frac *op = NULL;
    fd_frac_backend backend = FD_FRAC_MAXWELL;
    fd_duffing_operator(e->model, &op);
    fd_frac_get_backend(op, &backend);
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

/* One finished sample waiting to be merged: its rows and its window summary. */
typedef struct result {
    size_t sample;
    double *xv; /* rows x 2: x, v */
    size_t filled;
    moments wx, wv;
    histogram hx, hv;
} result;

typedef struct pass {
    fd_ensemble *e;
    pass_kind kind;
    size_t end;       /* samples [0, end) */
    size_t first_row; /* first row in the window */
    pthread_mutex_t lock;
    pthread_cond_t changed;
    size_t next_claim, next_merge;
    size_t fail_at; /* smallest failed sample, or end */
    fd_status fail_status;
    int cancelled;
    /* Reorder buffer: `slots` results; a finished sample i waits in
     * slot[i % slots] until every smaller sample is merged. A worker claims
     * sample i only while i < next_merge + slots, so slots never collide, and
     * memory is bounded by `slots`, not by N. */
    size_t slots;
    result **slot;  /* slots entries, NULL = empty */
    result **spare; /* free results, a stack */
    size_t nspare;
    double x_min, x_max, v_min, v_max; /* pilot */
} pass;

typedef struct worker {
    pass *p;
    fd_forcing *load;
    fd_driver *driver;
    result *r; /* being filled by the driver's output */
} worker;

static int worker_output(double t, double x, double v, void *user)
{
    (void)t;
    result *r = ((worker *)user)->r;
    r->xv[2 * r->filled] = x;
    r->xv[2 * r->filled + 1] = v;
    ++r->filled;
    return 0;
}

/* Everything computed from one sample outside the lock. */
static void result_summarise(result *r, const pass *p)
{
    const fd_ensemble *e = p->e;
    r->wx = r->wv = (moments){0.0, 0.0, 0.0};
    if (p->kind == PASS_MAIN) {
        memset(r->hx.count, 0, 2 * e->bins * sizeof(uint64_t));
        r->hx.outside = r->hv.outside = 0;
    }
    for (size_t k = p->first_row; k < r->filled; ++k) {
        const double x = r->xv[2 * k], v = r->xv[2 * k + 1];
        moments_add(&r->wx, x);
        moments_add(&r->wv, v);
        if (p->kind == PASS_MAIN) {
            histogram_add(&r->hx, e->bins, x);
            histogram_add(&r->hv, e->bins, v);
        }
    }
}

/* Under the lock, in sample order. */
static void merge_result(pass *p, const result *r)
{
    fd_ensemble *e = p->e;
    if (p->kind == PASS_PILOT) {
        for (size_t k = p->first_row; k < r->filled; ++k) {
            p->x_min = fmin(p->x_min, r->xv[2 * k]);
            p->x_max = fmax(p->x_max, r->xv[2 * k]);
            p->v_min = fmin(p->v_min, r->xv[2 * k + 1]);
            p->v_max = fmax(p->v_max, r->xv[2 * k + 1]);
        }
        return;
    }
    for (size_t k = 0; k < e->rows; ++k) {
        moments_add(&e->row_x[k], r->xv[2 * k]);
        moments_add(&e->row_v[k], r->xv[2 * k + 1]);
    }
    moments_merge(&e->win_x, &r->wx);
    moments_merge(&e->win_v, &r->wv);
    for (size_t b = 0; b < e->bins; ++b) {
        e->hist_x.count[b] += r->hx.count[b];
        e->hist_v.count[b] += r->hv.count[b];
    }
    e->hist_x.outside += r->hx.outside;
    e->hist_v.outside += r->hv.outside;
}

/* Under the lock: merge every waiting sample that is next in order. */
static void merge_ready(pass *p)
{
    fd_ensemble *e = p->e;
    for (;;) {
        result *r = p->slot[p->next_merge % p->slots];
        if (!r || r->sample != p->next_merge || p->next_merge >= p->fail_at || p->cancelled)
            return;
        merge_result(p, r);
        p->slot[p->next_merge % p->slots] = NULL;
        p->spare[p->nspare++] = r;
        ++p->next_merge;
        if (p->kind == PASS_MAIN && e->progress &&
            e->progress(p->next_merge, e->samples, e->progress_user) != 0)
            p->cancelled = 1;
    }
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    pass *p = w->p;
    fd_ensemble *e = p->e;
    pthread_mutex_lock(&p->lock);
    for (;;) {
        while (!p->cancelled && p->next_claim < p->fail_at &&
               (p->nspare == 0 || p->next_claim >= p->next_merge + p->slots))
            pthread_cond_wait(&p->changed, &p->lock);
        if (p->cancelled || p->next_claim >= p->fail_at)
            break;
        const size_t i = p->next_claim++;
        w->r = p->spare[--p->nspare];
        pthread_mutex_unlock(&p->lock);

        w->r->sample = i;
        w->r->filled = 0;
        fd_forcing_reseed(w->load, e->seed, i);
        const fd_status st = fd_driver_run(w->driver, w->load, e->t_end);
        if (st == FD_OK)
            result_summarise(w->r, p);

        pthread_mutex_lock(&p->lock);
        if (st == FD_OK && i < p->fail_at) {
            p->slot[i % p->slots] = w->r;
            merge_ready(p);
        } else {
            if (st != FD_OK && i < p->fail_at) {
                p->fail_at = i;
                p->fail_status = st;
            }
            p->spare[p->nspare++] = w->r;
        }
        w->r = NULL;
        pthread_cond_broadcast(&p->changed);
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

static fd_status worker_setup(worker *w, pass *p)
{
    fd_ensemble *e = p->e;
    const fd_allocator hook = {e->alloc};
    memset(w, 0, sizeof *w);
    w->p = p;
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

/* Everything a pass allocates, in one place so that one path frees it. */
typedef struct pass_memory {
    worker *workers;
    pthread_t *tids;
    result *results;
    result **pointers; /* slot[] then spare[] */
    double *rows;
    uint64_t *counts;
} pass_memory;

static void pass_memory_free(const fd_alloc_fns *fns, pass_memory *m)
{
    fd__free(fns, m->workers);
    fd__free(fns, m->tids);
    fd__free(fns, m->results);
    fd__free(fns, m->pointers);
    fd__free(fns, m->rows);
    fd__free(fns, m->counts);
}

static fd_status run_pass(fd_ensemble *e, pass_kind kind, size_t end, size_t first_row)
{
    const size_t nthreads = thread_count(e, end);
    const size_t slots = 2 * nthreads;
    pass p = {
        .e = e, .kind = kind, .end = end, .first_row = first_row, .fail_at = end,
        .fail_status = FD_OK, .slots = slots,
        .x_min = INFINITY, .x_max = -INFINITY, .v_min = INFINITY, .v_max = -INFINITY,
    };
    pass_memory mem = {
        .workers = fd__alloc_array(&e->alloc, nthreads, sizeof(worker)),
        .tids = fd__alloc_array(&e->alloc, nthreads, sizeof(pthread_t)),
        .results = fd__alloc_array(&e->alloc, slots, sizeof(result)),
        .pointers = fd__alloc_array(&e->alloc, slots, 2 * sizeof(result *)),
        .rows = fd__alloc_array(&e->alloc, slots, 2 * e->rows * sizeof(double)),
        .counts = fd__alloc_array(&e->alloc, slots, 2 * e->bins * sizeof(uint64_t)),
    };
    fd_status st = mem.workers && mem.tids && mem.results && mem.pointers && mem.rows && mem.counts
                       ? FD_OK
                       : FD_ENOMEM;
    size_t ready = 0; /* workers set up, to be released */
    if (st == FD_OK) {
        p.slot = mem.pointers;
        p.spare = mem.pointers + slots;
        for (size_t k = 0; k < slots; ++k) {
            result *r = &mem.results[k];
            memset(r, 0, sizeof *r);
            r->xv = mem.rows + 2 * e->rows * k;
            r->hx = (histogram){e->hist_x.lo, e->hist_x.width, mem.counts + 2 * e->bins * k, 0};
            r->hv = (histogram){e->hist_v.lo, e->hist_v.width, r->hx.count + e->bins, 0};
            p.slot[k] = NULL;
            p.spare[k] = r;
        }
        p.nspare = slots;
        while (st == FD_OK && ready < nthreads) {
            st = worker_setup(&mem.workers[ready], &p);
            if (st != FD_OK)
                worker_release(&mem.workers[ready]);
            else
                ++ready;
        }
    }
    if (st == FD_OK) {
        pthread_mutex_init(&p.lock, NULL);
        pthread_cond_init(&p.changed, NULL);
        /* Worker 0 is this thread. A thread that cannot be started only
         * means fewer workers: the results do not depend on their number. */
        size_t started = 1;
        for (size_t k = 1; k < nthreads; ++k, ++started)
            if (pthread_create(&mem.tids[k], NULL, worker_main, &mem.workers[k]) != 0)
                break;
        worker_main(&mem.workers[0]);
        for (size_t k = 1; k < started; ++k)
            pthread_join(mem.tids[k], NULL);
        pthread_mutex_destroy(&p.lock);
        pthread_cond_destroy(&p.changed);
        if (p.fail_at < end) {
            e->failed_sample = p.fail_at;
            st = p.fail_status;
        } else if (p.cancelled) {
            st = FD_ECANCELLED;
        }
    }
    for (size_t k = 0; k < ready; ++k)
        worker_release(&mem.workers[k]);
    if (st == FD_OK && kind == PASS_PILOT) {
        const double wx = p.x_max > p.x_min ? p.x_max - p.x_min : 1.0;
        const double wv = p.v_max > p.v_min ? p.v_max - p.v_min : 1.0;
        e->x_lo = p.x_min - PILOT_MARGIN * wx;
        e->x_hi = p.x_max + PILOT_MARGIN * wx;
        e->v_lo = p.v_min - PILOT_MARGIN * wv;
        e->v_hi = p.v_max + PILOT_MARGIN * wv;
    }
    pass_memory_free(&e->alloc, &mem);
    return st;
}

/* Output rows per sample: every K-th of round(t_end / dt) steps, and t = 0. */
static size_t row_count(const fd_ensemble *e)
{
    return (size_t)round(e->t_end / e->dt) / e->every + 1;
}

fd_status fd_ensemble_run(fd_ensemble *e)
{
    if (!e)
        return FD_ENULL;
    release_results(e);
    e->rows = row_count(e);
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
    *rows = row_count(e);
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
