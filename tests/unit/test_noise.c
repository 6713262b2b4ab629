/* SPDX-License-Identifier: MIT */
/* Random loads: spectral representation (eq. 29) and band-limited white
 * noise. Where possible the checks are exact identities rather than
 * statistics: over one full period T = 2 pi / dw sampled at N > 2M points,
 * discrete orthogonality of the cosines makes the mean 0, the mean square
 * exactly 2 S0 dw M and the DFT exactly A N / 2 at bins 1..M, for every
 * draw of the phases. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846
#define S0_PAPER (1.0 / (2.0 * PI))

static fd_forcing *spectral(double dw, size_t M, uint64_t seed, uint64_t sample)
{
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_spectral(&f, S0_PAPER, dw, M, seed, sample, NULL));
    return f;
}

static void spectral_mean_and_variance_over_a_period(void **state)
{
    (void)state;
    const double dw = 0.05, T = 2.0 * PI / dw;
    const size_t M = 500, N = 4096; /* N > 2M: no aliasing of cos^2 terms */
    double *w = malloc(N * sizeof *w);
    assert_non_null(w);
    for (uint64_t sample = 0; sample < 3; ++sample) {
        fd_forcing *f = spectral(dw, M, 7, sample);
        assert_ok(fd_forcing_values(f, T / (double)N, 0, N, w));
        double sum = 0.0, sq = 0.0;
        for (size_t n = 0; n < N; ++n) {
            sum += w[n];
            sq += w[n] * w[n];
        }
        /* Exact up to rounding of N sums of M terms: |w| <= A M = 11.2, so
         * allow 1e-11 absolute on the mean and 1e-11 relative on the square. */
        assert_close(sum / (double)N, 0.0, 1e-11, 0.0);
        assert_close(sq / (double)N, 2.0 * S0_PAPER * dw * (double)M, 0.0, 1e-11);
        fd_forcing_free(&f);
    }
    free(w);
}

static void spectral_periodogram_is_flat_and_band_limited(void **state)
{
    (void)state;
    /* DFT bin k of one period: A N / 2 for 1 <= k <= M (white), 0 above M
     * (band limit). Checked on every 7th bin up to 1.5 M. */
    const double dw = 0.2, T = 2.0 * PI / dw;
    const size_t M = 60, N = 512;
    const double A = sqrt(4.0 * S0_PAPER * dw);
    double w[512];
    fd_forcing *f = spectral(dw, M, 3, 11);
    assert_ok(fd_forcing_values(f, T / (double)N, 0, N, w));
    for (size_t k = 1; k <= 3 * M / 2; k += 7) {
        double re = 0.0, im = 0.0;
        for (size_t n = 0; n < N; ++n) {
            const double arg = 2.0 * PI * (double)(k * n % N) / (double)N;
            re += w[n] * cos(arg);
            im -= w[n] * sin(arg);
        }
        const double mag = hypot(re, im);
        if (k <= M)
            assert_close(mag, A * (double)N / 2.0, 0.0, 1e-9);
        else
            assert_close(mag, 0.0, 1e-9 * A * (double)N, 0.0);
    }
    fd_forcing_free(&f);
}

static void spectral_bulk_matches_direct_sum(void **state)
{
    (void)state;
    /* The rotation recurrence (re-anchored every 1024 points) against the
     * direct sum of M cosines over 200 s on the RK4 half-step grid: measured
     * max deviation 1.9e-12 for M = 500 (|w| up to ~11); bound 1e-10. The
     * periodicity w(t + T) = w(t) holds to the same accuracy. */
    fd_forcing *f = spectral(0.05, 500, 1, 0);
    const size_t n = 200001;
    double *w = malloc(n * sizeof *w);
    assert_non_null(w);
    assert_ok(fd_forcing_values(f, 0.001, 0, n, w));
    double worst = 0.0;
    for (size_t i = 0; i < n; i += 499) {
        double d;
        assert_ok(fd_forcing_eval(f, (double)i * 0.001, &d));
        worst = fmax(worst, fabs(d - w[i]));
    }
    print_message("# max |bulk - direct| = %.3g\n", worst);
    assert_true(worst < 1e-10);
    double a, b;
    assert_ok(fd_forcing_eval(f, 17.3, &a));
    assert_ok(fd_forcing_eval(f, 17.3 + 2.0 * PI / 0.05, &b));
    assert_close(b, a, 1e-10, 0.0);
    free(w);
    fd_forcing_free(&f);
}

static void values_do_not_depend_on_access_order(void **state)
{
    (void)state;
    /* Forward, backward and scattered reads give the same bits: a grid point
     * always comes from the same re-anchored block. */
    fd_forcing *f = spectral(0.05, 100, 1, 4);
    double fwd[3000], one;
    assert_ok(fd_forcing_values(f, 0.001, 0, 3000, fwd));
    for (size_t i = 3000; i-- > 0;) {
        assert_ok(fd_forcing_values(f, 0.001, i, 1, &one));
        assert_true(one == fwd[i]);
    }
    for (size_t i = 0; i < 3000; i += 731) {
        assert_ok(fd_forcing_values(f, 0.002, i / 2, 1, &one)); /* another grid in between */
        assert_ok(fd_forcing_values(f, 0.001, i, 1, &one));
        assert_true(one == fwd[i]);
    }
    fd_forcing_free(&f);
}

static void seeds_and_samples_are_reproducible_and_independent(void **state)
{
    (void)state;
    const double dw = 0.05, T = 2.0 * PI / dw;
    const size_t M = 500, N = 2048;
    double *a = malloc(3 * N * sizeof *a), *b = a + N, *c = a + 2 * N;
    assert_non_null(a);
    fd_forcing *f = spectral(dw, M, 42, 9), *g = spectral(dw, M, 42, 9);
    assert_ok(fd_forcing_values(f, T / (double)N, 0, N, a));
    assert_ok(fd_forcing_values(g, T / (double)N, 0, N, b));
    assert_int_equal(memcmp(a, b, N * sizeof *a), 0);
    /* Reseeding reaches the same sample as creating it. */
    fd_forcing *h = spectral(dw, M, 1, 0);
    assert_ok(fd_forcing_reseed(h, 42, 9));
    assert_ok(fd_forcing_values(h, T / (double)N, 0, N, c));
    assert_int_equal(memcmp(a, c, N * sizeof *a), 0);
    /* Other samples and other seeds: correlation over a period is
     * sum cos(phi_k - phi'_k) / M, mean 0, std 1/sqrt(2M) = 0.032 for
     * independent phases; |rho| < 0.15 is a 4.7-sigma bound. */
    const uint64_t others[][2] = {{42, 10}, {43, 9}, {0, 0}, {42, 0}};
    for (size_t k = 0; k < 4; ++k) {
        assert_ok(fd_forcing_reseed(h, others[k][0], others[k][1]));
        assert_ok(fd_forcing_values(h, T / (double)N, 0, N, c));
        double sab = 0.0, saa = 0.0, sbb = 0.0;
        for (size_t n = 0; n < N; ++n) {
            sab += a[n] * c[n];
            saa += a[n] * a[n];
            sbb += c[n] * c[n];
        }
        const double rho = sab / sqrt(saa * sbb);
        print_message("# correlation with (seed %llu, sample %llu): %+.4f\n",
                      (unsigned long long)others[k][0], (unsigned long long)others[k][1], rho);
        assert_true(fabs(rho) < 0.15);
    }
    fd_forcing_free(&f);
    fd_forcing_free(&g);
    fd_forcing_free(&h);
    free(a);
}

static void white_noise_statistics(void **state)
{
    (void)state;
    /* n = 2e5 steps. Relative standard error of the sample variance
     * sqrt(2/n) = 0.0032: bound 0.015 (4.7 sigma). Lag-1 correlation, std
     * 1/sqrt(n) = 0.0022: bound 0.011. Fraction within one sigma, std
     * sqrt(p(1-p)/n) = 0.001 around 0.6827: bound 0.005. Mean, std
     * sigma/sqrt(n): bound 5 sigma/sqrt(n). */
    const double dt = 0.002, sigma2 = 2.0 * PI * S0_PAPER / dt;
    const size_t n = 200000;
    double *w = malloc(n * sizeof *w);
    assert_non_null(w);
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_white(&f, S0_PAPER, dt, 5, 0, NULL));
    assert_ok(fd_forcing_values(f, dt, 0, n, w));
    double sum = 0.0, sq = 0.0, lag = 0.0;
    size_t inside = 0;
    for (size_t i = 0; i < n; ++i) {
        sum += w[i];
        sq += w[i] * w[i];
        if (i > 0)
            lag += w[i] * w[i - 1];
        inside += fabs(w[i]) <= sqrt(sigma2);
    }
    const double mean = sum / (double)n, var = sq / (double)n - mean * mean;
    print_message("# white: mean %.3g, var / sigma^2 - 1 = %.3g, lag-1 %.3g, P(|w|<s) %.4f\n", mean,
                  var / sigma2 - 1.0, lag / sq, (double)inside / (double)n);
    assert_true(fabs(mean) < 5.0 * sqrt(sigma2 / (double)n));
    assert_close(var, sigma2, 0.0, 0.015);
    assert_true(fabs(lag / sq) < 0.011);
    assert_close((double)inside / (double)n, 0.682689, 0.005, 0.0);
    fd_forcing_free(&f);
    free(w);
}

static void white_noise_is_held_over_the_step(void **state)
{
    (void)state;
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_white(&f, 1.0, 0.01, 9, 3, NULL));
    double grid[100];
    assert_ok(fd_forcing_values(f, 0.01, 0, 100, grid));
    for (int i = 0; i < 100; ++i) {
        double a, b;
        assert_ok(fd_forcing_eval(f, 0.01 * i, &a));
        assert_ok(fd_forcing_eval(f, 0.01 * i + 0.0099, &b));
        assert_true(a == grid[i] && b == grid[i]);
    }
    /* Random access: a pure function of the step index. */
    double late, again;
    assert_ok(fd_forcing_values(f, 0.01, 123456789, 1, &late));
    assert_ok(fd_forcing_values(f, 0.01, 5, 1, &again));
    assert_ok(fd_forcing_values(f, 0.01, 123456789, 1, &again));
    assert_true(late == again);
    fd_forcing_free(&f);
}

static void clone_is_independent(void **state)
{
    (void)state;
    fd_forcing *f = spectral(0.1, 50, 2, 2), *c = NULL;
    assert_ok(fd_forcing_clone(f, &c));
    double a[64], b[64];
    assert_ok(fd_forcing_values(f, 0.05, 0, 64, a));
    assert_ok(fd_forcing_values(c, 0.05, 0, 64, b));
    assert_int_equal(memcmp(a, b, sizeof a), 0);
    assert_ok(fd_forcing_reseed(c, 2, 3));
    assert_ok(fd_forcing_values(f, 0.05, 0, 64, b));
    assert_int_equal(memcmp(a, b, sizeof a), 0);
    fd_forcing_free(&f);
    fd_forcing_free(&c);
    /* Deterministic loads ignore reseeding. */
    fd_forcing *h = NULL;
    assert_ok(fd_forcing_create_harmonic(&h, 1.0, 2.0, NULL));
    assert_ok(fd_forcing_reseed(h, 1, 1));
    double v;
    assert_ok(fd_forcing_eval(h, 0.5, &v));
    assert_true(v == cos(1.0));
    fd_forcing_free(&h);
}

typedef struct psd_params {
    int kind; /* 0 Kanai-Tajimi, 1 Clough-Penzien, 2 constant, 3 ISO 8608 */
    double S0;
} psd_params;

static double psd_of(double w, void *user)
{
    const psd_params *p = user;
    if (p->kind == 0)
        return fd_psd_kanai_tajimi(w, p->S0, 3.0, 0.4);
    if (p->kind == 1)
        return fd_psd_clough_penzien(w, p->S0, 3.0, 0.4, 0.5, 0.7);
    if (p->kind == 3)
        return fd_psd_iso8608(w, p->S0 * 1e-3, 15.0, 2); /* road acceleration */
    return p->S0;
}

static void coloured_spectrum_has_its_psd(void **state)
{
    (void)state;
    /* Over one period at N > 2M points the DFT of each harmonic is exact:
     * |X_k| = N A_k / 2 with A_k = sqrt(2 S(k dw) dw), whatever the phases.
     * Relative tolerance 1e-9 (rounding of N-term sums). */
    const double dw = 0.2, T = 2.0 * PI / dw;
    const size_t M = 60, N = 512;
    double w[512];
    for (int kind = 0; kind < 4; ++kind) {
        psd_params p = {kind, 0.3};
        fd_forcing *f = NULL;
        assert_ok(fd_forcing_create_spectral_psd(&f, psd_of, &p, dw, M, 4, 2, NULL));
        assert_ok(fd_forcing_values(f, T / (double)N, 0, N, w));
        for (size_t k = 1; k <= M; k += 3) {
            double re = 0.0, im = 0.0;
            for (size_t n = 0; n < N; ++n) {
                const double arg = 2.0 * PI * (double)(k * n % N) / (double)N;
                re += w[n] * cos(arg);
                im -= w[n] * sin(arg);
            }
            const double A = sqrt(2.0 * psd_of((double)k * dw, &p) * dw);
            assert_close(hypot(re, im), A * (double)N / 2.0, 1e-12 * (double)N, 1e-9);
        }
        /* Bulk and direct paths agree for coloured spectra too. */
        double direct;
        assert_ok(fd_forcing_eval(f, 37.0 * T / (double)N, &direct));
        assert_close(direct, w[37], 1e-12, 0.0);
        fd_forcing *copy = NULL;
        assert_ok(fd_forcing_clone(f, &copy));
        double again[512];
        assert_ok(fd_forcing_values(copy, T / (double)N, 0, N, again));
        assert_int_equal(memcmp(w, again, sizeof w), 0);
        fd_forcing_free(&copy);
        fd_forcing_free(&f);
    }
    /* The paper's white noise is the constant S = 2 S0. */
    psd_params white = {2, 2.0 * S0_PAPER};
    fd_forcing *a = NULL, *b = NULL;
    assert_ok(fd_forcing_create_spectral_psd(&a, psd_of, &white, 0.05, 500, 1, 0, NULL));
    assert_ok(fd_forcing_create_spectral(&b, S0_PAPER, 0.05, 500, 1, 0, NULL));
    double va[300], vb[300];
    assert_ok(fd_forcing_values(a, 0.001, 0, 300, va));
    assert_ok(fd_forcing_values(b, 0.001, 0, 300, vb));
    for (int i = 0; i < 300; ++i)
        assert_close(va[i], vb[i], 1e-12, 0.0);
    fd_forcing_free(&a);
    fd_forcing_free(&b);
}

static double negative_psd(double w, void *user)
{
    (void)user;
    return w > 1.0 ? -1.0 : 1.0;
}

static void psd_presets_follow_their_formulas(void **state)
{
    (void)state;
    /* Kanai-Tajimi: S0 at w = 0, S0 (1 + 4 zg^2) / (4 zg^2) at w = wg. */
    assert_close(fd_psd_kanai_tajimi(0.0, 2.0, 3.0, 0.4), 2.0, 0.0, 1e-15);
    assert_close(fd_psd_kanai_tajimi(3.0, 2.0, 3.0, 0.4), 2.0 * (1.0 + 0.64) / 0.64, 0.0, 1e-15);
    /* Clough-Penzien vanishes at w = 0 and tends to Kanai-Tajimi far above wf. */
    assert_true(fd_psd_clough_penzien(0.0, 2.0, 3.0, 0.4, 0.5, 0.7) == 0.0);
    assert_close(fd_psd_clough_penzien(500.0, 2.0, 3.0, 0.4, 0.5, 0.7),
                 fd_psd_kanai_tajimi(500.0, 2.0, 3.0, 0.4), 0.0, 1e-5);
    assert_true(isnan(fd_psd_kanai_tajimi(-1.0, 1.0, 3.0, 0.4)));
    assert_true(isnan(fd_psd_kanai_tajimi(1.0, 1.0, 0.0, 0.4)));
    assert_true(isnan(fd_psd_clough_penzien(1.0, 1.0, 3.0, 0.4, NAN, 0.7)));
    fd_forcing *f = (fd_forcing *)(uintptr_t)0x1234;
    psd_params p = {0, 1.0};
    assert_status(fd_forcing_create_spectral_psd(NULL, psd_of, &p, 0.1, 10, 0, 0, NULL), FD_ENULL);
    assert_status(fd_forcing_create_spectral_psd(&f, NULL, &p, 0.1, 10, 0, 0, NULL), FD_ENULL);
    assert_status(fd_forcing_create_spectral_psd(&f, psd_of, &p, 0.0, 10, 0, 0, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_spectral_psd: dw = 0 must be > 0");
    assert_status(fd_forcing_create_spectral_psd(&f, psd_of, &p, 0.1, 0, 0, 0, NULL), FD_ESIZE);
    assert_status(fd_forcing_create_spectral_psd(&f, negative_psd, NULL, 0.1, 20, 0, 0, NULL),
                  FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_spectral_psd: psd(1.1) = -1 must be finite and >= 0");
    assert_ptr_equal(f, (fd_forcing *)(uintptr_t)0x1234);
}

static void noise_rejects_bad_input(void **state)
{
    (void)state;
    fd_forcing *f = (fd_forcing *)(uintptr_t)0x1234;
    assert_status(fd_forcing_create_spectral(NULL, 1, 1, 1, 0, 0, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_forcing_create_spectral: out is NULL");
    assert_status(fd_forcing_create_spectral(&f, 0, 1, 1, 0, 0, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_spectral(&f, 1, -1, 1, 0, 0, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_spectral(&f, NAN, 1, 1, 0, 0, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_spectral: S0 is NaN or infinite (nan)");
    assert_status(fd_forcing_create_spectral(&f, 1, INFINITY, 1, 0, 0, NULL), FD_ENOTFINITE);
    assert_status(fd_forcing_create_spectral(&f, 1, 1, 0, 0, 0, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_spectral: M = 0 outside [1, 16777216]");
    assert_status(fd_forcing_create_spectral(&f, 1, 1, SIZE_MAX, 0, 0, NULL), FD_ESIZE);
    assert_status(fd_forcing_create_spectral(&f, 1e308, 1e308, 1, 0, 0, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_white(NULL, 1, 0.1, 0, 0, NULL), FD_ENULL);
    assert_status(fd_forcing_create_white(&f, -1, 0.1, 0, 0, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_white(&f, 1, 0, 0, 0, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_forcing_create_white: dt = 0 must be > 0");
    assert_status(fd_forcing_create_white(&f, 1, NAN, 0, 0, NULL), FD_ENOTFINITE);
    assert_status(fd_forcing_create_white(&f, 1, 1e-320, 0, 0, NULL), FD_EDOMAIN);
    assert_ptr_equal(f, (fd_forcing *)(uintptr_t)0x1234);
    fd_forcing *g = spectral(0.1, 10, 0, 0);
    double v[2] = {7.0, 7.0};
    assert_status(fd_forcing_values(NULL, 0.1, 0, 2, v), FD_ENULL);
    assert_status(fd_forcing_values(g, 0.1, 0, 2, NULL), FD_ENULL);
    assert_status(fd_forcing_values(g, 0.0, 0, 2, v), FD_EDOMAIN);
    assert_status(fd_forcing_values(g, NAN, 0, 2, v), FD_ENOTFINITE);
    assert_status(fd_forcing_values(g, 0.1, 0, 0, v), FD_ESIZE);
    assert_status(fd_forcing_values(g, 0.1, UINT64_MAX, 2, v), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_values: first + n = 18446744073709551615 + 2 overflows "
                        "uint64_t");
    assert_true(v[0] == 7.0 && v[1] == 7.0);
    assert_status(fd_forcing_reseed(NULL, 0, 0), FD_ENULL);
    fd_forcing *c = NULL;
    assert_status(fd_forcing_clone(NULL, &c), FD_ENULL);
    assert_status(fd_forcing_clone(g, NULL), FD_ENULL);
    fd_forcing_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(spectral_mean_and_variance_over_a_period),
        cmocka_unit_test(spectral_periodogram_is_flat_and_band_limited),
        cmocka_unit_test(spectral_bulk_matches_direct_sum),
        cmocka_unit_test(values_do_not_depend_on_access_order),
        cmocka_unit_test(seeds_and_samples_are_reproducible_and_independent),
        cmocka_unit_test(white_noise_statistics),
        cmocka_unit_test(white_noise_is_held_over_the_step),
        cmocka_unit_test(clone_is_independent),
        cmocka_unit_test(noise_rejects_bad_input),
        cmocka_unit_test(coloured_spectrum_has_its_psd),
        cmocka_unit_test(psd_presets_follow_their_formulas),
    };
    return cmocka_run_group_tests_name("noise", tests, NULL, NULL);
}
