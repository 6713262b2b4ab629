/* SPDX-License-Identifier: MIT */
/* Structures against exact references: the steady-state amplitude of every
 * DOF of a 2-DOF and a 3-DOF system with springpots of two different orders
 * under a harmonic load, below, near and above their modes, against
 * |[Z(W)^-1 p]_i| with the true (iW)^a (fd_system_response), for the compact
 * bank (ETD-RK4) and GL-Newmark. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846
#define MAX_DOFS 3

/* Least-squares fit of every DOF to A cos Wt + B sin Wt over t >= t_from. */
typedef struct fit {
    double omega, t_from;
    size_t n;
    fd_test_fit dof[MAX_DOFS];
} fit;

static int fit_output(double t, const double *x, const double *v, const double *obs, void *user)
{
    (void)obs;
    fit *f = user;
    for (size_t i = 0; i < f->n; ++i)
        fd_test_fit_output(t, x[i], v[i], &f->dof[i]);
    return 0;
}

/* The test systems. kind 0: two masses (1, 0.5), springs 4 (to ground) and 2,
 * springpots 0.3 D^0.5 (to ground) and 0.2 D^0.3 (between), load on DOF 0;
 * modes 1.414 and 2.828 rad/s. kind 1: a chain of three unit masses, springs
 * 3, 2, 1, springpots 0.8 D^0.4, 0.6 D^0.4 and 0.5 D^0.7 on storeys 1, 2, 3,
 * load on the top; undamped modes 0.644, 1.515, 2.508 rad/s. */
/* The springpots' operators. */
enum { OP_COMPACT = 0, OP_GL = 1, OP_SPLIT = 2 };

static size_t make_system(int kind, int ops, double dt, double t_end, fd_system **out)
{
    static const double alphas[2][2] = {{0.5, 0.3}, {0.4, 0.7}};
    fd_frac *op[2] = {NULL, NULL};
    for (int k = 0; k < 2; ++k) {
        if (ops == OP_GL)
            assert_ok(fd_frac_create_gl(&op[k], alphas[kind][k], NULL));
        else if (ops == OP_SPLIT)
            assert_ok(fd_frac_create_maxwell_split(&op[k], alphas[kind][k], dt, t_end, 1e-8,
                                                   NULL));
        else
            assert_ok(fd_frac_create_maxwell_compact(&op[k], alphas[kind][k], dt, t_end, 1e-8,
                                                     NULL));
    }
    fd_system *s = NULL;
    size_t n;
    if (kind == 0) {
        n = 2;
        assert_ok(fd_system_create(&s, n, NULL));
        assert_ok(fd_system_set_mass(s, 1, 0.5));
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 4.0, 0.0));
        assert_ok(fd_system_add_spring(s, 1, 0, 2.0, 0.0));
        assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.3, op[0]));
        assert_ok(fd_system_add_springpot(s, 1, 0, 0.2, op[1]));
        assert_ok(fd_system_add_load(s, 0, 1.0));
    } else {
        n = 3;
        assert_ok(fd_system_create(&s, n, NULL));
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 3.0, 0.0));
        assert_ok(fd_system_add_spring(s, 1, 0, 2.0, 0.0));
        assert_ok(fd_system_add_spring(s, 2, 1, 1.0, 0.0));
        assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.8, op[0]));
        assert_ok(fd_system_add_springpot(s, 1, 0, 0.6, op[0]));
        assert_ok(fd_system_add_springpot(s, 2, 1, 0.5, op[1]));
        assert_ok(fd_system_add_load(s, 2, 1.0));
    }
    fd_frac_free(&op[0]);
    fd_frac_free(&op[1]);
    *out = s;
    return n;
}

/* The fitted amplitude of every DOF at W over the last 8 periods before
 * t_end; returns the DOF count. */
static size_t fitted_amplitudes(int kind, int ops, double W, double dt, double t_end,
                                fd_system **sys_out, double *amp)
{
    fd_system *s = NULL;
    const size_t n = make_system(kind, ops, dt, t_end, &s);
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_harmonic(&load, 1.0, W, NULL));
    fd_driver *d = NULL;
    assert_ok(fd_driver_create_system(&d, s, dt, NULL));
    fd_method method;
    assert_ok(fd_driver_method(d, &method));
    /* A split bank's states need no stiff stepper: the driver takes RK4. */
    assert_int_equal(method, ops == OP_GL      ? FD_METHOD_NEWMARK
                             : ops == OP_SPLIT ? FD_METHOD_RK4
                                               : FD_METHOD_ETDRK4);
    /* The last 8 periods. A fractional system's transient from rest decays
     * slowly (a power law, slowest at low W): at W = 0.4 on 3 DOF the fit
     * is 2.8e-3 off at t = 160, 4.5e-5 at t = 240 and 3e-6 at t = 400. */
    fit f = {.omega = W, .t_from = t_end - 8.0 * 2.0 * PI / W, .n = n};
    for (size_t i = 0; i < n; ++i)
        f.dof[i] = (fd_test_fit){.omega = W, .t_from = f.t_from};
    assert_ok(fd_driver_set_system_output(d, 1, fit_output, &f));
    assert_ok(fd_driver_run(d, load, t_end));
    for (size_t i = 0; i < n; ++i) {
        double lag;
        fd_test_fit_result(&f.dof[i], &amp[i], &lag);
    }
    fd_driver_free(&d);
    fd_forcing_free(&load);
    if (sys_out)
        *sys_out = s;
    else
        fd_system_free(&s);
    return n;
}

/* Worst relative amplitude error over the DOFs at W, against the exact
 * response (exact = 1) or the bank's own (exact = 0). */
static double amplitude_error(int kind, int ops, double W, double dt, double t_end, int exact)
{
    fd_system *s = NULL;
    double amp[MAX_DOFS], re[MAX_DOFS], im[MAX_DOFS], worst = 0.0;
    const size_t n = fitted_amplitudes(kind, ops, W, dt, t_end, &s, amp);
    assert_ok(fd_system_response(s, W, exact, n, re, im));
    for (size_t i = 0; i < n; ++i)
        worst = fmax(worst, fabs(amp[i] / hypot(re[i], im[i]) - 1.0));
    fd_system_free(&s);
    return worst;
}

static const double frequencies[2][5] = {{0.7, 1.41, 2.1, 2.83, 4.0}, {0.4, 0.64, 1.51, 2.51, 3.5}};

/* --quick (sanitizer builds): GL-Newmark, O(N^2), at one frequency only. */
static int quick;

static void compact_bank_amplitudes_match_the_exact_response(void **state)
{
    (void)state;
    /* Done when: within 1e-4 of |Z(W)^-1 p| with the true (iW)^a. The compact
     * bank at 1e-8 fits the kernel to 1e-8 on [dt, t_end]; its own response
     * (exact = 0) separates the integrator's share. Measured (the log):
     * <= 4e-5 at dt = 0.0025; the error at W = 3.5 halves with dt (8.5e-5 at
     * dt = 0.005), the unresolved kernel below one step (issue 14). */
    for (int kind = 0; kind < 2; ++kind)
        for (int k = 0; k < 5; ++k) {
            const double W = frequencies[kind][k];
            const double e_exact = amplitude_error(kind, 0, W, 0.0025, 400.0, 1);
            const double e_bank = amplitude_error(kind, 0, W, 0.0025, 400.0, 0);
            print_message("# %d DOF, W = %.2f: compact bank %.2e (vs exact), %.2e (vs its "
                          "own response)\n",
                          kind + 2, W, e_exact, e_bank);
            assert_true(e_exact < 1e-4);
        }
}

static void split_bank_amplitudes_match_the_exact_response(void **state)
{
    (void)state;
    /* The split bank (issue 14) on the same systems at dt = 0.0025: its
     * error is no longer the unresolved last step but the fit (1e-8), the
     * transient left at t = 400 and the time step. Measured 2e-9 .. 1.2e-7
     * (the compact-tail bank above: 1e-7 .. 4e-5). Bound 1e-6. */
    for (int kind = 0; kind < 2; ++kind)
        for (int k = 0; k < 5 && !(quick && k != 2); ++k) {
            const double W = frequencies[kind][k];
            const double e = amplitude_error(kind, OP_SPLIT, W, 0.0025, 400.0, 1);
            print_message("# %d DOF, W = %.2f: split bank %.2e (vs exact)\n", kind + 2, W, e);
            assert_true(e < 1e-6);
        }
}

static void gl_newmark_amplitudes_match_the_exact_response(void **state)
{
    (void)state;
    /* Done when: within 3e-3. GL-Newmark is first order in dt (measured
     * 1.1e-4 .. 3.7e-3 on one DOF at dt = 0.01); here dt = 0.002, t = 240. */
    for (int kind = 0; kind < 2; ++kind)
        for (int k = 0; k < 5 && !quick; ++k) {
            const double W = frequencies[kind][k];
            const double e = amplitude_error(kind, 1, W, 0.002, 240.0, 1);
            print_message("# %d DOF, W = %.2f: GL-Newmark %.2e\n", kind + 2, W, e);
            assert_true(e < 3e-3);
        }
    /* --quick: the two methods on the same response from rest (transient
     * included) at t = 30: the same physics, so within the methods' errors
     * (measured 1.7e-3 and 5.1e-4; bound 5e-3). */
    for (int kind = 0; kind < 2 && quick; ++kind) {
        const double W = frequencies[kind][2];
        double a_gl[MAX_DOFS], a_bank[MAX_DOFS], worst = 0.0;
        const size_t n = fitted_amplitudes(kind, 1, W, 0.002, 30.0, NULL, a_gl);
        fitted_amplitudes(kind, 0, W, 0.002, 30.0, NULL, a_bank);
        for (size_t i = 0; i < n; ++i)
            worst = fmax(worst, fabs(a_gl[i] / a_bank[i] - 1.0));
        print_message("# %d DOF, W = %.2f, t = 30: GL-Newmark vs compact bank %.2e\n",
                      kind + 2, W, worst);
        assert_true(worst < 5e-3);
    }
}

/* ---- Nonlinear: GL-Newmark and the compact bank on the same cubic frame ---- */

typedef struct record3 {
    double *x; /* rows x 3 */
    size_t n, cap;
} record3;

static int keep3(double t, const double *x, const double *v, const double *obs, void *user)
{
    (void)t;
    (void)v;
    (void)obs;
    record3 *r = user;
    if (r->n == r->cap)
        return 1;
    memcpy(r->x + 3 * r->n++, x, 3 * sizeof(double));
    return 0;
}

/* The 3-storey frame of make_system (kind 1) with cubic storey springs
 * (e3 = 4, 3, 2: hardening), under a spectral load on the top, 100 s; the
 * trajectory every 0.01 s. */
static void cubic_run(int gl, double dt, record3 *r)
{
    fd_system *s = NULL;
    static const double alphas[3] = {0.4, 0.4, 0.7}, c[3] = {0.8, 0.6, 0.5}, k[3] = {3, 2, 1},
                        e3[3] = {4, 3, 2};
    assert_ok(fd_system_create(&s, 3, NULL));
    for (size_t i = 0; i < 3; ++i) {
        fd_frac *op = NULL;
        if (gl)
            assert_ok(fd_frac_create_gl(&op, alphas[i], NULL));
        else
            assert_ok(fd_frac_create_maxwell_compact(&op, alphas[i], dt, 100.0, 1e-8, NULL));
        const size_t below = i == 0 ? FD_GROUND : i - 1;
        assert_ok(fd_system_add_spring(s, i, below, k[i], e3[i]));
        assert_ok(fd_system_add_springpot(s, i, below, c[i], op));
        fd_frac_free(&op);
    }
    assert_ok(fd_system_add_load(s, 2, 1.0));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 100, 5, 0, NULL));
    fd_driver *d = NULL;
    assert_ok(fd_driver_create_system(&d, s, dt, NULL));
    if (gl)
        assert_ok(fd_driver_set_newton(d, 5, 1e-12));
    r->n = 0;
    assert_ok(fd_driver_set_system_output(d, (size_t)llround(0.01 / dt), keep3, r));
    assert_ok(fd_driver_run(d, load, 100.0));
    assert_int_equal(r->n, 10001);
    fd_driver_free(&d);
    fd_forcing_free(&load);
    fd_system_free(&s);
}

static void nonlinear_frame_gl_and_compact_bank_agree(void **state)
{
    (void)state;
    /* Done when: GL-Newmark at dt = 0.0005 (with Newton: the cubic springs
     * solved at each step) and the compact bank at dt = 0.002 agree within
     * 1e-3 of the response RMS over 100 s, every storey. */
    if (quick) { /* cmocka's skip() reads as a failure in meson's TAP */
        print_message("# --quick: the 100 s GL-Newmark run at dt = 0.0005 is left out\n");
        return;
    }
    record3 a = {calloc(3 * 10001, sizeof(double)), 0, 10001};
    record3 b = {calloc(3 * 10001, sizeof(double)), 0, 10001};
    assert_non_null(a.x);
    assert_non_null(b.x);
    cubic_run(1, 0.0005, &a);
    cubic_run(0, 0.002, &b);
    for (size_t i = 0; i < 3; ++i) {
        double ra = 0.0, rb = 0.0, rd = 0.0, worst = 0.0;
        for (size_t k = 0; k < a.n; ++k) {
            const double xa = a.x[3 * k + i], xb = b.x[3 * k + i];
            ra += xa * xa;
            rb += xb * xb;
            rd += (xa - xb) * (xa - xb);
            worst = fmax(worst, fabs(xa - xb));
        }
        ra = sqrt(ra / (double)a.n);
        rb = sqrt(rb / (double)a.n);
        rd = sqrt(rd / (double)a.n);
        print_message("# cubic 3 DOF, storey %zu: RMS %.5f (GL) %.5f (compact), relative "
                      "difference %.2e; RMS of x_GL - x_compact %.2e, max %.2e (of the RMS)\n",
                      i + 1, ra, rb, fabs(ra / rb - 1.0), rd / rb, worst / rb);
        /* The response RMS within 1e-3; the trajectories too, in the RMS of
         * their difference (pointwise they differ by up to 1.4e-3 of the
         * RMS: GL's first-order phase error at the peaks). */
        assert_true(fabs(ra / rb - 1.0) < 1e-3);
        assert_true(rd < 1e-3 * rb);
    }
    free(a.x);
    free(b.x);
}

int main(int argc, char **argv)
{
    quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(compact_bank_amplitudes_match_the_exact_response),
        cmocka_unit_test(split_bank_amplitudes_match_the_exact_response),
        cmocka_unit_test(gl_newmark_amplitudes_match_the_exact_response),
        cmocka_unit_test(nonlinear_frame_gl_and_compact_bank_agree),
    };
    return cmocka_run_group_tests_name("structures", tests, NULL, NULL);
}
