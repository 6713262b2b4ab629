/* SPDX-License-Identifier: MIT */
/* Subset simulation and plain Monte Carlo over a user's response (rare.h),
 * numerically: the chains' c.o.v. against values worked by hand, and the
 * estimators over 12 seeds against exact failure probabilities (a linear
 * limit state in 10 to 1000 dimensions down to 1e-7, a series system, a
 * step response with ties, +inf responses, p0 = 0.5 and 0.2), the CCDF
 * against the exact tail; the figures are printed. The API's statuses and
 * edge cases are test_subset_api.c's. --quick (sanitizer builds) runs 6
 * seeds, no dimension 1000, and leaves out the c.o.v. comparison. */
#include <string.h>

#include "fd_test.h"

static int quick;

static double upper_tail(double b) { return 0.5 * erfc(b / sqrt(2.0)); } /* Phi(-b) */

/* y = sum(theta) / sqrt(d): N(0, 1), so P(y >= b) = Phi(-b) exactly. */
static fd_status linear(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i) {
        double s = 0.0;
        for (size_t c = 0; c < dim; ++c)
            s += theta[i * dim + c];
        y[i] = s / sqrt((double)dim);
    }
    return FD_OK;
}

/* y = max_i |theta_i|: a series system of 2d half-spaces,
 * P(y >= b) = 1 - (1 - 2 Phi(-b))^d. */
static fd_status series(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i) {
        double m = 0.0;
        for (size_t c = 0; c < dim; ++c)
            m = fmax(m, fabs(theta[i * dim + c]));
        y[i] = m;
    }
    return FD_OK;
}

/* y = floor(theta_0): integer responses, ties at every level. */
static fd_status step(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i)
        y[i] = floor(theta[i * dim]);
    return FD_OK;
}

/* ---- The chains' c.o.v. ---- */

static void chain_cov_is(const unsigned char *ind, size_t chains, size_t length, double p,
                         double gamma, double cov)
{
    double ph = -1.0, g = -1.0, d = -1.0;
    assert_ok(fd_subset_chain_cov(ind, chains, length, &ph, &g, &d));
    /* Sums of at most 12 terms of exact fractions: a few ulps. */
    assert_close(ph, p, 0.0, 1e-14);
    assert_close(g, gamma, 1e-14, 1e-14);
    if (isinf(cov))
        assert_true(isinf(d) && d > 0.0);
    else
        assert_close(d, cov, 0.0, 1e-14);
}

static void chain_cov_matches_hand_values(void **state)
{
    (void)state;
    /* 3 chains x 4 states, N = 12, Nc = 3:
     *   1 1 1 0 / 0 0 1 1 / 0 0 0 0,  p = 5/12, R(0) = p (1 - p) = 35/144.
     * tau = 1: products 2 + 1 + 0 = 3 over N - Nc = 9 pairs: R = 1/3 - 25/144
     *          = 23/144, rho = 23/35;
     * tau = 2: 1 + 0 + 0 = 1 over 6: R = 1/6 - 25/144 = -1/144, rho = -1/35;
     * tau = 3: 0 over 3: R = -25/144, rho = -25/35.
     * gamma = 2 (3/4 23/35 - 1/2 1/35 - 1/4 25/35) = 2 (42/4) / 35 = 0.6;
     * delta = sqrt((7/12) / (12 5/12) 1.6) = sqrt(7/60 1.6). */
    const unsigned char a[12] = {1, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0};
    chain_cov_is(a, 3, 4, 5.0 / 12.0, 0.6, sqrt(7.0 / 60.0 * 1.6));
    /* 1 1 0 0 / 0 1 1 1 / 0 0 0 1: p = 1/2; rho(1) = (3/9 - 1/4) / (1/4)
     * = 1/3, rho(2) = (1/6 - 1/4) / (1/4) = -1/3, rho(3) = -1: gamma =
     * 2 (1/4 - 1/6 - 1/4) = -1/3, clamped at 0; delta = sqrt(1/12). */
    const unsigned char b[12] = {1, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1};
    chain_cov_is(b, 3, 4, 0.5, 0.0, sqrt(1.0 / 12.0));
    /* Constant chains 1111 / 0000: rho = 1 at every lag, gamma = 2 (3/4 +
     * 1/2 + 1/4) = 3 = L - 1 (each chain one sample's worth): delta =
     * sqrt(1/8 4). */
    const unsigned char c[8] = {1, 1, 1, 1, 0, 0, 0, 0};
    chain_cov_is(c, 2, 4, 0.5, 3.0, sqrt(0.5));
    /* One chain 1 0: rho(1) = (0 - 1/4) / (1/4) = -1, gamma -1 -> 0,
     * delta = sqrt(1/2 / (2 1/2)). */
    const unsigned char d[2] = {1, 0};
    chain_cov_is(d, 1, 2, 0.5, 0.0, sqrt(0.5));
    /* Chains of length 1: no lag, independent samples. */
    const unsigned char e[4] = {1, 0, 0, 1};
    chain_cov_is(e, 4, 1, 0.5, 0.0, 0.5);
    /* All zero: delta = +inf; all one: delta = 0; gamma 0 both. */
    const unsigned char zero[6] = {0}, one[6] = {1, 1, 1, 1, 1, 1};
    chain_cov_is(zero, 2, 3, 0.0, 0.0, INFINITY);
    chain_cov_is(one, 2, 3, 1.0, 0.0, 0.0);
    /* Only some outputs wanted. */
    assert_ok(fd_subset_chain_cov(a, 3, 4, NULL, NULL, NULL));
}

static void chain_cov_refuses_bad_input(void **state)
{
    (void)state;
    const unsigned char ok[4] = {0, 1, 0, 1}, bad[4] = {0, 1, 2, 1};
    double p;
    assert_status(fd_subset_chain_cov(NULL, 2, 2, &p, NULL, NULL), FD_ENULL);
    assert_status(fd_subset_chain_cov(ok, 0, 2, &p, NULL, NULL), FD_ESIZE);
    assert_status(fd_subset_chain_cov(ok, 2, 0, &p, NULL, NULL), FD_ESIZE);
    assert_status(fd_subset_chain_cov(ok, SIZE_MAX / 2, 3, &p, NULL, NULL), FD_ESIZE);
    assert_status(fd_subset_chain_cov(bad, 2, 2, &p, NULL, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_subset_chain_cov: indicator[2] = 2 is neither 0 nor 1");
}

/* ---- Statistics over seeds ---- */

typedef struct seeds_stats {
    double mean, sd, cov, acceptance, levels;
    size_t max_evaluations;
} seeds_stats;

/* `seeds` runs; checks on every run that the evaluations are within the
 * bound N (1 + (1 - p0) (m - 1)) and that the CCDF is monotone. */
static void over_seeds(fd_subset_response_fn fn, size_t dim, double threshold,
                       fd_subset_move move, double p0, size_t n, int seeds, seeds_stats *out)
{
    double sum = 0.0, sum2 = 0.0, cov = 0.0, acc = 0.0, levels = 0.0;
    size_t max_eval = 0, moves = 0;
    for (int k = 0; k < seeds; ++k) {
        fd_subset *s = NULL;
        assert_ok(fd_subset_create(&s, dim, fn, NULL, threshold, NULL));
        assert_ok(fd_subset_set_move(s, move));
        assert_ok(fd_subset_set_p0(s, p0));
        assert_ok(fd_subset_set_level_samples(s, n));
        assert_ok(fd_subset_set_seed(s, 1000 + (uint64_t)k));
        assert_ok(fd_subset_run(s));
        double pf, c;
        size_t m, ev;
        assert_ok(fd_subset_result(s, &pf, &c, NULL, NULL, &m, &ev));
        assert_true(ev <= (size_t)((double)n * (1.0 + (1.0 - p0) * (double)(m - 1)) + 0.5));
        for (size_t j = 1; j < m; ++j, ++moves) {
            double a;
            assert_ok(fd_subset_level(s, j, NULL, NULL, NULL, NULL, &a));
            acc += a;
        }
        size_t np;
        assert_ok(fd_subset_ccdf_size(s, &np));
        double *y = malloc(np * sizeof *y), *p = malloc(np * sizeof *p);
        assert_non_null(y);
        assert_non_null(p);
        assert_ok(fd_subset_ccdf(s, np, y, p));
        for (size_t i = 1; i < np; ++i)
            assert_true(y[i] >= y[i - 1] && p[i] < p[i - 1]);
        free(y);
        free(p);
        sum += pf;
        sum2 += pf * pf;
        cov += c;
        levels += (double)m;
        max_eval = ev > max_eval ? ev : max_eval;
        fd_subset_free(&s);
    }
    out->mean = sum / seeds;
    out->sd = sqrt(fmax(0.0, (sum2 - sum * sum / seeds) / (seeds - 1)));
    out->cov = cov / seeds;
    out->acceptance = moves ? acc / (double)moves : NAN;
    out->levels = levels / seeds;
    out->max_evaluations = max_eval;
}

/* The mean of the seeds within 3 standard errors + 10 % of the exact Pf,
 * and the mean reported c.o.v. within cov_factor (0: not checked) of the
 * spread over the seeds: 2 is the bar, where the spread of 12
 * seeds is itself known to ~ +-25 % and the reported c.o.v. takes the
 * levels as uncorrelated. */
static void check_stats(const char *what, const seeds_stats *st, double exact, int seeds,
                        double cov_factor)
{
    const double spread = st->sd / st->mean;
    print_message("# %-28s mean/exact %.3f  spread %.3f  reported %.3f  acceptance %.3f  "
                  "levels %.1f  evaluations <= %zu\n",
                  what, st->mean / exact, spread, st->cov, st->acceptance, st->levels,
                  st->max_evaluations);
    /* --quick: 6 seeds' spread alone can come out far below the true one
     * (0.07 against a reported 0.24 once): the larger of the two. */
    const double sd = quick ? fmax(st->sd, st->cov * st->mean) : st->sd;
    assert_true(fabs(st->mean - exact) <= 3.0 * sd / sqrt((double)seeds) + 0.1 * exact);
    if (cov_factor > 0.0 && !quick) { /* 6 seeds' spread is too rough to judge it */
        assert_true(st->cov <= cov_factor * spread);
        assert_true(st->cov >= spread / cov_factor);
    }
}

static void linear_limit_state(void **state)
{
    (void)state;
    const int seeds = quick ? 6 : 12;
    static const struct {
        size_t d;
        double beta;
        fd_subset_move move;
        const char *name;
    } cases[] = {
        {10, 3.0902, FD_SUBSET_MOVE_ACS, "aCS  d = 10   Pf 1e-3"},
        {10, 4.7534, FD_SUBSET_MOVE_ACS, "aCS  d = 10   Pf 1e-6"},
        {100, 3.0902, FD_SUBSET_MOVE_ACS, "aCS  d = 100  Pf 1e-3"},
        {100, 4.7534, FD_SUBSET_MOVE_ACS, "aCS  d = 100  Pf 1e-6"},
        {100, 5.1993, FD_SUBSET_MOVE_ACS, "aCS  d = 100  Pf 1e-7"},
        {1000, 4.7534, FD_SUBSET_MOVE_ACS, "aCS  d = 1000 Pf 1e-6"},
        {10, 3.0902, FD_SUBSET_MOVE_MMA, "MMA  d = 10   Pf 1e-3"},
        {10, 4.7534, FD_SUBSET_MOVE_MMA, "MMA  d = 10   Pf 1e-6"},
        {100, 4.7534, FD_SUBSET_MOVE_MMA, "MMA  d = 100  Pf 1e-6"},
        {1000, 4.7534, FD_SUBSET_MOVE_MMA, "MMA  d = 1000 Pf 1e-6"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        if (quick && cases[k].d == 1000)
            continue;
        seeds_stats st;
        over_seeds(linear, cases[k].d, cases[k].beta, cases[k].move, 0.1, 1000, seeds, &st);
        check_stats(cases[k].name, &st, upper_tail(cases[k].beta), seeds, 2.0);
    }
}

static void series_system(void **state)
{
    (void)state;
    const int seeds = quick ? 6 : 12;
    const double bs[2] = {4.0, 4.75};
    for (int k = 0; k < 2; ++k) {
        const double b = bs[k], exact = -expm1(10.0 * log1p(-2.0 * upper_tail(b)));
        seeds_stats st;
        over_seeds(series, 10, b, FD_SUBSET_MOVE_ACS, 0.1, 1000, seeds, &st);
        check_stats(k ? "series aCS d = 10 Pf 2e-5" : "series aCS d = 10 Pf 6e-4", &st, exact, seeds, 2.0);
        over_seeds(series, 10, b, FD_SUBSET_MOVE_MMA, 0.1, 1000, seeds, &st);
        check_stats(k ? "series MMA d = 10 Pf 2e-5" : "series MMA d = 10 Pf 6e-4", &st, exact, seeds, 2.0);
    }
}

static void step_response(void **state)
{
    (void)state;
    const int seeds = quick ? 6 : 12;
    seeds_stats st;
    over_seeds(step, 2, 3.0, FD_SUBSET_MOVE_ACS, 0.1, 1000, seeds, &st);
    check_stats("step aCS", &st, upper_tail(3.0), seeds, 0);
    over_seeds(step, 2, 3.0, FD_SUBSET_MOVE_MMA, 0.1, 1000, seeds, &st);
    check_stats("step MMA", &st, upper_tail(3.0), seeds, 0);
}

/* The CCDF of a linear response is Phi(-y): averaged over 12 seeds at
 * four responses, each in another level's span (the thresholds are near
 * Phi^-1(1 - 0.1^j): 1.28, 2.33, 3.09), within 3 standard errors + 10 %. */
static void ccdf_follows_the_exact_tail(void **state)
{
    (void)state;
    const int seeds = quick ? 6 : 12;
    const double probe[4] = {1.0, 2.0, 2.7, 3.4};
    double sum[4] = {0}, sum2[4] = {0};
    for (int k = 0; k < seeds; ++k) {
        fd_subset *s = NULL;
        assert_ok(fd_subset_create(&s, 100, linear, NULL, 4.7534, NULL));
        assert_ok(fd_subset_set_seed(s, 77 + (uint64_t)k));
        assert_ok(fd_subset_run(s));
        size_t np;
        assert_ok(fd_subset_ccdf_size(s, &np));
        double *y = malloc(np * sizeof *y), *p = malloc(np * sizeof *p);
        assert_non_null(y);
        assert_non_null(p);
        assert_ok(fd_subset_ccdf(s, np, y, p));
        for (int q = 0; q < 4; ++q) {
            double t[2];
            assert_ok(fd_subset_level(s, (size_t)q, &t[1], NULL, NULL, NULL, NULL));
            t[0] = -INFINITY;
            if (q > 0)
                assert_ok(fd_subset_level(s, (size_t)q - 1, &t[0], NULL, NULL, NULL, NULL));
            assert_true(probe[q] > t[0] && probe[q] < t[1]); /* in level q's span */
            size_t i = 0;
            while (i < np && y[i] < probe[q])
                ++i;
            assert_true(i < np);
            sum[q] += p[i];
            sum2[q] += p[i] * p[i];
        }
        free(y);
        free(p);
        fd_subset_free(&s);
    }
    for (int q = 0; q < 4; ++q) {
        const double mean = sum[q] / seeds, exact = upper_tail(probe[q]);
        const double sd = sqrt(fmax(0.0, (sum2[q] - sum[q] * sum[q] / seeds) / (seeds - 1)));
        print_message("# CCDF at y = %.1f: mean/exact %.3f (spread %.3f)\n", probe[q],
                      mean / exact, sd / mean);
        assert_true(fabs(mean - exact) <= 3.0 * sd / sqrt((double)seeds) + 0.1 * exact);
    }
}

/* p0 = 0.5 (chains of 2) and 0.2 (of 5) with N = 500, Pf = 1e-4. */
static void other_level_probabilities(void **state)
{
    (void)state;
    const int seeds = quick ? 6 : 12;
    const double beta = 3.7190;
    seeds_stats st;
    /* With p0 = 0.5 half of each level's samples are the seeds again
     * (state 0 of every chain), so consecutive levels are strongly
     * correlated and sqrt(sum delta_j^2) is low by about 2: over 300
     * seeds, spread 0.41 against a reported 0.21 (aCS). Checked to a
     * factor 3. */
    over_seeds(linear, 10, beta, FD_SUBSET_MOVE_ACS, 0.5, 500, seeds, &st);
    check_stats("aCS p0 = 0.5 N = 500 Pf 1e-4", &st, upper_tail(beta), seeds, 3.0);
    over_seeds(linear, 10, beta, FD_SUBSET_MOVE_ACS, 0.2, 500, seeds, &st);
    check_stats("aCS p0 = 0.2 N = 500 Pf 1e-4", &st, upper_tail(beta), seeds, 2.0);
    over_seeds(linear, 10, beta, FD_SUBSET_MOVE_MMA, 0.2, 500, seeds, &st);
    check_stats("MMA p0 = 0.2 N = 500 Pf 1e-4", &st, upper_tail(beta), seeds, 2.0);
}

/* +inf is a failure at every level: y = +inf for theta_0 > 2.5, else
 * theta_0; threshold 3: Pf = Phi(-2.5). */
static fd_status with_inf(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i)
        y[i] = theta[i * dim] > 2.5 ? INFINITY : theta[i * dim];
    return FD_OK;
}

static void infinite_responses_fail(void **state)
{
    (void)state;
    const int seeds = quick ? 6 : 12;
    seeds_stats st;
    over_seeds(with_inf, 3, 3.0, FD_SUBSET_MOVE_ACS, 0.1, 1000, seeds, &st);
    check_stats("y = +inf beyond 2.5", &st, upper_tail(2.5), seeds, 0);
}

/* y = theta_0. */
static fd_status first(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i)
        y[i] = theta[i * dim];
    return FD_OK;
}

/* Plain Monte Carlo of y = theta_0 >= 2: binomial, 4 standard deviations
 * (a 6e-5 chance); the CCDF keeps the 2^20 largest of 2^20 + 5000. */
static void monte_carlo_of_a_normal_tail(void **state)
{
    (void)state;
    const size_t n = ((size_t)1 << 20) + 5000;
    fd_subset *s = NULL;
    assert_ok(fd_subset_create(&s, 1, first, NULL, 2.0, NULL));
    assert_ok(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_set_samples(s, n));
    assert_ok(fd_subset_run(s));
    double pf, exact = upper_tail(2.0);
    assert_ok(fd_subset_result(s, &pf, NULL, NULL, NULL, NULL, NULL));
    assert_true(fabs(pf - exact) <= 4.0 * sqrt(exact * (1.0 - exact) / (double)n));
    size_t np;
    assert_ok(fd_subset_ccdf_size(s, &np));
    assert_int_equal(np, (size_t)1 << 20);
    double *y = malloc(np * sizeof *y), *p = malloc(np * sizeof *p);
    assert_non_null(y);
    assert_non_null(p);
    assert_ok(fd_subset_ccdf(s, np, y, p));
    assert_true(p[np - 1] == 1.0 / (double)n && p[0] == (double)np / (double)n);
    for (size_t i = 1; i < np; ++i)
        assert_true(y[i] >= y[i - 1] && p[i] < p[i - 1]);
    /* The point at pf: the N_F-th largest is the smallest failure. */
    const size_t nf = (size_t)llround(pf * (double)n);
    assert_true(y[np - nf] >= 2.0 && y[np - nf - 1] < 2.0);
    free(y);
    free(p);
    fd_subset_free(&s);
}

int main(int argc, char **argv)
{
    quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chain_cov_matches_hand_values),
        cmocka_unit_test(chain_cov_refuses_bad_input),
        cmocka_unit_test(linear_limit_state),
        cmocka_unit_test(series_system),
        cmocka_unit_test(step_response),
        cmocka_unit_test(ccdf_follows_the_exact_tail),
        cmocka_unit_test(other_level_probabilities),
        cmocka_unit_test(infinite_responses_fail),
        cmocka_unit_test(monte_carlo_of_a_normal_tail),
    };
    return cmocka_run_group_tests_name("subset", tests, NULL, NULL);
}
