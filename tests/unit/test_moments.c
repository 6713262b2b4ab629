/* SPDX-License-Identifier: MIT */
/* Stationary moments without sampling (moments.h) against independent
 * evaluations: the harmonic sums of |H|^2 done here by hand (the SDOF's
 * closed H, a 3-DOF system's Z^-1 p by this file's own elimination), the
 * white-noise integral as dw -> 0, and statistical linearisation against a
 * fixed point solved in closed form. */
#include <complex.h>
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846

static double white_psd(double w, void *user)
{
    (void)w;
    return *(const double *)user;
}

static double bad_psd(double w, void *user)
{
    (void)w;
    return *(const double *)user;
}

/* sum_k 2 S0 dw |H(w_k)|^2 (and w_k^2 |H|^2) of x'' + c D^a x + w0^2 x. */
static void sdof_sums(double a, double c, double S0, double dw, size_t M, double *vx, double *vv)
{
    *vx = *vv = 0.0;
    for (size_t k = 1; k <= M; ++k) {
        const double w = (double)k * dw;
        const double complex H = 1.0 / (1.0 - w * w + c * cpow(I * w, a));
        const double h2 = creal(H) * creal(H) + cimag(H) * cimag(H);
        *vx += 2.0 * S0 * dw * h2;
        *vv += 2.0 * S0 * dw * w * w * h2;
    }
}

static void sdof_harmonics_are_the_exact_sums(void **state)
{
    (void)state;
    /* The same sum in another order of operations: equal to ~1e-15; bound
     * 1e-12 (issue 15 asks 1e-10). With the compact banks' own responses
     * instead of (iw)^a: within their G(w) error, measured -2.2e-5 / -6.3e-5
     * (compact-tail 1e-6, var x at a = 0.3 / 0.6) and 3.8e-9 / 3.2e-11
     * (split 1e-8); bounds 2e-4 (the issue's) and 1e-6. */
    const double S0 = 1.0 / (2.0 * PI), dw = 0.05, as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        const double a = as[ia];
        fd_frac *gl = NULL, *tail = NULL, *split = NULL;
        assert_ok(fd_frac_create_gl(&gl, a, NULL));
        assert_ok(fd_frac_create_maxwell_compact(&tail, a, 0.002, 200.0, 1e-6, NULL));
        assert_ok(fd_frac_create_maxwell_split(&split, a, 0.002, 200.0, 1e-8, NULL));
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral(&load, S0, dw, 500, 1, 0, NULL));
        double ex, ev;
        sdof_sums(a, 1.0, S0, dw, 500, &ex, &ev);
        const fd_frac *ops[3] = {gl, tail, split};
        for (int k = 0; k < 3; ++k) {
            fd_duffing *m = NULL;
            assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, ops[k], NULL));
            fd_moments *mo = NULL;
            assert_ok(fd_moments_create_duffing(&mo, m, NULL));
            if (k > 0)
                assert_ok(fd_moments_set_operator(mo, FD_MOMENTS_BANK));
            assert_ok(fd_moments_stationary_spectral(mo, load));
            double vx, vv, err = 1.0;
            assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
            assert_ok(fd_moments_error_estimate(mo, &err));
            assert_true(err == 0.0);
            print_message("# a = %.1f %s: var x %+.2e, var v %+.2e\n", a,
                          k == 0 ? "exact" : k == 1 ? "compact-tail bank" : "split bank",
                          vx / ex - 1.0, vv / ev - 1.0);
            const double tol = k == 0 ? 1e-12 : k == 1 ? 2e-4 : 1e-6;
            assert_close(vx, ex, 0.0, tol);
            assert_close(vv, ev, 0.0, tol);
            fd_moments_free(&mo);
            fd_duffing_free(&m);
        }
        fd_forcing_free(&load);
        fd_frac_free(&gl);
        fd_frac_free(&tail);
        fd_frac_free(&split);
    }
}

/* Solve the 3 x 3 complex system Z x = p by Cramer's rule (independent of
 * the library's elimination). */
static void cramer3(double complex Z[3][3], const double complex p[3], double complex x[3])
{
    const double complex det = Z[0][0] * (Z[1][1] * Z[2][2] - Z[1][2] * Z[2][1]) -
                               Z[0][1] * (Z[1][0] * Z[2][2] - Z[1][2] * Z[2][0]) +
                               Z[0][2] * (Z[1][0] * Z[2][1] - Z[1][1] * Z[2][0]);
    for (int c = 0; c < 3; ++c) {
        double complex M[3][3];
        memcpy(M, Z, sizeof M);
        for (int r = 0; r < 3; ++r)
            M[r][c] = p[r];
        x[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
               det;
    }
}

static void three_dofs_match_an_independent_sum(void **state)
{
    (void)state;
    /* A chain of three masses (1, 1.5, 0.8), springs 3, 2, 1, springpots
     * 0.8 D^0.4 (ground), 0.6 D^0.4 and 0.5 D^0.7 (storeys), a dashpot 0.1
     * on the top storey, load on the top DOF, drifts of storeys 2 and 3
     * observed. Spectral load S0 = 0.05, dw = 0.1, M = 300. */
    const double masses[3] = {1.0, 1.5, 0.8}, k[3] = {3.0, 2.0, 1.0}, c[3] = {0.8, 0.6, 0.5};
    const double al[3] = {0.4, 0.4, 0.7}, S0 = 0.05, dw = 0.1;
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 3, NULL));
    for (size_t i = 0; i < 3; ++i) {
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_gl(&op, al[i], NULL));
        assert_ok(fd_system_set_mass(s, i, masses[i]));
        assert_ok(fd_system_add_spring(s, i, i == 0 ? FD_GROUND : i - 1, k[i], 0.0));
        assert_ok(fd_system_add_springpot(s, i, i == 0 ? FD_GROUND : i - 1, c[i], op));
        fd_frac_free(&op);
    }
    assert_ok(fd_system_add_dashpot(s, 2, 1, 0.1));
    assert_ok(fd_system_add_load(s, 2, 1.0));
    assert_ok(fd_system_add_observed(s, 1, 0));
    assert_ok(fd_system_add_observed(s, 2, 1));
    assert_ok(fd_system_add_observed(s, 2, FD_GROUND)); /* its rate is v of DOF 2 */
    double ex[3] = {0}, ev[3] = {0}, eo[3] = {0}, er[3] = {0};
    for (size_t q = 1; q <= 300; ++q) {
        const double w = (double)q * dw;
        double complex Z[3][3] = {{0}}, p[3] = {0, 0, 1.0}, x[3];
        for (int i = 0; i < 3; ++i) {
            Z[i][i] += -w * w * masses[i];
            const double complex kk = k[i] + c[i] * cpow(I * w, al[i]) + (i == 2 ? I * w * 0.1 : 0.0);
            Z[i][i] += kk;
            if (i > 0) {
                Z[i - 1][i - 1] += kk;
                Z[i][i - 1] -= kk;
                Z[i - 1][i] -= kk;
            }
        }
        cramer3(Z, p, x);
        for (int i = 0; i < 3; ++i) {
            const double x2 = creal(x[i] * conj(x[i]));
            ex[i] += 2.0 * S0 * dw * x2;
            ev[i] += 2.0 * S0 * dw * w * w * x2;
        }
        eo[0] += 2.0 * S0 * dw * creal((x[1] - x[0]) * conj(x[1] - x[0]));
        eo[1] += 2.0 * S0 * dw * creal((x[2] - x[1]) * conj(x[2] - x[1]));
        eo[2] += 2.0 * S0 * dw * creal(x[2] * conj(x[2]));
        /* The drifts' rates (issue 27): sum 2 S0 dw w^2 |X_a - X_b|^2. */
        er[0] += 2.0 * S0 * dw * w * w * creal((x[1] - x[0]) * conj(x[1] - x[0]));
        er[1] += 2.0 * S0 * dw * w * w * creal((x[2] - x[1]) * conj(x[2] - x[1]));
        er[2] += 2.0 * S0 * dw * w * w * creal(x[2] * conj(x[2]));
    }
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, S0, dw, 300, 9, 4, NULL));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_stationary_spectral(mo, load));
    double vx[3], vv[3], vo[3], vr[3];
    assert_ok(fd_moments_variances(mo, 3, vx, vv));
    assert_ok(fd_moments_observed_variances(mo, 3, vo));
    assert_ok(fd_moments_observed_rate_variances(mo, 3, vr));
    assert_status(fd_moments_observed_rate_variances(mo, 2, vr), FD_ESIZE);
    assert_status(fd_moments_observed_rate_variances(mo, 3, NULL), FD_ENULL);
    for (int o = 0; o < 3; ++o) {
        print_message("# observed %d: var_v %.15e vs the exact sum %.15e (%+.1e)\n", o, vr[o],
                      er[o], vr[o] / er[o] - 1.0);
        assert_close(vr[o], er[o], 0.0, 1e-9);
    }
    assert_close(vo[2], eo[2], 0.0, 1e-12);
    for (int i = 0; i < 3; ++i) {
        assert_close(vx[i], ex[i], 0.0, 1e-12);
        assert_close(vv[i], ev[i], 0.0, 1e-12);
    }
    assert_close(vo[0], eo[0], 0.0, 1e-12);
    assert_close(vo[1], eo[1], 0.0, 1e-12);
    fd_moments_free(&mo);
    fd_forcing_free(&load);
    fd_system_free(&s);
}

static void continuous_white_noise_is_the_limit_of_the_sums(void **state)
{
    (void)state;
    /* sum_k S dw |H(k dw)|^2 over [dw, M dw] is a right-endpoint rule for
     * the integral over (0, inf): as dw -> 0 with M dw = 400 its distance
     * to the adaptive integral falls like dw (measured -1.52e-2, -3.18e-3,
     * -6.46e-4 for var x at dw = 0.05, 0.01, 0.002, a = 0.6). The
     * quadrature's own error estimate is <= its tolerance 1e-9. */
    const double S0 = 0.1, S = 2.0 * S0, a = 0.6;
    fd_frac *gl = NULL;
    assert_ok(fd_frac_create_gl(&gl, a, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, gl, NULL));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create_duffing(&mo, m, NULL));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-9));
    double vx, vv, err;
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    assert_ok(fd_moments_error_estimate(mo, &err));
    assert_true(err <= 1e-9);
    double prev = INFINITY;
    const double dws[] = {0.05, 0.01, 0.002};
    for (int k = 0; k < 3; ++k) {
        double sx, sv;
        sdof_sums(a, 1.0, S0, dws[k], (size_t)llround(400.0 / dws[k]), &sx, &sv);
        const double d = fabs(sx / vx - 1.0);
        print_message("# dw = %g: harmonic sum var x %+.2e from the integral\n", dws[k],
                      sx / vx - 1.0);
        assert_true(d < 0.5 * prev);
        prev = d;
    }
    assert_true(prev < 1e-3);
    fd_moments_free(&mo);
    fd_duffing_free(&m);
    fd_frac_free(&gl);
}

static void linearization_reaches_the_closed_fixed_point(void **state)
{
    (void)state;
    /* x'' + c x' + k x + e3 x^3 = w, white of one-sided S = 2 S0: the
     * linearised system has var x = pi S0 / (c k_eq), k_eq = k + 3 e3 var x,
     * so var x = (-k + sqrt(k^2 + 12 e3 pi S0 / c)) / (6 e3) and
     * var v = pi S0 / c whatever k_eq. Measured: 2.4e-13 after 32
     * iterations at tol 1e-12; bound 1e-10 (the integral's tolerance). */
    const double k = 1.0, e3 = 0.5, c = 0.2, S0 = 0.05, S = 2.0 * S0;
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, k, e3));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, c));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_status(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_stationary_psd: 1 cubic spring(s) or user element(s) need "
                        "fd_moments_set_linearization with max_iter >= 1 first");
    /* Too few iterations: the residual reached and the tolerance missed. */
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 2));
    assert_status(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11), FD_ENOCONVERGE);
    const char *msg = fd_last_error_message(), *pre =
        "fd_moments_stationary_psd: statistical linearisation did not converge: residual ";
    assert_true(strncmp(msg, pre, strlen(pre)) == 0);
    assert_non_null(strstr(msg, " > tol = 1e-12 after max_iter = 2 iterations"));
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 200));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11));
    double vx, vv, residual;
    unsigned it;
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    assert_ok(fd_moments_linearization_info(mo, &it, &residual));
    const double closed = (-k + sqrt(k * k + 12.0 * e3 * PI * S0 / c)) / (6.0 * e3);
    print_message("# closed fixed point: var x %+.2e after %u iterations (residual %.1e)\n",
                  vx / closed - 1.0, it, residual);
    assert_close(vx, closed, 0.0, 1e-10);
    assert_close(vv, PI * S0 / c, 0.0, 1e-10);
    assert_true(it >= 2 && residual <= 1e-12);
    fd_moments_free(&mo);
    fd_system_free(&s);
}

typedef struct last_row {
    double t, vx, vv, at5_x;
} last_row;

static int keep_last(double t, const double *vx, const double *vv, const double *vo, void *user)
{
    (void)vo;
    last_row *r = user;
    r->t = t;
    r->vx = vx[0];
    r->vv = vv[0];
    if (fabs(t - 5.0) < 1e-9)
        r->at5_x = vx[0];
    return 0;
}

/* k d + e3 d^3 (user[0] = k, user[1] = e3) as a user element. */
static int cubic_force(double d, double v, double t, double *f, double *dfdd, double *dfdv,
                       void *user)
{
    (void)v;
    (void)t;
    const double *p = user;
    *f = (p[0] + p[1] * d * d) * d;
    if (dfdd)
        *dfdd = p[0] + 3.0 * p[1] * d * d;
    if (dfdv)
        *dfdv = 0.0;
    return 0;
}

/* c v + c3 v^3 (user[0] = c, user[1] = c3): a cubic damper. */
static int cubic_damper(double d, double v, double t, double *f, double *dfdd, double *dfdv,
                        void *user)
{
    (void)d;
    (void)t;
    const double *p = user;
    *f = (p[0] + p[1] * v * v) * v;
    if (dfdd)
        *dfdd = 0.0;
    if (dfdv)
        *dfdv = p[0] + 3.0 * p[1] * v * v;
    return 0;
}

static void user_elements_are_linearized_through_their_slopes(void **state)
{
    (void)state;
    /* (1) The cubic spring written as a user element reaches the closed
     * fixed point of linearization_reaches_the_closed_fixed_point: the
     * 16-point Gauss-Hermite rule integrates 3 e3 d^2 exactly. (2) A cubic
     * damper c v + c3 v^3 on a linear spring k: c_eq = c + 3 c3 E[v^2] and
     * E[v^2] = pi S0 / c_eq, so c_eq = (c + sqrt(c^2 + 12 c3 pi S0)) / 2,
     * var v = pi S0 / c_eq, var x = var v / k. Measured ~1e-13 for both;
     * bound 1e-10. (3) With a bank's springpot added, the Lyapunov path
     * reaches the frequency path's fixed point (measured 1.2e-13; bound
     * 1e-8), and the linearised transient settles on it. */
    const double k = 1.0, e3 = 0.5, c = 0.2, S0 = 0.05, S = 2.0 * S0;
    double spring[2] = {k, e3}, damper[2] = {c, 0.3};
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_element(s, 0, FD_GROUND, cubic_force, spring));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, c));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 200));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11));
    double vx, vv;
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    const double closed = (-k + sqrt(k * k + 12.0 * e3 * PI * S0 / c)) / (6.0 * e3);
    print_message("# user cubic spring: var x %+.1e of the closed fixed point\n",
                  vx / closed - 1.0);
    assert_close(vx, closed, 0.0, 1e-10);
    fd_moments_free(&mo);
    fd_system_free(&s);

    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, k, 0.0));
    assert_ok(fd_system_add_element(s, 0, FD_GROUND, cubic_damper, damper));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 200));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11));
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    const double c_eq = 0.5 * (c + sqrt(c * c + 12.0 * damper[1] * PI * S0));
    print_message("# user cubic damper: var v %+.1e, var x %+.1e of the closed fixed point\n",
                  vv / (PI * S0 / c_eq) - 1.0, vx / (PI * S0 / (c_eq * k)) - 1.0);
    assert_close(vv, PI * S0 / c_eq, 0.0, 1e-10);
    assert_close(vx, PI * S0 / (c_eq * k), 0.0, 1e-10);
    fd_moments_free(&mo);

    fd_system_free(&s);
    /* The same damper beside a tailed bank, whose ODE model is exactly its
     * frequency response: both paths to one fixed point. */
    fd_frac *op = NULL;
    double lx, lv, fx, fv;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, k, 0.0));
    assert_ok(fd_system_add_element(s, 0, FD_GROUND, cubic_damper, damper));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_frac_create_maxwell_compact(&op, 0.5, 0.01, 100.0, 1e-6, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.3, op));
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 200));
    assert_ok(fd_moments_stationary_lyapunov(mo, S0));
    assert_ok(fd_moments_variances(mo, 1, &lx, &lv));
    assert_ok(fd_moments_set_operator(mo, FD_MOMENTS_BANK));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-12));
    assert_ok(fd_moments_variances(mo, 1, &fx, &fv));
    print_message("# user damper + bank: Lyapunov vs frequency domain %+.1e, %+.1e\n",
                  lx / fx - 1.0, lv / fv - 1.0);
    assert_close(lx, fx, 0.0, 1e-8);
    assert_close(lv, fv, 0.0, 1e-8);
    /* From rest, the linearised user element settles on the same point. */
    last_row r = {0};
    assert_ok(fd_moments_set_operator(mo, FD_MOMENTS_EXACT));
    assert_ok(fd_moments_transient(mo, S0, NULL, NULL, 0.1, 3000, keep_last, &r));
    assert_close(r.vv, lv, 0.0, 1e-4);
    fd_moments_free(&mo);
    fd_frac_free(&op);
    fd_system_free(&s);
}

static void paper_sets_linearize(void **state)
{
    (void)state;
    /* The paper's sets (a = 0.3, e0 = 2; a = 0.6, e0 = 4; c = w0 = 1)
     * under its load's 500 harmonics: the values an independent
     * calculation gave (../shared/DESIGN.md: 0.42180 / 1.94104 and
     * 0.20443 / 0.86716). */
    const double as[] = {0.3, 0.6}, es[] = {2.0, 4.0};
    const double want[2][2] = {{0.42180, 1.94104}, {0.20443, 0.86716}};
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 500, 1, 0, NULL));
    for (int s = 0; s < 2; ++s) {
        fd_frac *gl = NULL;
        assert_ok(fd_frac_create_gl(&gl, as[s], NULL));
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create(&m, 1.0, 1.0, es[s], gl, NULL));
        fd_moments *mo = NULL;
        assert_ok(fd_moments_create_duffing(&mo, m, NULL));
        assert_ok(fd_moments_set_linearization(mo, 1e-10, 100));
        assert_ok(fd_moments_stationary_spectral(mo, load));
        double vx, vv;
        unsigned it;
        assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
        assert_ok(fd_moments_linearization_info(mo, &it, NULL));
        print_message("# set %d: E[x^2] %.5f, E[x'^2] %.5f, %u iterations\n", s + 1, vx, vv, it);
        assert_close(vx, want[s][0], 5e-6, 0.0);
        assert_close(vv, want[s][1], 5e-6, 0.0);
        fd_moments_free(&mo);
        fd_duffing_free(&m);
        fd_frac_free(&gl);
    }
    fd_forcing_free(&load);
}

static int user_force(double d, double v, double t, double *f, double *dfdd, double *dfdv,
                      void *user)
{
    (void)v;
    (void)t;
    (void)dfdd;
    (void)dfdv;
    (void)user;
    *f = d;
    return 0;
}

static void bad_input_gets_a_status(void **state)
{
    (void)state;
    fd_moments *mo = NULL;
    fd_system *s = NULL;
    assert_status(fd_moments_create(NULL, s, NULL), FD_ENULL);
    assert_status(fd_moments_create(&mo, NULL, NULL), FD_ENULL);
    assert_status(fd_moments_create_duffing(&mo, NULL, NULL), FD_ENULL);
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_element(s, 0, FD_GROUND, user_force, NULL));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_moments_create(&mo, s, NULL));
    fd_forcing *sp0 = NULL;
    assert_ok(fd_forcing_create_spectral(&sp0, 0.1, 0.1, 100, 0, 0, NULL));
    assert_status(fd_moments_stationary_spectral(mo, sp0), FD_EBACKEND); /* not allowed */
    fd_forcing_free(&sp0);
    fd_moments_free(&mo);
    fd_system_free(&s);

    /* A mass on a dashpot alone: no stiffness, var x infinite. */
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.5));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 0.0, 0.0));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_moments_create(&mo, s, NULL));
    double v[2], S = 1.0, nan_value = NAN, negative = -1.0;
    assert_status(fd_moments_variances(mo, 1, v, v + 1), FD_ESTATE);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_variances: no results: call fd_moments_stationary_spectral, "
                        "_psd, _lyapunov or fd_moments_transient first (none was made, or the "
                        "last one failed)");
    assert_status(fd_moments_error_estimate(mo, v), FD_ESTATE);
    assert_status(fd_moments_set_operator(mo, (fd_moments_operator)7), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_set_operator: op = 7 is not FD_MOMENTS_EXACT or "
                        "FD_MOMENTS_BANK");
    assert_status(fd_moments_set_operator(NULL, FD_MOMENTS_BANK), FD_ENULL);
    assert_status(fd_moments_set_linearization(mo, 0.0, 10), FD_EDOMAIN);
    assert_status(fd_moments_set_linearization(mo, 1.0, 10), FD_EDOMAIN);
    assert_status(fd_moments_set_linearization(mo, NAN, 10), FD_ENOTFINITE);
    assert_status(fd_moments_stationary_psd(mo, white_psd, &S, 0.5), FD_EDOMAIN);
    assert_status(fd_moments_stationary_psd(mo, white_psd, &S, NAN), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_stationary_psd: rel_tol is NaN or infinite (nan)");
    assert_status(fd_moments_stationary_psd(mo, NULL, &S, 1e-6), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_moments_stationary_psd: psd is NULL");
    assert_status(fd_moments_stationary_psd(mo, bad_psd, &nan_value, 1e-6), FD_ENOTFINITE);
    assert_status(fd_moments_stationary_psd(mo, bad_psd, &negative, 1e-6), FD_EDOMAIN);
    /* Singular at w -> 0: var x infinite, not a result (issue 26). */
    assert_status(fd_moments_stationary_psd(mo, white_psd, &S, 1e-6), FD_EDIVERGED);
    assert_non_null(strstr(fd_last_error_message(),
                           "fd_moments_stationary_psd: var x of dof 0 is not finite (inf): the "
                           "integrand overflows at w = "));
    fd_forcing *h = NULL, *sp = NULL;
    assert_ok(fd_forcing_create_harmonic(&h, 1.0, 1.0, NULL));
    assert_status(fd_moments_stationary_spectral(mo, h), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_stationary_spectral: load is not a spectral representation "
                        "(fd_forcing_create_spectral or fd_forcing_create_spectral_psd, "
                        "modulated or not)");
    assert_status(fd_moments_stationary_spectral(mo, NULL), FD_ENULL);
    assert_ok(fd_forcing_create_spectral(&sp, 0.1, 0.1, 100, 0, 0, NULL));
    assert_ok(fd_moments_stationary_spectral(mo, sp)); /* fine at w >= dw */
    assert_status(fd_moments_variances(mo, 2, v, v + 1), FD_ESIZE);
    assert_status(fd_moments_observed_variances(mo, 1, v), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_observed_variances: count = 1 must be the system's 0 "
                        "observed quantities");
    assert_ok(fd_moments_observed_variances(mo, 0, NULL));
    fd_moments_free(&mo);
    fd_system_free(&s);

    /* A softening spring driven hard has no fixed point. */
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.0, -5.0));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.1));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-8, 50));
    const fd_status st = fd_moments_stationary_spectral(mo, sp);
    assert_true(st == FD_ENOCONVERGE || st == FD_EDOMAIN);
    assert_status(fd_moments_variances(mo, 1, v, v + 1), FD_ESTATE);
    assert_string_equal(fd_status_string(FD_ENOCONVERGE),
                        "an iteration or quadrature did not reach its tolerance");
    fd_moments_free(&mo);
    fd_moments_free(&mo); /* NULL: a no-op */
    fd_system_free(&s);
    fd_forcing_free(&h);
    fd_forcing_free(&sp);
}

static double kt_psd(double w, void *user)
{
    const double *p = user; /* level, wg, zg, wf, zf, clough-penzien? */
    return p[5] > 0.0 ? fd_psd_clough_penzien(w, p[0], p[1], p[2], p[3], p[4])
                      : fd_psd_kanai_tajimi(w, p[0], p[1], p[2]);
}

static void lyapunov_equals_the_banks_frequency_response(void **state)
{
    (void)state;
    /* The bank model's stationary covariance (Schur + Sylvester) against
     * the integral of S |H_bank|^2 (the same model in the frequency domain,
     * quadrature at 1e-12): measured <= 2e-12 for white noise, the filters
     * alike; bound 1e-8 (issue 15). A 2-DOF system with two banks and an
     * observed drift too. Linearised, both paths reach the same fixed point. */
    const double as[] = {0.3, 0.6}, S0 = 0.05;
    for (int ia = 0; ia < 2; ++ia)
        for (int filter = 0; filter < 3; ++filter) {
            fd_frac *op = NULL;
            assert_ok(fd_frac_create_maxwell_compact(&op, as[ia], 0.002, 200.0, 1e-8, NULL));
            fd_duffing *m = NULL;
            assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
            fd_moments *mo = NULL;
            assert_ok(fd_moments_create_duffing(&mo, m, NULL));
            double prm[6] = {2.0 * S0, 3.0, 0.4, 0.5, 0.7, filter == 2 ? 1.0 : 0.0};
            if (filter > 0)
                assert_ok(fd_moments_set_filter(mo, filter == 1 ? FD_MOMENTS_KANAI_TAJIMI
                                                                : FD_MOMENTS_CLOUGH_PENZIEN,
                                                prm[1], prm[2], prm[3], prm[4]));
            assert_ok(fd_moments_stationary_lyapunov(mo, S0));
            double lx, lv, fx, fv;
            assert_ok(fd_moments_variances(mo, 1, &lx, &lv));
            assert_ok(fd_moments_set_operator(mo, FD_MOMENTS_BANK));
            if (filter == 0)
                assert_ok(fd_moments_stationary_psd(mo, white_psd, &prm[0], 1e-12));
            else
                assert_ok(fd_moments_stationary_psd(mo, kt_psd, prm, 1e-12));
            assert_ok(fd_moments_variances(mo, 1, &fx, &fv));
            print_message("# a = %.1f, filter %d: Lyapunov vs frequency domain %+.1e, %+.1e\n",
                          as[ia], filter, lx / fx - 1.0, lv / fv - 1.0);
            assert_close(lx, fx, 0.0, 1e-8);
            assert_close(lv, fv, 0.0, 1e-8);
            fd_moments_free(&mo);
            fd_duffing_free(&m);
            fd_frac_free(&op);
        }
    /* Two DOFs, two alphas, a drift observed; and a cubic spring linearised. */
    fd_frac *op1 = NULL, *op2 = NULL;
    assert_ok(fd_frac_create_maxwell_compact(&op1, 0.5, 0.005, 100.0, 1e-6, NULL));
    assert_ok(fd_frac_create_maxwell_compact(&op2, 0.3, 0.005, 100.0, 1e-6, NULL));
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 2, NULL));
    assert_ok(fd_system_set_mass(s, 1, 0.5));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 4.0, 0.0));
    assert_ok(fd_system_add_spring(s, 1, 0, 2.0, 1.5));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.3, op1));
    assert_ok(fd_system_add_springpot(s, 1, 0, 0.2, op2));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_system_add_observed(s, 1, 0));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 200));
    assert_ok(fd_moments_stationary_lyapunov(mo, S0));
    double lx[2], lv[2], lo, fx[2], fv[2], fo, S = 2.0 * S0;
    assert_ok(fd_moments_variances(mo, 2, lx, lv));
    assert_ok(fd_moments_observed_variances(mo, 1, &lo));
    double lr, fr; /* the drift's rate: P_v1v1 + P_v0v0 - 2 P_v1v0 against w^2 |X1 - X0|^2 */
    assert_ok(fd_moments_observed_rate_variances(mo, 1, &lr));
    assert_ok(fd_moments_set_operator(mo, FD_MOMENTS_BANK));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, &S, 1e-12));
    assert_ok(fd_moments_variances(mo, 2, fx, fv));
    assert_ok(fd_moments_observed_variances(mo, 1, &fo));
    assert_ok(fd_moments_observed_rate_variances(mo, 1, &fr));
    print_message("# drift rate: Lyapunov vs frequency domain %+.1e\n", lr / fr - 1.0);
    assert_close(lr, fr, 0.0, 1e-8);
    for (int i = 0; i < 2; ++i) {
        assert_close(lx[i], fx[i], 0.0, 1e-8);
        assert_close(lv[i], fv[i], 0.0, 1e-8);
    }
    assert_close(lo, fo, 0.0, 1e-8);
    fd_moments_free(&mo);
    fd_system_free(&s);
    fd_frac_free(&op1);
    fd_frac_free(&op2);
}

typedef struct rows {
    double t[8], vx[8], vv[8];
    size_t n;
    const double *want; /* times to keep */
} rows;

static int keep_times(double t, const double *vx, const double *vv, const double *vo, void *user)
{
    (void)vo;
    rows *r = user;
    for (size_t k = 0; r->want[k] > 0.0; ++k)
        if (fabs(t - r->want[k]) < 1e-9) {
            r->t[r->n] = t;
            r->vx[r->n] = vx[0];
            r->vv[r->n++] = vv[0];
        }
    return 0;
}

static double step_envelope(double t, void *user)
{
    (void)user;
    return t < 10.0 ? 1.0 : 0.5;
}

static void transient_variance_matches_an_ensemble(void **state)
{
    (void)state;
    /* From rest under white noise (S0 = 0.05, held over dt = 0.01 steps in
     * the ensemble: its PSD is white to 1e-3 over the response's band):
     * var x(t), var v(t) at t = 5, 20, 100 of the compact-tail bank model
     * against 1000 samples of the same bank, seed 11. The response is
     * Gaussian, so the estimate's standard error is var sqrt(2 / N);
     * bound 4 of them, as issue 15 asks. Measured: printed (z-scores).
     * The covariance is stepped exactly (h = 0.05); with an envelope
     * g = 1 then 0.5 from t = 10, var falls towards a quarter. */
    const double a = 0.5, S0 = 0.05, dt = 0.01;
    const double want[] = {5.0, 20.0, 100.0, 0.0};
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_compact(&op, a, dt, 100.0, 1e-6, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create_duffing(&mo, m, NULL));
    rows lr = {.want = want};
    assert_ok(fd_moments_transient(mo, S0, NULL, NULL, 0.05, 2000, keep_times, &lr));
    assert_int_equal(lr.n, 3);
    fd_forcing *white = NULL;
    assert_ok(fd_forcing_create_white(&white, S0, dt, 11, 0, NULL));
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, white, dt, 100.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 1000));
    assert_ok(fd_ensemble_set_seed(e, 11));
    assert_ok(fd_ensemble_set_every(e, 500)); /* rows every 5 s */
    assert_ok(fd_ensemble_run(e));
    double t[21], vx[21], vv[21];
    assert_ok(fd_ensemble_moments(e, 21, t, NULL, vx, NULL, vv));
    const size_t row_of[3] = {1, 4, 20};
    for (int k = 0; k < 3; ++k) {
        const size_t r = row_of[k];
        assert_close(t[r], want[k], 1e-9, 0.0);
        const double se_x = lr.vx[k] * sqrt(2.0 / 1000.0), se_v = lr.vv[k] * sqrt(2.0 / 1000.0);
        const double zx = (vx[r] - lr.vx[k]) / se_x, zv = (vv[r] - lr.vv[k]) / se_v;
        print_message("# t = %5.1f: var x %.4f (Lyapunov %.4f, z %+.2f), var v %.4f (%.4f, "
                      "z %+.2f)\n",
                      t[r], vx[r], lr.vx[k], zx, vv[r], lr.vv[k], zv);
        assert_true(fabs(zx) < 4.0 && fabs(zv) < 4.0);
    }
    /* The envelope: g^2 = 1/4 after t = 10, so the variance heads to a
     * quarter of the stationary one. */
    double stat_x, stat_v;
    assert_ok(fd_moments_stationary_lyapunov(mo, S0));
    assert_ok(fd_moments_variances(mo, 1, &stat_x, &stat_v));
    rows env = {.want = want};
    assert_ok(fd_moments_transient(mo, S0, step_envelope, NULL, 0.05, 2000, keep_times, &env));
    print_message("# envelope: var x(100) / stationary = %.4f, without %.4f\n",
                  env.vx[2] / stat_x, lr.vx[2] / stat_x);
    assert_close(env.vx[2] / stat_x, 0.25, 0.01, 0.0);
    assert_close(lr.vx[2] / stat_x, 1.0, 0.01, 0.0);
    fd_ensemble_free(&e);
    fd_forcing_free(&white);
    fd_moments_free(&mo);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void linearized_transient_reaches_the_linearized_stationary_state(void **state)
{
    (void)state;
    /* The paper's set 1 (a = 0.3, e0 = 2) on a compact-tail bank under
     * white noise: k_eq(t) follows E[x^2](t) from rest and the variances
     * settle on the stationary fixed point of the same model (measured
     * -7.4e-8 / -1.3e-8 at t = 200, the power-law tail; bound 1e-5). The
     * predictor-corrector's step error: var x(5) moves 5.3e-4, then 1.6e-4
     * as h halves from 0.1 to 0.025, order 1.68 (second order, blunted by
     * the non-smooth start from rest); bound 1.4. */
    const double S0 = 1.0 / (2.0 * PI);
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_compact(&op, 0.3, 0.002, 200.0, 1e-6, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 2.0, op, NULL));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create_duffing(&mo, m, NULL));
    last_row coarse = {0}, fine = {0}, finer = {0};
    assert_status(fd_moments_transient(mo, S0, NULL, NULL, 0.1, 2000, keep_last, &coarse),
                  FD_EBACKEND);
    assert_ok(fd_moments_set_linearization(mo, 1e-12, 200));
    assert_ok(fd_moments_transient(mo, S0, NULL, NULL, 0.1, 2000, keep_last, &coarse));
    assert_ok(fd_moments_transient(mo, S0, NULL, NULL, 0.05, 100, keep_last, &fine));
    assert_ok(fd_moments_transient(mo, S0, NULL, NULL, 0.025, 200, keep_last, &finer));
    assert_ok(fd_moments_stationary_lyapunov(mo, S0));
    double sx, sv;
    assert_ok(fd_moments_variances(mo, 1, &sx, &sv));
    const double d1 = fabs(coarse.at5_x - fine.at5_x), d2 = fabs(fine.at5_x - finer.at5_x);
    print_message("# linearised from rest: var x(200) %+.1e, var v(200) %+.1e of stationary; "
                  "var x(5) changes %.1e, %.1e (h 0.1 -> 0.05 -> 0.025): order %.2f\n",
                  coarse.vx / sx - 1.0, coarse.vv / sv - 1.0, d1 / finer.at5_x,
                  d2 / finer.at5_x, log2(d1 / d2));
    assert_close(coarse.vx, sx, 0.0, 1e-5);
    assert_close(coarse.vv, sv, 0.0, 1e-5);
    assert_true(log2(d1 / d2) > 1.4);
    fd_moments_free(&mo);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static int no_rows(double t, const double *vx, const double *vv, const double *vo, void *user)
{
    (void)t;
    (void)vx;
    (void)vv;
    (void)vo;
    (void)user;
    return 1;
}

/* The smallest model, a spring and a dashpot (N = 2 states, no bank): the
 * Lyapunov path once gave LAPACK's dgees fewer than the 3 N doubles of
 * workspace it needs and failed (FD_EDOMAIN, info -14). Exact: x'' + c x' +
 * k x = w with E[w(t) w(s)] = 2 pi S0 delta has var v = pi S0 / c, var x =
 * pi S0 / (c k); the solve is direct, so 1e-12 is rounding. */
static void lyapunov_solves_a_bankless_oscillator(void **state)
{
    (void)state;
    const double k = 4.0, c = 0.3, S0 = 0.05;
    fd_system *s = NULL;
    fd_moments *mo = NULL;
    double vx, vv;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, k, 0.0));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, c));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_stationary_lyapunov(mo, S0));
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    assert_close(vv, PI * S0 / c, 0.0, 1e-12);
    assert_close(vx, PI * S0 / (c * k), 0.0, 1e-12);
    fd_moments_free(&mo);
    fd_system_free(&s);
}

static void lyapunov_bad_input_gets_a_status(void **state)
{
    (void)state;
    fd_frac *gl = NULL, *bank = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    assert_ok(fd_frac_create_maxwell_compact(&bank, 0.5, 0.01, 50.0, 1e-4, NULL));
    fd_duffing *m = NULL, *undamped = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, gl, NULL));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create_duffing(&mo, m, NULL));
    assert_status(fd_moments_stationary_lyapunov(mo, 0.1), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_stationary_lyapunov: element 0: not a Maxwell-bank operator "
                        "(backend is GL); the Lyapunov equations need banks");
    assert_status(fd_moments_transient(mo, 0.1, NULL, NULL, 0.1, 10, no_rows, NULL), FD_EBACKEND);
    fd_moments_free(&mo);
    assert_ok(fd_duffing_create(&undamped, 0.0, 1.0, 0.0, bank, NULL));
    assert_ok(fd_moments_create_duffing(&mo, undamped, NULL));
    assert_status(fd_moments_stationary_lyapunov(mo, 0.1), FD_EDOMAIN); /* c = 0: no stationary state */
    const char *unstable = "fd_moments_stationary_lyapunov: the model is not asymptotically "
                           "stable (an eigenvalue of A has real part ";
    assert_true(strncmp(fd_last_error_message(), unstable, strlen(unstable)) == 0);
    assert_status(fd_moments_stationary_lyapunov(mo, 0.0), FD_EDOMAIN);
    assert_status(fd_moments_stationary_lyapunov(mo, NAN), FD_ENOTFINITE);
    assert_status(fd_moments_stationary_lyapunov(NULL, 0.1), FD_ENULL);
    assert_status(fd_moments_set_filter(mo, FD_MOMENTS_KANAI_TAJIMI, 0.0, 0.5, 0.0, 0.0),
                  FD_EDOMAIN);
    assert_status(fd_moments_set_filter(mo, FD_MOMENTS_CLOUGH_PENZIEN, 1.0, 0.5, 1.0, 0.0),
                  FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_moments_set_filter: zf = 0 must be > 0");
    assert_status(fd_moments_set_filter(mo, (fd_moments_filter)9, 1.0, 0.5, 1.0, 0.5),
                  FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_set_filter: filter = 9 is not a fd_moments_filter");
    assert_status(fd_moments_set_filter(mo, FD_MOMENTS_KANAI_TAJIMI, NAN, 0.5, 0.0, 0.0),
                  FD_ENOTFINITE);
    assert_status(fd_moments_set_filter(NULL, FD_MOMENTS_WHITE, 0, 0, 0, 0), FD_ENULL);
    assert_status(fd_moments_transient(mo, 0.1, NULL, NULL, 0.0, 10, no_rows, NULL), FD_EDOMAIN);
    assert_status(fd_moments_transient(mo, 0.1, NULL, NULL, 0.1, 0, no_rows, NULL), FD_ESIZE);
    assert_status(fd_moments_transient(mo, 0.1, NULL, NULL, 0.1, 10, NULL, NULL), FD_ENULL);
    fd_moments_free(&mo);
    fd_duffing *ok = NULL;
    assert_ok(fd_duffing_create(&ok, 1.0, 1.0, 0.0, bank, NULL));
    assert_ok(fd_moments_create_duffing(&mo, ok, NULL));
    assert_status(fd_moments_transient(mo, 0.1, NULL, NULL, 0.1, 10, no_rows, NULL),
                  FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_moments_transient: fn returned non-zero at t = 0");
    fd_moments_free(&mo);
    fd_duffing_free(&ok);
    fd_duffing_free(&undamped);
    fd_duffing_free(&m);
    fd_frac_free(&bank);
    fd_frac_free(&gl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sdof_harmonics_are_the_exact_sums),
        cmocka_unit_test(three_dofs_match_an_independent_sum),
        cmocka_unit_test(continuous_white_noise_is_the_limit_of_the_sums),
        cmocka_unit_test(linearization_reaches_the_closed_fixed_point),
        cmocka_unit_test(paper_sets_linearize),
        cmocka_unit_test(user_elements_are_linearized_through_their_slopes),
        cmocka_unit_test(bad_input_gets_a_status),
        cmocka_unit_test(lyapunov_equals_the_banks_frequency_response),
        cmocka_unit_test(transient_variance_matches_an_ensemble),
        cmocka_unit_test(lyapunov_solves_a_bankless_oscillator),
        cmocka_unit_test(lyapunov_bad_input_gets_a_status),
        cmocka_unit_test(linearized_transient_reaches_the_linearized_stationary_state),
    };
    return cmocka_run_group_tests_name("moments", tests, NULL, NULL);
}
