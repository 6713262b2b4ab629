/* SPDX-License-Identifier: MIT */
/* The two methods against each other on the nonlinear Duffing oscillator
 * (eps = 2, no closed form): as the Maxwell bank is refined, RK4 on the
 * bank must converge to GL-Newmark. Suite "numerics" (too slow for
 * valgrind: four GL runs of 10^4-4*10^4 steps). */
#include "fd_test.h"

#define T_END 20.0
#define OUT_DT 0.01
#define N_OUT 2001 /* T_END / OUT_DT + 1 */

typedef struct trace {
    double x[N_OUT];
    size_t n;
} trace;

static int keep(double t, double x, double v, void *user)
{
    (void)t;
    (void)v;
    trace *tr = user;
    if (tr->n < N_OUT)
        tr->x[tr->n++] = x;
    return 0;
}

static void run(const fd_frac *op, double dt, trace *tr)
{
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 2.0, op, NULL));
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_harmonic(&f, 2.0, 1.2, NULL));
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, m, dt, NULL));
    tr->n = 0;
    assert_ok(fd_driver_set_output(d, (size_t)llround(OUT_DT / dt), keep, tr));
    assert_ok(fd_driver_run(d, f, T_END));
    assert_int_equal(tr->n, N_OUT);
    fd_driver_free(&d);
    fd_forcing_free(&f);
    fd_duffing_free(&m);
}

static double max_diff(const trace *a, const double *b)
{
    double e = 0.0;
    for (size_t i = 0; i < N_OUT; ++i)
        e = fmax(e, fabs(a->x[i] - b[i]));
    return e;
}

static void maxwell_converges_to_gl_as_the_bank_is_refined(void **state)
{
    (void)state;
    /* Reference: GL-Newmark Richardson-extrapolated, 2 x(dt/2) - x(dt) at
     * dt = 0.001, which cancels GL's first-order error (GL alone at
     * dt = 0.0005 is 2.5e-4 from it). The Maxwell runs use log banks on
     * y in [1e-4, 35] with tails, RK4 at dt = 0.002. Measured max |dx| over
     * [0, 20] (max |x| = 1.2): n = 8, 16, 32, 64, 128 -> 1.0e-1, 5.1e-3,
     * 5.5e-4, 1.3e-4, 3.2e-5 (a = 0.6) and 9.6e-2, 6.2e-3, 1.4e-4, 3.4e-5,
     * 8.2e-6 (a = 0.3). Required: each doubling reduces the gap by >= 2x,
     * and n = 128 is within 1e-4; the paper grid stays >= 2e-2 away (it
     * measured 9.9e-2 and 4.8e-2) - its bias, not a rounding matter. */
    static trace coarse, fine, tr;
    static double ref[N_OUT];
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        const double a = as[ia];
        fd_frac *gl = NULL;
        assert_ok(fd_frac_create_gl(&gl, a, NULL));
        run(gl, 0.001, &coarse);
        run(gl, 0.0005, &fine);
        for (size_t i = 0; i < N_OUT; ++i)
            ref[i] = 2.0 * fine.x[i] - coarse.x[i];
        fd_frac_free(&gl);

        double prev = INFINITY;
        for (size_t n = 8; n <= 128; n *= 2) {
            fd_frac *bank = NULL;
            assert_ok(fd_frac_create_maxwell_log(&bank, a, n, 1e-4, 35.0, NULL));
            run(bank, 0.002, &tr);
            const double gap = max_diff(&tr, ref);
            print_message("# a = %.1f, n = %3zu: max |x_maxwell - x_gl| = %.2e\n", a, n, gap);
            if (!(gap < 0.5 * prev))
                fail_msg("a = %.1f, n = %zu: gap %.3g did not halve from %.3g", a, n, gap, prev);
            prev = gap;
            fd_frac_free(&bank);
        }
        assert_true(prev < 1e-4);

        fd_frac *paper = NULL;
        assert_ok(fd_frac_create_maxwell_grid(&paper, a, FD_FRAC_GRID_PAPER, NULL));
        run(paper, 0.002, &tr);
        const double gap = max_diff(&tr, ref);
        print_message("# a = %.1f, paper grid: max |x_maxwell - x_gl| = %.2e\n", a, gap);
        assert_true(gap > 2e-2);
        fd_frac_free(&paper);
    }
}

/* Exact stationary variances of the linear oscillator under eq. (29):
 * sum_k 2 S0 dw |H(w_k)|^2 (x) and the same with w_k^2 (x'). */
static void exact_variances(double a, double S0, double dw, size_t M, double *vx, double *vv)
{
    *vx = *vv = 0.0;
    for (size_t k = 1; k <= M; ++k) {
        const double w = (double)k * dw, m = pow(w, a), phi = a * 1.5707963267948966;
        const double re = 1.0 - w * w + m * cos(phi), im = m * sin(phi);
        const double h2 = 1.0 / (re * re + im * im);
        *vx += 2.0 * S0 * dw * h2;
        *vv += 2.0 * S0 * dw * w * w * h2;
    }
}

static void linear_stationary_variance_matches_the_exact_value(void **state)
{
    (void)state;
    /* Tolerance by construction, not by luck: with a window of exactly one
     * period T = 2 pi / dw of the spectral load, the cross terms
     * cos(theta_k + phi_k) cos(theta_l + phi_l), k != l, of x^2 integrate to
     * zero for every draw of the phases, so each sample's window average is
     * the exact variance up to (i) the method's own error (GL: O(dt), the
     * bank: its quadrature), (ii) the transient left at t_stat, and (iii)
     * the window being a grid sum. The Monte Carlo error vanishes; 4 samples
     * suffice. Measured (S0 = 1/(2 pi), dw = 0.2, M = 50, t_stat = 30):
     * GL at dt = 0.002: +3.3e-4 .. +1.0e-3; Maxwell (48 log states) at
     * dt = 0.005: -4.0e-4 .. +3.2e-4. Bounds 2e-3 and 1.5e-3. */
    const double S0 = 1.0 / (2.0 * 3.141592653589793), dw = 0.2, T = 2.0 * 3.141592653589793 / dw;
    const size_t M = 50;
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia)
        for (int gl = 0; gl < 2; ++gl) {
            const double a = as[ia], dt = gl ? 0.002 : 0.005;
            fd_frac *op = NULL;
            if (gl)
                assert_ok(fd_frac_create_gl(&op, a, NULL));
            else
                assert_ok(fd_frac_create_maxwell_log(&op, a, 48, 1e-4, sqrt(2.5 / dt), NULL));
            fd_duffing *m = NULL;
            assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
            fd_forcing *load = NULL;
            assert_ok(fd_forcing_create_spectral(&load, S0, dw, M, 0, 0, NULL));
            fd_ensemble *e = NULL;
            assert_ok(fd_ensemble_create(&e, m, load, dt, 30.0 + T, NULL));
            assert_ok(fd_ensemble_set_samples(e, 4));
            assert_ok(fd_ensemble_set_window(e, 30.0));
            assert_ok(fd_ensemble_run(e));
            double vx, vv, ex, ev;
            assert_ok(fd_ensemble_stationary(e, NULL, &vx, NULL, &vv));
            exact_variances(a, S0, dw, M, &ex, &ev);
            print_message("# a = %.1f %s: var x %+.2e, var v %+.2e (relative error)\n", a,
                          gl ? "GL-Newmark" : "Maxwell", vx / ex - 1.0, vv / ev - 1.0);
            const double tol = gl ? 2e-3 : 1.5e-3;
            assert_close(vx, ex, 0.0, tol);
            assert_close(vv, ev, 0.0, tol);
            fd_ensemble_free(&e);
            fd_forcing_free(&load);
            fd_duffing_free(&m);
            fd_frac_free(&op);
        }
}

/* Stationary variances of x and x' from 4 samples over the last load period
 * T (the random-phase cross terms cancel), against the exact ones. */
static void check_period_variances(const fd_duffing *m, const fd_forcing *load, double T,
                                   size_t threads, double ex, double ev, double tol,
                                   const char *label)
{
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, 0.002, 200.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 4));
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_every(e, 5));
    assert_ok(fd_ensemble_set_window(e, 200.0 - T));
    assert_ok(fd_ensemble_run(e));
    double vx, vv;
    assert_ok(fd_ensemble_stationary(e, NULL, &vx, NULL, &vv));
    print_message("# %s: var x %+.2e, var x' %+.2e (relative error)\n", label, vx / ex - 1.0,
                  vv / ev - 1.0);
    assert_close(vx, ex, 0.0, tol);
    assert_close(vv, ev, 0.0, tol);
    fd_ensemble_free(&e);
}

static void compact_bank_variance_is_within_1e_4(void **state)
{
    (void)state;
    /* The compact bank (tol 1e-6, horizon 200 s) at the paper's dt = 0.002
     * under the paper's load (dw = 0.05, M = 500), window of one full load
     * period [200 - 2 pi / dw, 200] so the random phases cancel (4 samples
     * suffice, see above). Measured -1.5e-5 / -2.1e-5 (a = 0.3, x / x') and
     * -7.0e-5 / -3.4e-5 (a = 0.6); the bound is 1e-4. */
    const double S0 = 1.0 / (2.0 * 3.141592653589793), dw = 0.05, T = 2.0 * 3.141592653589793 / dw;
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_compact(&op, as[ia], 0.002, 200.0, 1e-6, NULL));
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral(&load, S0, dw, 500, 0, 0, NULL));
        double ex, ev;
        exact_variances(as[ia], S0, dw, 500, &ex, &ev);
        check_period_variances(m, load, T, 1, ex, ev, 1e-4,
                               ia == 0 ? "compact bank, a = 0.3" : "compact bank, a = 0.6");
        fd_forcing_free(&load);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

/* The four --psd presets, one-sided. */
static double preset_psd(double w, void *user)
{
    switch (*(const int *)user) {
    case 0:
        return 2.0 * 0.05; /* white, two-sided S0 = 0.05 */
    case 1:
        return fd_psd_kanai_tajimi(w, 0.1, 3.0, 0.4);
    case 2:
        return fd_psd_clough_penzien(w, 0.1, 3.0, 0.4, 0.3, 0.7);
    default:
        return fd_psd_iso8608(w, fd_iso8608_class_gd('C'), 20.0, 2); /* road acceleration */
    }
}

static void psd_presets_give_their_exact_variances(void **state)
{
    (void)state;
    /* One-sided S: exact var x = sum_k S(w_k) dw |H(w_k)|^2 and var x' the
     * same with w_k^2, for the spectral load w_k = k dw, k = 1..500. Compact
     * bank (1e-6), dt = 0.002, window of one load period (phases cancel, as
     * for white noise), through the ensemble on 2 threads. The bank's
     * |H(w)| is within 5.4e-5 of the exact one on [0.3, 3] (tests of the
     * compact bank), so |H|^2 within 1.1e-4, and RK4's error at w dt <= 0.05
     * is far smaller: bound 2e-4 on every preset. Measured: docs/excitations.md. */
    const char *names[] = {"white, a = 0.6", "Kanai-Tajimi, a = 0.6", "Clough-Penzien, a = 0.6",
                           "ISO 8608 C, 20 m/s, a = 0.6"};
    const double dw = 0.05, T = 2.0 * 3.141592653589793 / dw, a = 0.6;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_compact(&op, a, 0.002, 200.0, 1e-6, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    for (int preset = 0; preset < 4; ++preset) {
        double ex = 0.0, ev = 0.0;
        for (int k = 1; k <= 500; ++k) {
            const double w = k * dw, mag = pow(w, a), phi = a * 1.5707963267948966;
            const double re = 1.0 - w * w + mag * cos(phi), im = mag * sin(phi);
            const double term = preset_psd(w, &preset) * dw / (re * re + im * im);
            ex += term;
            ev += term * w * w;
        }
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral_psd(&load, preset_psd, &preset, dw, 500, 0, 0, NULL));
        check_period_variances(m, load, T, 2, ex, ev, 2e-4, names[preset]);
        fd_forcing_free(&load);
    }
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void fixed_time_variance_is_within_monte_carlo_error(void **state)
{
    (void)state;
    /* At one fixed time the ensemble variance is a genuine Monte Carlo
     * estimate. x(t) is a sum of M = 50 independent random-phase cosines,
     * nearly Gaussian, so Var(x^2) ~= 2 sigma^4 and the estimate's relative
     * standard error is sqrt(2 / N) = 0.071 for N = 400; the average over 8
     * rows 4 s apart (beyond the response's correlation time, ~2 s) reduces
     * it to ~0.025. Bound: 4 standard errors of the single-row value, 0.28,
     * on each row, and 0.1 on the average. */
    const double S0 = 1.0 / (2.0 * 3.141592653589793), dw = 0.2;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_log(&op, 0.6, 32, 1e-3, 20.0, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, S0, dw, 50, 0, 0, NULL));
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, 0.005, 62.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 400));
    assert_ok(fd_ensemble_set_every(e, 800)); /* rows every 4 s */
    assert_ok(fd_ensemble_run(e));
    double var[16], ex, ev;
    size_t rows;
    assert_ok(fd_ensemble_rows(e, &rows));
    assert_int_equal(rows, 16);
    assert_ok(fd_ensemble_moments(e, rows, NULL, NULL, var, NULL, NULL));
    exact_variances(0.6, S0, dw, 50, &ex, &ev);
    double avg = 0.0;
    for (size_t r = 8; r < 16; ++r) {
        assert_close(var[r], ex, 0.0, 0.28);
        avg += var[r] / 8.0;
    }
    print_message("# fixed-time variance, 8-row average: %+.3f relative\n", avg / ex - 1.0);
    assert_close(avg, ex, 0.0, 0.1);
    fd_ensemble_free(&e);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(maxwell_converges_to_gl_as_the_bank_is_refined),
        cmocka_unit_test(linear_stationary_variance_matches_the_exact_value),
        cmocka_unit_test(fixed_time_variance_is_within_monte_carlo_error),
        cmocka_unit_test(compact_bank_variance_is_within_1e_4),
        cmocka_unit_test(psd_presets_give_their_exact_variances),
    };
    return cmocka_run_group_tests_name("methods", tests, NULL, NULL);
}
