/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 1: the fractional derivative of a sampled signal.
 *
 * We sample x(t) = t^2 on a uniform grid and compute its Caputo derivative
 * D^a x with three operators, printed next to the exact value
 *     D^a t^2 = Gamma(3) / Gamma(3 - a) t^(2 - a):
 *
 *   gl      Grunwald-Letnikov: first order in dt, cost O(N^2) over N samples;
 *   paper   a Maxwell bank on the seed paper's 300-node grid: cost O(N n),
 *           but the grid is coarse and the error is tens of percent;
 *   log     a Maxwell bank on 200 log-spaced nodes that we build ourselves
 *           with fd_frac_create_maxwell_nodes(): same cost, far smaller error.
 *
 * Build it with the library (it is built by default) or on its own:
 *     cc frac_signal.c $(pkg-config --cflags --libs fracdamp) -o frac_signal
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define ALPHA 0.5
#define DT 1e-3
#define T_END 10.0

/* Report a failed call and exit: examples keep error handling short but
 * never ignore a status. */
static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "frac_signal: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

/* A Maxwell bank whose nodes are equally spaced in s = ln y, weighted by the
 * trapezoid rule: dy = y ds. Log spacing puts nodes where the integrand of
 * the change of variable lives, over many decades of y. */
static fd_frac *make_log_bank(double alpha, double y_min, double y_max, size_t n)
{
    double *y = malloc(n * sizeof *y), *dy = malloc(n * sizeof *dy);
    if (!y || !dy)
        check(FD_ENOMEM, "node arrays");
    const double ds = (log(y_max) - log(y_min)) / (double)(n - 1);
    for (size_t j = 0; j < n; ++j) {
        y[j] = exp(log(y_min) + ds * (double)j);
        dy[j] = y[j] * ds * ((j == 0 || j == n - 1) ? 0.5 : 1.0);
    }
    fd_frac *op = NULL;
    check(fd_frac_create_maxwell_nodes(&op, alpha, n, y, dy, NULL), "log bank");
    free(y);
    free(dy);
    return op;
}

int main(void)
{
    const size_t n = (size_t)llround(T_END / DT) + 1;
    double *x = malloc(n * sizeof *x);
    double *d_gl = malloc(n * sizeof *d_gl);
    double *d_paper = malloc(n * sizeof *d_paper);
    double *d_log = malloc(n * sizeof *d_log);
    if (!x || !d_gl || !d_paper || !d_log)
        check(FD_ENOMEM, "signal arrays");
    for (size_t i = 0; i < n; ++i) {
        const double t = (double)i * DT;
        x[i] = t * t;
    }

    /* Three operators of the same order behind the same handle type. */
    fd_frac *gl = NULL, *paper = NULL, *logb = NULL;
    check(fd_frac_create_gl(&gl, ALPHA, NULL), "GL operator");
    check(fd_frac_create_maxwell_grid(&paper, ALPHA, FD_FRAC_GRID_PAPER, NULL), "paper grid");
    logb = make_log_bank(ALPHA, 1e-8, 1e8, 200);

    /* Bulk evaluation: one call per operator over the whole signal. */
    check(fd_frac_apply(gl, DT, n, x, d_gl), "GL apply");
    check(fd_frac_apply(paper, DT, n, x, d_paper), "paper apply");
    check(fd_frac_apply(logb, DT, n, x, d_log), "log apply");

    printf("# D^a t^2 with a = %.2f, dt = %g: value and relative error of each operator\n",
           ALPHA, DT);
    printf("%6s %12s %12s %10s %12s %10s %12s %10s\n", "t", "exact", "gl", "err", "paper",
           "err", "log", "err");
    const double report[] = {0.1, 0.5, 1.0, 2.0, 5.0, 10.0};
    for (size_t k = 0; k < sizeof report / sizeof report[0]; ++k) {
        const size_t i = (size_t)llround(report[k] / DT);
        const double t = (double)i * DT;
        const double exact = tgamma(3.0) / tgamma(3.0 - ALPHA) * pow(t, 2.0 - ALPHA);
        printf("%6.2f %12.6e %12.6e %+10.2e %12.6e %+10.2e %12.6e %+10.2e\n", t, exact,
               d_gl[i], d_gl[i] / exact - 1.0, d_paper[i], d_paper[i] / exact - 1.0, d_log[i],
               d_log[i] / exact - 1.0);
    }

    /* Streaming gives the same numbers sample by sample, for data that
     * arrives one value at a time (a sensor, a time stepper). */
    check(fd_frac_stream_begin(logb, DT, x[0]), "stream begin");
    double last = 0.0;
    for (size_t i = 1; i < n; ++i)
        check(fd_frac_stream_push(logb, x[i], &last), "stream push");
    printf("# streaming the log bank reproduces its bulk value at t = %.0f: %s\n", T_END,
           last == d_log[n - 1] ? "yes, bit for bit" : "NO");

    fd_frac_free(&gl);
    fd_frac_free(&paper);
    fd_frac_free(&logb);
    free(x);
    free(d_gl);
    free(d_paper);
    free(d_log);
    return 0;
}
