/* SPDX-License-Identifier: MIT */
/* The ensemble engine: statistics against a direct computation, thread
 * invariance, memory independent of N, progress, cancellation, errors
 * (divergence: test_lanes.c). */
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846

typedef struct rig {
    fd_frac *op;
    fd_duffing *model;
    fd_forcing *load;
} rig;

static void rig_make(rig *r, int gl, double eps)
{
    if (gl)
        assert_ok(fd_frac_create_gl(&r->op, 0.5, NULL));
    else
        assert_ok(fd_frac_create_maxwell_log(&r->op, 0.5, 16, 1e-3, 15.0, NULL));
    assert_ok(fd_duffing_create(&r->model, 1.0, 1.0, eps, r->op, NULL));
    assert_ok(fd_forcing_create_spectral(&r->load, 1.0 / (2.0 * PI), 0.2, 40, 0, 0, NULL));
}

static void rig_free(rig *r)
{
    fd_forcing_free(&r->load);
    fd_duffing_free(&r->model);
    fd_frac_free(&r->op);
}

/* Everything the ensemble reports, for byte comparison. */
typedef struct results {
    double mom[5][201];
    double pdf[6][20];
    double stat[4];
    uint64_t outside[2];
} results;

static fd_status run(const rig *r, size_t samples, size_t threads, results *out)
{
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, r->model, r->load, 0.01, 10.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, samples));
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_every(e, 5));
    assert_ok(fd_ensemble_set_bins(e, 20));
    assert_ok(fd_ensemble_set_seed(e, 77));
    fd_status st = fd_ensemble_run(e);
    if (st == FD_OK) {
        size_t rows;
        assert_ok(fd_ensemble_rows(e, &rows));
        assert_int_equal(rows, 201);
        memset(out, 0, sizeof *out);
        assert_ok(fd_ensemble_moments(e, rows, out->mom[0], out->mom[1], out->mom[2],
                                      out->mom[3], out->mom[4]));
        assert_ok(fd_ensemble_pdf(e, 20, out->pdf[0], out->pdf[1], out->pdf[2], out->pdf[3],
                                  out->pdf[4], out->pdf[5]));
        assert_ok(fd_ensemble_stationary(e, &out->stat[0], &out->stat[1], &out->stat[2],
                                         &out->stat[3]));
        assert_ok(fd_ensemble_outside(e, &out->outside[0], &out->outside[1]));
    }
    fd_ensemble_free(&e);
    return st;
}


static void statistics_match_a_direct_computation(void **state)
{
    (void)state;
    /* Sample i is the driver under the load reseeded to (seed, i): rerun
     * them one by one and compute the moments in the plainest way. Two-pass
     * formulas and Welford agree to ~1e-15 relative here; bound 1e-12. */
    rig r;
    rig_make(&r, 0, 1.0);
    results res;
    assert_ok(run(&r, 5, 2, &res));
    static double xs[5][201], vs[5][201];
    fd_test_trace tr[5];
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, r.model, 0.01, NULL));
    for (int i = 0; i < 5; ++i) {
        tr[i] = (fd_test_trace){xs[i], vs[i], 0, 201};
        assert_ok(fd_forcing_reseed(r.load, 77, (uint64_t)i));
        assert_ok(fd_driver_set_output(d, 5, fd_test_keep, &tr[i]));
        assert_ok(fd_driver_run(d, r.load, 10.0));
    }
    double wsum = 0.0, wsq = 0.0, wn = 0.0;
    for (size_t k = 0; k < 201; ++k) {
        double m = 0.0, s = 0.0;
        for (int i = 0; i < 5; ++i)
            m += tr[i].x[k] / 5.0;
        for (int i = 0; i < 5; ++i)
            s += (tr[i].x[k] - m) * (tr[i].x[k] - m) / 4.0;
        assert_close(res.mom[0][k], 0.05 * (double)k, 1e-12, 0.0);
        assert_close(res.mom[1][k], m, 1e-12, 1e-12);
        assert_close(res.mom[2][k], s, 1e-12, 1e-12);
        if (k >= 100) /* window from t_end / 2 = 5 s: rows 100..200 */
            for (int i = 0; i < 5; ++i) {
                wsum += tr[i].x[k];
                wsq += tr[i].x[k] * tr[i].x[k];
                wn += 1.0;
            }
    }
    const double wmean = wsum / wn, wvar = (wsq - wn * wmean * wmean) / (wn - 1.0);
    assert_close(res.stat[0], wmean, 1e-12, 1e-12);
    assert_close(res.stat[1], wvar, 1e-12, 1e-10);
    /* The pdf and what fell outside account for every window value. */
    const double width = res.pdf[0][1] - res.pdf[0][0];
    double mass = 0.0;
    for (int b = 0; b < 20; ++b)
        mass += res.pdf[1][b] * width;
    assert_close(mass + (double)res.outside[0] / wn, 1.0, 1e-12, 0.0);
    fd_driver_free(&d);
    rig_free(&r);
}

static void results_do_not_depend_on_the_thread_count(void **state)
{
    (void)state;
    const int methods[] = {0, 1};
    for (int k = 0; k < 2; ++k) {
        rig r;
        rig_make(&r, methods[k], 2.0);
        static results one, two, three;
        assert_ok(run(&r, 7, 1, &one));
        assert_ok(run(&r, 7, 2, &two));
        assert_ok(run(&r, 7, 3, &three));
        assert_int_equal(memcmp(&one, &two, sizeof one), 0);
        assert_int_equal(memcmp(&one, &three, sizeof one), 0);
        rig_free(&r);
    }
}

/* Peak of live bytes through the hook: a size header per block. Workers
 * allocate concurrently, so the counts are kept under a lock. */
typedef struct tracker {
    size_t live, peak;
    pthread_mutex_t lock;
} tracker;

static void *track_malloc(size_t size, void *user)
{
    tracker *t = user;
    size_t *p = malloc(size + sizeof(max_align_t));
    if (!p)
        return NULL;
    *p = size;
    pthread_mutex_lock(&t->lock);
    t->live += size;
    t->peak = t->live > t->peak ? t->live : t->peak;
    pthread_mutex_unlock(&t->lock);
    return (char *)p + sizeof(max_align_t);
}

static void track_free(void *ptr, void *user)
{
    if (!ptr)
        return;
    tracker *t = user;
    size_t *p = (size_t *)(void *)((char *)ptr - sizeof(max_align_t));
    pthread_mutex_lock(&t->lock);
    t->live -= *p;
    pthread_mutex_unlock(&t->lock);
    free(p);
}

static void *track_realloc(void *ptr, size_t size, void *user)
{
    void *q = track_malloc(size, user);
    if (q && ptr) {
        const size_t old = *(size_t *)(void *)((char *)ptr - sizeof(max_align_t));
        memcpy(q, ptr, old < size ? old : size);
        track_free(ptr, user);
    }
    return q;
}

static size_t peak_bytes(const rig *r, size_t samples, size_t threads)
{
    tracker t = {0, 0, PTHREAD_MUTEX_INITIALIZER};
    fd_allocator *hook = NULL;
    assert_ok(fd_allocator_create(&hook, track_malloc, track_realloc, track_free, &t));
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, r->model, r->load, 0.01, 10.0, hook));
    assert_ok(fd_ensemble_set_samples(e, samples));
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_run(e));
    fd_ensemble_free(&e);
    fd_allocator_free(&hook);
    assert_int_equal(t.live, 0);
    return t.peak;
}

static void memory_grows_only_with_the_log_of_the_sample_count(void **state)
{
    (void)state;
    /* The results are combined in a binary tree of blocks of 64 samples
     * (lib/ensemble/accum.h), which holds at most log2(blocks) + 1 nodes
     * of accumulators at once: NODE bytes each for this rig (1001 rows x 2
     * quantities x a Welford triple, plus 2 x 100 bins, 2 outside counts).
     * Everything else does not depend on N. One thread: N = 32 and 64 are
     * one block each, the same bytes; N = 128 (2 blocks) and 1024 (16)
     * add at most 2 and 5 nodes. Two threads: the workers' allocations
     * may or may not overlap in time (~1.3 kB), so 10 % on top. */
    enum { NODE = (1001 * 2 + 2) * 24 + (2 * 100 + 2) * 8 };
    rig r;
    rig_make(&r, 0, 1.0);
    const size_t one_32 = peak_bytes(&r, 32, 1), one_64 = peak_bytes(&r, 64, 1);
    const size_t one_128 = peak_bytes(&r, 128, 1), one_1024 = peak_bytes(&r, 1024, 1);
    const size_t two_64 = peak_bytes(&r, 64, 2), two_1024 = peak_bytes(&r, 1024, 2);
    print_message("# peak bytes, 1 thread: %zu, %zu, %zu, %zu (N = 32, 64, 128, 1024); 2 "
                  "threads: %zu, %zu (N = 64, 1024); a node %d\n",
                  one_32, one_64, one_128, one_1024, two_64, two_1024, (int)NODE);
    assert_int_equal(one_32, one_64);
    assert_true(one_128 <= one_64 + 2 * NODE);
    assert_true(one_1024 <= one_64 + 5 * NODE);
    assert_true((double)two_1024 <= 1.1 * (double)(two_64 + 5 * NODE));
    rig_free(&r);
}

typedef struct progress_log {
    size_t calls, last, total, stop_at;
} progress_log;

static int on_progress(size_t done, size_t total, void *user)
{
    progress_log *p = user;
    if (done != p->last + 1)
        p->last = SIZE_MAX; /* out of order: poisons the check below */
    else
        p->last = done;
    p->total = total;
    ++p->calls;
    return p->stop_at && done >= p->stop_at;
}

static void progress_is_reported_in_order_and_can_cancel(void **state)
{
    (void)state;
    rig r;
    rig_make(&r, 0, 1.0);
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, r.model, r.load, 0.01, 2.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 12));
    assert_ok(fd_ensemble_set_threads(e, 2));
    progress_log p = {0};
    assert_ok(fd_ensemble_set_progress(e, on_progress, &p));
    assert_ok(fd_ensemble_run(e));
    assert_int_equal(p.calls, 12);
    assert_int_equal(p.last, 12);
    assert_int_equal(p.total, 12);
    p = (progress_log){.stop_at = 3};
    assert_status(fd_ensemble_run(e), FD_ECANCELLED);
    /* Cancelled on a worker thread, said on this one. */
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_run: cancelled by the progress callback");
    assert_int_equal(p.calls, 3);
    double v;
    assert_status(fd_ensemble_stationary(e, NULL, &v, NULL, NULL), FD_ESTATE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_stationary: no results: call fd_ensemble_run first");
    fd_ensemble_free(&e);
    rig_free(&r);
}

static void ensemble_rejects_bad_input(void **state)
{
    (void)state;
    rig r;
    rig_make(&r, 0, 1.0);
    fd_ensemble *e = (fd_ensemble *)(uintptr_t)0x1234;
    assert_status(fd_ensemble_create(NULL, r.model, r.load, 0.01, 1, NULL), FD_ENULL);
    assert_status(fd_ensemble_create(&e, NULL, r.load, 0.01, 1, NULL), FD_ENULL);
    assert_status(fd_ensemble_create(&e, r.model, NULL, 0.01, 1, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_create: load is NULL");
    assert_status(fd_ensemble_create(&e, r.model, r.load, 0.0, 1, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_create: dt = 0 must be > 0");
    assert_status(fd_ensemble_create(&e, r.model, r.load, 0.01, -1, NULL), FD_EDOMAIN);
    assert_status(fd_ensemble_create(&e, r.model, r.load, NAN, 1, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_create: dt is NaN or infinite (nan)");
    assert_status(fd_ensemble_create(&e, r.model, r.load, 1e-300, 1e300, NULL), FD_ESIZE);
    assert_ptr_equal(e, (fd_ensemble *)(uintptr_t)0x1234);
    assert_ok(fd_ensemble_create(&e, r.model, r.load, 0.01, 1.0, NULL));
    assert_status(fd_ensemble_set_samples(e, 0), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_set_samples: samples = 0 must be >= 1");
    assert_status(fd_ensemble_set_samples(e, SIZE_MAX), FD_ESIZE); /* past 2^53 */
    assert_status(fd_ensemble_set_threads(e, 5000), FD_ESIZE);
    assert_status(fd_ensemble_set_every(e, 0), FD_ESIZE);
    assert_status(fd_ensemble_set_bins(e, 0), FD_ESIZE);
    assert_status(fd_ensemble_set_window(e, 2.0), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_set_window: t_stat = 2 outside [0, t_end = 1]");
    assert_status(fd_ensemble_set_window(e, -1.0), FD_EDOMAIN);
    assert_status(fd_ensemble_set_window(e, NAN), FD_ENOTFINITE);
    assert_status(fd_ensemble_set_range(e, 1, 1, 0, 1), FD_EDOMAIN);
    assert_status(fd_ensemble_set_range(e, 0, 1, 0, INFINITY), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_set_range: v_hi is NaN or infinite (inf)");
    assert_status(fd_ensemble_set_bound(e, 0), FD_EDOMAIN);
    assert_status(fd_ensemble_set_newton(e, 3, 0.0), FD_EDOMAIN);
    assert_status(fd_ensemble_set_samples(NULL, 1), FD_ENULL);
    assert_status(fd_ensemble_set_seed(NULL, 1), FD_ENULL);
    assert_status(fd_ensemble_set_progress(NULL, NULL, NULL), FD_ENULL);
    assert_status(fd_ensemble_run(NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_run: ensemble is NULL");
    double v[400];
    uint64_t o1, o2;
    size_t rows = 0, failed;
    assert_ok(fd_ensemble_rows(e, &rows));
    assert_int_equal(rows, 101);
    assert_status(fd_ensemble_moments(e, rows, v, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_ensemble_pdf(e, 100, v, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_ensemble_outside(e, &o1, &o2), FD_ESTATE);
    assert_status(fd_ensemble_failed_sample(e, &failed), FD_ESTATE);
    assert_ok(fd_ensemble_set_samples(e, 2));
    assert_ok(fd_ensemble_run(e));
    assert_status(fd_ensemble_moments(e, rows + 1, v, NULL, NULL, NULL, NULL), FD_ESIZE);
    assert_status(fd_ensemble_pdf(e, 99, v, NULL, NULL, NULL, NULL, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_pdf: bins = 99 must be the configured 100");
    assert_status(fd_ensemble_outside(e, NULL, &o2), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_outside: x_outside is NULL");
    assert_status(fd_ensemble_failed_sample(e, &failed), FD_ESTATE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_failed_sample: the last run did not diverge");
    fd_ensemble_free(&e);
    fd_ensemble_free(NULL);
    /* Beyond RK4's stability limit the ensemble, like the driver, uses
     * ETD-RK4 rather than refusing. */
    fd_frac *paper = NULL;
    fd_duffing *pm = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&paper, 0.5, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_duffing_create(&pm, 1, 1, 1, paper, NULL));
    assert_ok(fd_ensemble_create(&e, pm, r.load, 0.01, 1.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 2));
    assert_ok(fd_ensemble_run(e));
    fd_ensemble_free(&e);
    fd_duffing_free(&pm);
    fd_frac_free(&paper);
    rig_free(&r);
}

/* A finished run's results belong to its settings (issue: set_bins(5) then
 * fd_ensemble_pdf(e, 5) returned the first 5 bins of the old 100-bin
 * histogram; after set_every(10), fd_ensemble_rows gave a count that
 * fd_ensemble_moments refused). Every setter that changes the computation
 * drops them; threads and progress do not; Newton on a bank is refused as
 * by the driver. */
static void setters_after_a_run_invalidate_its_results(void **state)
{
    (void)state;
    rig r;
    rig_make(&r, 0, 1.0);
    fd_ensemble *e = NULL;
    double v[1000];
    size_t rows = 0;
    assert_ok(fd_ensemble_create(&e, r.model, r.load, 0.01, 1.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 2));
    assert_ok(fd_ensemble_run(e));
    assert_ok(fd_ensemble_pdf(e, 100, v, NULL, NULL, NULL, NULL, NULL));
    assert_ok(fd_ensemble_set_threads(e, 1)); /* results do not depend on it */
    assert_ok(fd_ensemble_set_progress(e, NULL, NULL));
    assert_ok(fd_ensemble_pdf(e, 100, v, NULL, NULL, NULL, NULL, NULL));
    assert_status(fd_ensemble_set_newton(e, 3, 1e-12), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_set_newton: backend is a Maxwell "
                                                 "bank, not GL: no Newmark step");
    assert_ok(fd_ensemble_pdf(e, 100, v, NULL, NULL, NULL, NULL, NULL)); /* refused: no change */

    assert_ok(fd_ensemble_set_bins(e, 5));
    assert_status(fd_ensemble_pdf(e, 5, v, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_ensemble_pdf(e, 100, v, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_ok(fd_ensemble_run(e));
    assert_ok(fd_ensemble_pdf(e, 5, v, NULL, NULL, NULL, NULL, NULL));

    assert_ok(fd_ensemble_set_every(e, 10));
    assert_ok(fd_ensemble_rows(e, &rows));
    assert_int_equal(rows, 11); /* what the next run writes */
    assert_status(fd_ensemble_moments(e, rows, v, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_ok(fd_ensemble_run(e));
    assert_ok(fd_ensemble_moments(e, rows, v, NULL, NULL, NULL, NULL));

    /* Each other setter that changes the computation. */
    for (int k = 0; k < 5; ++k) {
        assert_ok(fd_ensemble_run(e));
        assert_ok(fd_ensemble_stationary(e, NULL, NULL, NULL, NULL));
        switch (k) {
        case 0: assert_ok(fd_ensemble_set_samples(e, 3)); break;
        case 1: assert_ok(fd_ensemble_set_seed(e, 9)); break;
        case 2: assert_ok(fd_ensemble_set_window(e, 0.2)); break;
        case 3: assert_ok(fd_ensemble_set_range(e, -1, 1, -1, 1)); break;
        default: assert_ok(fd_ensemble_set_bound(e, 1e9)); break;
        }
        assert_status(fd_ensemble_stationary(e, NULL, NULL, NULL, NULL), FD_ESTATE);
        uint64_t o1, o2;
        assert_status(fd_ensemble_outside(e, &o1, &o2), FD_ESTATE);
    }
    fd_ensemble_free(&e);
    rig_free(&r);

    /* On GL the Newton setter works, and it too drops the results. */
    rig_make(&r, 1, 1.0);
    assert_ok(fd_ensemble_create(&e, r.model, r.load, 0.01, 0.5, NULL));
    assert_ok(fd_ensemble_set_samples(e, 2));
    assert_ok(fd_ensemble_run(e));
    assert_ok(fd_ensemble_set_newton(e, 3, 1e-12));
    assert_status(fd_ensemble_stationary(e, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_ok(fd_ensemble_run(e));
    assert_ok(fd_ensemble_stationary(e, NULL, NULL, NULL, NULL));
    fd_ensemble_free(&e);
    rig_free(&r);
}

/* ---- Calls on an ensemble from callbacks of its own run (issue 26) ----
 * Every setter, run and free called from the progress callback (on the
 * merging thread) or from a system's user element (on the workers, several
 * at once) returned FD_OK and corrupted the run (ASan: heap-use-after-free,
 * SEGV). They must be refused with FD_ESTATE, the result getters too, and
 * the run's results must be those of an undisturbed run, bit for bit. */

enum { M_SAMPLES = 130, M_ROWS = 41, M_BINS = 20 }; /* 3 blocks; 2 s every 5 steps */

/* What the callbacks saw, counted atomically (the elements run on several
 * workers at once). e == NULL: a callback that leaves the ensemble alone. */
typedef struct meddler {
    fd_ensemble *e;
    atomic_int calls, wrong, said;
} meddler;

/* `call` on m->e must be refused: FD_ESTATE, with a fresh message that
 * names it and says why. The first wrong one is printed. */
static void refused(meddler *m, fd_status st, const char *call)
{
    const size_t n = fd_test_called_name(call);
    const char *msg = fd_last_error_message();
    if (st == FD_ESTATE && strncmp(msg, call, n) == 0 && msg[n] == ':' &&
        strstr(msg, "a run of this ensemble"))
        return;
    atomic_fetch_add(&m->wrong, 1);
    if (atomic_exchange(&m->said, 1) == 0)
        print_message("# %s: %s, \"%s\"\n", call, fd_status_string(st), msg);
}
#define REFUSED(m, call) refused((m), (fd_test_prime_error(#call), (call)), #call)

static void meddle(meddler *m)
{
    fd_ensemble *e = m->e, *h = e;
    if (!e)
        return;
    atomic_fetch_add(&m->calls, 1);
    double d[M_SAMPLES];
    uint64_t o1, o2;
    size_t k;
    REFUSED(m, fd_ensemble_set_samples(e, 3));
    REFUSED(m, fd_ensemble_set_seed(e, 9));
    REFUSED(m, fd_ensemble_set_threads(e, 1));
    REFUSED(m, fd_ensemble_set_every(e, 2));
    REFUSED(m, fd_ensemble_set_window(e, 0.5));
    REFUSED(m, fd_ensemble_set_bins(e, 7));
    REFUSED(m, fd_ensemble_set_range(e, -1, 1, -1, 1));
    REFUSED(m, fd_ensemble_set_bound(e, 5.0));
    REFUSED(m, fd_ensemble_set_newton(e, 3, 1e-9));
    REFUSED(m, fd_ensemble_set_progress(e, NULL, NULL));
    REFUSED(m, fd_ensemble_add_barrier(e, 0, 0.25));
    REFUSED(m, fd_ensemble_clear_barriers(e));
    REFUSED(m, fd_ensemble_set_one_sided(e, 1));
    REFUSED(m, fd_ensemble_set_peak_window(e, 1));
    REFUSED(m, fd_ensemble_set_shard(e, 0, 1));
    REFUSED(m, fd_ensemble_run(e));
    static const unsigned char junk[64];
    const void *part = junk;
    const size_t size = sizeof junk;
    REFUSED(m, fd_ensemble_merge_partials(e, "", &part, &size, 1, NULL));
    /* The results are being computed: no getter hands them out. */
    REFUSED(m, fd_ensemble_moments(e, M_ROWS, d, d, NULL, NULL, NULL));
    REFUSED(m, fd_ensemble_quantity_moments(e, 1, M_ROWS, NULL, d, NULL));
    REFUSED(m, fd_ensemble_stationary(e, d, NULL, NULL, NULL));
    REFUSED(m, fd_ensemble_quantity_stationary(e, 1, d, NULL));
    REFUSED(m, fd_ensemble_pdf(e, M_BINS, d, NULL, NULL, NULL, NULL, NULL));
    REFUSED(m, fd_ensemble_quantity_pdf(e, 1, M_BINS, d, NULL, NULL));
    REFUSED(m, fd_ensemble_outside(e, &o1, &o2));
    REFUSED(m, fd_ensemble_quantity_outside(e, 1, &o1));
    REFUSED(m, fd_ensemble_failed_sample(e, &k));
    REFUSED(m, fd_ensemble_passage(e, 0, M_ROWS, d, NULL, NULL));
    REFUSED(m, fd_ensemble_peaks(e, 0, M_SAMPLES, d, NULL, NULL));
    REFUSED(m, fd_ensemble_crossings(e, 0, d, NULL, NULL));
    REFUSED(m, fd_ensemble_partial_size(e, 0, &k));
    REFUSED(m, fd_ensemble_partial_write(e, "", d, sizeof d));
    /* fd_ensemble_free returns nothing: it leaves the handle and says why. */
    fd_test_prime_error("fd_ensemble_free");
    fd_ensemble_free(&h);
    refused(m, h == e ? FD_ESTATE : FD_OK, "fd_ensemble_free(&h)");
    /* What a run does not change is still answered. */
    size_t rows = 0, q = 0, b = 0;
    if (fd_ensemble_rows(e, &rows) != FD_OK || rows != M_ROWS ||
        fd_ensemble_quantities(e, &q) != FD_OK || q != 2 ||
        fd_ensemble_barriers(e, &b) != FD_OK || b != 1)
        atomic_fetch_add(&m->wrong, 1);
}

static int meddling_progress(size_t done, size_t total, void *user)
{
    (void)done;
    (void)total;
    meddle(user);
    return 0;
}

/* A linear spring k = 0.5 that meddles at each sample's start. */
static int meddling_element(double d, double ddot, double t, double *force, double *dforce_dd,
                            double *dforce_dddot, void *user)
{
    (void)ddot;
    if (t == 0.0)
        meddle(user);
    *force = 0.5 * d;
    if (dforce_dd)
        *dforce_dd = 0.5;
    if (dforce_dddot)
        *dforce_dddot = 0.0;
    return 0;
}

/* Everything a run reports, for byte comparison. */
typedef struct outcome {
    double mom[5][M_ROWS], pdf[6][M_BINS], stat[4], pass[3][M_ROWS], peaks[M_SAMPLES];
    double fit[2], cross[3];
    uint64_t outside[2];
} outcome;

/* how: 0 undisturbed, 1 meddling from the progress callback, 2 from the
 * system's user element. Frees e. */
static void run_meddled(fd_ensemble *e, meddler *m, int how, outcome *out)
{
    m->e = how ? e : NULL;
    assert_ok(fd_ensemble_set_samples(e, M_SAMPLES));
    assert_ok(fd_ensemble_set_threads(e, 2));
    assert_ok(fd_ensemble_set_every(e, 5));
    assert_ok(fd_ensemble_set_bins(e, M_BINS));
    assert_ok(fd_ensemble_set_seed(e, 77));
    assert_ok(fd_ensemble_add_barrier(e, 0, 0.5));
    if (how == 1)
        assert_ok(fd_ensemble_set_progress(e, meddling_progress, m));
    assert_ok(fd_ensemble_run(e));
    memset(out, 0, sizeof *out);
    assert_ok(fd_ensemble_moments(e, M_ROWS, out->mom[0], out->mom[1], out->mom[2],
                                  out->mom[3], out->mom[4]));
    assert_ok(fd_ensemble_pdf(e, M_BINS, out->pdf[0], out->pdf[1], out->pdf[2], out->pdf[3],
                              out->pdf[4], out->pdf[5]));
    assert_ok(fd_ensemble_stationary(e, &out->stat[0], &out->stat[1], &out->stat[2],
                                     &out->stat[3]));
    assert_ok(fd_ensemble_outside(e, &out->outside[0], &out->outside[1]));
    assert_ok(fd_ensemble_passage(e, 0, M_ROWS, out->pass[0], out->pass[1], out->pass[2]));
    assert_ok(fd_ensemble_peaks(e, 0, M_SAMPLES, out->peaks, &out->fit[0], &out->fit[1]));
    assert_ok(fd_ensemble_crossings(e, 0, &out->cross[0], &out->cross[1], &out->cross[2]));
    /* The handle still works: rerun it without the meddling. */
    m->e = NULL;
    assert_ok(fd_ensemble_run(e));
    fd_ensemble_free(&e);
}

static void calls_from_the_progress_callback_are_refused(void **state)
{
    (void)state;
    rig r;
    rig_make(&r, 0, 1.0);
    static outcome calm, meddled;
    meddler m = {0};
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, r.model, r.load, 0.01, 2.0, NULL));
    run_meddled(e, &m, 0, &calm);
    assert_ok(fd_ensemble_create(&e, r.model, r.load, 0.01, 2.0, NULL));
    run_meddled(e, &m, 1, &meddled);
    assert_int_equal(m.calls, M_SAMPLES);
    assert_int_equal(m.wrong, 0);
    assert_int_equal(memcmp(&calm, &meddled, sizeof calm), 0);
    rig_free(&r);
}

static void calls_from_a_user_element_are_refused(void **state)
{
    (void)state;
    rig r;
    rig_make(&r, 0, 1.0);
    meddler m = {0};
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.0, 0.0));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 1.0, r.op));
    assert_ok(fd_system_add_element(s, 0, FD_GROUND, meddling_element, &m));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    static outcome calm, meddled;
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create_system(&e, s, r.load, 0.01, 2.0, NULL));
    run_meddled(e, &m, 0, &calm);
    assert_int_equal(m.calls, 0);
    assert_ok(fd_ensemble_create_system(&e, s, r.load, 0.01, 2.0, NULL));
    run_meddled(e, &m, 2, &meddled);
    assert_true(m.calls >= M_SAMPLES);
    assert_int_equal(m.wrong, 0);
    assert_int_equal(memcmp(&calm, &meddled, sizeof calm), 0);
    fd_system_free(&s);
    rig_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(statistics_match_a_direct_computation),
        cmocka_unit_test(results_do_not_depend_on_the_thread_count),
        cmocka_unit_test(memory_grows_only_with_the_log_of_the_sample_count),
        cmocka_unit_test(progress_is_reported_in_order_and_can_cancel),
        cmocka_unit_test(ensemble_rejects_bad_input),
        cmocka_unit_test(setters_after_a_run_invalidate_its_results),
        cmocka_unit_test(calls_from_the_progress_callback_are_refused),
        cmocka_unit_test(calls_from_a_user_element_are_refused),
    };
    return cmocka_run_group_tests_name("ensemble", tests, NULL, NULL);
}
