/* SPDX-License-Identifier: MIT */
/* fd_moments never reports a variance that is not finite as a result
 * (issue 26, finding 7): an infinite integral, one beyond the range of a
 * double, or a covariance from rest that stopped being finite is
 * FD_EDIVERGED, naming the quantity; the values reached stay readable so
 * that the caller can see which diverged, and fd_moments_transient never
 * passes such a row on. */
#include "fd_test.h"

static double white_psd(double w, void *user)
{
    (void)w;
    return *(const double *)user;
}

/* d1 held only by a springpot of alpha 1/2 to d0, which a spring and a
 * dashpot hold: |X_1|^2 ~ 1 / (c^2 w) at w -> 0, var x of d1 infinite. */
static fd_system *springpot_held(void)
{
    fd_system *s = NULL;
    fd_frac *op = NULL;
    assert_ok(fd_system_create(&s, 2, NULL));
    assert_ok(fd_frac_create_gl(&op, 0.5, NULL));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.0, 0.0));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.1));
    assert_ok(fd_system_add_springpot(s, 1, 0, 0.5, op));
    assert_ok(fd_system_add_load(s, 1, 1.0));
    fd_frac_free(&op);
    return s;
}

static void an_infinite_integral_is_diverged(void **state)
{
    (void)state;
    fd_system *s = springpot_held();
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    const double S = 1.0 / (2.0 * 3.14159265358979323846);
    assert_status(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-10), FD_EDIVERGED);
    const char *msg = fd_last_error_message();
    assert_non_null(strstr(msg, "fd_moments_stationary_psd: var x of dof 1 is not finite"));
    assert_non_null(strstr(msg, "near 0"));
    double vx[2], vv[2];
    assert_ok(fd_moments_variances(mo, 2, vx, vv)); /* the values reached */
    assert_false(isfinite(vx[1]));
    /* Over harmonics (w_k >= dw > 0) the same model is finite. */
    fd_forcing *sp = NULL;
    assert_ok(fd_forcing_create_spectral(&sp, 0.1, 0.05, 500, 0, 0, NULL));
    assert_ok(fd_moments_stationary_spectral(mo, sp));
    assert_ok(fd_moments_variances(mo, 2, vx, vv));
    for (int i = 0; i < 2; ++i)
        assert_true(isfinite(vx[i]) && isfinite(vv[i]));
    fd_forcing_free(&sp);
    fd_moments_free(&mo);
    fd_system_free(&s);
}

static void a_variance_beyond_a_double_is_diverged(void **state)
{
    (void)state;
    /* A mass of 2.3e-308 on a springpot alone: var v ~ (c / m)^(2.4 / 1.7). */
    fd_system *s = NULL;
    fd_frac *op = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_set_mass(s, 0, 2.3e-308));
    assert_ok(fd_frac_create_gl(&op, 0.3, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.5, op));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_frac_free(&op);
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    const double S = 1.0;
    assert_status(fd_moments_stationary_psd(mo, white_psd, (void *)&S, 1e-10), FD_EDIVERGED);
    assert_non_null(strstr(fd_last_error_message(), "of dof 0 is not finite"));
    fd_moments_free(&mo);
    fd_system_free(&s);
}

typedef struct rows_seen {
    size_t rows, bad;
} rows_seen;

static int count_rows(double t, const double *vx, const double *vv, const double *vo, void *user)
{
    (void)t;
    (void)vo;
    rows_seen *seen = user;
    ++seen->rows;
    seen->bad += !isfinite(vx[0]) || !isfinite(vv[0]);
    return 0;
}

static void a_covariance_from_rest_that_stops_being_finite_is_diverged(void **state)
{
    (void)state;
    /* Stiff: k 1e12 on a mass of 1e-6, a springpot and a dashpot of 1e-3
     * (the CLI's 'paper' bank): not finite from the first step of 1e-3. */
    fd_system *s = NULL;
    fd_frac *op = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_set_mass(s, 0, 1e-6));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1e12, 0.0));
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 1e-3, op));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 1e-3));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_frac_free(&op);
    fd_moments *mo = NULL;
    assert_ok(fd_moments_create(&mo, s, NULL));
    rows_seen seen = {0, 0};
    assert_status(fd_moments_transient(mo, 1.0 / (2.0 * 3.14159265358979323846), NULL, NULL,
                                       1e-3, 5, count_rows, &seen),
                  FD_EDIVERGED);
    assert_non_null(strstr(fd_last_error_message(), "var x of dof 0 at t = 0.001 is not finite"));
    assert_int_equal(seen.bad, 0);  /* never passed on */
    assert_int_equal(seen.rows, 1); /* t = 0 only */
    double vx, vv;
    assert_ok(fd_moments_variances(mo, 1, &vx, &vv)); /* the row that was not */
    assert_false(isfinite(vx) && isfinite(vv));
    fd_moments_free(&mo);
    fd_system_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(an_infinite_integral_is_diverged),
        cmocka_unit_test(a_variance_beyond_a_double_is_diverged),
        cmocka_unit_test(a_covariance_from_rest_that_stops_being_finite_is_diverged),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
