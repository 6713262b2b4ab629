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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(maxwell_converges_to_gl_as_the_bank_is_refined),
    };
    return cmocka_run_group_tests_name("methods", tests, NULL, NULL);
}
