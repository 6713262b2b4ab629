/* SPDX-License-Identifier: MIT */
/* Ensembles of structures: every DOF's and every observed drift's stationary
 * variance against the exact sum over the load's harmonics, byte-identical
 * results for any thread count, and the Duffing model's ensemble equal to
 * its one-DOF system's. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846
#define S0 (1.0 / (2.0 * PI))

/* --quick (sanitizer builds): fewer cases, the same code paths. */
static int quick;

/* A 3-storey shear frame on a moving base: unit masses, storey springs 3, 2,
 * 1 and springpots 1.2 D^0.4, 1.0 D^0.4, 0.8 D^0.7; observed: the drifts of
 * storeys 2 and 3. */
static fd_system *frame(int gl, double dt, double t_end)
{
    const double k[3] = {3.0, 2.0, 1.0}, c[3] = {1.2, 1.0, 0.8}, a[3] = {0.4, 0.4, 0.7};
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 3, NULL));
    for (size_t i = 0; i < 3; ++i) {
        const size_t below = i == 0 ? FD_GROUND : i - 1;
        fd_frac *op = NULL;
        if (gl)
            assert_ok(fd_frac_create_gl(&op, a[i], NULL));
        else
            assert_ok(fd_frac_create_maxwell_compact(&op, a[i], dt, t_end, 1e-6, NULL));
        assert_ok(fd_system_add_spring(s, i, below, k[i], 0.0));
        assert_ok(fd_system_add_springpot(s, i, below, c[i], op));
        fd_frac_free(&op);
    }
    assert_ok(fd_system_add_base(s));
    assert_ok(fd_system_add_observed(s, 1, 0));
    assert_ok(fd_system_add_observed(s, 2, 1));
    return s;
}

/* Exact stationary variances under the spectral load w = sum_k
 * sqrt(4 S0 dw) cos(w_k t + phi_k): sum_k 2 S0 dw |Y(w_k)|^2 for each DOF's
 * x (Y = X_i), v (Y = i w X_i) and observed drift (Y = X_a - X_b). */
static void exact_variances(const fd_system *s, double dw, size_t M, double *var)
{
    double re[3], im[3];
    memset(var, 0, 8 * sizeof *var);
    for (size_t k = 1; k <= M; ++k) {
        const double w = (double)k * dw, weight = 2.0 * S0 * dw;
        assert_ok(fd_system_response(s, w, 1, 3, re, im));
        for (size_t i = 0; i < 3; ++i) {
            const double m2 = re[i] * re[i] + im[i] * im[i];
            var[i] += weight * m2;
            var[3 + i] += weight * w * w * m2;
        }
        for (size_t o = 0; o < 2; ++o) {
            const double dr = re[o + 1] - re[o], di = im[o + 1] - im[o];
            var[6 + o] += weight * (dr * dr + di * di);
        }
    }
}

static void stationary_variances_match_the_exact_sums(void **state)
{
    (void)state;
    /* As for one DOF (test_methods): over a window of exactly one load
     * period T = 2 pi / dw the random-phase cross terms vanish for every
     * sample, so 4 samples measure the method, not the draw. The start of
     * the window matters: the fractional transient from rest decays as a
     * power law, and at t_stat = 40 it still biases var x by +9e-4 (var v
     * by 6e-5); at 120 by < 3e-6 (300 gives the same digits). Done when:
     * the compact bank within 2e-4, GL-Newmark within 2e-3. Measured: the
     * log (compact <= 6.6e-5, GL <= 6.7e-4). */
    /* T = 32 s is a whole number of steps, and the window [t_stat, t_end]
     * holds exactly one period of samples (no endpoint twice), so that the
     * grid sum, too, cancels the cross terms exactly. */
    const double T = 32.0, dw = 2.0 * PI / T, t_stat = 120.0;
    const size_t M = 50;
    static const char *const names[8] = {"x1", "x2", "x3", "v1", "v2", "v3", "drift 2",
                                         "drift 3"};
    for (int gl = 0; gl < (quick ? 1 : 2); ++gl) {
        const double dt = gl ? 0.002 : 0.004, t_end = t_stat + T - dt;
        fd_system *s = frame(gl, dt, t_end);
        double exact[8];
        exact_variances(s, dw, M, exact);
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral(&load, S0, dw, M, 7, 0, NULL));
        fd_ensemble *e = NULL;
        assert_ok(fd_ensemble_create_system(&e, s, load, dt, t_end, NULL));
        assert_ok(fd_ensemble_set_samples(e, quick ? 2 : 4));
        assert_ok(fd_ensemble_set_window(e, t_stat));
        assert_ok(fd_ensemble_run(e));
        size_t Q = 0;
        assert_ok(fd_ensemble_quantities(e, &Q));
        assert_int_equal(Q, 8);
        double worst = 0.0;
        for (size_t q = 0; q < Q; ++q) {
            double var;
            assert_ok(fd_ensemble_quantity_stationary(e, q, NULL, &var));
            const double err = var / exact[q] - 1.0;
            print_message("# %s, %s: var %.6g, relative error %+.2e\n",
                          gl ? "GL-Newmark" : "compact bank", names[q], var, err);
            worst = fmax(worst, fabs(err));
        }
        assert_true(worst < (gl ? 2e-3 : 2e-4));
        fd_ensemble_free(&e);
        fd_forcing_free(&load);
        fd_system_free(&s);
    }
}

/* Everything an ensemble of Q quantities reports, for byte comparison. */
static void collect(const fd_ensemble *e, size_t Q, size_t rows, size_t bins, double *out)
{
    for (size_t q = 0; q < Q; ++q) {
        double *p = out + q * (3 * rows + 3 * bins + 2);
        assert_ok(fd_ensemble_quantity_moments(e, q, rows, p, p + rows, p + 2 * rows));
        p += 3 * rows;
        assert_ok(fd_ensemble_quantity_pdf(e, q, bins, p, p + bins, p + 2 * bins));
        p += 3 * bins;
        assert_ok(fd_ensemble_quantity_stationary(e, q, p, p + 1));
    }
}

static void ten_dof_results_do_not_depend_on_the_thread_count(void **state)
{
    (void)state;
    /* Done when: ensembles of a 10-DOF system byte-identical on 1 and 2
     * threads (and 3, which leaves one worker uneven). A 10-storey frame,
     * a compact bank per storey, under base excitation. */
    const size_t n = 10, samples = quick ? 3 : 6;
    const double dt = 0.005, t_end = 8.0;
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, n, NULL));
    for (size_t i = 0; i < n; ++i) {
        const size_t below = i == 0 ? FD_GROUND : i - 1;
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_compact(&op, 0.3 + 0.04 * (double)i, dt, t_end, 1e-6,
                                                 NULL));
        assert_ok(fd_system_set_mass(s, i, 1.0 - 0.05 * (double)i));
        assert_ok(fd_system_add_spring(s, i, below, 40.0 - 3.0 * (double)i, 5.0));
        assert_ok(fd_system_add_springpot(s, i, below, 0.5, op));
        assert_ok(fd_system_add_observed(s, i, below));
        fd_frac_free(&op);
    }
    assert_ok(fd_system_add_base(s));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, S0, 0.1, 200, 11, 0, NULL));
    const size_t Q = 3 * n, bins = 16, rows = (size_t)llround(t_end / dt) / 4 + 1;
    const size_t size = Q * (3 * rows + 3 * bins + 2);
    double *first = calloc(size, sizeof(double)), *other = calloc(size, sizeof(double));
    assert_non_null(first);
    assert_non_null(other);
    for (size_t threads = 1; threads <= 3; ++threads) {
        fd_ensemble *e = NULL;
        assert_ok(fd_ensemble_create_system(&e, s, load, dt, t_end, NULL));
        assert_ok(fd_ensemble_set_samples(e, samples));
        assert_ok(fd_ensemble_set_threads(e, threads));
        assert_ok(fd_ensemble_set_every(e, 4));
        assert_ok(fd_ensemble_set_bins(e, bins));
        assert_ok(fd_ensemble_run(e));
        size_t got_rows = 0;
        assert_ok(fd_ensemble_rows(e, &got_rows));
        assert_int_equal(got_rows, rows);
        collect(e, Q, rows, bins, threads == 1 ? first : other);
        if (threads > 1)
            assert_memory_equal(first, other, size * sizeof(double));
        fd_ensemble_free(&e);
    }
    print_message("# 10 DOF, %zu quantities x %zu rows: identical on 1, 2, 3 threads\n", Q,
                  rows);
    free(first);
    free(other);
    fd_forcing_free(&load);
    fd_system_free(&s);
}

static void duffing_ensemble_is_its_one_dof_systems(void **state)
{
    (void)state;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_compact(&op, 0.5, 0.005, 10.0, 1e-6, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 0.8, 1.2, 1.5, op, NULL));
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.8, op));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.2 * 1.2, 1.5));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, S0, 0.1, 100, 2, 0, NULL));
    fd_ensemble *a = NULL, *b = NULL;
    assert_ok(fd_ensemble_create(&a, m, load, 0.005, 10.0, NULL));
    assert_ok(fd_ensemble_create_system(&b, s, load, 0.005, 10.0, NULL));
    for (fd_ensemble **e = &a; e; e = e == &a ? &b : NULL) {
        assert_ok(fd_ensemble_set_samples(*e, 5));
        assert_ok(fd_ensemble_set_every(*e, 10));
        assert_ok(fd_ensemble_set_bins(*e, 12));
        assert_ok(fd_ensemble_run(*e));
    }
    const size_t rows = 201, bins = 12, size = 2 * (3 * rows + 3 * bins + 2);
    double *ra = calloc(size, sizeof(double)), *rb = calloc(size, sizeof(double));
    assert_non_null(ra);
    assert_non_null(rb);
    collect(a, 2, rows, bins, ra);
    collect(b, 2, rows, bins, rb);
    assert_memory_equal(ra, rb, size * sizeof(double));
    /* The one-DOF getters are the quantities 0 (x) and 1 (x'). */
    double mx[201], vv[201];
    assert_ok(fd_ensemble_moments(a, rows, NULL, mx, NULL, NULL, vv));
    assert_memory_equal(mx, ra + rows, rows * sizeof(double));
    assert_memory_equal(vv, ra + (3 * rows + 3 * bins + 2) + 2 * rows, rows * sizeof(double));
    size_t Q;
    assert_ok(fd_ensemble_quantities(a, &Q));
    assert_int_equal(Q, 2);
    assert_status(fd_ensemble_quantity_stationary(a, 2, NULL, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_quantity_stationary: q = 2 must be < 2 (the quantities)");
    free(ra);
    free(rb);
    fd_ensemble_free(&a);
    fd_ensemble_free(&b);
    fd_forcing_free(&load);
    fd_system_free(&s);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

/* Springpots of both kinds have no one method: refused, saying so. */
static void a_system_of_both_backends_is_refused(void **state)
{
    (void)state;
    fd_system *s = NULL;
    fd_frac *gl = NULL, *bank = NULL;
    fd_forcing *load = NULL;
    assert_ok(fd_system_create(&s, 2, NULL));
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    assert_ok(fd_frac_create_maxwell_compact(&bank, 0.5, 0.01, 1.0, 1e-6, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 1.0, gl));
    assert_ok(fd_system_add_springpot(s, 1, 0, 1.0, bank));
    assert_ok(fd_forcing_create_spectral(&load, S0, 0.1, 10, 1, 0, NULL));
    fd_ensemble *e = NULL;
    assert_status(fd_ensemble_create_system(&e, s, load, 0.01, 1.0, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_create_system: system has "
                                                 "springpots of both kinds (GL and Maxwell)");
    assert_null(e);
    fd_forcing_free(&load);
    fd_frac_free(&bank);
    fd_frac_free(&gl);
    fd_system_free(&s);
}

int main(int argc, char **argv)
{
    quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stationary_variances_match_the_exact_sums),
        cmocka_unit_test(ten_dof_results_do_not_depend_on_the_thread_count),
        cmocka_unit_test(duffing_ensemble_is_its_one_dof_systems),
        cmocka_unit_test(a_system_of_both_backends_is_refused),
    };
    return cmocka_run_group_tests_name("system_ensemble", tests, NULL, NULL);
}
