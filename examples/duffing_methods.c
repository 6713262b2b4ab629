/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 3: one Duffing response, two methods.
 *
 *     x'' + c D^a x + omega0^2 x + eps x^3 = A cos(W t)
 *
 * with the seed paper's first parameter set (a = 0.3, c = 1, omega0 = 1,
 * eps = 2), integrated from rest three ways:
 *
 *   gl      Grunwald-Letnikov series + linear-acceleration Newmark (the
 *           paper's reference method; cost grows with the history);
 *   paper   RK4 on the Maxwell bank of the paper's 300-node grid;
 *   log     RK4 on a 48-node log-spaced bank with analytic tails.
 *
 * The model says what is solved; the operator inside it decides how: the
 * driver picks Newmark for a GL operator and RK4 for a Maxwell bank.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define ALPHA 0.3
#define DT 0.002
#define T_END 20.0
#define EVERY 500 /* one row per second */
#define ROWS 21

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "duffing_methods: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

/* The driver hands every EVERY-th state to this callback. */
typedef struct samples {
    double x[ROWS];
    size_t n;
} samples;

static int keep(double t, double x, double v, void *user)
{
    (void)t;
    (void)v;
    samples *s = user;
    if (s->n < ROWS)
        s->x[s->n++] = x;
    return 0; /* non-zero would stop the run */
}

static void solve(fd_frac *op, fd_forcing *load, samples *out)
{
    /* The model copies the operator, so `op` can be freed afterwards. */
    fd_duffing *model = NULL;
    check(fd_duffing_create(&model, 1.0, 1.0, 2.0, op, NULL), "model");
    fd_driver *driver = NULL;
    check(fd_driver_create(&driver, model, DT, NULL), "driver");
    out->n = 0;
    check(fd_driver_set_output(driver, EVERY, keep, out), "output");
    check(fd_driver_run(driver, load, T_END), "run");
    fd_driver_free(&driver);
    fd_duffing_free(&model);
}

int main(void)
{
    fd_forcing *load = NULL;
    check(fd_forcing_create_harmonic(&load, 2.0, 1.2, NULL), "load");

    fd_frac *gl = NULL, *paper = NULL, *logb = NULL;
    check(fd_frac_create_gl(&gl, ALPHA, NULL), "GL operator");
    check(fd_frac_create_maxwell_grid(&paper, ALPHA, FD_FRAC_GRID_PAPER, NULL), "paper grid");
    /* y in [1e-4, 35]: 35^2 * dt = 2.45 keeps RK4 stable (limit 2.785). */
    check(fd_frac_create_maxwell_log(&logb, ALPHA, 48, 1e-4, 35.0, NULL), "log bank");

    static samples s_gl, s_paper, s_log;
    solve(gl, load, &s_gl);
    solve(paper, load, &s_paper);
    solve(logb, load, &s_log);

    printf("# x(t) of the Duffing oscillator (a = %.1f, eps = 2) under 2 cos(1.2 t)\n", ALPHA);
    printf("%5s %12s %12s %12s\n", "t", "gl", "paper", "log");
    double gap_paper = 0.0, gap_log = 0.0;
    for (size_t i = 0; i < ROWS; ++i) {
        printf("%5.1f %12.6f %12.6f %12.6f\n", (double)i * EVERY * DT, s_gl.x[i], s_paper.x[i],
               s_log.x[i]);
        gap_paper = fmax(gap_paper, fabs(s_paper.x[i] - s_gl.x[i]));
        gap_log = fmax(gap_log, fabs(s_log.x[i] - s_gl.x[i]));
    }
    printf("# largest difference from GL: paper grid %.2e, log bank %.2e\n", gap_paper, gap_log);

    fd_frac_free(&gl);
    fd_frac_free(&paper);
    fd_frac_free(&logb);
    fd_forcing_free(&load);
    return 0;
}
