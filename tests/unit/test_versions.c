/* SPDX-License-Identifier: MIT */
/* RK4's stability limit (FD_EUNSTABLE, since 1.1) and the 1.0 behaviour the
 * library keeps for programs linked against 1.0: fd_rk4_step@FRACDAMP_1.0
 * takes any step, fd_driver_set_method@FRACDAMP_1.0 answers FD_EDOMAIN
 * (lib/core/symver.h). The old versions are looked up as the dynamic linker
 * binds an old program, with dlvsym. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <string.h>

#include "fd_test.h"

typedef fd_status (*rk4_step_fn)(fd_rk4 *, double, double, double *);
typedef fd_status (*set_method_fn)(fd_driver *, fd_method);

/* A Duffing oscillator on a classic log bank (its fastest state limits
 * RK4) and its RK4 stepper; r_max: that state's decay rate. */
typedef struct bank_case {
    fd_frac *op;
    fd_duffing *model;
    fd_rk4 *rk;
    double r_max;
} bank_case;

static void bank_case_make(bank_case *c)
{
    memset(c, 0, sizeof *c);
    assert_ok(fd_frac_create_maxwell_log(&c->op, 0.5, 24, 1e-3, 30.0, NULL));
    size_t n = 0;
    assert_ok(fd_frac_states(c->op, &n));
    double rate[24];
    assert_true(n == 24);
    assert_ok(fd_frac_maxwell_coefficients(c->op, n, rate, NULL));
    for (size_t j = 0; j < n; ++j)
        c->r_max = fmax(c->r_max, rate[j]);
    assert_ok(fd_duffing_create(&c->model, 0.4, 1.0, 0.0, c->op, NULL));
    assert_ok(fd_rk4_create_duffing(&c->rk, c->model, NULL, NULL));
}

static void bank_case_free(bank_case *c)
{
    fd_rk4_free(&c->rk);
    fd_duffing_free(&c->model);
    fd_frac_free(&c->op);
}

static void rk4_refuses_steps_beyond_its_limit(void **state)
{
    (void)state;
    bank_case c;
    bank_case_make(&c);
    double h_max = 0.0;
    assert_ok(fd_rk4_max_step(c.rk, &h_max));
    /* The same arithmetic as the library's: exact. */
    assert_true(h_max == 2.785 / c.r_max);
    size_t dim = 0;
    assert_ok(fd_rk4_dim(c.rk, &dim));
    double z[26] = {0.1}, before[26];
    assert_true(dim == 26);
    memcpy(before, z, sizeof z);
    assert_status(fd_rk4_step(c.rk, 0.0, 1.01 * h_max, z), FD_EUNSTABLE);
    assert_memory_equal(z, before, sizeof z); /* refused before any stage */
    const char *why = "fd_rk4_step: h = ";
    assert_true(strncmp(fd_last_error_message(), why, strlen(why)) == 0);
    assert_non_null(strstr(fd_last_error_message(), "stability limit"));
    assert_ok(fd_rk4_step(c.rk, 0.0, h_max, z));

    bank_case_free(&c);
}

static void unlimited_where_nothing_limits(void **state)
{
    (void)state;
    fd_rk4 *user = NULL;
    double h_max = 0.0;
    assert_ok(fd_rk4_create(&user, 2, fd_test_unit_oscillator, NULL, NULL));
    assert_ok(fd_rk4_max_step(user, &h_max));
    assert_true(isinf(h_max) && h_max > 0.0);
    fd_rk4_free(&user);

    /* A split bank's states step exactly: no limit either. */
    fd_frac *split = NULL;
    fd_duffing *model = NULL;
    fd_rk4 *rk = NULL;
    assert_ok(fd_frac_create_maxwell_split(&split, 0.5, 0.01, 100.0, 1e-6, NULL));
    assert_ok(fd_duffing_create(&model, 0.4, 1.0, 0.0, split, NULL));
    assert_ok(fd_rk4_create_duffing(&rk, model, NULL, NULL));
    assert_ok(fd_rk4_max_step(rk, &h_max));
    assert_true(isinf(h_max));
    assert_status(fd_rk4_max_step(NULL, &h_max), FD_ENULL);
    assert_status(fd_rk4_max_step(rk, NULL), FD_ENULL);
    fd_rk4_free(&rk);
    fd_duffing_free(&model);
    fd_frac_free(&split);
}

static void programs_linked_against_1_0_keep_its_behaviour(void **state)
{
    (void)state;
    /* POSIX's way from dlvsym's void * to a function pointer (ISO C has none). */
    void *sym[4] = {dlvsym(RTLD_DEFAULT, "fd_rk4_step", "FRACDAMP_1.0"),
                    dlvsym(RTLD_DEFAULT, "fd_rk4_step", "FRACDAMP_1.1"),
                    dlvsym(RTLD_DEFAULT, "fd_driver_set_method", "FRACDAMP_1.0"),
                    dlvsym(RTLD_DEFAULT, "fd_driver_set_method", "FRACDAMP_1.1")};
    for (int i = 0; i < 4; ++i)
        if (!sym[i])
            fail_msg("versioned symbol %d of 4 is missing", i + 1);
    rk4_step_fn step_1_0, step_1_1;
    set_method_fn method_1_0, method_1_1;
    memcpy(&step_1_0, &sym[0], sizeof step_1_0);
    memcpy(&step_1_1, &sym[1], sizeof step_1_1);
    memcpy(&method_1_0, &sym[2], sizeof method_1_0);
    memcpy(&method_1_1, &sym[3], sizeof method_1_1);
    assert_true(sym[0] != sym[1] && sym[2] != sym[3]);

    bank_case c;
    bank_case_make(&c);
    double h_max = 0.0;
    assert_ok(fd_rk4_max_step(c.rk, &h_max));
    double z_old[26] = {0.1}, z_new[26] = {0.1};
    /* 1.0: the step is taken (and amplifies the fastest state, as it did). */
    assert_int_equal(step_1_0(c.rk, 0.0, 1.01 * h_max, z_old), FD_OK);
    assert_true(z_old[0] != 0.1);
    assert_int_equal(step_1_1(c.rk, 0.0, 1.01 * h_max, z_new), FD_EUNSTABLE);
    assert_true(z_new[0] == 0.1);
    /* Within the limit both versions give the same bits. */
    double a[26] = {0.1}, b[26] = {0.1};
    assert_int_equal(step_1_0(c.rk, 0.0, 0.5 * h_max, a), FD_OK);
    assert_int_equal(step_1_1(c.rk, 0.0, 0.5 * h_max, b), FD_OK);
    assert_memory_equal(a, b, sizeof a);

    /* The driver: RK4 beyond its limit. */
    fd_driver *d = NULL;
    const double dt = 2.0 * h_max;
    assert_ok(fd_driver_create(&d, c.model, dt, NULL));
    assert_int_equal(method_1_0(d, FD_METHOD_RK4), FD_EDOMAIN);
    assert_int_equal(method_1_1(d, FD_METHOD_RK4), FD_EUNSTABLE);
    assert_true(strstr(fd_last_error_message(), "RK4 is unstable here") != NULL);
    assert_int_equal(method_1_0(d, FD_METHOD_ETDRK4), FD_OK);
    fd_driver_free(&d);
    bank_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rk4_refuses_steps_beyond_its_limit),
        cmocka_unit_test(unlimited_where_nothing_limits),
        cmocka_unit_test(programs_linked_against_1_0_keep_its_behaviour),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
