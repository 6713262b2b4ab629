/* SPDX-License-Identifier: MIT */
/* Barriers of an ensemble: first passage (monotone, 0 at a quiescent
 * start, Wilson intervals by their closed formula, the b -> 0 and b above
 * every peak limits), peaks, one-sided barriers, the same bits on any
 * thread count, and the up-crossing rate of the linear oscillator against
 * Rice's formula from its exact variances (moments.h). --quick (sanitizer
 * builds) runs fewer samples. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846

static int quick;

static void make_model(double a, double e0, double dt, double t_end, fd_duffing **m,
                       fd_forcing **load)
{
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_split(&op, a, dt, t_end, 1e-6, NULL));
    assert_ok(fd_duffing_create(m, 1.0, 1.0, e0, op, NULL));
    assert_ok(fd_forcing_create_spectral(load, 1.0 / (2.0 * PI), 0.05, 500, 1, 0, NULL));
    fd_frac_free(&op);
}

static void barriers_reject_bad_input(void **state)
{
    (void)state;
    fd_duffing *m = NULL;
    fd_forcing *load = NULL;
    make_model(0.3, 2.0, 0.01, 5.0, &m, &load);
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, 0.01, 5.0, NULL));
    assert_status(fd_ensemble_add_barrier(NULL, 0, 1.0), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_add_barrier: ensemble is NULL");
    assert_status(fd_ensemble_add_barrier(e, 0, NAN), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_add_barrier: b is NaN or infinite (nan)");
    assert_status(fd_ensemble_add_barrier(e, 0, 0.0), FD_EDOMAIN);
    assert_status(fd_ensemble_add_barrier(e, 0, -1.0), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_add_barrier: b = -1 must be > 0");
    assert_status(fd_ensemble_add_barrier(e, 2, 1.0), FD_ESIZE); /* Q = 2 */
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_add_barrier: q = 2 must be < 2 (the quantities)");
    for (int k = 0; k < 20; ++k) /* beyond the first capacity */
        assert_ok(fd_ensemble_add_barrier(e, (size_t)(k % 2), 1.0 + k));
    size_t count = 0;
    assert_ok(fd_ensemble_barriers(e, &count));
    assert_int_equal(count, 20);
    double p[600], rate;
    assert_status(fd_ensemble_passage(e, 0, 501, p, NULL, NULL), FD_ESTATE);
    assert_status(fd_ensemble_crossings(e, 0, &rate, NULL, NULL), FD_ESTATE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_crossings: no results: call fd_ensemble_run first");
    assert_ok(fd_ensemble_set_samples(e, 3));
    assert_ok(fd_ensemble_run(e));
    assert_status(fd_ensemble_passage(e, 20, 501, p, NULL, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_passage: barrier = 20 must be < 20 (the barriers)");
    assert_status(fd_ensemble_passage(e, 0, 500, p, NULL, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_passage: rows = 500 must be the run's 501");
    assert_status(fd_ensemble_peaks(e, 0, 4, p, NULL, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_peaks: samples = 4 must be the run's 3");
    assert_ok(fd_ensemble_passage(e, 0, 501, p, NULL, NULL));
    assert_ok(fd_ensemble_clear_barriers(e));
    assert_ok(fd_ensemble_barriers(e, &count));
    assert_int_equal(count, 0);
    assert_status(fd_ensemble_passage(e, 0, 501, p, NULL, NULL), FD_ESIZE);
    fd_ensemble_free(&e);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
}

/* A 40-sample Duffing ensemble (set 1, dt 0.01, 30 s) with barriers at
 * levels[0..nb-1] on x, every `every` steps. */
static fd_ensemble *run_with(const double *levels, size_t nb, size_t every, size_t threads,
                             int one_sided, fd_duffing *m, fd_forcing *load)
{
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, 0.01, 30.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 40));
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_every(e, every));
    assert_ok(fd_ensemble_set_window(e, 10.0));
    assert_ok(fd_ensemble_set_one_sided(e, one_sided));
    for (size_t k = 0; k < nb; ++k)
        assert_ok(fd_ensemble_add_barrier(e, 0, levels[k]));
    assert_ok(fd_ensemble_run(e));
    return e;
}

static void first_passage_is_monotone_and_has_its_wilson_interval(void **state)
{
    (void)state;
    /* Wilson's score interval, closed form, z = 1.96 (95 %): the bounds
     * must contain p and equal the formula to rounding (1e-15). b = 1e-9:
     * every sample is past it at the first step it moves (x(dt) != 0 from
     * rest under the load); b = 100, above every peak: none is. */
    fd_duffing *m = NULL;
    fd_forcing *load = NULL;
    make_model(0.3, 2.0, 0.01, 30.0, &m, &load);
    const double levels[] = {0.8, 1.2, 1e-9, 100.0};
    fd_ensemble *e = run_with(levels, 4, 5, 2, 0, m, load);
    size_t rows = 0;
    assert_ok(fd_ensemble_rows(e, &rows));
    double *p = malloc(3 * rows * sizeof *p);
    assert_non_null(p);
    const double n = 40.0, z = 1.959963984540054;
    for (size_t j = 0; j < 4; ++j) {
        assert_ok(fd_ensemble_passage(e, j, rows, p, p + rows, p + 2 * rows));
        assert_true(p[0] == 0.0); /* quiescent start */
        for (size_t r = 0; r < rows; ++r) {
            if (r > 0)
                assert_true(p[r] >= p[r - 1]);
            const double ph = p[r], lo = p[rows + r], hi = p[2 * rows + r];
            assert_true(lo <= ph && ph <= hi);
            const double c = (ph + z * z / (2 * n)) / (1 + z * z / n);
            const double h = z * sqrt(ph * (1 - ph) / n + z * z / (4 * n * n)) / (1 + z * z / n);
            assert_close(lo, fmax(0.0, c - h), 1e-15, 0.0);
            assert_close(hi, fmin(1.0, c + h), 1e-15, 0.0);
        }
        if (j == 2)
            assert_true(p[1] == 1.0); /* row 1 = step 5: everyone has moved */
        if (j == 3)
            assert_true(p[rows - 1] == 0.0);
    }
    assert_true(p[rows - 1] == 0.0);
    double peaks[40], loc, scale;
    assert_ok(fd_ensemble_peaks(e, 3, 40, peaks, &loc, &scale));
    double top = 0.0;
    for (int i = 0; i < 40; ++i)
        top = fmax(top, peaks[i]);
    assert_true(top < 100.0 && top > 0.8);
    assert_true(scale > 0.0);
    /* Barrier 1.2 (j = 1) above barrier 0.8 (j = 0): never more likely. */
    double *q = malloc(rows * sizeof *q);
    assert_non_null(q);
    assert_ok(fd_ensemble_passage(e, 0, rows, p, NULL, NULL));
    assert_ok(fd_ensemble_passage(e, 1, rows, q, NULL, NULL));
    for (size_t r = 0; r < rows; ++r)
        assert_true(q[r] <= p[r]);
    /* One-sided: x >= b is rarer than |x| >= b. */
    fd_ensemble *one = run_with(levels, 2, 5, 2, 1, m, load);
    assert_ok(fd_ensemble_passage(one, 0, rows, q, NULL, NULL));
    for (size_t r = 0; r < rows; ++r)
        assert_true(q[r] <= p[r]);
    print_message("# P_f(30 s) at b = 0.8: double %.3f, one-sided %.3f\n", p[rows - 1],
                  q[rows - 1]);
    free(q);
    free(p);
    fd_ensemble_free(&one);
    fd_ensemble_free(&e);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
}

static void reliability_is_the_same_bits_on_any_thread_count(void **state)
{
    (void)state;
    fd_duffing *m = NULL;
    fd_forcing *load = NULL;
    make_model(0.6, 4.0, 0.01, 30.0, &m, &load);
    const double levels[] = {0.5, 1.0};
    fd_ensemble *a = run_with(levels, 2, 10, 1, 0, m, load);
    fd_ensemble *b = run_with(levels, 2, 10, 3, 0, m, load);
    size_t rows = 0;
    assert_ok(fd_ensemble_rows(a, &rows));
    double *pa = malloc(2 * 3 * rows * sizeof *pa), ka[40], kb[40], ca[3], cb[3];
    assert_non_null(pa);
    double *pb = pa + 3 * rows;
    for (size_t j = 0; j < 2; ++j) {
        assert_ok(fd_ensemble_passage(a, j, rows, pa, pa + rows, pa + 2 * rows));
        assert_ok(fd_ensemble_passage(b, j, rows, pb, pb + rows, pb + 2 * rows));
        assert_memory_equal(pa, pb, 3 * rows * sizeof *pa);
        assert_ok(fd_ensemble_peaks(a, j, 40, ka, NULL, NULL));
        assert_ok(fd_ensemble_peaks(b, j, 40, kb, NULL, NULL));
        assert_memory_equal(ka, kb, sizeof ka);
        assert_ok(fd_ensemble_crossings(a, j, &ca[0], &ca[1], &ca[2]));
        assert_ok(fd_ensemble_crossings(b, j, &cb[0], &cb[1], &cb[2]));
        assert_memory_equal(ca, cb, sizeof ca);
    }
    free(pa);
    fd_ensemble_free(&a);
    fd_ensemble_free(&b);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
}

/* Measured rate against Rice's sigma_v / (2 pi sigma_x) exp(-b^2 / 2 sigma_x^2)
 * from the exact (linear) or linearised (Duffing) variances; returns the
 * largest |z| over b = 1, 2, 3 sigma_x, the standard error at 2 sigma_x
 * relative to the rate in *rel_se. */
static double rice_check(double a, double e0, size_t samples, double *rel_se)
{
    const double dt = 0.002, t_end = 200.0;
    fd_duffing *m = NULL;
    fd_forcing *load = NULL;
    make_model(a, e0, dt, t_end, &m, &load);
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create_duffing(&mo, m, NULL));
    if (e0 != 0.0)
        assert_ok(fd_moments_set_linearization(mo, 1e-10, 200));
    assert_ok(fd_moments_stationary_spectral(mo, load));
    double vx, vv;
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, dt, t_end, NULL));
    assert_ok(fd_ensemble_set_samples(e, samples));
    assert_ok(fd_ensemble_set_every(e, 50));
    assert_ok(fd_ensemble_set_window(e, 50.0));
    for (int k = 1; k <= 3; ++k)
        assert_ok(fd_ensemble_add_barrier(e, 0, k * sqrt(vx)));
    assert_ok(fd_ensemble_run(e));
    double worst = 0.0;
    for (int k = 1; k <= 3; ++k) {
        double rate, se, own;
        assert_ok(fd_ensemble_crossings(e, (size_t)(k - 1), &rate, &se, &own));
        const double b = k * sqrt(vx);
        const double rice = sqrt(vv) / (2.0 * PI * sqrt(vx)) * exp(-b * b / (2.0 * vx));
        const double zs = (rate - rice) / se;
        print_message("# a = %.1f, e0 = %g, b = %d sigma: rate %.5f +- %.5f, Rice %.5f "
                      "(%+.1f %%, z %+.2f), Rice from the ensemble's variances %.5f\n",
                      a, e0, k, rate, se, rice, 100.0 * (rate / rice - 1.0), zs, own);
        worst = fmax(worst, fabs(zs));
        if (k == 2)
            *rel_se = se / rate;
    }
    fd_ensemble_free(&e);
    fd_moments_free(&mo);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
    return worst;
}

static void linear_upcrossings_follow_rice(void **state)
{
    (void)state;
    /* Issue 16: the linear oscillator (paper load, a = 0.3) crosses
     * b = 1, 2, 3 sigma_x at Rice's rate within 3 standard errors, with
     * the standard error below 5 % of the rate at 2 sigma_x (200 samples,
     * window [50, 200], rows every 0.1 s: measured 2.9 %; z = -0.18,
     * -1.53, -0.55). The
     * Duffing sets are printed against Rice from their linearised
     * variances, where Gaussian closure is expected to be off. */
    double rel_se = 1.0;
    const double z = rice_check(0.3, 0.0, quick ? 120 : 200, &rel_se);
    assert_true(z < 3.0);
    assert_true(rel_se < 0.05);
    if (!quick) {
        rice_check(0.3, 2.0, 200, &rel_se);
        rice_check(0.6, 4.0, 200, &rel_se);
    }
}

int main(int argc, char **argv)
{
    quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(barriers_reject_bad_input),
        cmocka_unit_test(first_passage_is_monotone_and_has_its_wilson_interval),
        cmocka_unit_test(reliability_is_the_same_bits_on_any_thread_count),
        cmocka_unit_test(linear_upcrossings_follow_rice),
    };
    return cmocka_run_group_tests_name("reliability", tests, NULL, NULL);
}
