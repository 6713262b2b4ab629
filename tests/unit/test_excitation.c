/* SPDX-License-Identifier: MIT */
/* Standard excitations: the ISO 8608 road spectrum, the envelopes of
 * non-stationary loads and the modulated-load handle. Formulas are checked
 * against values worked out by hand; the modulated handle against its
 * definition g(t) w(t), bit for bit, on every path the steppers use. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846

static void iso8608_classes_and_spectrum(void **state)
{
    (void)state;
    /* Classes: 16e-6 m^3 for A, x4 per class; exact powers of two apart. */
    assert_true(fd_iso8608_class_gd('A') == 16e-6);
    assert_true(fd_iso8608_class_gd('c') == 256e-6);
    assert_true(fd_iso8608_class_gd('H') == 16e-6 * 16384.0);
    assert_true(isnan(fd_iso8608_class_gd('I')));
    assert_true(isnan(fd_iso8608_class_gd('@')));
    assert_true(isnan(fd_iso8608_class_gd('\0')));
    /* At the reference spatial frequency n0 = 0.1 cycles/m and V = 20 m/s,
     * omega = 2 pi n0 V = 4 pi rad/s, and S(omega) = G_d(n0) / (2 pi V). */
    const double gd = 256e-6, V = 20.0, w0 = 2.0 * PI * 0.1 * V;
    assert_close(fd_psd_iso8608(w0, gd, V, 0), gd / (2.0 * PI * V), 0.0, 1e-15);
    /* Waviness 2: S ~ omega^-2; each derivative multiplies by omega^2. */
    assert_close(fd_psd_iso8608(2.0 * w0, gd, V, 0), fd_psd_iso8608(w0, gd, V, 0) / 4.0, 0.0,
                 1e-15);
    assert_close(fd_psd_iso8608(3.0, gd, V, 1), 9.0 * fd_psd_iso8608(3.0, gd, V, 0), 0.0, 1e-15);
    assert_close(fd_psd_iso8608(3.0, gd, V, 2), 81.0 * fd_psd_iso8608(3.0, gd, V, 0), 0.0,
                 1e-15);
    /* The variance of the height between spatial frequencies n1 and n2 is
     * G_d(n0) n0^2 (1/n1 - 1/n2), whatever the speed: integrate S(omega)
     * over [2 pi n1 V, 2 pi n2 V] (midpoint rule, 2e5 panels: relative error
     * ~ (h / omega_min)^2 / 24 < 1e-9). */
    const double n1 = 0.05, n2 = 1.0;
    for (double speed = 5.0; speed <= 45.0; speed += 20.0) {
        const double a = 2.0 * PI * n1 * speed, b = 2.0 * PI * n2 * speed;
        const int panels = 200000;
        const double h = (b - a) / panels;
        double var = 0.0;
        for (int i = 0; i < panels; ++i)
            var += fd_psd_iso8608(a + (i + 0.5) * h, gd, speed, 0) * h;
        assert_close(var, gd * 0.01 * (1.0 / n1 - 1.0 / n2), 0.0, 1e-8);
    }
    assert_true(isnan(fd_psd_iso8608(0.0, gd, V, 0)));
    assert_true(isnan(fd_psd_iso8608(1.0, -1.0, V, 0)));
    assert_true(isnan(fd_psd_iso8608(1.0, gd, 0.0, 0)));
    assert_true(isnan(fd_psd_iso8608(1.0, gd, V, 3)));
    assert_true(isnan(fd_psd_iso8608(1.0, gd, V, -1)));
    assert_true(isnan(fd_psd_iso8608(NAN, gd, V, 0)));
    assert_true(isnan(fd_psd_iso8608(1.0, gd, INFINITY, 0)));
}

static void shinozuka_sato_envelope(void **state)
{
    (void)state;
    const double b1 = 0.2, b2 = 0.6, t_peak = log(3.0) / 0.4;
    /* Peak 1 at t* = ln(b2 / b1) / (b2 - b1), and it is the maximum. */
    assert_close(fd_envelope_shinozuka_sato(t_peak, b1, b2), 1.0, 0.0, 1e-15);
    assert_true(fd_envelope_shinozuka_sato(t_peak - 0.01, b1, b2) < 1.0);
    assert_true(fd_envelope_shinozuka_sato(t_peak + 0.01, b1, b2) < 1.0);
    /* Hand value at t = 5: (e^-1 - e^-3) / (e^(-0.2 t*) - e^(-0.6 t*)), and
     * e^(-0.2 t*) = 3^-0.5, e^(-0.6 t*) = 3^-1.5. */
    const double norm = pow(3.0, -0.5) - pow(3.0, -1.5);
    assert_close(fd_envelope_shinozuka_sato(5.0, b1, b2), (exp(-1.0) - exp(-3.0)) / norm, 0.0,
                 1e-14);
    assert_true(fd_envelope_shinozuka_sato(0.0, b1, b2) == 0.0);
    assert_true(fd_envelope_shinozuka_sato(-3.0, b1, b2) == 0.0);
    assert_true(fd_envelope_shinozuka_sato(1e4, b1, b2) == 0.0); /* decayed, no NaN */
    assert_true(isnan(fd_envelope_shinozuka_sato(1.0, 0.6, 0.2)));
    assert_true(isnan(fd_envelope_shinozuka_sato(1.0, 0.2, 0.2)));
    assert_true(isnan(fd_envelope_shinozuka_sato(1.0, 0.0, 0.2)));
    assert_true(isnan(fd_envelope_shinozuka_sato(NAN, 0.2, 0.6)));
    assert_true(isnan(fd_envelope_shinozuka_sato(1.0, 0.2, INFINITY)));
    /* b2 / b1 overflows (found by the hostile pass: the envelope was NaN
     * everywhere and every run "diverged"): t* = (ln b2 - ln b1) / (b2 - b1)
     * = 1381.55 / 1e300, and g(t*) = 1 - e^-1381.55 = 1 exactly. */
    const double t_tiny = (log(1e300) - log(1e-300)) / 1e300;
    assert_close(fd_envelope_shinozuka_sato(t_tiny, 1e-300, 1e300), 1.0, 0.0, 1e-15);
    assert_close(fd_envelope_shinozuka_sato(1.0, 1e-300, 1e300), 1.0, 0.0, 1e-15);
}

static void trapezoid_envelope(void **state)
{
    (void)state;
    /* Corners (2, 5, 9): rise to 1 at t = 2, hold to 5, zero at 9. */
    assert_true(fd_envelope_trapezoid(-1.0, 2, 5, 9) == 0.0);
    assert_true(fd_envelope_trapezoid(0.0, 2, 5, 9) == 0.0);
    assert_true(fd_envelope_trapezoid(0.5, 2, 5, 9) == 0.25);
    assert_true(fd_envelope_trapezoid(2.0, 2, 5, 9) == 1.0);
    assert_true(fd_envelope_trapezoid(5.0, 2, 5, 9) == 1.0);
    assert_true(fd_envelope_trapezoid(8.0, 2, 5, 9) == 0.25);
    assert_true(fd_envelope_trapezoid(9.0, 2, 5, 9) == 0.0);
    assert_true(fd_envelope_trapezoid(1e9, 2, 5, 9) == 0.0);
    /* No rise, no hold. */
    assert_true(fd_envelope_trapezoid(0.0, 0, 0, 4) == 1.0);
    assert_true(fd_envelope_trapezoid(3.0, 0, 0, 4) == 0.25);
    assert_true(isnan(fd_envelope_trapezoid(1.0, -1, 5, 9)));
    assert_true(isnan(fd_envelope_trapezoid(1.0, 6, 5, 9)));
    assert_true(isnan(fd_envelope_trapezoid(1.0, 2, 5, 5)));
    assert_true(isnan(fd_envelope_trapezoid(NAN, 2, 5, 9)));
    assert_true(isnan(fd_envelope_trapezoid(1.0, 2, 5, INFINITY)));
}

static double ramp(double t, void *user)
{
    return t * *(const double *)user;
}

/* Modulated values on every path equal g(t) times the inner load's. */
static void check_modulation(fd_forcing *inner, fd_forcing *mod, double (*g)(double))
{
    enum { N = 2100 };
    static double w[N], mw[N];
    const double delta = 0.01;
    assert_ok(fd_forcing_values(inner, delta, 0, N, w));
    assert_ok(fd_forcing_values(mod, delta, 0, N, mw));
    for (int n = 0; n < N; ++n)
        assert_true(mw[n] == g(n * delta) * w[n]);
    double a, b;
    assert_ok(fd_forcing_eval(inner, 3.217, &a));
    assert_ok(fd_forcing_eval(mod, 3.217, &b));
    assert_true(b == g(3.217) * a);
}

static double g_trapezoid(double t) { return fd_envelope_trapezoid(t, 2.0, 10.0, 19.0); }
static double g_ss(double t) { return fd_envelope_shinozuka_sato(t, 0.3, 0.9); }
static double g_ramp(double t) { return 0.5 * t; }

static void modulated_load_is_envelope_times_load(void **state)
{
    (void)state;
    fd_forcing *noise = NULL, *mod = NULL, *copy = NULL;
    assert_ok(fd_forcing_create_spectral(&noise, 0.2, 0.1, 80, 5, 3, NULL));
    assert_ok(fd_forcing_create_trapezoid(&mod, noise, 2.0, 10.0, 19.0, NULL));
    check_modulation(noise, mod, g_trapezoid);
    /* A clone is the same load; reseeding follows the inner process. */
    assert_ok(fd_forcing_clone(mod, &copy));
    check_modulation(noise, copy, g_trapezoid);
    assert_ok(fd_forcing_reseed(copy, 5, 11));
    assert_ok(fd_forcing_reseed(noise, 5, 11));
    check_modulation(noise, copy, g_trapezoid);
    fd_forcing_free(&copy);
    fd_forcing_free(&mod);
    /* The handle holds its own copy: freeing the original changes nothing. */
    fd_forcing *kept = NULL, *reference = NULL;
    assert_ok(fd_forcing_create_shinozuka_sato(&kept, noise, 0.3, 0.9, NULL));
    assert_ok(fd_forcing_clone(noise, &reference));
    fd_forcing_free(&noise);
    check_modulation(reference, kept, g_ss);
    fd_forcing_free(&kept);
    /* A user envelope, and modulation of white noise and of a modulated load. */
    const double slope = 0.5;
    assert_ok(fd_forcing_create_modulated(&mod, reference, ramp, (void *)&slope, NULL));
    check_modulation(reference, mod, g_ramp);
    fd_forcing *white = NULL, *twice = NULL;
    assert_ok(fd_forcing_create_white(&white, 0.3, 0.01, 1, 2, NULL));
    assert_ok(fd_forcing_create_modulated(&twice, white, ramp, (void *)&slope, NULL));
    check_modulation(white, twice, g_ramp);
    fd_forcing_free(&twice);
    fd_forcing *inner_mod = NULL;
    assert_ok(fd_forcing_create_trapezoid(&inner_mod, reference, 2.0, 10.0, 19.0, NULL));
    assert_ok(fd_forcing_create_modulated(&twice, inner_mod, ramp, (void *)&slope, NULL));
    check_modulation(inner_mod, twice, g_ramp);
    fd_forcing_free(&twice);
    fd_forcing_free(&inner_mod);
    fd_forcing_free(&white);
    fd_forcing_free(&mod);
    fd_forcing_free(&reference);
}

static void modulated_rejects_bad_input(void **state)
{
    (void)state;
    fd_forcing *noise = NULL, *f = (fd_forcing *)(uintptr_t)0x1234;
    assert_ok(fd_forcing_create_spectral(&noise, 0.2, 0.1, 8, 5, 3, NULL));
    const double slope = 1.0;
    assert_status(fd_forcing_create_modulated(NULL, noise, ramp, (void *)&slope, NULL), FD_ENULL);
    assert_status(fd_forcing_create_modulated(&f, NULL, ramp, (void *)&slope, NULL), FD_ENULL);
    assert_status(fd_forcing_create_modulated(&f, noise, NULL, NULL, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_forcing_create_modulated: fn is NULL");
    assert_status(fd_forcing_create_shinozuka_sato(NULL, noise, 0.1, 0.2, NULL), FD_ENULL);
    assert_status(fd_forcing_create_shinozuka_sato(&f, NULL, 0.1, 0.2, NULL), FD_ENULL);
    assert_status(fd_forcing_create_shinozuka_sato(&f, noise, 0.2, 0.1, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_shinozuka_sato: b2 = 0.1 must be > b1 = 0.2");
    assert_status(fd_forcing_create_shinozuka_sato(&f, noise, 0.0, 0.1, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_shinozuka_sato(&f, noise, NAN, 0.1, NULL), FD_ENOTFINITE);
    assert_status(fd_forcing_create_trapezoid(NULL, noise, 1, 2, 3, NULL), FD_ENULL);
    assert_status(fd_forcing_create_trapezoid(&f, noise, -1, 2, 3, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_trapezoid(&f, noise, 3, 2, 4, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_trapezoid(&f, noise, 1, 2, 2, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_trapezoid(&f, noise, 1, 2, INFINITY, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_trapezoid: t3 is NaN or infinite (inf)");
    assert_ptr_equal(f, (fd_forcing *)(uintptr_t)0x1234);
    fd_forcing_free(&noise);
}

static void envelope_shapes_the_mean_square(void **state)
{
    (void)state;
    /* E[w^2(t)] of the modulated load is g(t)^2 sigma^2, sigma^2 = sum_k
     * A_k^2 / 2, estimated over N samples. w(t) is a sum of random-phase
     * cosines, for which E[w^4] = 3 sigma^4 - (3/8) sum A_k^4 <= 3 sigma^4:
     * the estimate's relative standard error is at most sqrt(2 / N) = 0.032
     * for N = 2000. Each time point is checked at 4.5 of those (0.142). The
     * mean over 12 times >= 1.5 s apart (correlation time of a band
     * [0.1, 8] rad/s: ~1 s) is checked at 4.5 / sqrt(12) of them (0.041). */
    const size_t N = 2000;
    const double dw = 0.1, S0 = 0.05, sigma2 = 2.0 * S0 * dw * 80;
    fd_forcing *noise = NULL, *mod = NULL;
    assert_ok(fd_forcing_create_spectral(&noise, S0, dw, 80, 9, 0, NULL));
    assert_ok(fd_forcing_create_shinozuka_sato(&mod, noise, 0.1, 0.4, NULL));
    enum { TIMES = 12 };
    double sq[TIMES] = {0};
    for (size_t s = 0; s < N; ++s) {
        assert_ok(fd_forcing_reseed(mod, 9, s));
        for (int j = 0; j < TIMES; ++j) {
            double w;
            assert_ok(fd_forcing_eval(mod, 1.0 + 1.5 * j, &w));
            sq[j] += w * w;
        }
    }
    double mean_ratio = 0.0;
    for (int j = 0; j < TIMES; ++j) {
        const double g = fd_envelope_shinozuka_sato(1.0 + 1.5 * j, 0.1, 0.4);
        const double ratio = sq[j] / (double)N / (g * g * sigma2);
        assert_close(ratio, 1.0, 0.142, 0.0);
        mean_ratio += ratio / TIMES;
    }
    print_message("# Shinozuka-Sato: mean of E[w^2(t)] / (g^2 sigma^2) over 12 times: %.4f\n",
                  mean_ratio);
    assert_close(mean_ratio, 1.0, 0.041, 0.0);
    fd_forcing_free(&mod);
    fd_forcing_free(&noise);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(iso8608_classes_and_spectrum),
        cmocka_unit_test(shinozuka_sato_envelope),
        cmocka_unit_test(trapezoid_envelope),
        cmocka_unit_test(modulated_load_is_envelope_times_load),
        cmocka_unit_test(modulated_rejects_bad_input),
        cmocka_unit_test(envelope_shapes_the_mean_square),
    };
    return cmocka_run_group_tests_name("excitation", tests, NULL, NULL);
}
