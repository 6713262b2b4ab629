/* SPDX-License-Identifier: MIT */
/* The fast kernels against the textbook algorithms they replace
 * (FRACDAMP_KERNEL=reference): the fused Maxwell-bank RK4 and ETD-RK4
 * steps, the blocked GL history sum and the FFT noise. They must agree
 * within rounding, and the two FMA builds (AVX2, AVX-512) bit for bit. Kernels are chosen when a
 * handle is created, so each run sets FRACDAMP_KERNEL first. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "fd_test.h"

#define STEPS 10000
#define DT 0.002

typedef struct trace {
    double x[STEPS + 1], v[STEPS + 1];
} trace;

enum { PAPER_GRID, GL, COMPACT };
static const char *const method_names[] = {"Maxwell RK4", "GL-Newmark", "compact ETD-RK4"};

/* One 20 s sample of the paper's oscillator under its spectral load with the
 * given kernel; 0 if that kernel is not available on this CPU. */
static int run_with(const char *kernel, int method, trace *tr)
{
    setenv("FRACDAMP_KERNEL", kernel, 1);
    const int available = strcmp(fd_kernel_name(), kernel) == 0;
    if (available) {
        fd_frac *op = NULL;
        if (method == GL)
            assert_ok(fd_frac_create_gl(&op, 0.3, NULL));
        else if (method == COMPACT)
            assert_ok(fd_frac_create_maxwell_compact(&op, 0.3, DT, STEPS * DT, 1e-6, NULL));
        else
            assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create(&m, 1.0, 1.0, 2.0, op, NULL));
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * 3.141592653589793), 0.05, 500,
                                             1, 3, NULL));
        fd_driver *d = NULL;
        assert_ok(fd_driver_create(&d, m, DT, NULL));
        fd_method used;
        assert_ok(fd_driver_method(d, &used));
        assert_int_equal(used, method == GL ? FD_METHOD_NEWMARK
                               : method == COMPACT ? FD_METHOD_ETDRK4 : FD_METHOD_RK4);
        fd_test_trace view = {tr->x, tr->v, 0, STEPS + 1};
        assert_ok(fd_driver_set_output(d, 1, fd_test_keep, &view));
        assert_ok(fd_driver_run(d, load, STEPS * DT));
        assert_int_equal(view.n, STEPS + 1);
        fd_driver_free(&d);
        fd_forcing_free(&load);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
    unsetenv("FRACDAMP_KERNEL");
    return available;
}

static double max_diff(const trace *a, const trace *b, double *scale)
{
    double diff = 0.0, big = 0.0;
    for (size_t i = 0; i <= STEPS; ++i) {
        diff = fmax(diff, fmax(fabs(a->x[i] - b->x[i]), fabs(a->v[i] - b->v[i])));
        big = fmax(big, fmax(fabs(b->x[i]), fabs(b->v[i])));
    }
    *scale = big;
    return diff;
}

static trace ref, fast, other;

static void compare_kernels(int method)
{
    assert_true(run_with("reference", method, &ref));
    const char *kernels[] = {"generic", "avx2", "avx512"};
    int have_first = 0;
    for (int k = 0; k < 3; ++k) {
        if (!run_with(kernels[k], method, &fast))
            continue;
        double scale;
        const double diff = max_diff(&fast, &ref, &scale);
        print_message("# %s, %s kernel: max |difference| from the reference %.2e (max |x|, "
                      "|v| = %.2f)\n",
                      method_names[method], kernels[k], diff, scale);
        /* Rounding: each step reorders sums of ~300 (bank) or up to 1e4 (GL)
         * terms, ~1e-16 relative each, and the damped oscillator does not
         * amplify them much over 20 s. Measured <= 1e-13; bound 1e-11 of
         * the response's size. */
        assert_close(diff, 0.0, 1e-11 * scale, 0.0);
        if (!have_first) { /* the first kernel: the others must match it */
            have_first = 1;
            memcpy(&other, &fast, sizeof other);
        } else {
            /* Same lanes, same FMAs (fma() in the portable kernel too):
             * the same bits. */
            assert_int_equal(memcmp(other.x, fast.x, sizeof fast.x), 0);
            assert_int_equal(memcmp(other.v, fast.v, sizeof fast.v), 0);
        }
    }
}

static void maxwell_rk4_kernels_match_the_reference(void **state)
{
    (void)state;
    compare_kernels(PAPER_GRID);
}

static void compact_etd4_kernels_match_the_reference(void **state)
{
    (void)state;
    compare_kernels(COMPACT);
}

/* 2e5 half-step values of the paper's noise (or a coloured one) with a kernel. */
#define NOISE_N 200001
static double noise_ref[NOISE_N], noise_fast[NOISE_N], noise_other[NOISE_N];

static double ramp_psd(double w, void *user)
{
    (void)user;
    return 0.1 * w / (1.0 + w * w);
}

static int noise_with(const char *kernel, int coloured, size_t M, double *values)
{
    setenv("FRACDAMP_KERNEL", kernel, 1);
    const int available = strcmp(fd_kernel_name(), kernel) == 0;
    if (available) {
        fd_forcing *f = NULL;
        if (coloured)
            assert_ok(fd_forcing_create_spectral_psd(&f, ramp_psd, NULL, 0.05, M, 7, 1, NULL));
        else
            assert_ok(fd_forcing_create_spectral(&f, 1.0 / (2.0 * 3.141592653589793), 0.05, M,
                                                 7, 1, NULL));
        /* Read in chunks that straddle the blocks, as a stepper does. */
        for (size_t first = 0; first < NOISE_N; first += 1000) {
            const size_t len = NOISE_N - first < 1000 ? NOISE_N - first : 1000;
            assert_ok(fd_forcing_values(f, 0.001, first, len, values + first));
        }
        fd_forcing_free(&f);
    }
    unsetenv("FRACDAMP_KERNEL");
    return available;
}

static void noise_kernels_match_the_reference(void **state)
{
    (void)state;
    const size_t Ms[] = {64, 500, 3000};
    for (int coloured = 0; coloured < 2; ++coloured)
        for (size_t im = 0; im < 3; ++im) {
            const size_t M = Ms[im];
            assert_true(noise_with("reference", coloured, M, noise_ref));
            double rms = 0.0;
            for (size_t n = 0; n < NOISE_N; ++n)
                rms += noise_ref[n] * noise_ref[n] / NOISE_N;
            rms = sqrt(rms);
            const char *kernels[] = {"generic", "avx2", "avx512"};
            int have_first = 0;
            for (int k = 0; k < 3; ++k) {
                if (!noise_with(kernels[k], coloured, M, noise_fast))
                    continue;
                double diff = 0.0;
                for (size_t n = 0; n < NOISE_N; ++n)
                    diff = fmax(diff, fabs(noise_fast[n] - noise_ref[n]));
                print_message("# %s noise, M = %4zu, %-7s: max |chirp-z - recurrence| = %.2e "
                              "(RMS %.3f)\n",
                              coloured ? "coloured" : "white", M, kernels[k], diff, rms);
                /* Both are within rounding of the exact sum, not of each
                 * other: the phases w_k t reach w_max T = 2 pi M ~ 2e4 rad,
                 * so every cosine carries ~2e4 eps of phase error, and the
                 * direct sum, the recurrence and the chirp-z all sit the
                 * same ~1e-11 (M = 3000) from one another (measured: 3.5e-11
                 * each from the direct sum, 5.7e-11 apart). Bound 1e-13 M
                 * of the RMS: 3e-10 relative at M = 3000. */
                assert_close(diff, 0.0, 1e-13 * (double)M * rms, 0.0);
                if (!have_first) {
                    have_first = 1;
                    memcpy(noise_other, noise_fast, sizeof noise_other);
                } else {
                    assert_int_equal(memcmp(noise_other, noise_fast, sizeof noise_fast), 0);
                }
            }
        }
}

static void gl_newmark_kernels_match_the_reference(void **state)
{
    (void)state;
    compare_kernels(GL);
}

static void kernel_names(void **state)
{
    (void)state;
    setenv("FRACDAMP_KERNEL", "reference", 1);
    assert_string_equal(fd_kernel_name(), "reference");
    setenv("FRACDAMP_KERNEL", "generic", 1);
    assert_string_equal(fd_kernel_name(), "generic");
    setenv("FRACDAMP_KERNEL", "no-such-kernel", 1); /* ignored: the CPU's best */
    const char *best = fd_kernel_name();
    unsetenv("FRACDAMP_KERNEL");
    assert_string_equal(fd_kernel_name(), best);
    assert_true(strcmp(best, "generic") == 0 || strcmp(best, "avx2") == 0 ||
                strcmp(best, "avx512") == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(kernel_names),
        cmocka_unit_test(maxwell_rk4_kernels_match_the_reference),
        cmocka_unit_test(noise_kernels_match_the_reference),
        cmocka_unit_test(gl_newmark_kernels_match_the_reference),
        cmocka_unit_test(compact_etd4_kernels_match_the_reference),
    };
    return cmocka_run_group_tests_name("kernels", tests, NULL, NULL);
}
