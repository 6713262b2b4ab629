/* SPDX-License-Identifier: MIT */
/* fd_subset on models (lib/rare/evaluate.c): the response of a structure
 * or a Duffing model under a load set from theta.
 * - exact: the fixed-time exceedance of a linear oscillator under the
 *   Gaussian spectral load, P(|x(T)| >= b) = 2 Phi(-b / sigma) with sigma
 *   from fd_moments, at Pf = 1e-6 (the theta map and the estimator);
 * - plain Monte Carlo fails exactly the samples fd_ensemble fails for the
 *   same seed (level 0 is the ensemble's samples), on the lane-batched
 *   Duffing path and on a structure;
 * - 1, 2 and 3 threads give the same bits (estimate, levels, CCDF);
 * - a fractional Duffing oscillator against 2 x 10^6 plain Monte Carlo
 *   samples (recorded below) at Pf ~ 6e-4;
 * - the model functions' statuses.
 * --quick (sanitizer builds): fewer seeds, the same code paths. */
#include <string.h>

#include "fd_test.h"

static int quick;

static double upper_tail(double b) { return 0.5 * erfc(b / sqrt(2.0)); } /* Phi(-b) */

static double white_psd(double omega, void *user)
{
    (void)omega;
    return *(const double *)user;
}

/* x'' + 2 zeta w x' + w^2 x = f on one DOF. */
static fd_system *oscillator(double w, double zeta)
{
    fd_system *sys = NULL;
    assert_ok(fd_system_create(&sys, 1, NULL));
    assert_ok(fd_system_add_spring(sys, 0, FD_GROUND, w * w, 0.0));
    assert_ok(fd_system_add_dashpot(sys, 0, FD_GROUND, 2.0 * zeta * w));
    assert_ok(fd_system_add_load(sys, 0, 1.0));
    return sys;
}

/* The paper's oscillator (a = 0.3, c = 1, w0 = 1, e0 = 2) on the compact
 * split bank the CLI builds by default (tolerance 1e-6 over [dt, t_end]). */
static fd_duffing *duffing(double dt, double t_end)
{
    fd_frac *op = NULL;
    fd_duffing *model = NULL;
    assert_ok(fd_frac_create_maxwell_split(&op, 0.3, dt, t_end, 1e-6, NULL));
    assert_ok(fd_duffing_create(&model, 1.0, 1.0, 2.0, op, NULL));
    fd_frac_free(&op);
    return model;
}

/* ---- The fixed-time exceedance, exactly ---- */

/* Steady state of a linear oscillator under the Gaussian spectral load:
 * x(T) is linear in theta, hence exactly Gaussian, of variance sum_k
 * S(w_k) dw |H(w_k)|^2 once the start's transient has decayed
 * (exp(-zeta w T) = e^-31 here). With one row at T besides t = 0 (x = 0),
 * Y = |x(T)| / b and Pf = 2 Phi(-b / sigma). The integration's error in
 * sigma is RK4's O((w dt)^4) ~ 1e-6 relative, 2e-5 in Pf at b = 4.9
 * sigma: nothing beside the estimator's c.o.v. */
static void fixed_time_exceedance_is_exact(void **state)
{
    (void)state;
    const double w = 2.0 * 3.14159265358979323846, zeta = 0.1, dt = 0.02, T = 50.0, S = 0.5;
    fd_system *sys = oscillator(w, zeta);
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral_gaussian(&load, white_psd, (void *)&S, 0.1, 200, 1, 0,
                                                  NULL));
    fd_moments *mo = NULL;
    double var = 0.0;
    assert_ok(fd_moments_create(&mo, sys, NULL));
    assert_ok(fd_moments_stationary_spectral(mo, load));
    assert_ok(fd_moments_variances(mo, 1, &var, NULL));
    fd_moments_free(&mo);
    const double ratio = 4.891638475699412; /* 2 Phi(-ratio) = 1e-6 */
    const double b = ratio * sqrt(var), exact = 2.0 * upper_tail(ratio);

    const size_t seeds = quick ? 1 : 4;
    double sum = 0.0, var_sum = 0.0;
    for (size_t s = 0; s < seeds; ++s) {
        fd_subset *sub = NULL;
        assert_ok(fd_subset_create_system(&sub, sys, load, dt, T, NULL));
        assert_ok(fd_subset_add_barrier(sub, 0, b));
        assert_ok(fd_subset_set_every(sub, (size_t)llround(T / dt)));
        assert_ok(fd_subset_set_seed(sub, 100 + s));
        assert_ok(fd_subset_set_threads(sub, 2));
        assert_ok(fd_subset_run(sub));
        double pf, cov;
        size_t levels, evaluations;
        assert_ok(fd_subset_result(sub, &pf, &cov, NULL, NULL, &levels, &evaluations));
        print_message("# fixed time: seed %zu Pf %.3e (exact %.3e) cov %.2f levels %zu evals %zu\n",
                      s, pf, exact, cov, levels, evaluations);
        assert_true(levels >= 5 && levels <= 8);
        assert_true(evaluations <= 1000 + (levels - 1) * 900);
        sum += pf;
        var_sum += cov * cov * pf * pf;
        fd_subset_free(&sub);
    }
    /* The mean of the seeds within 3 of its standard errors (from the
     * reported c.o.v.s) and 10 % (subset simulation's O(1/N) bias). */
    const double mean = sum / (double)seeds, se = sqrt(var_sum) / (double)seeds;
    assert_close(mean, exact, 3.0 * se + 0.1 * exact, 0.0);
    fd_forcing_free(&load);
    fd_system_free(&sys);
}

/* ---- Plain Monte Carlo is the ensemble's samples ---- */

static void mc_fails_the_ensembles_samples(fd_ensemble *e, fd_subset *sub, size_t samples,
                                           size_t q, double b)
{
    assert_ok(fd_ensemble_set_samples(e, samples));
    assert_ok(fd_ensemble_set_seed(e, 7));
    assert_ok(fd_ensemble_add_barrier(e, q, b));
    assert_ok(fd_ensemble_set_threads(e, 2));
    assert_ok(fd_ensemble_run(e));
    size_t rows = 0;
    assert_ok(fd_ensemble_rows(e, &rows));
    double *p = malloc(rows * sizeof *p);
    assert_non_null(p);
    assert_ok(fd_ensemble_passage(e, 0, rows, p, NULL, NULL));

    assert_ok(fd_subset_add_barrier(sub, q, b));
    assert_ok(fd_subset_set_estimator(sub, FD_SUBSET_MONTE_CARLO));
    assert_ok(fd_subset_set_samples(sub, samples));
    assert_ok(fd_subset_set_seed(sub, 7));
    assert_ok(fd_subset_run(sub));
    double pf;
    assert_ok(fd_subset_result(sub, &pf, NULL, NULL, NULL, NULL, NULL));
    print_message("# MC %.0f failures of %zu, ensemble %.0f\n", pf * (double)samples, samples,
                  p[rows - 1] * (double)samples);
    /* Counts, exactly: both are N_F / N of the same N. */
    assert_true(p[rows - 1] > 0.0 && p[rows - 1] < 1.0);
    assert_true(pf == p[rows - 1]);
    free(p);
}

static void mc_is_the_ensemble_on_lanes_and_structures(void **state)
{
    (void)state;
    const double dt = 0.01, T = 5.0;
    fd_duffing *model = duffing(dt, T);
    fd_forcing *white = NULL;
    assert_ok(fd_forcing_create_white(&white, 0.1, dt, 1, 0, NULL));
    fd_ensemble *e = NULL;
    fd_subset *sub = NULL;
    assert_ok(fd_ensemble_create(&e, model, white, dt, T, NULL));
    assert_ok(fd_subset_create_duffing(&sub, model, white, dt, T, NULL));
    mc_fails_the_ensembles_samples(e, sub, 300, 0, 1.2);
    fd_ensemble_free(&e);
    fd_subset_free(&sub);

    fd_system *sys = oscillator(2.0, 0.05);
    fd_forcing *spectral = NULL;
    assert_ok(fd_forcing_create_spectral(&spectral, 0.05, 0.05, 200, 1, 0, NULL));
    assert_ok(fd_ensemble_create_system(&e, sys, spectral, dt, T, NULL));
    assert_ok(fd_subset_create_system(&sub, sys, spectral, dt, T, NULL));
    mc_fails_the_ensembles_samples(e, sub, 300, 1, 0.8); /* the velocity */
    fd_ensemble_free(&e);
    fd_subset_free(&sub);
    fd_forcing_free(&spectral);
    fd_system_free(&sys);
    fd_forcing_free(&white);
    fd_duffing_free(&model);
}

/* ---- Threads ---- */

typedef struct run_bits {
    double result[4];
    size_t levels, evaluations, points;
    double level[16][5];
    double *ccdf;
} run_bits;

static run_bits run_on(const fd_duffing *model, const fd_forcing *load, size_t threads)
{
    fd_subset *sub = NULL;
    assert_ok(fd_subset_create_duffing(&sub, model, load, 0.01, 5.0, NULL));
    assert_ok(fd_subset_add_barrier(sub, 0, 1.9));
    assert_ok(fd_subset_set_level_samples(sub, 300));
    assert_ok(fd_subset_set_threads(sub, threads));
    assert_ok(fd_subset_run(sub));
    run_bits r;
    memset(&r, 0, sizeof r);
    assert_ok(fd_subset_result(sub, &r.result[0], &r.result[1], &r.result[2], &r.result[3],
                               &r.levels, &r.evaluations));
    assert_true(r.levels >= 2 && r.levels <= 16);
    for (size_t j = 0; j < r.levels; ++j)
        assert_ok(fd_subset_level(sub, j, &r.level[j][0], &r.level[j][1], &r.level[j][2],
                                  &r.level[j][3], &r.level[j][4]));
    assert_ok(fd_subset_ccdf_size(sub, &r.points));
    r.ccdf = malloc(2 * r.points * sizeof(double));
    assert_non_null(r.ccdf);
    assert_ok(fd_subset_ccdf(sub, r.points, r.ccdf, r.ccdf + r.points));
    fd_subset_free(&sub);
    return r;
}

static void threads_do_not_change_the_bits(void **state)
{
    (void)state;
    fd_duffing *model = duffing(0.01, 5.0);
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_white(&load, 0.1, 0.01, 1, 0, NULL));
    run_bits one = run_on(model, load, 1);
    for (size_t threads = 2; threads <= 3; ++threads) {
        run_bits other = run_on(model, load, threads);
        assert_memory_equal(one.result, other.result, sizeof one.result);
        assert_int_equal(one.levels, other.levels);
        assert_int_equal(one.evaluations, other.evaluations);
        /* NaN acceptance at level 0: compare the bytes. */
        assert_memory_equal(one.level, other.level, sizeof one.level);
        assert_int_equal(one.points, other.points);
        assert_memory_equal(one.ccdf, other.ccdf, 2 * one.points * sizeof(double));
        free(other.ccdf);
    }
    free(one.ccdf);
    fd_forcing_free(&load);
    fd_duffing_free(&model);
}

/* ---- A fractional Duffing oscillator against plain Monte Carlo ---- */

/* The reference: `fracdamp ensemble --forcing white --S0 0.1 --dt 0.01
 * --t-end 10 --samples 2000000 --barrier 1.85 --passage P` (the CLI's
 * default compact bank, seed 1): 1177 of 2 x 10^6 samples past 1.85,
 * Pf = 5.885e-4 with a standard error of 1.7e-5 (2.9 %). Subset
 * simulation over 8 other seeds (N = 1000): their mean within 3 of its
 * standard errors (from the spread of the seeds) plus the reference's
 * 3 SE and 15 % (the bound; subset simulation's O(1/N) bias). */
static void fractional_duffing_matches_monte_carlo(void **state)
{
    (void)state;
    const double dt = 0.01, T = 10.0, reference = 5.885e-4, reference_se = 1.7e-5;
    fd_duffing *model = duffing(dt, T);
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_white(&load, 0.1, dt, 1, 0, NULL));
    const size_t seeds = quick ? 2 : 8;
    double sum = 0.0, sum2 = 0.0, cov_sum = 0.0;
    for (size_t s = 0; s < seeds; ++s) {
        fd_subset *sub = NULL;
        assert_ok(fd_subset_create_duffing(&sub, model, load, dt, T, NULL));
        assert_ok(fd_subset_add_barrier(sub, 0, 1.85));
        assert_ok(fd_subset_set_seed(sub, 1000 + s));
        assert_ok(fd_subset_run(sub));
        double pf, cov;
        assert_ok(fd_subset_result(sub, &pf, &cov, NULL, NULL, NULL, NULL));
        sum += pf;
        sum2 += pf * pf;
        cov_sum += cov;
        fd_subset_free(&sub);
    }
    const double n = (double)seeds, mean = sum / n;
    const double spread = seeds > 1 ? sqrt(fmax(sum2 - n * mean * mean, 0.0) / (n - 1)) : 0.0;
    print_message("# Duffing: SuS mean %.4e over %zu seeds (spread %.2f, reported cov %.2f), "
                  "MC %.4e\n",
                  mean, seeds, spread / mean, cov_sum / n, reference);
    assert_close(mean, reference, 3.0 * (spread / sqrt(n) + reference_se) + 0.15 * reference,
                 0.0);
    if (!quick) /* the reported c.o.v. within a factor 2 of the spread */
        assert_true(cov_sum / n < 2.0 * spread / mean && spread / mean < 2.0 * cov_sum / n);
    fd_forcing_free(&load);
    fd_duffing_free(&model);
}

/* ---- Statuses ---- */

static void model_functions_refuse_bad_input(void **state)
{
    (void)state;
    fd_system *sys = oscillator(2.0, 0.05);
    fd_forcing *white = NULL, *harmonic = NULL;
    assert_ok(fd_forcing_create_white(&white, 1.0, 0.01, 1, 0, NULL));
    assert_ok(fd_forcing_create_harmonic(&harmonic, 1.0, 1.0, NULL));
    fd_subset *sub = NULL;
    assert_status(fd_subset_create_system(NULL, sys, white, 0.01, 1.0, NULL), FD_ENULL);
    assert_status(fd_subset_create_system(&sub, NULL, white, 0.01, 1.0, NULL), FD_ENULL);
    assert_status(fd_subset_create_system(&sub, sys, NULL, 0.01, 1.0, NULL), FD_ENULL);
    assert_status(fd_subset_create_duffing(&sub, NULL, white, 0.01, 1.0, NULL), FD_ENULL);
    assert_status(fd_subset_create_system(&sub, sys, white, NAN, 1.0, NULL), FD_ENOTFINITE);
    assert_status(fd_subset_create_system(&sub, sys, white, 0.01, INFINITY, NULL),
                  FD_ENOTFINITE);
    assert_status(fd_subset_create_system(&sub, sys, white, 0.0, 1.0, NULL), FD_EDOMAIN);
    assert_status(fd_subset_create_system(&sub, sys, white, 0.01, 0.0, NULL), FD_EDOMAIN);
    assert_status(fd_subset_create_system(&sub, sys, white, 1e-300, 1e300, NULL), FD_ESIZE);
    assert_status(fd_subset_create_system(&sub, sys, harmonic, 0.01, 1.0, NULL), FD_EBACKEND);
    assert_null(sub);

    assert_ok(fd_subset_create_system(&sub, sys, white, 0.01, 1.0, NULL));
    assert_status(fd_subset_run(sub), FD_EBACKEND); /* no barrier */
    assert_status(fd_subset_add_barrier(sub, 2, 1.0), FD_ESIZE); /* x and v only */
    assert_status(fd_subset_add_barrier(sub, 0, NAN), FD_ENOTFINITE);
    assert_status(fd_subset_add_barrier(sub, 0, 0.0), FD_EDOMAIN);
    assert_status(fd_subset_add_barrier(sub, 0, -1.0), FD_EDOMAIN);
    for (size_t j = 0; j < FD_SUBSET_MAX_BARRIERS; ++j)
        assert_ok(fd_subset_add_barrier(sub, j % 2, 1.0 + (double)j));
    assert_status(fd_subset_add_barrier(sub, 0, 1.0), FD_ESIZE);
    assert_status(fd_subset_set_every(sub, 0), FD_ESIZE);
    assert_status(fd_subset_set_bound(sub, NAN), FD_ENOTFINITE);
    assert_status(fd_subset_set_bound(sub, 0.0), FD_EDOMAIN);
    assert_ok(fd_subset_set_one_sided(sub, 1));
    assert_ok(fd_subset_set_bound(sub, 1e-3)); /* every sample diverges */
    assert_ok(fd_subset_set_level_samples(sub, 100));
    assert_status(fd_subset_run(sub), FD_EDIVERGED);
    assert_status(fd_subset_result(sub, NULL, NULL, NULL, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_subset_add_barrier(NULL, 0, 1.0), FD_ENULL);
    assert_status(fd_subset_set_one_sided(NULL, 1), FD_ENULL);
    assert_status(fd_subset_set_every(NULL, 1), FD_ENULL);
    assert_status(fd_subset_set_bound(NULL, 1.0), FD_ENULL);
    fd_subset_free(&sub);

    fd_forcing_free(&harmonic);
    fd_forcing_free(&white);
    fd_system_free(&sys);
}

static fd_status zero_response(size_t count, size_t dim, const double *theta, double *y,
                               void *user)
{
    (void)dim, (void)theta, (void)user;
    for (size_t i = 0; i < count; ++i)
        y[i] = 0.0;
    return FD_OK;
}

static void a_users_response_has_no_model(void **state)
{
    (void)state;
    fd_subset *sub = NULL;
    assert_ok(fd_subset_create(&sub, 3, zero_response, NULL, 1.0, NULL));
    assert_status(fd_subset_add_barrier(sub, 0, 1.0), FD_EBACKEND);
    assert_status(fd_subset_set_one_sided(sub, 1), FD_EBACKEND);
    assert_status(fd_subset_set_every(sub, 2), FD_EBACKEND);
    assert_status(fd_subset_set_bound(sub, 2.0), FD_EBACKEND);
    fd_subset_free(&sub);
}

int main(int argc, char **argv)
{
    quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fixed_time_exceedance_is_exact),
        cmocka_unit_test(mc_is_the_ensemble_on_lanes_and_structures),
        cmocka_unit_test(threads_do_not_change_the_bits),
        cmocka_unit_test(fractional_duffing_matches_monte_carlo),
        cmocka_unit_test(model_functions_refuse_bad_input),
        cmocka_unit_test(a_users_response_has_no_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
