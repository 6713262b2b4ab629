/* SPDX-License-Identifier: MIT */
/* The fd_subset handle over a user's response (rare.h): every setter's
 * refusals, the run's (shapes, NaN, a response's error), Pf = 1, no
 * failure by max_levels, chains that barely move, plain Monte Carlo
 * against hand-computed binomial figures, cancellation, calls from the
 * callbacks, and allocation failures at every site. Small runs (N = 100
 * to 10000, dimension <= 3): the statistics are test_subset.c's. */
#include <string.h>

#include "fd_test.h"

static double upper_tail(double b) { return 0.5 * erfc(b / sqrt(2.0)); } /* Phi(-b) */

/* y = theta_0 (dimension >= 1). */
static fd_status first(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i)
        y[i] = theta[i * dim];
    return FD_OK;
}

static fd_subset *made(size_t dim, fd_subset_response_fn fn, void *user, double threshold)
{
    fd_subset *s = NULL;
    assert_ok(fd_subset_create(&s, dim, fn, user, threshold, NULL));
    return s;
}

static void setters_refuse_bad_values(void **state)
{
    (void)state;
    fd_subset *s = NULL;
    assert_status(fd_subset_create(NULL, 1, first, NULL, 1.0, NULL), FD_ENULL);
    assert_status(fd_subset_create(&s, 1, NULL, NULL, 1.0, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_subset_create: fn is NULL");
    assert_status(fd_subset_create(&s, 0, first, NULL, 1.0, NULL), FD_ESIZE);
    assert_status(fd_subset_create(&s, ((size_t)1 << 26) + 1, first, NULL, 1.0, NULL),
                  FD_ESIZE);
    assert_status(fd_subset_create(&s, 1, first, NULL, NAN, NULL), FD_ENOTFINITE);
    assert_status(fd_subset_create(&s, 1, first, NULL, INFINITY, NULL), FD_ENOTFINITE);
    assert_null(s);
    s = made(2, first, NULL, 1.0);
    assert_status(fd_subset_set_estimator(NULL, FD_SUBSET_SUBSET), FD_ENULL);
    assert_status(fd_subset_set_estimator(s, (fd_subset_estimator)0), FD_EDOMAIN);
    assert_status(fd_subset_set_estimator(s, (fd_subset_estimator)3), FD_EDOMAIN);
    assert_status(fd_subset_set_p0(NULL, 0.1), FD_ENULL);
    assert_status(fd_subset_set_p0(s, NAN), FD_ENOTFINITE);
    assert_status(fd_subset_set_p0(s, 0.0), FD_EDOMAIN);
    assert_status(fd_subset_set_p0(s, -0.1), FD_EDOMAIN);
    assert_status(fd_subset_set_p0(s, 0.51), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_subset_set_p0: p0 = 0.51 outside (0, 0.5]");
    assert_ok(fd_subset_set_p0(s, 0.5));
    assert_status(fd_subset_set_level_samples(NULL, 100), FD_ENULL);
    assert_status(fd_subset_set_level_samples(s, 0), FD_ESIZE);
#if SIZE_MAX > 0xFFFFFFFFu
    assert_status(fd_subset_set_level_samples(s, ((size_t)1 << 32) + 1), FD_ESIZE);
    assert_status(fd_subset_set_samples(s, ((size_t)1 << 53) + 1), FD_ESIZE);
#endif
    assert_status(fd_subset_set_max_levels(NULL, 3), FD_ENULL);
    assert_status(fd_subset_set_max_levels(s, 0), FD_ESIZE);
    assert_status(fd_subset_set_max_levels(s, 1001), FD_ESIZE);
    assert_ok(fd_subset_set_max_levels(s, 1000));
    assert_status(fd_subset_set_move(NULL, FD_SUBSET_MOVE_ACS), FD_ENULL);
    assert_status(fd_subset_set_move(s, (fd_subset_move)0), FD_EDOMAIN);
    assert_status(fd_subset_set_move(s, (fd_subset_move)3), FD_EDOMAIN);
    assert_status(fd_subset_set_samples(NULL, 10), FD_ENULL);
    assert_status(fd_subset_set_samples(s, 0), FD_ESIZE);
    assert_status(fd_subset_set_seed(NULL, 1), FD_ENULL);
    assert_status(fd_subset_set_threads(NULL, 1), FD_ENULL);
    assert_status(fd_subset_set_threads(s, 4097), FD_ESIZE);
    assert_ok(fd_subset_set_threads(s, 4096));
    assert_status(fd_subset_set_progress(NULL, NULL, NULL), FD_ENULL);
    assert_status(fd_subset_run(NULL), FD_ENULL);
    /* A user's response has no barriers, sides, rows or bound. */
    assert_status(fd_subset_add_barrier(s, 0, 1.0), FD_EBACKEND);
    assert_status(fd_subset_set_one_sided(s, 1), FD_EBACKEND);
    assert_status(fd_subset_set_every(s, 2), FD_EBACKEND);
    assert_status(fd_subset_set_bound(s, 1.0), FD_EBACKEND);
    /* No results yet. */
    double pf;
    size_t count;
    assert_status(fd_subset_result(NULL, &pf, NULL, NULL, NULL, NULL, NULL), FD_ENULL);
    assert_status(fd_subset_result(s, &pf, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_subset_level(s, 0, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_subset_ccdf_size(s, &count), FD_ESTATE);
    assert_status(fd_subset_ccdf_size(s, NULL), FD_ENULL);
    assert_status(fd_subset_ccdf(s, 0, NULL, NULL), FD_ESTATE);
    fd_subset_free(&s);
    assert_null(s);
    fd_subset_free(&s);
    fd_subset_free(NULL);
}

static void run_refuses_bad_shapes(void **state)
{
    (void)state;
    fd_subset *s = made(1, first, NULL, 2.0);
    assert_ok(fd_subset_set_p0(s, 0.3)); /* 1 / p0 = 3.33 */
    assert_status(fd_subset_run(s), FD_EDOMAIN);
    assert_non_null(strstr(fd_last_error_message(), "p0 = 0.3"));
    assert_non_null(strstr(fd_last_error_message(), "N = 1000"));
    assert_ok(fd_subset_set_p0(s, 0.1));
    assert_ok(fd_subset_set_level_samples(s, 1005)); /* p0 N = 100.5 */
    assert_status(fd_subset_run(s), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_subset_run: p0 N = 0.1 x 1005 = 100.5 must be an integer (the "
                        "chains' count) and N a multiple of 1 / p0");
    assert_ok(fd_subset_set_level_samples(s, 50)); /* < 10 / p0 */
    assert_status(fd_subset_run(s), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_subset_run: N = 50 samples per level must "
                                                 "be >= 10 / p0 = 100 (p0 = 0.1)");
    /* Plain Monte Carlo does not use p0 or N. */
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_set_samples(s, 100));
    assert_ok(fd_subset_run(s));
    fd_subset_free(&s);
    /* A level's N x dim beyond 2^30 doubles: refused before allocating. */
    s = made((size_t)1 << 26, first, NULL, 2.0);
    assert_status(fd_subset_run(s), FD_ESIZE);
    fd_subset_free(&s);
}

static void every_sample_failing_gives_one(void **state)
{
    (void)state;
    fd_subset *s = made(3, first, NULL, -100.0);
    assert_ok(fd_subset_run(s));
    double pf, cov, lo, hi, p, t, c, g, a;
    size_t m, ev, np;
    assert_ok(fd_subset_result(s, &pf, &cov, &lo, &hi, &m, &ev));
    assert_true(pf == 1.0 && cov == 0.0 && lo == 1.0 && hi == 1.0);
    assert_int_equal(m, 1);
    assert_int_equal(ev, 1000);
    assert_ok(fd_subset_level(s, 0, &t, &p, &c, &g, &a));
    assert_true(t == -100.0 && p == 1.0 && c == 0.0 && g == 0.0 && isnan(a));
    assert_status(fd_subset_level(s, 1, &t, NULL, NULL, NULL, NULL), FD_ESIZE);
    assert_ok(fd_subset_ccdf_size(s, &np));
    assert_int_equal(np, 1000);
    double y[1000], pp[1000];
    assert_status(fd_subset_ccdf(s, 999, y, pp), FD_ESIZE);
    assert_ok(fd_subset_ccdf(s, np, y, pp));
    for (size_t i = 0; i < np; ++i)
        assert_true(pp[i] == (double)(np - i) / 1000.0);
    fd_subset_free(&s);
}

static void no_failure_by_max_levels_gives_the_bound(void **state)
{
    (void)state;
    fd_subset *s = made(2, first, NULL, 100.0);
    assert_ok(fd_subset_set_max_levels(s, 3));
    assert_ok(fd_subset_run(s));
    double pf, cov, lo, hi, p[3];
    size_t m, ev;
    assert_ok(fd_subset_result(s, &pf, &cov, &lo, &hi, &m, &ev));
    assert_true(pf == 0.0 && isinf(cov) && lo == 0.0);
    assert_int_equal(m, 3);
    assert_int_equal(ev, 1000 + 2 * 900); /* aCS: every candidate differs */
    for (size_t j = 0; j < 3; ++j)
        assert_ok(fd_subset_level(s, j, NULL, &p[j], NULL, NULL, NULL));
    assert_true(p[2] == 0.0);
    /* p0 = 0.1 but where a rejected chain's repeated states tie at the
     * (p0 N)-th largest (then 0.099, 0.101, ...). The bound is p_0 p_1
     * (1 - 0.05^(1/1000)): 2.9912495450953316e-05 with p = 0.1 twice
     * (by hand), to a few roundings. */
    assert_true(p[0] == 0.1 && p[1] > 0.05 && p[1] < 0.2);
    assert_close(hi, 2.9912495450953316e-05 * (p[0] / 0.1) * (p[1] / 0.1), 0.0, 1e-13);
    fd_subset_free(&s);
}

/* Chains from one seed: y = theta_0 where theta_0 reaches the largest
 * theta_0 of the first call (level 0's 1000 samples), else 0. Level 0 has
 * one sample above the 999 tied at 0: the one seed of all 100 chains
 * (aCS's spread falls back to 1), and few candidates move. */
typedef struct one_seed {
    double c;
    int set;
} one_seed;

static fd_status one_seed_response(size_t count, size_t dim, const double *theta, double *y,
                                   void *user)
{
    one_seed *o = user;
    if (!o->set) {
        o->c = -INFINITY;
        for (size_t i = 0; i < count; ++i)
            o->c = fmax(o->c, theta[i * dim]);
        o->set = 1;
    }
    for (size_t i = 0; i < count; ++i)
        y[i] = theta[i * dim] >= o->c ? theta[i * dim] : 0.0;
    return FD_OK;
}

/* Chains that barely move: y = theta_0 only where the low bits of
 * theta_0 hit 3 in 1000, else -1: each candidate is accepted with
 * probability ~ 0.003, so most levels have one or no moving chain. */
static fd_status sparse_response(size_t count, size_t dim, const double *theta, double *y,
                                 void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i) {
        uint64_t bits;
        memcpy(&bits, &theta[i * dim], sizeof bits);
        y[i] = (bits >> 8) % 1000 < 3 ? theta[i * dim] : -1.0;
    }
    return FD_OK;
}

static void chains_that_barely_move_still_estimate(void **state)
{
    (void)state;
    for (int move = FD_SUBSET_MOVE_ACS; move <= FD_SUBSET_MOVE_MMA; ++move) {
        one_seed o = {0.0, 0};
        fd_subset *s = made(2, one_seed_response, &o, 3.5);
        assert_ok(fd_subset_set_move(s, (fd_subset_move)move));
        assert_ok(fd_subset_run(s));
        double pf, cov, p;
        size_t m;
        assert_ok(fd_subset_result(s, &pf, &cov, NULL, NULL, &m, NULL));
        assert_ok(fd_subset_level(s, 0, NULL, &p, NULL, NULL, NULL));
        assert_true(p == 0.001); /* the strict side of the tie at 0 */
        /* One seed: a crude estimate of P(theta_0 >= 3.5) = 2.3e-4 (the
         * seed is level 0's largest of 1000, so P(Y > 0) ~ 1e-3): within
         * a factor 10. */
        print_message("# one seed, move %d: Pf %.3g (exact %.3g), c.o.v. %.3g, %zu levels\n",
                      move, pf, upper_tail(3.5), cov, m);
        assert_true(pf > 0.1 * upper_tail(3.5) && pf < 10.0 * upper_tail(3.5));
        assert_true(isfinite(cov) && cov > 0.0);
        fd_subset_free(&s);

        s = made(1, sparse_response, NULL, 2.0);
        assert_ok(fd_subset_set_move(s, (fd_subset_move)move));
        assert_ok(fd_subset_set_max_levels(s, 6));
        assert_ok(fd_subset_run(s));
        double lo, hi;
        assert_ok(fd_subset_result(s, &pf, &cov, &lo, &hi, &m, NULL));
        print_message("# sparse, move %d: Pf %.3g (exact %.3g), c.o.v. %.3g, %zu levels\n",
                      move, pf, 0.003 * upper_tail(2.0), cov, m);
        assert_true(pf >= 0.0 && pf <= 1.0 && lo <= pf && pf <= hi && m >= 1 && m <= 6);
        for (size_t j = 1; j < m; ++j) {
            double a;
            assert_ok(fd_subset_level(s, j, NULL, &p, NULL, NULL, &a));
            assert_true(a >= 0.0 && a <= 1.0 && p >= 0.0 && p <= 1.0);
        }
        fd_subset_free(&s);
    }
}

/* Fails exactly every 250th evaluation: N_F known without randomness. */
static fd_status every_250th(size_t count, size_t dim, const double *theta, double *y,
                             void *user)
{
    (void)dim;
    (void)theta;
    size_t *calls = user;
    for (size_t i = 0; i < count; ++i)
        y[i] = (*calls)++ % 250 == 0 ? 1.0 : 0.0;
    return FD_OK;
}

static void monte_carlo_matches_binomial_figures(void **state)
{
    (void)state;
    size_t calls = 0;
    fd_subset *s = made(1, every_250th, &calls, 0.5);
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_run(s)); /* default 10000 samples: N_F = 40 */
    double pf, cov, lo, hi, p, a;
    size_t m, ev, np;
    assert_ok(fd_subset_result(s, &pf, &cov, &lo, &hi, &m, &ev));
    /* By hand (python, z = 1.959963984540054): Wilson's interval of 40 in
     * 10000 is [0.002939013737731544, 0.005441912645979639]; c.o.v.
     * sqrt(0.996 / 40) = 0.157797338380595. One rounding per operation. */
    assert_true(pf == 0.004);
    assert_close(cov, 0.157797338380595, 0.0, 1e-13);
    assert_close(lo, 0.002939013737731544, 0.0, 1e-13);
    assert_close(hi, 0.005441912645979639, 0.0, 1e-13);
    assert_int_equal(m, 1);
    assert_int_equal(ev, 10000);
    assert_ok(fd_subset_level(s, 0, NULL, &p, NULL, NULL, &a));
    assert_true(p == 0.004 && isnan(a));
    assert_ok(fd_subset_ccdf_size(s, &np));
    assert_int_equal(np, 10000);
    fd_subset_free(&s);
    /* No failure: the Wilson bound z^2 / (N + z^2) = 0.00038399837067659573;
     * all failing: [N / (N + z^2), 1] = [0.9996160016293234, 1]. */
    s = made(1, first, NULL, 100.0);
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_run(s));
    assert_ok(fd_subset_result(s, &pf, &cov, &lo, &hi, NULL, NULL));
    assert_true(pf == 0.0 && isinf(cov) && lo == 0.0);
    assert_close(hi, 0.00038399837067659573, 0.0, 1e-13);
    fd_subset_free(&s);
    s = made(1, first, NULL, -100.0);
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_run(s));
    assert_ok(fd_subset_result(s, &pf, &cov, &lo, &hi, NULL, NULL));
    assert_true(pf == 1.0 && cov == 0.0 && hi == 1.0);
    assert_close(lo, 0.9996160016293234, 0.0, 1e-13);
    fd_subset_free(&s);
}

/* y = theta_0, but `bad` (NaN, -inf) where theta_0 > 3.8: a region level
 * 0's 1000 samples (P = 7.2e-5) almost never reach and the chains do;
 * or a status other than FD_OK at the call number `fail_call`. */
typedef struct faulty {
    double bad;
    fd_status status;
    int calls, fail_call;
} faulty;

static fd_status faulty_response(size_t count, size_t dim, const double *theta, double *y,
                                 void *user)
{
    faulty *f = user;
    if (++f->calls == f->fail_call)
        return f->status;
    for (size_t i = 0; i < count; ++i)
        y[i] = theta[i * dim] > 3.8 ? f->bad : theta[i * dim];
    return FD_OK;
}

static void bad_responses_stop_the_run(void **state)
{
    (void)state;
    faulty f = {NAN, FD_OK, 0, 0};
    fd_subset *s = made(2, faulty_response, &f, 5.0);
    assert_status(fd_subset_run(s), FD_ENOTFINITE);
    assert_true(f.calls > 1); /* in a chain's step, not level 0 */
    assert_non_null(strstr(fd_last_error_message(), "the response gave nan"));
    assert_status(fd_subset_result(s, NULL, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    f = (faulty){-INFINITY, FD_OK, 0, 0};
    assert_status(fd_subset_run(s), FD_ENOTFINITE);
    assert_non_null(strstr(fd_last_error_message(), "the response gave -inf"));
    f = (faulty){0.0, FD_EDOMAIN, 0, 3}; /* the second step of level 1's chains */
    assert_status(fd_subset_run(s), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_subset_run: the response returned status 3 (a numeric argument "
                        "is outside its valid range)");
    f = (faulty){0.0, FD_ENOMEM, 0, 1};
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_status(fd_subset_run(s), FD_ENOMEM);
    f = (faulty){0.0, FD_OK, 0, 0};
    assert_ok(fd_subset_run(s)); /* the same handle runs again */
    fd_subset_free(&s);
}

static void results_follow_the_configuration(void **state)
{
    (void)state;
    fd_subset *s = made(3, first, NULL, 3.0);
    assert_ok(fd_subset_set_level_samples(s, 200));
    assert_ok(fd_subset_run(s));
    double a, b;
    assert_ok(fd_subset_result(s, &a, NULL, NULL, NULL, NULL, NULL));
    /* Threads and progress do not change what a run computes. */
    assert_ok(fd_subset_set_threads(s, 3));
    assert_ok(fd_subset_set_progress(s, NULL, NULL));
    assert_ok(fd_subset_result(s, &b, NULL, NULL, NULL, NULL, NULL));
    assert_ok(fd_subset_run(s));
    assert_ok(fd_subset_result(s, &b, NULL, NULL, NULL, NULL, NULL));
    assert_true(a == b); /* the same seed: the same bits */
    assert_ok(fd_subset_set_seed(s, 2));
    assert_status(fd_subset_result(s, &b, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_string_equal(fd_last_error_message(),
                        "fd_subset_result: no results: call fd_subset_run first (a setter "
                        "since, or a failed run, discards them)");
    assert_ok(fd_subset_run(s));
    assert_ok(fd_subset_set_move(s, FD_SUBSET_MOVE_MMA));
    assert_status(fd_subset_level(s, 0, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    fd_subset_free(&s);
}

/* Progress: records the calls, cancels at call `cancel_at`. */
typedef struct progress_log {
    size_t calls, cancel_at, done[64], total[64];
} progress_log;

static int log_progress(size_t done, size_t total, void *user)
{
    progress_log *g = user;
    if (g->calls < 64) {
        g->done[g->calls] = done;
        g->total[g->calls] = total;
    }
    return ++g->calls == g->cancel_at;
}

static void progress_reports_and_cancels(void **state)
{
    (void)state;
    progress_log g = {0, 0, {0}, {0}};
    fd_subset *s = made(2, first, NULL, 3.0);
    assert_ok(fd_subset_set_level_samples(s, 200));
    assert_ok(fd_subset_set_max_levels(s, 5));
    assert_ok(fd_subset_set_progress(s, log_progress, &g));
    assert_ok(fd_subset_run(s));
    /* Level 0 in one batch, then one call per step of 9: the total is
     * N (1 + (1 - p0) (max_levels - 1)) = 200 + 4 x 180. */
    size_t m, ev;
    assert_ok(fd_subset_result(s, NULL, NULL, NULL, NULL, &m, &ev));
    assert_int_equal(g.calls, 1 + 9 * (m - 1));
    assert_int_equal(g.done[0], 200);
    assert_int_equal(g.done[1], 220);
    assert_int_equal(g.done[g.calls - 1], ev);
    for (size_t k = 0; k < g.calls; ++k)
        assert_int_equal(g.total[k], 920);
    g = (progress_log){0, 2, {0}, {0}};
    assert_status(fd_subset_run(s), FD_ECANCELLED);
    assert_int_equal(g.calls, 2);
    assert_status(fd_subset_result(s, NULL, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    /* Plain Monte Carlo: batches of 1024 of its samples. */
    g = (progress_log){0, 0, {0}, {0}};
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_set_samples(s, 3000));
    assert_ok(fd_subset_run(s));
    assert_int_equal(g.calls, 3);
    assert_true(g.done[0] == 1024 && g.done[1] == 2048 && g.done[2] == 3000);
    assert_true(g.total[0] == 3000 && g.total[2] == 3000);
    g = (progress_log){0, 1, {0}, {0}};
    assert_status(fd_subset_run(s), FD_ECANCELLED);
    fd_subset_free(&s);
}

/* From inside a run, every call on the handle is refused with FD_ESTATE
 * and changes nothing; counts the calls that were not. */
typedef struct reentry {
    fd_subset *s;
    int wrong, checked;
} reentry;

static void try_reentry(reentry *r)
{
    fd_subset *s = r->s, *copy = r->s;
    double pf;
    size_t n;
    const fd_status st[] = {
        fd_subset_run(s),
        fd_subset_set_seed(s, 9),
        fd_subset_set_p0(s, 0.2),
        fd_subset_set_level_samples(s, 500),
        fd_subset_set_max_levels(s, 2),
        fd_subset_set_move(s, FD_SUBSET_MOVE_MMA),
        fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO),
        fd_subset_set_samples(s, 5),
        fd_subset_set_threads(s, 2),
        fd_subset_set_progress(s, NULL, NULL),
        fd_subset_result(s, &pf, NULL, NULL, NULL, NULL, NULL),
        fd_subset_level(s, 0, NULL, NULL, NULL, NULL, NULL),
        fd_subset_ccdf_size(s, &n),
        fd_subset_ccdf(s, 0, NULL, NULL),
    };
    for (size_t k = 0; k < sizeof st / sizeof st[0]; ++k)
        r->wrong += st[k] != FD_ESTATE;
    fd_subset_free(&copy);
    r->wrong += copy != s; /* left alone */
    ++r->checked;
}

static fd_status reentrant_response(size_t count, size_t dim, const double *theta, double *y,
                                    void *user)
{
    try_reentry(user);
    return first(count, dim, theta, y, NULL);
}

static int reentrant_progress(size_t done, size_t total, void *user)
{
    (void)done;
    (void)total;
    try_reentry(user);
    return 0;
}

static void calls_from_callbacks_are_refused(void **state)
{
    (void)state;
    reentry r = {NULL, 0, 0};
    r.s = made(2, reentrant_response, &r, 2.5);
    assert_ok(fd_subset_set_level_samples(r.s, 100));
    assert_ok(fd_subset_set_progress(r.s, reentrant_progress, &r));
    assert_ok(fd_subset_run(r.s));
    assert_true(r.checked > 2);
    assert_int_equal(r.wrong, 0);
    /* Nothing was changed: the same result as a fresh handle's. */
    fd_subset *ref = made(2, first, NULL, 2.5);
    assert_ok(fd_subset_set_level_samples(ref, 100));
    assert_ok(fd_subset_run(ref));
    double a, b;
    assert_ok(fd_subset_result(r.s, &a, NULL, NULL, NULL, NULL, NULL));
    assert_ok(fd_subset_result(ref, &b, NULL, NULL, NULL, NULL, NULL));
    assert_true(a == b);
    fd_subset_free(&ref);
    fd_subset_free(&r.s);
}

/* The k-th allocation fails, for k = 0, 1, ... until a run reaches none:
 * each call returns FD_OK or FD_ENOMEM with "<fn>: out of memory", and
 * the heap is empty once the handle is freed. */
static fd_status alloc_scenario(const fd_allocator *a)
{
    fd_subset *s = NULL;
    fd_status st = fd_subset_create(&s, 3, first, NULL, 2.0, a);
    if (st != FD_OK) {
        assert_string_equal(fd_last_error_message(), "fd_subset_create: out of memory");
        return st;
    }
    assert_ok(fd_subset_set_level_samples(s, 100));
    for (int k = 0; k < 4 && st == FD_OK; ++k) {
        assert_ok(fd_subset_set_move(s, k % 2 ? FD_SUBSET_MOVE_MMA : FD_SUBSET_MOVE_ACS));
        assert_ok(fd_subset_set_estimator(s, k < 2 ? FD_SUBSET_SUBSET : FD_SUBSET_MONTE_CARLO));
        st = fd_subset_run(s);
        if (st == FD_ENOMEM) {
            assert_string_equal(fd_last_error_message(), "fd_subset_run: out of memory");
            assert_status(fd_subset_result(s, NULL, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
        }
    }
    fd_subset_free(&s);
    return st;
}

static void allocation_failures_leave_nothing(void **state)
{
    (void)state;
    for (long k = 0;; ++k) {
        fd_test_heap heap = {0, 0, -1, 0};
        fd_allocator *a = NULL;
        assert_ok(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free, &heap));
        heap.fail_at = k;
        heap.calls = 0;
        const fd_status st = alloc_scenario(a);
        heap.fail_at = -1;
        fd_allocator_free(&a);
        if (heap.live != 0)
            fail_msg("failure at allocation %ld leaked %ld block(s)", k, heap.live);
        if (st != FD_ENOMEM && st != FD_OK)
            fail_msg("failure at allocation %ld gave status %d", k, (int)st);
        if (st == FD_OK && heap.calls <= k)
            break; /* every site has been reached */
        assert_true(k < 1000);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(setters_refuse_bad_values),
        cmocka_unit_test(run_refuses_bad_shapes),
        cmocka_unit_test(every_sample_failing_gives_one),
        cmocka_unit_test(no_failure_by_max_levels_gives_the_bound),
        cmocka_unit_test(chains_that_barely_move_still_estimate),
        cmocka_unit_test(monte_carlo_matches_binomial_figures),
        cmocka_unit_test(bad_responses_stop_the_run),
        cmocka_unit_test(results_follow_the_configuration),
        cmocka_unit_test(progress_reports_and_cancels),
        cmocka_unit_test(calls_from_callbacks_are_refused),
        cmocka_unit_test(allocation_failures_leave_nothing),
    };
    return cmocka_run_group_tests_name("subset_api", tests, NULL, NULL);
}
