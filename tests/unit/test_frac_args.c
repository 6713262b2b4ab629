/* SPDX-License-Identifier: MIT */
/* Every invalid argument of the fd_frac API gets its specific status and
 * leaves outputs and handles untouched. */
#include "fd_test.h"

#define SENTINEL_PTR ((fd_frac *)(uintptr_t)0x1234)
#define SENTINEL 12345.0

static const double nan_ = NAN;
static const double inf_ = INFINITY;

static void create_rejects_bad_alpha(void **state)
{
    (void)state;
    const double bad_domain[] = {0.0, 1.0, -0.5, 1.5};
    const double bad_finite[] = {NAN, INFINITY, -INFINITY};
    const double y[] = {1.0}, dy[] = {0.1};
    const double lo[] = {0.0}, hi[] = {1.0};
    const size_t cnt[] = {10};
    for (size_t i = 0; i < 4; ++i) {
        fd_frac *op = SENTINEL_PTR;
        double a = bad_domain[i];
        assert_status(fd_frac_create_gl(&op, a, NULL), FD_EDOMAIN);
        assert_status(fd_frac_create_maxwell_nodes(&op, a, 1, y, dy, NULL), FD_EDOMAIN);
        assert_status(fd_frac_create_maxwell_segments(&op, a, 1, lo, hi, cnt, NULL), FD_EDOMAIN);
        assert_status(fd_frac_create_maxwell_grid(&op, a, FD_FRAC_GRID_PAPER, NULL), FD_EDOMAIN);
        assert_ptr_equal(op, SENTINEL_PTR);
    }
    for (size_t i = 0; i < 3; ++i) {
        fd_frac *op = SENTINEL_PTR;
        double a = bad_finite[i];
        assert_status(fd_frac_create_gl(&op, a, NULL), FD_ENOTFINITE);
        assert_status(fd_frac_create_maxwell_nodes(&op, a, 1, y, dy, NULL), FD_ENOTFINITE);
        assert_status(fd_frac_create_maxwell_segments(&op, a, 1, lo, hi, cnt, NULL),
                      FD_ENOTFINITE);
        assert_ptr_equal(op, SENTINEL_PTR);
    }
}

static void create_rejects_null(void **state)
{
    (void)state;
    fd_frac *op = SENTINEL_PTR;
    const double y[] = {1.0}, dy[] = {0.1};
    const double lo[] = {0.0}, hi[] = {1.0};
    const size_t cnt[] = {10};
    assert_status(fd_frac_create_gl(NULL, 0.5, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_nodes(NULL, 0.5, 1, y, dy, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 1, NULL, dy, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 1, y, NULL, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_segments(NULL, 0.5, 1, lo, hi, cnt, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, NULL, hi, cnt, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, lo, NULL, cnt, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, lo, hi, NULL, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_grid(NULL, 0.5, FD_FRAC_GRID_PAPER, NULL), FD_ENULL);
    assert_status(fd_frac_clone(NULL, &op), FD_ENULL);
    assert_ptr_equal(op, SENTINEL_PTR);
    fd_frac_free(NULL);
    fd_frac *none = NULL;
    fd_frac_free(&none);
}

static void create_rejects_bad_nodes(void **state)
{
    (void)state;
    fd_frac *op = SENTINEL_PTR;
    const double ok_y[] = {1.0, 2.0}, ok_dy[] = {0.1, 0.1};
    const double zero_y[] = {0.0, 2.0}, neg_dy[] = {0.1, -0.1};
    const double nan_y[] = {1.0, NAN}, inf_dy[] = {INFINITY, 0.1};
    const double huge_y[] = {1.0, 1e200}; /* y^2 overflows */
    const double tiny_y[] = {1.0, 1e-200}; /* y^2 underflows to 0 */
    const double denorm_y[] = {1.0, 5e-324}; /* y^(2a-1) overflows for a = 0.001 */
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 0, ok_y, ok_dy, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, FD_FRAC_MAX_STATES + 1, ok_y, ok_dy,
                                               NULL),
                  FD_ESIZE);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, SIZE_MAX, ok_y, ok_dy, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, zero_y, ok_dy, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, ok_y, neg_dy, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, nan_y, ok_dy, NULL), FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, ok_y, inf_dy, NULL), FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, huge_y, ok_dy, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, tiny_y, ok_dy, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.001, 2, denorm_y, ok_dy, NULL), FD_EDOMAIN);
    assert_ptr_equal(op, SENTINEL_PTR);
}

static void create_rejects_bad_segments(void **state)
{
    (void)state;
    fd_frac *op = SENTINEL_PTR;
    const double lo[] = {0.0, 1.0}, hi[] = {1.0, 2.0};
    const double neg_lo[] = {-1.0}, rev_hi[] = {0.0}, nan_lo[] = {NAN}, inf_hi[] = {INFINITY};
    const size_t cnt[] = {10, 10}, zero[] = {10, 0};
    const size_t wrap[] = {SIZE_MAX, 2}; /* would wrap a naive total */
    const size_t big[] = {FD_FRAC_MAX_STATES, 1};
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 0, lo, hi, cnt, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 2, lo, hi, zero, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 2, lo, hi, wrap, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 2, lo, hi, big, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, neg_lo, hi, cnt, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, lo, rev_hi, cnt, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, nan_lo, hi, cnt, NULL),
                  FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_segments(&op, 0.5, 1, lo, inf_hi, cnt, NULL),
                  FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_grid(&op, 0.5, (fd_frac_grid)0, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_grid(&op, 0.5, (fd_frac_grid)77, NULL), FD_EDOMAIN);
    assert_ptr_equal(op, SENTINEL_PTR);
}

static void queries_reject_null_and_wrong_backend(void **state)
{
    (void)state;
    fd_frac *gl = NULL, *mw = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.4, NULL));
    assert_ok(fd_frac_create_maxwell_grid(&mw, 0.4, FD_FRAC_GRID_PAPER, NULL));
    double d = SENTINEL, buf[300];
    size_t n = 7;
    fd_frac_backend be = (fd_frac_backend)0;
    assert_status(fd_frac_alpha(NULL, &d), FD_ENULL);
    assert_status(fd_frac_alpha(gl, NULL), FD_ENULL);
    assert_status(fd_frac_get_backend(NULL, &be), FD_ENULL);
    assert_status(fd_frac_get_backend(gl, NULL), FD_ENULL);
    assert_status(fd_frac_states(NULL, &n), FD_ENULL);
    assert_status(fd_frac_states(mw, NULL), FD_ENULL);
    assert_true(n == 7 && d == SENTINEL && be == (fd_frac_backend)0);

    buf[0] = SENTINEL;
    assert_status(fd_frac_maxwell_nodes(gl, 300, buf, buf), FD_EBACKEND);
    assert_status(fd_frac_maxwell_coefficients(gl, 300, buf, NULL), FD_EBACKEND);
    assert_status(fd_frac_maxwell_derivs(gl, buf, 1.0, buf), FD_EBACKEND);
    assert_status(fd_frac_maxwell_eval(gl, buf, &d), FD_EBACKEND);
    assert_status(fd_frac_maxwell_response(gl, 1.0, &d, &d), FD_EBACKEND);
    assert_status(fd_frac_gl_coefficients(mw, 3, buf), FD_EBACKEND);
    assert_status(fd_frac_maxwell_nodes(mw, 300, NULL, NULL), FD_ENULL);
    assert_status(fd_frac_maxwell_nodes(mw, 299, buf, NULL), FD_ESIZE);
    assert_status(fd_frac_maxwell_coefficients(mw, 301, NULL, buf), FD_ESIZE);
    assert_status(fd_frac_maxwell_derivs(mw, NULL, 1.0, buf), FD_ENULL);
    assert_status(fd_frac_maxwell_derivs(mw, buf, NAN, buf), FD_ENOTFINITE);
    assert_status(fd_frac_maxwell_eval(mw, buf, NULL), FD_ENULL);
    assert_status(fd_frac_maxwell_response(mw, NAN, &d, &d), FD_ENOTFINITE);
    assert_status(fd_frac_maxwell_response(mw, -1.0, &d, &d), FD_EDOMAIN);
    assert_status(fd_frac_maxwell_response(mw, 1.0, NULL, &d), FD_ENULL);
    assert_status(fd_frac_gl_coefficients(gl, 0, buf), FD_ESIZE);
    assert_status(fd_frac_gl_coefficients(gl, 3, NULL), FD_ENULL);
    assert_true(d == SENTINEL && buf[0] == SENTINEL);
    fd_frac_free(&gl);
    fd_frac_free(&mw);
}

static void stream_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *ops[2];
    assert_ok(fd_frac_create_gl(&ops[0], 0.4, NULL));
    assert_ok(fd_frac_create_maxwell_grid(&ops[1], 0.4, FD_FRAC_GRID_PAPER, NULL));
    for (int k = 0; k < 2; ++k) {
        fd_frac *op = ops[k];
        double d = SENTINEL;
        size_t n = 99;
        assert_status(fd_frac_stream_push(op, 1.0, &d), FD_ESTATE);
        assert_status(fd_frac_stream_length(op, &n), FD_ESTATE);
        assert_status(fd_frac_stream_begin(NULL, 0.1, 0.0), FD_ENULL);
        assert_status(fd_frac_stream_begin(op, 0.0, 0.0), FD_EDOMAIN);
        assert_status(fd_frac_stream_begin(op, -0.1, 0.0), FD_EDOMAIN);
        assert_status(fd_frac_stream_begin(op, nan_, 0.0), FD_ENOTFINITE);
        assert_status(fd_frac_stream_begin(op, inf_, 0.0), FD_ENOTFINITE);
        assert_status(fd_frac_stream_begin(op, 0.1, nan_), FD_ENOTFINITE);
        assert_status(fd_frac_stream_length(op, &n), FD_ESTATE); /* still no stream */
        assert_ok(fd_frac_stream_begin(op, 0.1, 0.0));
        assert_ok(fd_frac_stream_push(op, 0.1, &d));
        const double good = d;
        assert_status(fd_frac_stream_push(NULL, 0.2, &d), FD_ENULL);
        assert_status(fd_frac_stream_push(op, 0.2, NULL), FD_ENULL);
        assert_status(fd_frac_stream_push(op, nan_, &d), FD_ENOTFINITE);
        assert_status(fd_frac_stream_push(op, -inf_, &d), FD_ENOTFINITE);
        assert_status(fd_frac_stream_length(NULL, &n), FD_ENULL);
        assert_status(fd_frac_stream_length(op, NULL), FD_ENULL);
        assert_ok(fd_frac_stream_length(op, &n));
        assert_int_equal(n, 2); /* the rejected pushes changed nothing */
        assert_true(d == good);
        fd_frac_free(&ops[k]);
    }
}

static void apply_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.4, NULL));
    double x[4] = {0.0, 1.0, 2.0, 3.0}, d[4] = {SENTINEL, SENTINEL, SENTINEL, SENTINEL};
    assert_status(fd_frac_apply(NULL, 0.1, 4, x, d), FD_ENULL);
    assert_status(fd_frac_apply(op, 0.1, 4, NULL, d), FD_ENULL);
    assert_status(fd_frac_apply(op, 0.1, 4, x, NULL), FD_ENULL);
    assert_status(fd_frac_apply(op, 0.1, 0, x, d), FD_ESIZE);
    assert_status(fd_frac_apply(op, 0.1, SIZE_MAX, x, d), FD_ESIZE);
    assert_status(fd_frac_apply(op, 0.0, 4, x, d), FD_EDOMAIN);
    assert_status(fd_frac_apply(op, nan_, 4, x, d), FD_ENOTFINITE);
    x[2] = nan_;
    assert_status(fd_frac_apply(op, 0.1, 4, x, d), FD_ENOTFINITE);
    for (int i = 0; i < 4; ++i)
        assert_true(d[i] == SENTINEL);
    fd_frac_free(&op);
}

static void log_bank_and_tails_reject_bad_input(void **state)
{
    (void)state;
    fd_frac *op = SENTINEL_PTR;
    assert_status(fd_frac_create_maxwell_log(NULL, 0.5, 8, 1e-3, 10, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_log(&op, 1.0, 8, 1e-3, 10, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, 1, 1e-3, 10, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, SIZE_MAX, 1e-3, 10, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, 8, 0.0, 10, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, 8, 10, 10, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, 8, NAN, 10, NULL), FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, 8, 1e-3, INFINITY, NULL), FD_ENOTFINITE);
    assert_ptr_equal(op, SENTINEL_PTR);
    fd_frac *mw = NULL, *gl = NULL;
    assert_ok(fd_frac_create_maxwell_log(&mw, 0.5, 8, 1e-3, 10, NULL));
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    double ke = SENTINEL, kv = SENTINEL;
    assert_status(fd_frac_maxwell_set_tails(NULL, 0, 0), FD_ENULL);
    assert_status(fd_frac_maxwell_set_tails(gl, 0, 0), FD_EBACKEND);
    assert_status(fd_frac_maxwell_set_tails(mw, -1, 0), FD_EDOMAIN);
    assert_status(fd_frac_maxwell_set_tails(mw, 0, -1), FD_EDOMAIN);
    assert_status(fd_frac_maxwell_set_tails(mw, 5, 5), FD_EDOMAIN);
    assert_status(fd_frac_maxwell_set_tails(mw, NAN, 5), FD_ENOTFINITE);
    assert_status(fd_frac_maxwell_set_tails(mw, 0, INFINITY), FD_ENOTFINITE);
    assert_status(fd_frac_maxwell_tails(gl, &ke, &kv), FD_EBACKEND);
    assert_status(fd_frac_maxwell_tails(mw, NULL, &kv), FD_ENULL);
    assert_true(ke == SENTINEL && kv == SENTINEL);
    assert_ok(fd_frac_maxwell_set_tails(mw, 0, 7)); /* viscous tail alone */
    assert_ok(fd_frac_maxwell_tails(mw, &ke, &kv));
    assert_true(ke == 0.0 && kv > 0.0);
    fd_frac_free(&mw);
    fd_frac_free(&gl);
}

/* The text of fd_last_error_message() for representative failures: the
 * public function called (a builder that calls another names itself), the
 * argument, its value and the rule. */
static void error_messages_name_call_argument_and_rule(void **state)
{
    (void)state;
    fd_frac *op = NULL, *gl = NULL, *mw = NULL;
    const double y[] = {1.0, -2.0}, dy[] = {0.1, 0.1};
    assert_status(fd_frac_create_gl(&op, NAN, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_frac_create_gl: alpha is NaN or infinite (nan)");
    assert_status(fd_frac_create_maxwell_nodes(&op, 0.5, 2, y, dy, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_frac_create_maxwell_nodes: y[1] = -2 must be > 0");
    assert_status(fd_frac_create_maxwell_grid(&op, 1.5, FD_FRAC_GRID_PAPER, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_create_maxwell_grid: alpha = 1.5 outside (0, 1)");
    assert_status(fd_frac_create_maxwell_grid(&op, 0.5, (fd_frac_grid)7, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_create_maxwell_grid: grid = 7 is not a known fd_frac_grid");
    assert_status(fd_frac_create_maxwell_log(&op, 0.5, 10, 1.0, 0.5, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_create_maxwell_log: y_max = 0.5 must be > y_min = 1");
    assert_status(fd_frac_clone(NULL, &op), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_frac_clone: src is NULL");

    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    assert_ok(fd_frac_create_maxwell_log(&mw, 0.5, 10, 0.1, 10.0, NULL));
    double dax = 0.0, r[10];
    assert_status(fd_frac_stream_push(gl, 1.0, &dax), FD_ESTATE);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_stream_push: no stream begun: call fd_frac_stream_begin first");
    assert_status(fd_frac_stream_begin(gl, -0.01, 0.0), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_frac_stream_begin: dt = -0.01 must be > 0");
    assert_status(fd_frac_maxwell_tails(gl, &dax, &dax), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_maxwell_tails: not a Maxwell-bank operator (backend is GL)");
    assert_status(fd_frac_maxwell_coefficients(mw, 9, r, r), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_maxwell_coefficients: n = 9 does not match the bank's 10 states");
    assert_status(fd_frac_maxwell_nodes(mw, 10, NULL, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_frac_maxwell_nodes: y and dy are both NULL");
    const double x[] = {0.0, 1.0, INFINITY};
    assert_status(fd_frac_apply(mw, 0.01, 3, x, r), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_frac_apply: x[2] is NaN or infinite (inf)");
    fd_frac_free(&mw);
    fd_frac_free(&gl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(create_rejects_bad_alpha),
        cmocka_unit_test(create_rejects_null),
        cmocka_unit_test(create_rejects_bad_nodes),
        cmocka_unit_test(create_rejects_bad_segments),
        cmocka_unit_test(queries_reject_null_and_wrong_backend),
        cmocka_unit_test(stream_rejects_bad_input),
        cmocka_unit_test(apply_rejects_bad_input),
        cmocka_unit_test(log_bank_and_tails_reject_bad_input),
        cmocka_unit_test(error_messages_name_call_argument_and_rule),
    };
    return cmocka_run_group_tests_name("frac_args", tests, NULL, NULL);
}
