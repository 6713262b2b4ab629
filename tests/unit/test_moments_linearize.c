/* SPDX-License-Identifier: MIT */
/* The statistical linearisation's fixed point under hostile input (issue
 * 26, minors): over a spectral load's discrete harmonics a lightly damped
 * resonance makes g(s) = var d(k + 3 e3 s) ripple with slopes beyond -1,
 * where the relaxed substitution fell into a 2-cycle for 1000 iterations;
 * each result here is checked against its own fixed-point equation (a
 * linear model with the k_eq it implies gives back its variances) and, on
 * a fine grid, against the continuous PSD's. And a k_eq that overflows a
 * double is named as such, not as "singular". */
#include "fd_test.h"

#define PI 3.14159265358979323846

static double white_psd(double w, void *user)
{
    (void)w;
    return *(const double *)user;
}

/* x'' + c D^a x + k x + e3 x^3 (GL: the true (i w)^a), as a calculator. */
static fd_moments *oscillator(double c, double a, double k, double e3, unsigned max_iter)
{
    fd_frac *op = NULL;
    fd_duffing *m = NULL;
    fd_moments *mo = NULL;
    assert_ok(fd_frac_create_gl(&op, a, NULL));
    assert_ok(fd_duffing_create(&m, c, sqrt(k), e3, op, NULL));
    assert_ok(fd_moments_create_duffing(&mo, m, NULL));
    if (max_iter)
        assert_ok(fd_moments_set_linearization(mo, 1e-10, max_iter));
    fd_duffing_free(&m);
    fd_frac_free(&op);
    return mo;
}

static void a_rippling_harmonic_sum_reaches_its_fixed_point(void **state)
{
    (void)state;
    /* e3 = 0.1, c = 0.1, a = 0.5 under the paper's load (S0 = 1/(2 pi),
     * dw 0.05, M 500). Before: FD_ENOCONVERGE, residual 0.0564 after 1000
     * iterations (s = 3.860 <-> 4.091). Measured: var x 3.958821, 9
     * iterations, residual 1.3e-13; the linear model at its k_eq gives var
     * x back to 3.4e-13. Bounds: 20 iterations; 10 tol (|g'| is 2.3 here:
     * g(s) - s <= tol g(s) moves the fixed point by at most (1 + |g'|) tol). */
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 500, 1, 0, NULL));
    fd_moments *mo = oscillator(0.1, 0.5, 1.0, 0.1, 1000);
    assert_ok(fd_moments_stationary_spectral(mo, load));
    double vx, vv, residual, lx, lv;
    unsigned it;
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv));
    assert_ok(fd_moments_linearization_info(mo, &it, &residual));
    fd_moments *lin = oscillator(0.1, 0.5, 1.0 + 3.0 * 0.1 * vx, 0.0, 0);
    assert_ok(fd_moments_stationary_spectral(lin, load));
    assert_ok(fd_moments_variances(lin, 1, &lx, &lv));
    print_message("# harmonics: var x %.6f after %u iterations (residual %.1e); the linear "
                  "model at its k_eq: var x %+.1e, var v %+.1e\n",
                  vx, it, residual, lx / vx - 1.0, lv / vv - 1.0);
    assert_true(it <= 20 && residual <= 1e-10);
    assert_close(lx, vx, 0.0, 1e-9);
    assert_close(lv, vv, 0.0, 1e-9);
    fd_moments_free(&lin);
    fd_moments_free(&mo);
    fd_forcing_free(&load);
}

static void fine_harmonics_approach_the_continuous_fixed_point(void **state)
{
    (void)state;
    /* The same oscillator on dw = 0.005 (M = 20000, the band [dw, 100])
     * against the white PSD's integral of the same level (S = 2 S0).
     * Measured: var x -3.1e-5 (the harmonic sum is a right-endpoint rule:
     * -6.2e-5 at dw 0.01, -1.3e-5 at 0.002), var v -3.7e-4 (the band's
     * end: int_100^inf 2 S0 / w^2 dw = 3.2e-3 of 8.7); 6 iterations each.
     * Bounds 1e-4 and 1e-3, 20 iterations. */
    const double S0 = 1.0 / (2.0 * PI), S = 2.0 * S0;
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, S0, 0.005, 20000, 1, 0, NULL));
    fd_moments *mo = oscillator(0.1, 0.5, 1.0, 0.1, 200);
    double hx, hv, cx, cv;
    unsigned hit, cit;
    assert_ok(fd_moments_stationary_spectral(mo, load));
    assert_ok(fd_moments_variances(mo, 1, &hx, &hv));
    assert_ok(fd_moments_linearization_info(mo, &hit, NULL));
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11));
    assert_ok(fd_moments_variances(mo, 1, &cx, &cv));
    assert_ok(fd_moments_linearization_info(mo, &cit, NULL));
    print_message("# dw 0.005: harmonics vs continuous var x %+.1e, var v %+.1e (%u and %u "
                  "iterations)\n", hx / cx - 1.0, hv / cv - 1.0, hit, cit);
    assert_close(hx, cx, 0.0, 1e-4);
    assert_close(hv, cv, 0.0, 1e-3);
    assert_true(hit <= 20 && cit <= 20);
    fd_moments_free(&mo);
    fd_forcing_free(&load);
}

/* The three storeys of tests/cli/three-storey.model, springpots of
 * coefficient c, a dashpot cd, cubic springs e3 (or linear springs of the
 * given k_eq when keq is not NULL), drifts d2, d3 observed: every spring's
 * deformation is x_a, d2 or d3. */
static fd_system *storeys(double c, double cd, double e3, const double *keq)
{
    static const double k[3] = {3.0, 2.0, 1.0}, alpha[3] = {0.4, 0.4, 0.7};
    static const double mass[3] = {1.0, 1.5, 0.8};
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 3, NULL));
    for (size_t i = 0; i < 3; ++i) {
        const size_t b = i ? i - 1 : FD_GROUND;
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_gl(&op, alpha[i], NULL));
        assert_ok(fd_system_set_mass(s, i, mass[i]));
        assert_ok(fd_system_add_spring(s, i, b, keq ? keq[i] : k[i], keq ? 0.0 : e3));
        assert_ok(fd_system_add_springpot(s, i, b, c, op));
        fd_frac_free(&op);
    }
    assert_ok(fd_system_add_dashpot(s, 2, 1, cd));
    assert_ok(fd_system_add_load(s, 2, 1.0));
    assert_ok(fd_system_add_observed(s, 1, 0));
    assert_ok(fd_system_add_observed(s, 2, 1));
    return s;
}

/* var of each spring's deformation from a computed calculator. */
static void spring_variances(const fd_moments *mo, double *vd, double *vx, double *vv)
{
    double vo[2];
    assert_ok(fd_moments_variances(mo, 3, vx, vv));
    assert_ok(fd_moments_observed_variances(mo, 2, vo));
    vd[0] = vx[0];
    vd[1] = vo[0];
    vd[2] = vo[1];
}

static void several_springs_reach_their_fixed_point(void **state)
{
    (void)state;
    /* Springpots of c = 0.02 and a dashpot of 0.01 (lighter than the
     * file's 0.8 / 0.6 / 0.5 and 0.1), e3 = 0.1 on every storey, the
     * paper's load: three unknowns. Before: FD_ENOCONVERGE after 1000
     * iterations. Measured: 36 passes, and the linear system at the k_eq
     * of the result gives its variances back to 3e-12. Bounds 100 passes,
     * 1e-8 (as above, (1 + |g'|) tol with a steeper g). Then the file's
     * damping on dw = 0.005 (M = 20000) against the continuous integral:
     * measured var x -2.5e-4, -3.0e-4, -5.3e-4 (first order in dw, as
     * above), bound 1e-3. */
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 500, 1, 0, NULL));
    fd_system *s = storeys(0.02, 0.01, 0.1, NULL);
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-10, 1000));
    assert_ok(fd_moments_stationary_spectral(mo, load));
    double vd[3], vx[3], vv[3], keq[3], ld[3], lx[3], lv[3], residual;
    unsigned it;
    spring_variances(mo, vd, vx, vv);
    assert_ok(fd_moments_linearization_info(mo, &it, &residual));
    static const double k[3] = {3.0, 2.0, 1.0};
    for (int i = 0; i < 3; ++i)
        keq[i] = k[i] + 3.0 * 0.1 * vd[i];
    fd_system *lin = storeys(0.02, 0.01, 0.0, keq);
    fd_moments *lmo = NULL;
    assert_ok(fd_moments_create(&lmo, lin, NULL));
    assert_ok(fd_moments_stationary_spectral(lmo, load));
    spring_variances(lmo, ld, lx, lv);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        worst = fmax(worst, fabs(ld[i] / vd[i] - 1.0));
        worst = fmax(worst, fabs(lx[i] / vx[i] - 1.0));
        worst = fmax(worst, fabs(lv[i] / vv[i] - 1.0));
    }
    print_message("# three storeys, c 0.02: %u passes (residual %.1e); the linear system at "
                  "its k_eq: %.1e\n", it, residual, worst);
    assert_true(it <= 100 && residual <= 1e-10);
    assert_true(worst <= 1e-8);
    fd_moments_free(&lmo);
    fd_system_free(&lin);
    fd_moments_free(&mo);
    fd_system_free(&s);
    fd_forcing_free(&load);

    const double S0 = 1.0 / (2.0 * PI), S = 2.0 * S0;
    assert_ok(fd_forcing_create_spectral(&load, S0, 0.005, 20000, 1, 0, NULL));
    s = storeys(0.6, 0.1, 0.1, NULL);
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-10, 200));
    double hx[3], cx[3];
    assert_ok(fd_moments_stationary_spectral(mo, load));
    spring_variances(mo, vd, hx, vv);
    assert_ok(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-11));
    spring_variances(mo, vd, cx, vv);
    print_message("# three storeys, dw 0.005: harmonics vs continuous var x %+.1e %+.1e %+.1e\n",
                  hx[0] / cx[0] - 1.0, hx[1] / cx[1] - 1.0, hx[2] / cx[2] - 1.0);
    for (int i = 0; i < 3; ++i)
        assert_close(hx[i], cx[i], 0.0, 1e-3);
    fd_moments_free(&mo);
    fd_system_free(&s);
    fd_forcing_free(&load);
}

static void an_overflowing_k_eq_is_named(void **state)
{
    (void)state;
    /* e3 = 1e308: k + 3 e3 E[d^2] is beyond a double at the first pass.
     * Before: FD_EDOMAIN, "the system is singular at omega = 0.05" (the
     * solve saw k = inf); now FD_ENOTFINITE naming the spring and k_eq,
     * from every path. */
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.0, 1e308));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.1));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    assert_ok(fd_moments_set_linearization(mo, 1e-10, 200));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.05, 500, 1, 0, NULL));
    const double S = 1.0 / PI;
    const char *want = "element 0 (a cubic spring): its equivalent stiffness k + 3 e3 E[d^2] = "
                       "1 + 3 (1e+308) (";
    assert_status(fd_moments_stationary_spectral(mo, load), FD_ENOTFINITE);
    assert_non_null(strstr(fd_last_error_message(), want));
    assert_non_null(strstr(fd_last_error_message(), ") overflows a double"));
    assert_status(fd_moments_variances(mo, 1, NULL, NULL), FD_ESTATE);
    assert_status(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-10), FD_ENOTFINITE);
    assert_non_null(strstr(fd_last_error_message(), want));
    assert_status(fd_moments_stationary_lyapunov(mo, 0.1), FD_ENOTFINITE);
    assert_non_null(strstr(fd_last_error_message(), want));
    fd_forcing_free(&load);
    fd_moments_free(&mo);
    fd_system_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_rippling_harmonic_sum_reaches_its_fixed_point),
        cmocka_unit_test(fine_harmonics_approach_the_continuous_fixed_point),
        cmocka_unit_test(several_springs_reach_their_fixed_point),
        cmocka_unit_test(an_overflowing_k_eq_is_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
