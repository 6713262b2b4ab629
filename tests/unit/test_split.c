/* SPDX-License-Identifier: MIT */
/* The split Maxwell bank (fd_frac_create_maxwell_split): its arguments and
 * state layout, the L1-2 order of its stream, its frequency response, and
 * the response of the linear oscillator against the exact solution
 * (examples/linear_reference.h): order 3 - a in dt, statistics within 2e-6.
 * --quick (sanitizer builds) runs the orders at one alpha. */
#include <string.h>

#include "fd_test.h"
#include "linear_reference.h"

#define PI 3.14159265358979323846

static int quick;

static void split_bank_arguments_and_queries(void **state)
{
    (void)state;
    fd_frac *op = NULL, *tail = NULL, *copy = NULL, *gl = NULL;
    assert_status(fd_frac_create_maxwell_split(NULL, 0.5, 0.002, 50.0, 1e-8, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_split(&op, NAN, 0.002, 50.0, 1e-8, NULL),
                  FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_split(&op, 0.5, 0.002, INFINITY, 1e-8, NULL),
                  FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_split(&op, 0.99, 0.002, 50.0, 1e-8, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_split(&op, 0.5, -1.0, 50.0, 1e-8, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_split(&op, 0.5, 0.002, 0.001, 1e-8, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_split(&op, 0.5, 0.002, 50.0, 1e-11, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_split(&op, 0.5, 1e-9, 10.0, 1e-6, NULL), FD_ESIZE);
    assert_null(op);

    /* The same fitted states as the compact bank, without its viscous tail. */
    assert_ok(fd_frac_create_maxwell_split(&op, 0.4, 0.002, 50.0, 1e-8, NULL));
    assert_ok(fd_frac_create_maxwell_compact(&tail, 0.4, 0.002, 50.0, 1e-8, NULL));
    size_t n = 0, n_tail = 0;
    assert_ok(fd_frac_states(op, &n));
    assert_ok(fd_frac_states(tail, &n_tail));
    assert_int_equal(n, n_tail);
    double r[64], w[64], r_tail[64], w_tail[64], ke, kv;
    assert_ok(fd_frac_maxwell_coefficients(op, n, r, w));
    assert_ok(fd_frac_maxwell_coefficients(tail, n, r_tail, w_tail));
    assert_memory_equal(r, r_tail, n * sizeof(double));
    assert_memory_equal(w, w_tail, n * sizeof(double));
    assert_ok(fd_frac_maxwell_tails(op, &ke, &kv));
    assert_true(ke == 0.0 && kv == 0.0);
    assert_ok(fd_frac_maxwell_tails(tail, &ke, &kv));
    assert_true(kv > 0.0);

    double lag = -1.0;
    assert_ok(fd_frac_maxwell_split_lag(op, &lag));
    assert_true(lag == 0.002);
    assert_ok(fd_frac_maxwell_split_lag(tail, &lag));
    assert_true(lag == 0.0);
    assert_status(fd_frac_maxwell_split_lag(NULL, &lag), FD_ENULL);
    assert_status(fd_frac_maxwell_split_lag(op, NULL), FD_ENULL);
    assert_ok(fd_frac_create_gl(&gl, 0.4, NULL));
    assert_status(fd_frac_maxwell_split_lag(gl, &lag), FD_EBACKEND);
    assert_ok(fd_frac_clone(op, &copy));
    assert_ok(fd_frac_maxwell_split_lag(copy, &lag));
    assert_true(lag == 0.002);

    /* Its short lags are exact: a viscous tail is refused, the elastic one
     * is not. */
    assert_status(fd_frac_maxwell_set_tails(op, 0.0, 30.0), FD_EDOMAIN);
    assert_ok(fd_frac_maxwell_set_tails(copy, 1e-4, 0.0));

    /* A step below the lag is refused by every user of the history. */
    double dax;
    assert_status(fd_frac_stream_begin(op, 0.001, 0.0), FD_EDOMAIN);
    assert_status(fd_frac_apply(op, 0.001, 1, &dax, &dax), FD_EDOMAIN);
    assert_ok(fd_frac_stream_begin(op, 0.004, 0.0));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    size_t dim = 0;
    assert_ok(fd_duffing_state_size(m, &dim));
    assert_int_equal(dim, 2 + n + 4); /* + the previous step's quadratic and length */
    fd_driver *d = NULL;
    assert_status(fd_driver_create(&d, m, 0.001, NULL), FD_EDOMAIN);
    fd_rk4 *rk = NULL;
    assert_ok(fd_rk4_create_duffing(&rk, m, NULL, NULL));
    double z[80] = {0};
    z[0] = 1.0;
    assert_status(fd_rk4_step(rk, 0.0, 0.001, z), FD_EDOMAIN);
    assert_ok(fd_rk4_step(rk, 0.0, 0.002, z));
    assert_true(z[2 + n + 3] == 0.002); /* the step just taken, for the next */
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 1.0, op));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 1.0, tail));
    assert_ok(fd_system_state_size(s, &dim));
    assert_int_equal(dim, 2 + (n + 4) + n);

    fd_system_free(&s);
    fd_rk4_free(&rk);
    fd_duffing_free(&m);
    fd_frac_free(&gl);
    fd_frac_free(&copy);
    fd_frac_free(&tail);
    fd_frac_free(&op);
}

/* max |D^a x - exact| over t in [0.5, 1] for x = t^3 sampled at step dt. */
static double cube_error(const fd_frac *op, double a, double dt, int bulk)
{
    const size_t n = (size_t)llround(1.0 / dt) + 1;
    double *x = malloc(n * sizeof *x), *dax = malloc(n * sizeof *dax);
    assert_non_null(x);
    assert_non_null(dax);
    for (size_t i = 0; i < n; ++i)
        x[i] = pow((double)i * dt, 3.0);
    if (bulk) {
        assert_ok(fd_frac_apply(op, dt, n, x, dax));
    } else {
        fd_frac *s = NULL;
        assert_ok(fd_frac_clone(op, &s));
        assert_ok(fd_frac_stream_begin(s, dt, x[0]));
        dax[0] = 0.0;
        for (size_t i = 1; i < n; ++i)
            assert_ok(fd_frac_stream_push(s, x[i], &dax[i]));
        fd_frac_free(&s);
    }
    double worst = 0.0;
    for (size_t i = (n - 1) / 2; i < n; ++i) {
        const double t = (double)i * dt;
        worst = fmax(worst, fabs(dax[i] - 6.0 * pow(t, 3.0 - a) / tgamma(4.0 - a)));
    }
    free(x);
    free(dax);
    return worst;
}

static void split_stream_converges_at_order_3_minus_a(void **state)
{
    (void)state;
    /* The L1-2 scheme: x' from the parabola through the last three
     * samples, exact product integration over the last step, the history in
     * the bank (fitted to 1e-10 on [dt_min, 2]). Expected order 3 - a;
     * measured 2.7x / 2.4x / 2.1x for a = 0.3 / 0.6 / 0.9 between dt = 0.01
     * and 0.0025 (printed). Bound 3 - a - 0.35. Stream and bulk give the
     * same bits. */
    const double as[] = {0.3, 0.6, 0.9};
    for (int ia = 0; ia < 3; ++ia) {
        const double a = as[ia];
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_split(&op, a, 0.0025, 2.0, 1e-10, NULL));
        const double e1 = cube_error(op, a, 0.01, 0), e2 = cube_error(op, a, 0.0025, 0);
        assert_true(e2 == cube_error(op, a, 0.0025, 1));
        const double order = log(e1 / e2) / log(4.0);
        print_message("# a = %.1f: D^a t^3 error %.2e (dt 0.01), %.2e (dt 0.0025), order %.2f\n",
                      a, e1, e2, order);
        assert_true(order > 3.0 - a - 0.35);
        fd_frac_free(&op);
    }
}

static void split_response_tends_to_the_exact_one(void **state)
{
    (void)state;
    /* The continuous model (exact kernel below the lag, the bank beyond):
     * |G(w) / (iw)^a - 1| over the paper's band [0.05, 25] falls with the
     * fit tolerance: measured 8.9e-7 / 9.7e-9 (a = 0.3, tol 1e-6 / 1e-8)
     * and 8.9e-8 / 1.6e-9 (a = 0.6), where the 1.1.0 compact bank stalls
     * at 2e-5 .. 5e-4 (docs/accuracy.md). Bound: 3 tol. The
     * local integral switches from its series to a contour integral at
     * w lag = 8: both sides agree there to 1e-12. */
    const double as[] = {0.3, 0.6}, tols[] = {1e-6, 1e-8};
    for (int ia = 0; ia < 2; ++ia)
        for (int it = 0; it < 2; ++it) {
            const double a = as[ia];
            fd_frac *op = NULL;
            assert_ok(fd_frac_create_maxwell_split(&op, a, 0.002, 200.0, tols[it], NULL));
            double worst = 0.0;
            for (int i = 0; i < 400; ++i) {
                const double w = 0.05 * pow(25.0 / 0.05, i / 399.0);
                double re, im;
                assert_ok(fd_frac_maxwell_response(op, w, &re, &im));
                const double mag = pow(w, a), phi = a * PI / 2.0;
                worst = fmax(worst, hypot(re - mag * cos(phi), im - mag * sin(phi)) / mag);
            }
            print_message("# a = %.1f, tol %.0e: band error %.2e\n", a, tols[it], worst);
            assert_true(worst < 3.0 * tols[it]);
            double re1, im1, re2, im2;
            assert_ok(fd_frac_maxwell_response(op, 8.0 / 0.002 * (1.0 - 1e-12), &re1, &im1));
            assert_ok(fd_frac_maxwell_response(op, 8.0 / 0.002 * (1.0 + 1e-12), &re2, &im2));
            assert_close(re2, re1, 0.0, 1e-11);
            assert_close(im2, im1, 0.0, 1e-11);
            fd_frac_free(&op);
        }
}

/* ---- The linear oscillator against its exact solution ---- */

#define T_END 50.0
#define ROW 0.02 /* compare every 0.02 s */

typedef struct trace {
    double *x;
    size_t every, k, n;
} trace;

static int keep_rows(double t, double x, double v, void *user)
{
    (void)t;
    (void)v;
    trace *tr = user;
    if (tr->k % tr->every == 0 && tr->k / tr->every < tr->n)
        tr->x[tr->k / tr->every] = x;
    tr->k++;
    return 0;
}

/* max |x - x_ref| / rms(x_ref) over [0, T_END] of x'' + D^a x + x =
 * cos(1.2 t) from rest, split bank at tolerance tol, step dt. */
static double linear_error(double a, double dt, double tol, const double *ref, size_t rows)
{
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_split(&op, a, dt, T_END, tol, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_harmonic(&load, 1.0, 1.2, NULL));
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, m, dt, NULL));
    trace tr = {calloc(rows, sizeof(double)), (size_t)llround(ROW / dt), 0, rows};
    assert_non_null(tr.x);
    assert_ok(fd_driver_set_output(d, 1, keep_rows, &tr));
    assert_ok(fd_driver_run(d, load, T_END));
    double worst = 0.0, sq = 0.0;
    for (size_t i = 0; i < rows; ++i) {
        worst = fmax(worst, fabs(tr.x[i] - ref[i]));
        sq += ref[i] * ref[i];
    }
    free(tr.x);
    fd_driver_free(&d);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
    fd_frac_free(&op);
    return worst / sqrt(sq / (double)rows);
}

static void split_bank_converges_to_the_exact_linear_response(void **state)
{
    (void)state;
    /* Issue 14's "done when": order >= 1.8 between dt = 0.002 and 0.0005,
     * and <= 1e-6 at dt = 0.0005 with compact:1e-8. The order is measured
     * with the fit at 1e-10, so that the kernel's floor (~2.5 tol) stays
     * below the time error; expected 3 - a (docs/accuracy.md), measured
     * 2.73 / 2.50 / 2.41 for a = 0.3 / 0.5 / 0.6. Bound 2.2, well above
     * the 1.8 and below the measured by the order's spread. At
     * 1e-8 and dt = 0.0005 measured 2.5e-8 / 2.8e-9 / 2.3e-9: bound 1e-7.
     * The reference is exact to ~1e-15 (it gives x(0) = x'(0) = 0 to
     * 2e-16). */
    const double as[] = {0.3, 0.5, 0.6};
    const size_t rows = (size_t)llround(T_END / ROW) + 1;
    double *ref = malloc(rows * sizeof *ref);
    assert_non_null(ref);
    for (int ia = quick ? 1 : 0; ia < (quick ? 2 : 3); ++ia) {
        linear_reference lr = {.a = as[ia], .c = 1.0, .w0 = 1.0, .F = 1.0, .W = 1.2};
        assert_true(linear_reference_init(&lr));
        assert_close(linear_reference_eval(&lr, 0.0, 0), 0.0, 1e-14, 0.0);
        assert_close(linear_reference_eval(&lr, 0.0, 1), 0.0, 1e-14, 0.0);
        for (size_t i = 0; i < rows; ++i)
            ref[i] = linear_reference_eval(&lr, ROW * (double)i, 0);
        const double coarse = linear_error(as[ia], 0.002, 1e-10, ref, rows);
        const double fine = linear_error(as[ia], 0.0005, 1e-10, ref, rows);
        const double order = log(coarse / fine) / log(4.0);
        const double at_1e8 = linear_error(as[ia], 0.0005, 1e-8, ref, rows);
        print_message("# a = %.1f: %.2e (dt 0.002), %.2e (dt 0.0005), order %.2f; "
                      "compact:1e-8 at dt 0.0005: %.2e\n",
                      as[ia], coarse, fine, order, at_1e8);
        assert_true(order >= 2.2);
        assert_true(at_1e8 <= 1e-7);
    }
    free(ref);
}

static void split_harmonic_amplitude_is_within_2e_6(void **state)
{
    (void)state;
    /* Issue 14: the harmonic steady-state amplitude at dt = 0.002 with
     * compact:1e-8 within 2e-6 of |H(W)|. The response from rest carries a
     * power-law transient (~t^(-1-a)), so the test subtracts the exact
     * transient (x_ref minus its steady state) before fitting A cos + B sin
     * over [150, 200]. Measured |err| <= 1.2e-8 (print); the 1.1.0 compact
     * bank gave 3.5e-5 / 6.6e-5 (a = 0.3 / 0.6). Bound 1e-7, stricter
     * than the 2e-6 so that a tenfold regression fails. */
    const double as[] = {0.3, 0.6}, Ws[] = {0.5, 1.0, 2.0};
    const double dt = 0.002, t_end = 200.0;
    for (int ia = 0; ia < 2; ++ia)
        for (int iw = quick ? 1 : 0; iw < (quick ? 2 : 3); ++iw) {
            const double a = as[ia], W = Ws[iw];
            linear_reference lr = {.a = a, .c = 1.0, .w0 = 1.0, .F = 1.0, .W = W};
            assert_true(linear_reference_init(&lr));
            fd_frac *op = NULL;
            assert_ok(fd_frac_create_maxwell_split(&op, a, dt, t_end, 1e-8, NULL));
            fd_duffing *m = NULL;
            assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
            fd_forcing *load = NULL;
            assert_ok(fd_forcing_create_harmonic(&load, 1.0, W, NULL));
            fd_driver *d = NULL;
            assert_ok(fd_driver_create(&d, m, dt, NULL));
            const size_t from = (size_t)llround(150.0 / dt), rows = (size_t)llround(t_end / dt);
            trace tr = {calloc(rows + 1, sizeof(double)), 1, 0, rows + 1};
            assert_non_null(tr.x);
            assert_ok(fd_driver_set_output(d, 1, keep_rows, &tr));
            assert_ok(fd_driver_run(d, load, t_end));
            fd_test_fit fit = {.omega = W, .t_from = 150.0};
            for (size_t i = from; i <= rows; i += 5) {
                const double t = dt * (double)i;
                const double steady = creal(lr.F * lr.H * cexp(I * W * t));
                const double transient = linear_reference_eval(&lr, t, 0) - steady;
                fd_test_fit_output(t, tr.x[i] - transient, 0.0, &fit);
            }
            double amp, lag;
            fd_test_fit_result(&fit, &amp, &lag);
            const double err = amp / cabs(lr.H) - 1.0;
            print_message("# a = %.1f, W = %.1f: amplitude %+.2e\n", a, W, err);
            assert_true(fabs(err) <= 1e-7);
            free(tr.x);
            fd_driver_free(&d);
            fd_forcing_free(&load);
            fd_duffing_free(&m);
            fd_frac_free(&op);
        }
}

/* Mean of x^2 and x'^2 over exactly one period [t0, t0 + T] of one sample,
 * the trapezoid rule on the step grid with the last, partial cell cut by
 * linear interpolation (a window that is not a whole number of rows leaves
 * ~1e-5 of the cross terms). */
typedef struct period_mean {
    double t0, t1, dt, px, pv, sx, sv;
    int started;
} period_mean;

static int add_period(double t, double x, double v, void *user)
{
    period_mean *p = user;
    const double x2 = x * x, v2 = v * v;
    if (p->started) {
        const double ta = t - p->dt, lo = fmax(ta, p->t0), hi = fmin(t, p->t1);
        if (hi > lo) {
            const double f_lo = (lo - ta) / p->dt, f_hi = (hi - ta) / p->dt;
            p->sx += 0.5 * (2.0 * p->px + (x2 - p->px) * (f_lo + f_hi)) * (hi - lo);
            p->sv += 0.5 * (2.0 * p->pv + (v2 - p->pv) * (f_lo + f_hi)) * (hi - lo);
        }
    }
    p->px = x2;
    p->pv = v2;
    p->started = 1;
    return 0;
}

static void split_stationary_variance_is_within_2e_6(void **state)
{
    (void)state;
    /* Issue 14: the linear stationary variances over one load period at the
     * paper's dt = 0.002 with compact:1e-8 within 2e-6 of the exact sums
     * sum_k 2 S0 dw |H(w_k)|^2 (w_k^2 for x'), paper load (dw = 0.05,
     * M = 500). Over exactly one period the random-phase cross terms
     * cancel for every sample, so one sample measures the method. The
     * window starts at t0 = 1500: the power-law transient from rest is
     * ~1e-5 of var x at t0 = 74 and up to 3e-7 at 1500 (seed-dependent).
     * Measured here -4.6e-8 / -2.5e-9 (x, a = 0.3 / 0.6), 4.2e-9 / 2.1e-8
     * (x'); the compact-tail bank stays at -1.1e-5 / -4.2e-5. Bounds 1e-6
     * (x: the transient's share) and 2e-7 (x'). */
    const double S0 = 1.0 / (2.0 * PI), dw = 0.05, T = 2.0 * PI / dw, dt = 0.002;
    const double t0 = quick ? 500.0 : 1500.0, as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        const double a = as[ia];
        double ex = 0.0, ev = 0.0;
        for (int k = 1; k <= 500; ++k) {
            const double w = k * dw, mag = pow(w, a), phi = a * PI / 2.0;
            const double re = 1.0 - w * w + mag * cos(phi), im = mag * sin(phi);
            ex += 2.0 * S0 * dw / (re * re + im * im);
            ev += 2.0 * S0 * dw * w * w / (re * re + im * im);
        }
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_split(&op, a, dt, t0 + T + 1.0, 1e-8, NULL));
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral(&load, S0, dw, 500, 7, 0, NULL));
        fd_driver *d = NULL;
        assert_ok(fd_driver_create(&d, m, dt, NULL));
        period_mean p = {.t0 = t0, .t1 = t0 + T, .dt = dt};
        assert_ok(fd_driver_set_output(d, 1, add_period, &p));
        assert_ok(fd_driver_run(d, load, t0 + T + 1.0));
        const double vx = p.sx / T, vv = p.sv / T;
        print_message("# a = %.1f, t0 = %g: var x %+.2e, var x' %+.2e\n", a, t0, vx / ex - 1.0,
                      vv / ev - 1.0);
        /* --quick starts at t0 = 500, where the transient leaves 5e-6. */
        assert_close(vx, ex, 0.0, quick ? 1e-5 : 1e-6);
        assert_close(vv, ev, 0.0, 2e-7);
        fd_driver_free(&d);
        fd_forcing_free(&load);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

/* ---- One scheme, every path ---- */

/* n steps of a stepper from the Duffing model's initial state. */
static void steps_of(int which, const fd_duffing *m, const fd_system *s, fd_forcing *f,
                     size_t steps, double *z, size_t dim)
{
    fd_rk4 *rk = NULL;
    fd_etd4 *et = NULL;
    memset(z, 0, dim * sizeof(double));
    z[0] = 0.1;
    z[1] = -0.2;
    if (which == 0)
        assert_ok(fd_rk4_create_duffing(&rk, m, f, NULL));
    else if (which == 1)
        assert_ok(fd_etd4_create(&et, m, f, NULL));
    else
        assert_ok(fd_rk4_create_system(&rk, s, f, NULL));
    for (size_t i = 0; i < steps; ++i) {
        if (et)
            assert_ok(fd_etd4_step(et, 0.002 * (double)i, 0.002, z));
        else
            assert_ok(fd_rk4_step(rk, 0.002 * (double)i, 0.002, z));
    }
    fd_rk4_free(&rk);
    fd_etd4_free(&et);
}

static void rk4_etd4_and_systems_step_a_split_bank_alike(void **state)
{
    (void)state;
    /* RK4 and ETD-RK4 differ only in how they step bank states, which a
     * split bank steps exactly: the same bits. So does the general system
     * path (a dashpot of 0 keeps it off the Duffing fast path). */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_split(&op, 0.45, 0.002, 20.0, 1e-8, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 0.7, 1.3, 2.0, op, NULL));
    assert_ok(fd_duffing_set_initial(m, 0.1, -0.2));
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    assert_ok(fd_system_set_initial(s, 0, 0.1, -0.2));
    assert_ok(fd_system_add_springpot(s, 0, FD_GROUND, 0.7, op));
    assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 1.3 * 1.3, 2.0));
    assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.0));
    assert_ok(fd_system_add_load(s, 0, 1.0));
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_harmonic(&f, 0.8, 1.1, NULL));
    size_t dim = 0, dim_s = 0;
    assert_ok(fd_duffing_state_size(m, &dim));
    assert_ok(fd_system_state_size(s, &dim_s));
    assert_int_equal(dim, dim_s);
    double *z = calloc(3 * dim, sizeof(double));
    assert_non_null(z);
    for (int which = 0; which < 3; ++which)
        steps_of(which, m, s, f, 2000, z + which * dim, dim);
    assert_memory_equal(z, z + dim, dim * sizeof(double));
    assert_memory_equal(z, z + 2 * dim, dim * sizeof(double));
    free(z);
    fd_forcing_free(&f);
    fd_system_free(&s);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

/* The moments of a 20-sample nonlinear ensemble on `threads` threads. */
static void ensemble_moments(size_t threads, double *out, size_t rows)
{
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_split(&op, 0.6, 0.005, 20.0, 1e-8, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 4.0, op, NULL));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 1.0 / (2.0 * PI), 0.2, 50, 3, 0, NULL));
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, 0.005, 20.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, 20));
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_every(e, 100));
    assert_ok(fd_ensemble_run(e));
    size_t n = 0;
    assert_ok(fd_ensemble_rows(e, &n));
    assert_int_equal(n, rows);
    assert_ok(fd_ensemble_moments(e, rows, NULL, out, out + rows, out + 2 * rows,
                                  out + 3 * rows));
    fd_ensemble_free(&e);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void split_ensembles_are_the_same_bits_on_any_thread_count(void **state)
{
    (void)state;
    /* Each worker's stepper caches its split coefficients per (previous
     * step, step); the cache only saves work, so samples give the same bits
     * wherever they run. */
    enum { ROWS = 41 };
    double one[4 * ROWS], three[4 * ROWS];
    ensemble_moments(1, one, ROWS);
    ensemble_moments(3, three, ROWS);
    assert_memory_equal(one, three, sizeof one);
    assert_true(one[ROWS + ROWS - 1] > 0.0); /* a real variance */
}

int main(int argc, char **argv)
{
    quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(split_bank_arguments_and_queries),
        cmocka_unit_test(split_stream_converges_at_order_3_minus_a),
        cmocka_unit_test(split_response_tends_to_the_exact_one),
        cmocka_unit_test(split_bank_converges_to_the_exact_linear_response),
        cmocka_unit_test(split_harmonic_amplitude_is_within_2e_6),
        cmocka_unit_test(split_stationary_variance_is_within_2e_6),
        cmocka_unit_test(rk4_etd4_and_systems_step_a_split_bank_alike),
        cmocka_unit_test(split_ensembles_are_the_same_bits_on_any_thread_count),
    };
    return cmocka_run_group_tests_name("split", tests, NULL, NULL);
}
