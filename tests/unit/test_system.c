/* SPDX-License-Identifier: MIT */
/* The structural model (system.h): its arguments, its exact frequency
 * response against closed forms, and the Duffing model as its one-DOF case,
 * bit for bit, through every integrator. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846

static void system_rejects_bad_input(void **state)
{
    (void)state;
    fd_system *s = (fd_system *)(uintptr_t)0x1234;
    assert_status(fd_system_create(NULL, 2, NULL), FD_ENULL);
    assert_status(fd_system_create(&s, 0, NULL), FD_ESIZE);
    assert_status(fd_system_create(&s, FD_SYSTEM_MAX_DOFS + 1, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_system_create: dofs = 100001 outside [1, 100000]");
    assert_ptr_equal(s, (fd_system *)(uintptr_t)0x1234);
    assert_ok(fd_system_create(&s, 2, NULL));
    assert_status(fd_system_set_mass(s, 2, 1.0), FD_ESIZE);
    assert_status(fd_system_set_mass(s, 0, 0.0), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_system_set_mass: mass = 0 must be > 0");
    assert_status(fd_system_set_mass(s, 0, -1.0), FD_EDOMAIN);
    assert_status(fd_system_set_mass(s, 0, NAN), FD_ENOTFINITE);
    assert_status(fd_system_set_mass(NULL, 0, 1.0), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_system_set_mass: system is NULL");
    assert_status(fd_system_set_initial(s, 5, 0, 0), FD_ESIZE);
    assert_status(fd_system_set_initial(s, 0, INFINITY, 0), FD_ENOTFINITE);
    assert_status(fd_system_add_spring(s, 0, 0, 1, 0), FD_ESIZE);     /* to itself */
    assert_string_equal(fd_last_error_message(),
                        "fd_system_add_spring: a = b = 0: the two ends must differ");
    assert_status(fd_system_add_spring(s, 2, FD_GROUND, 1, 0), FD_ESIZE);
    assert_status(fd_system_add_spring(s, FD_GROUND, 0, 1, 0), FD_ESIZE); /* a is a DOF */
    assert_string_equal(fd_last_error_message(),
                        "fd_system_add_spring: a = FD_GROUND: a must be a DOF (< 2)");
    assert_status(fd_system_add_spring(s, 0, 1, -1, 0), FD_EDOMAIN);
    assert_status(fd_system_add_spring(s, 0, 1, 1, NAN), FD_ENOTFINITE);
    assert_status(fd_system_add_dashpot(s, 0, 1, -0.1), FD_EDOMAIN);
    assert_status(fd_system_add_springpot(s, 0, 1, 1.0, NULL), FD_ENULL);
    assert_status(fd_system_add_element(s, 0, 1, NULL, NULL), FD_ENULL);
    assert_status(fd_system_add_load(s, 3, 1.0), FD_ESIZE);
    assert_status(fd_system_add_load(s, 0, NAN), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_system_add_load: p is NaN or infinite (nan)");
    assert_status(fd_system_add_observed(s, 1, 1), FD_ESIZE);
    size_t count = 9;
    assert_ok(fd_system_elements(s, &count));
    assert_int_equal(count, 0); /* nothing refused was added */
    assert_ok(fd_system_observed(s, &count));
    assert_int_equal(count, 0);
    assert_status(fd_system_dofs(s, NULL), FD_ENULL);
    /* Mixed backends are refused by whoever must integrate them. */
    fd_frac *gl = NULL, *bank = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    assert_ok(fd_frac_create_maxwell_log(&bank, 0.5, 12, 1e-3, 10.0, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 1.0, gl));
    fd_frac_backend backend;
    assert_ok(fd_system_backend(s, &backend));
    assert_int_equal(backend, FD_FRAC_GL);
    assert_ok(fd_system_add_springpot(s, 0, 1, 1.0, bank));
    assert_status(fd_system_backend(s, &backend), FD_EBACKEND);
    fd_rk4 *rk = NULL;
    fd_newmark *nm = NULL;
    fd_driver *d = NULL;
    assert_status(fd_rk4_create_system(&rk, s, NULL, NULL), FD_EBACKEND);
    assert_status(fd_newmark_create_system(&nm, s, NULL, 0.01, NULL), FD_EBACKEND);
    assert_status(fd_driver_create_system(&d, s, 0.01, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(), "fd_driver_create_system: springpots on both "
                                                 "Maxwell banks and GL: one kind only");
    /* State: 2 n plus the bank's states (GL adds none). */
    size_t dim = 0, states = 0;
    assert_ok(fd_frac_states(bank, &states));
    assert_ok(fd_system_state_size(s, &dim));
    assert_int_equal(dim, 4 + states);
    double z[64];
    assert_status(fd_system_initial_state(s, dim + 1, z), FD_ESIZE);
    fd_frac_free(&gl);
    fd_frac_free(&bank);
    fd_system_free(&s);
    fd_system_free(&s);
    fd_system_free(NULL);
}

/* One DOF, mass m, spring k, dashpot c under p e^(iwt): X = p / (k - m w^2 + i w c). */
static void response_of_one_dof_is_the_closed_form(void **state)
{
    (void)state;
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_set_mass(s, 0, 2.0));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 8.0, 5.0)); /* e3 is not linear: unused */
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.4));
    assert_ok(fd_system_add_load(s, 0, 3.0));
    for (double w = 0.0; w < 5.0; w += 0.37) {
        double re, im;
        assert_ok(fd_system_response(s, w, 1, 1, &re, &im));
        const double dr = 8.0 - 2.0 * w * w, di = 0.4 * w, den = dr * dr + di * di;
        /* Rounding of a 1 x 1 complex solve: a few ulps. */
        assert_close(re, 3.0 * dr / den, 1e-14, 1e-13);
        assert_close(im, -3.0 * di / den, 1e-14, 1e-13);
    }
    /* A springpot: H = 1 / (w0^2 - w^2 + c (iw)^a), the linear oscillator. */
    fd_system_free(&s);
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.6, NULL));
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.8, op));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.5, 0.0));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    for (double w = 0.1; w < 4.0; w += 0.3) {
        double re, im, amp, lag;
        assert_ok(fd_system_response(s, w, 1, 1, &re, &im));
        fd_test_exact_transfer(sqrt(1.5), 0.8, 0.6, w, &amp, &lag);
        assert_close(hypot(re, im), amp, 0.0, 1e-13);
        assert_close(atan2(-im, re), lag, 1e-13, 0.0);
    }
    /* No stiffness at all and w = 0: Z is singular. */
    fd_system *free_mass = NULL;
    double re, im;
    assert_ok(fd_system_create(&free_mass, 1, NULL));
    assert_status(fd_system_response(free_mass, 0.0, 1, 1, &re, &im), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_system_response: Z(omega) is singular at "
                                                 "omega = 0 (or X is not finite)");
    assert_status(fd_system_response(free_mass, -1.0, 1, 1, &re, &im), FD_EDOMAIN);
    assert_status(fd_system_response(free_mass, 1.0, 1, 2, &re, &im), FD_ESIZE);
    fd_system_free(&free_mass);
    fd_system_free(&s);
    fd_frac_free(&op);
}

/* Two masses on springs, undamped: X = Z^-1 p by the 2 x 2 inverse, and
 * the base load p = -m. */
static void response_of_two_dofs_is_the_2x2_inverse(void **state)
{
    (void)state;
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 2, NULL));
    assert_ok(fd_system_set_mass(s, 0, 1.0));
    assert_ok(fd_system_set_mass(s, 1, 0.5));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 4.0, 0.0));
    assert_ok(fd_system_add_spring(s, 1, 0, 2.0, 0.0)); /* either end first */
    assert_ok(fd_system_add_base(s));
    for (double w = 0.3; w < 4.0; w += 0.41) {
        /* Z = [[6 - w^2, -2], [-2, 2 - w^2/2]], p = -[1, 0.5]. */
        const double z11 = 6.0 - w * w, z22 = 2.0 - 0.5 * w * w, det = z11 * z22 - 4.0;
        const double x1 = (z22 * -1.0 + 2.0 * -0.5) / det, x2 = (2.0 * -1.0 + z11 * -0.5) / det;
        double re[2], im[2];
        assert_ok(fd_system_response(s, w, 1, 2, re, im));
        assert_close(re[0], x1, 1e-13, 1e-12);
        assert_close(re[1], x2, 1e-13, 1e-12);
        assert_close(im[0], 0.0, 1e-13, 0.0);
    }
    fd_system_free(&s);
}

/* ---- The Duffing model is the one-DOF system ---- */

typedef struct record {
    double x[2001], v[2001];
    size_t n;
} record;

static int keep_system(double t, const double *x, const double *v, const double *obs, void *user)
{
    (void)t;
    (void)obs;
    record *r = user;
    if (r->n >= 2001)
        return 1;
    r->x[r->n] = x[0];
    r->v[r->n] = v[0];
    ++r->n;
    return 0;
}

static int keep_dof(double t, double x, double v, void *user)
{
    (void)t;
    record *r = user;
    if (r->n >= 2001)
        return 1;
    r->x[r->n] = x;
    r->v[r->n] = v;
    ++r->n;
    return 0;
}

/* Same trajectory, bit for bit, from fd_duffing and from the system a user
 * builds by hand (springpot, then spring; mass 1; load scale as p). */
static void duffing_is_its_one_dof_system(void **state)
{
    (void)state;
    static record a, b;
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 200, 3, 1, NULL));
    for (int kind = 0; kind < 4; ++kind) {
        fd_frac *op = NULL;
        if (kind == 0)
            assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
        else if (kind == 1)
            assert_ok(fd_frac_create_maxwell_compact(&op, 0.6, 0.005, 10.0, 1e-6, NULL));
        else
            assert_ok(fd_frac_create_gl(&op, 0.45, NULL));
        const double c = 0.7, w0 = 1.3, eps = kind == 3 ? 0.0 : 2.5, s = 0.5;
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create_physical(&m, 1.0 / s, c / s, w0 * w0 / s, eps / s, op, NULL));
        assert_ok(fd_duffing_set_initial(m, 0.2, -0.3));
        fd_system *sys = NULL;
        double c_n, w0_n, eps_n, s_n;
        assert_ok(fd_duffing_parameters(m, &c_n, &w0_n, &eps_n, &s_n));
        assert_ok(fd_system_create(&sys, 1, NULL));
        assert_ok(fd_system_add_springpot(sys, 0, FD_GROUND, c_n, op));
        assert_ok(fd_system_add_spring(sys, 0, FD_GROUND, w0_n * w0_n, eps_n));
        assert_ok(fd_system_add_load(sys, 0, s_n));
        assert_ok(fd_system_set_initial(sys, 0, 0.2, -0.3));
        fd_driver *dm = NULL, *ds = NULL;
        assert_ok(fd_driver_create(&dm, m, 0.005, NULL));
        assert_ok(fd_driver_create_system(&ds, sys, 0.005, NULL));
        fd_method mm, ms;
        assert_ok(fd_driver_method(dm, &mm));
        assert_ok(fd_driver_method(ds, &ms));
        assert_int_equal(mm, ms);
        if (kind == 2) {
            assert_ok(fd_driver_set_newton(dm, 3, 1e-12));
            assert_ok(fd_driver_set_newton(ds, 3, 1e-12));
        }
        a.n = b.n = 0;
        assert_ok(fd_driver_set_output(dm, 5, keep_dof, &a));
        assert_ok(fd_driver_set_system_output(ds, 5, keep_system, &b));
        assert_ok(fd_driver_run(dm, load, 10.0));
        assert_ok(fd_driver_run(ds, load, 10.0));
        assert_int_equal(a.n, 401);
        assert_int_equal(b.n, 401);
        assert_memory_equal(a.x, b.x, a.n * sizeof(double));
        assert_memory_equal(a.v, b.v, a.n * sizeof(double));
        print_message("# %s: %zu outputs, trajectories identical\n",
                      kind == 0 ? "paper grid, RK4" : kind == 1 ? "compact, ETD-RK4"
                                                    : kind == 2 ? "GL-Newmark, Newton"
                                                                : "GL-Newmark, linear",
                      b.n);
        fd_driver_free(&dm);
        fd_driver_free(&ds);
        fd_system_free(&sys);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
    fd_forcing_free(&load);
}

/* The one-DOF Duffing shape has a scalar fast path; a dashpot with c = 0
 * (which subtracts exactly 0) sends the same system down the general path:
 * both must give the same bits, for RK4 and ETD-RK4. */
static void duffing_fast_path_is_the_general_path(void **state)
{
    (void)state;
    static record a, b;
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 200, 4, 0, NULL));
    for (int compact = 0; compact < 2; ++compact) {
        fd_frac *op = NULL;
        if (compact)
            assert_ok(fd_frac_create_maxwell_compact(&op, 0.6, 0.005, 10.0, 1e-6, NULL));
        else
            assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
        fd_system *s[2] = {NULL, NULL};
        for (int k = 0; k < 2; ++k) {
            assert_ok(fd_system_create(&s[k], 1, NULL));
            assert_ok(fd_system_set_mass(s[k], 0, 1.7));
            assert_ok(fd_system_set_initial(s[k], 0, 0.1, 0.2));
            assert_ok(fd_system_add_spring(s[k], 0, FD_GROUND, 2.0, -0.3));
            assert_ok(fd_system_add_springpot(s[k], 0, FD_GROUND, 0.9, op));
            if (k)
                assert_ok(fd_system_add_dashpot(s[k], 0, FD_GROUND, 0.0));
            assert_ok(fd_system_add_load(s[k], 0, 1.3));
        }
        fd_driver *d0 = NULL, *d1 = NULL;
        assert_ok(fd_driver_create_system(&d0, s[0], 0.005, NULL));
        assert_ok(fd_driver_create_system(&d1, s[1], 0.005, NULL));
        a.n = b.n = 0;
        assert_ok(fd_driver_set_system_output(d0, 5, keep_system, &a));
        assert_ok(fd_driver_set_system_output(d1, 5, keep_system, &b));
        assert_ok(fd_driver_run(d0, load, 10.0));
        assert_ok(fd_driver_run(d1, load, 10.0));
        assert_int_equal(a.n, b.n);
        assert_memory_equal(a.x, b.x, a.n * sizeof(double));
        assert_memory_equal(a.v, b.v, a.n * sizeof(double));
        fd_driver_free(&d0);
        fd_driver_free(&d1);
        fd_system_free(&s[0]);
        fd_system_free(&s[1]);
        fd_frac_free(&op);
    }
    fd_forcing_free(&load);
}

/* ---- User elements ---- */

/* A user element f = k d + c d' must act exactly as a spring plus a dashpot. */
static int kelvin(double d, double ddot, double t, double *f, double *kf, double *cf, void *user)
{
    (void)t;
    const double *kc = user;
    *f = kc[0] * d + kc[1] * ddot;
    if (kf)
        *kf = kc[0];
    if (cf)
        *cf = kc[1];
    return 0;
}

static int stop_at_one(double d, double ddot, double t, double *f, double *kf, double *cf,
                       void *user)
{
    (void)d;
    (void)ddot;
    (void)user;
    *f = 0.0;
    if (kf)
        *kf = 0.0;
    if (cf)
        *cf = 0.0;
    return t >= 1.0;
}

static void user_elements_act_as_their_forces(void **state)
{
    (void)state;
    static record a, b;
    double kc[2] = {3.0, 0.2};
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_harmonic(&load, 1.0, 1.1, NULL));
    for (int gl = 0; gl < 2; ++gl) {
        fd_frac *op = NULL;
        if (gl)
            assert_ok(fd_frac_create_gl(&op, 0.5, NULL));
        else
            assert_ok(fd_frac_create_maxwell_log(&op, 0.5, 20, 1e-3, 30.0, NULL));
        fd_system *plain = NULL, *user = NULL;
        for (int u = 0; u < 2; ++u) {
            fd_system **s = u ? &user : &plain;
            assert_ok(fd_system_create(s, 2, NULL));
            assert_ok(fd_system_add_springpot(*s, 0, FD_GROUND, 0.5, op));
            assert_ok(fd_system_add_spring(*s, 1, 0, 2.0, 0.0));
            if (u) {
                assert_ok(fd_system_add_element(*s, 1, FD_GROUND, kelvin, kc));
            } else {
                assert_ok(fd_system_add_spring(*s, 1, FD_GROUND, 3.0, 0.0));
                assert_ok(fd_system_add_dashpot(*s, 1, FD_GROUND, 0.2));
            }
            assert_ok(fd_system_add_load(*s, 1, 1.0));
        }
        fd_driver *dp = NULL, *du = NULL;
        assert_ok(fd_driver_create_system(&dp, plain, 0.005, NULL));
        assert_ok(fd_driver_create_system(&du, user, 0.005, NULL));
        a.n = b.n = 0;
        assert_ok(fd_driver_set_system_output(dp, 5, keep_system, &a));
        assert_ok(fd_driver_set_system_output(du, 5, keep_system, &b));
        assert_ok(fd_driver_run(dp, load, 10.0));
        assert_ok(fd_driver_run(du, load, 10.0));
        /* One force instead of two: a sum's rounding, 1e-13 of the motion. */
        for (size_t i = 0; i < a.n; ++i)
            assert_close(b.x[i], a.x[i], 1e-13, 1e-11);
        fd_system_free(&user);
        /* A user element that stops the run: FD_ECANCELLED, no crash. */
        assert_ok(fd_system_create(&user, 1, NULL));
        assert_ok(fd_system_add_spring(user, 0, FD_GROUND, 1.0, 0.0));
        assert_ok(fd_system_add_element(user, 0, FD_GROUND, stop_at_one, NULL));
        fd_driver_free(&du);
        assert_ok(fd_driver_create_system(&du, user, 0.01, NULL));
        assert_status(fd_driver_run(du, load, 5.0), FD_ECANCELLED);
        assert_string_equal(fd_last_error_message(), "fd_driver_run: a user element stopped "
                                                     "the run in the step from t = 0.99");
        double t;
        assert_ok(fd_driver_state(du, &t, NULL, NULL));
        assert_true(t < 1.0 + 1e-9);
        fd_driver_free(&dp);
        fd_driver_free(&du);
        fd_system_free(&plain);
        fd_system_free(&user);
        fd_frac_free(&op);
    }
    fd_forcing_free(&load);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(system_rejects_bad_input),
        cmocka_unit_test(response_of_one_dof_is_the_closed_form),
        cmocka_unit_test(response_of_two_dofs_is_the_2x2_inverse),
        cmocka_unit_test(duffing_is_its_one_dof_system),
        cmocka_unit_test(duffing_fast_path_is_the_general_path),
        cmocka_unit_test(user_elements_act_as_their_forces),
    };
    return cmocka_run_group_tests_name("system", tests, NULL, NULL);
}
