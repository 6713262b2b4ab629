/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 5: how accurate is a Maxwell bank, and what limits it?
 *
 * 1. States against kernel error: for a = 0.3 and 0.6, dt = 0.002 and a
 *    horizon of 200 s, the paper's grid, a log-spaced bank and compact banks
 *    for tolerances 1e-2 .. 1e-9: the number of states, the kernel's max
 *    relative error on [dt, T], and the frequency response's max relative
 *    error |G(w) / (iw)^a - 1| over the paper's noise band [0.05, 25] - of
 *    the compact bank with its viscous tail (fd_frac_create_maxwell_compact)
 *    and of the split bank (fd_frac_create_maxwell_split: the same states,
 *    the last step exact).
 * 2. The response against the exact solution (examples/linear_reference.h)
 *    of x'' + D^a x + x = cos(1.2 t) from rest over [0, 50]: the error
 *    max |x - x_ref| / rms(x_ref) against dt and tolerance, with the orders.
 * 3. Where the compact-tail bank's error comes from: fit, stepper, last step,
 *    each varied alone.
 * 4. Two Duffing cases against a reference computed by the split bank at
 *    dt = 0.0005 / 8 and 1e-10 (its own error estimated by dt / 16).
 * docs/accuracy.md discusses the tables. `accuracy_study --time` adds the
 * cost of a sample (machine-dependent, so not in the golden output).
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "linear_reference.h"

#define DT 0.002
#define HORIZON 200.0
#define PI 3.14159265358979323846
#define T_END 50.0
#define ROW 0.02 /* compare the responses every 0.02 s */
#define ROWS 2501

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "accuracy_study: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

/* ---- 1. States against kernel error ---- */

/* max over the band of |G(w) / (iw)^a - 1|, 400 log-spaced w */
static double band_error(const fd_frac *op, double a)
{
    double worst = 0.0;
    for (int i = 0; i < 400; ++i) {
        const double w = 0.05 * pow(25.0 / 0.05, i / 399.0);
        double re, im;
        check(fd_frac_maxwell_response(op, w, &re, &im), "response");
        const double m = pow(w, a), phi = a * PI / 2;
        worst = fmax(worst, hypot(re - m * cos(phi), im - m * sin(phi)) / m);
    }
    return worst;
}

static void states_table(void)
{
    printf("# 1. states against kernel error (dt %g, T %g)\n", DT, HORIZON);
    printf("# a     bank          tol states kernel_error   band_error  band_split\n");
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        const double a = as[ia];
        fd_frac *op = NULL, *split = NULL;
        size_t n;
        double kernel;
        check(fd_frac_create_maxwell_grid(&op, a, FD_FRAC_GRID_PAPER, NULL), "paper grid");
        check(fd_frac_maxwell_kernel_error(op, DT, HORIZON, &kernel), "kernel error");
        printf("%4.1f  %-8s %8s %6d %12.3e %12.3e %11s\n", a, "paper", "-", 300, kernel,
               band_error(op, a), "-");
        fd_frac_free(&op);
        check(fd_frac_create_maxwell_log(&op, a, 48, 1e-4, 35.0, NULL), "log bank");
        check(fd_frac_maxwell_kernel_error(op, DT, HORIZON, &kernel), "kernel error");
        printf("%4.1f  %-8s %8s %6d %12.3e %12.3e %11s\n", a, "log48", "-", 48, kernel,
               band_error(op, a), "-");
        fd_frac_free(&op);
        for (int k = 2; k <= 9; ++k) {
            const double tol = pow(10.0, -k);
            check(fd_frac_create_maxwell_compact(&op, a, DT, HORIZON, tol, NULL), "compact");
            check(fd_frac_create_maxwell_split(&split, a, DT, HORIZON, tol, NULL), "split");
            check(fd_frac_states(op, &n), "states");
            check(fd_frac_maxwell_kernel_error(op, DT, HORIZON, &kernel), "kernel error");
            printf("%4.1f  %-8s %8.0e %6zu %12.3e %12.3e %11.3e\n", a, "compact", tol, n, kernel,
                   band_error(op, a), band_error(split, a));
            fd_frac_free(&op);
            fd_frac_free(&split);
        }
    }
}

/* ---- Running one response ---- */

typedef struct rows {
    double x[ROWS];
    size_t every, k;
} rows;

static int keep_row(double t, double x, double v, void *user)
{
    (void)t;
    (void)v;
    rows *r = user;
    if (r->k % r->every == 0 && r->k / r->every < ROWS)
        r->x[r->k / r->every] = x;
    r->k++;
    return 0;
}

/* The two-tone load of the third case. */
static double two_tone(double t, void *user)
{
    (void)user;
    return cos(1.2 * t) + 0.5 * cos(3.1 * t);
}

typedef struct problem {
    double a, e0;
    int two_tone;
} problem;

/* The banks compared, and GL for the cross-check of the references. */
enum { COMPACT_TAIL = 0, SPLIT = 1, GL = 2 };

/* x on the rows for a bank (split or compact-tail at tol, fitted for step
 * fit_dt; or GL-Newmark) stepped at dt; the wall time of the run in
 * *seconds, the bank's states in *states (either may be NULL). */
static void respond(const problem *p, int kind, double tol, double fit_dt, double dt, rows *r,
                    double *seconds, size_t *states)
{
    fd_frac *op = NULL;
    if (kind == SPLIT)
        check(fd_frac_create_maxwell_split(&op, p->a, fit_dt, T_END, tol, NULL), "split");
    else if (kind == COMPACT_TAIL)
        check(fd_frac_create_maxwell_compact(&op, p->a, fit_dt, T_END, tol, NULL), "compact");
    else
        check(fd_frac_create_gl(&op, p->a, NULL), "gl");
    if (states)
        check(fd_frac_states(op, states), "states");
    fd_duffing *m = NULL;
    check(fd_duffing_create(&m, 1.0, 1.0, p->e0, op, NULL), "model");
    fd_forcing *load = NULL;
    if (p->two_tone)
        check(fd_forcing_create_callback(&load, two_tone, NULL, NULL), "load");
    else
        check(fd_forcing_create_harmonic(&load, 1.0, 1.2, NULL), "load");
    fd_driver *d = NULL;
    check(fd_driver_create(&d, m, dt, NULL), "driver");
    r->every = (size_t)llround(ROW / dt);
    r->k = 0;
    check(fd_driver_set_output(d, 1, keep_row, r), "output");
    const clock_t start = clock();
    check(fd_driver_run(d, load, T_END), "run");
    if (seconds)
        *seconds = (double)(clock() - start) / CLOCKS_PER_SEC;
    fd_driver_free(&d);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

/* max |x - ref| / rms(ref) over the rows */
static double error_of(const rows *r, const double *ref)
{
    double worst = 0.0, sq = 0.0;
    for (size_t i = 0; i < ROWS; ++i) {
        worst = fmax(worst, fabs(r->x[i] - ref[i]));
        sq += ref[i] * ref[i];
    }
    return worst / sqrt(sq / ROWS);
}

static rows run_rows; /* one response at a time: no need for the stack */

/* Errors at dt = 0.002, 0.001, 0.0005 and the orders between them. */
static void dt_row(const problem *p, int split, double tol, const double *ref)
{
    printf("%4.1f %4.0f  %-12s %6.0e", p->a, p->e0, split ? "split" : "compact-tail", tol);
    double prev = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double dt = DT / (double)(1 << k);
        size_t n;
        respond(p, split, tol, dt, dt, &run_rows, NULL, &n);
        if (k == 0)
            printf(" %6zu", n);
        const double e = error_of(&run_rows, ref);
        printf(" %10.3e", e);
        if (k > 0)
            printf(" (%.2f)", log2(prev / e));
        prev = e;
    }
    printf("\n");
}

/* ---- 2. Against the exact linear solution ---- */

static double ref_rows[ROWS];

static void linear_reference_rows(double a)
{
    linear_reference lr = {.a = a, .c = 1.0, .w0 = 1.0, .F = 1.0, .W = 1.2};
    if (!linear_reference_init(&lr)) {
        fprintf(stderr, "accuracy_study: no pole pair found for a = %g\n", a);
        exit(1);
    }
    for (size_t i = 0; i < ROWS; ++i)
        ref_rows[i] = linear_reference_eval(&lr, ROW * (double)i, 0);
}

static void linear_table(void)
{
    printf("\n# 2. x'' + D^a x + x = cos(1.2 t) from rest, [0, 50]: max |x - x_exact| / rms"
           " (order)\n");
    printf("#  a   e0  bank            tol states dt 0.002  dt 0.001         dt 0.0005\n");
    const double as[] = {0.3, 0.5, 0.6}, tols[] = {1e-6, 1e-8, 1e-10};
    for (int ia = 0; ia < 3; ++ia) {
        const problem p = {as[ia], 0.0, 0};
        linear_reference_rows(p.a);
        for (int split = 0; split < 2; ++split)
            for (int it = 0; it < 3; ++it)
                dt_row(&p, split, tols[it], ref_rows);
    }
}

/* ---- 3. The compact-tail bank's error, one cause at a time ---- */

static void diagnosis(void)
{
    printf("\n# 3. compact-tail, a = 0.5, linear: vary one thing at a time (errors as in 2)\n");
    const problem p = {0.5, 0.0, 0};
    linear_reference_rows(p.a);
    /* The fit alone: tighter tolerance, same dt. */
    printf("# fit:     tol 1e-6 / 1e-8 / 1e-10 at dt 0.002         ");
    for (int k = 6; k <= 10; k += 2) {
        respond(&p, COMPACT_TAIL, pow(10.0, -k), DT, DT, &run_rows, NULL, NULL);
        printf(" %10.3e", error_of(&run_rows, ref_rows));
    }
    /* The stepper alone: the bank built for dt = 0.002 (its tail too),
     * stepped at dt / 2 and dt / 4: ETD-RK4's share of the error. */
    printf("\n# stepper: one bank (1e-8, fitted for 0.002) at dt 0.002 / 0.001 / 0.0005");
    for (int k = 0; k < 3; ++k) {
        respond(&p, COMPACT_TAIL, 1e-8, DT, DT / (double)(1 << k), &run_rows, NULL, NULL);
        printf(" %10.3e", error_of(&run_rows, ref_rows));
    }
    /* The last step alone: the same states, the tail replaced by the exact
     * local term. */
    printf("\n# step:    the same states split, 1e-6 / 1e-8 / 1e-10 at dt 0.002");
    for (int k = 6; k <= 10; k += 2) {
        respond(&p, SPLIT, pow(10.0, -k), DT, DT, &run_rows, NULL, NULL);
        printf(" %10.3e", error_of(&run_rows, ref_rows));
    }
    printf("\n");
}

/* ---- 4. Duffing ---- */

static void duffing_table(void)
{
    printf("\n# 4. Duffing against the split bank at dt 0.0005/8, 1e-10 (reference error:"
           " its distance to dt 0.0005/16)\n");
    printf("#  a   e0  bank            tol states dt 0.002  dt 0.001         dt 0.0005\n");
    static const problem cases[] = {{0.3, 2.0, 0}, {0.6, 4.0, 1}};
    static double finer[ROWS];
    for (int c = 0; c < 2; ++c) {
        const problem *p = &cases[c];
        const double h = DT / 32.0;
        respond(p, SPLIT, 1e-10, h, h, &run_rows, NULL, NULL);
        memcpy(ref_rows, run_rows.x, sizeof ref_rows);
        respond(p, SPLIT, 1e-10, h / 2.0, h / 2.0, &run_rows, NULL, NULL);
        memcpy(finer, run_rows.x, sizeof finer);
        run_rows = (rows){.every = 1};
        memcpy(run_rows.x, finer, sizeof finer);
        const double self = error_of(&run_rows, ref_rows);
        /* An independent method: GL-Newmark (first order) at dt 0.002 and
         * 0.001, Richardson-extrapolated (2 x_fine - x_coarse). */
        respond(p, GL, 0.0, 0.0, 0.002, &run_rows, NULL, NULL);
        memcpy(finer, run_rows.x, sizeof finer);
        respond(p, GL, 0.0, 0.0, 0.001, &run_rows, NULL, NULL);
        const double gl_fine = error_of(&run_rows, ref_rows);
        for (size_t i = 0; i < ROWS; ++i)
            run_rows.x[i] = 2.0 * run_rows.x[i] - finer[i];
        printf("# a = %.1f, e0 = %.0f, %s load: reference error %.1e; GL-Newmark at dt 0.001"
               " %.1e from it, extrapolated from 0.002 and 0.001 %.1e\n",
               p->a, p->e0, p->two_tone ? "two-tone" : "harmonic", self, gl_fine,
               error_of(&run_rows, ref_rows));
        for (int split = 0; split < 2; ++split)
            for (int it = 0; it < 3; ++it)
                dt_row(p, split, it == 0 ? 1e-6 : it == 1 ? 1e-8 : 1e-10, ref_rows);
    }
}

/* ---- Cost (--time) ---- */

static void cost(void)
{
    printf("\n# cost of one 50 s Duffing sample (a = 0.3, e0 = 2), median of 5, ms\n");
    const problem p = {0.3, 2.0, 0};
    for (int split = 0; split < 2; ++split)
        for (int k = 0; k < 3; ++k) {
            const double dt = DT / (double)(1 << k);
            double t[5];
            for (int r = 0; r < 5; ++r)
                respond(&p, split, 1e-8, dt, dt, &run_rows, &t[r], NULL);
            for (int i = 1; i < 5; ++i) /* insertion sort of 5 */
                for (int j = i; j > 0 && t[j] < t[j - 1]; --j) {
                    const double s = t[j];
                    t[j] = t[j - 1];
                    t[j - 1] = s;
                }
            printf("%-12s 1e-8 dt %-7g %8.2f\n", split ? "split" : "compact-tail", dt, 1e3 * t[2]);
        }
}

int main(int argc, char **argv)
{
    states_table();
    linear_table();
    diagnosis();
    duffing_table();
    if (argc > 1 && strcmp(argv[1], "--time") == 0)
        cost();
    return 0;
}
