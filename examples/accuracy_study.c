/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 5: how many Maxwell states does D^a need?
 *
 * For a = 0.3 and 0.6, dt = 0.002 and a horizon of 200 s (T/dt = 1e5) this
 * prints, for the paper's grid, a log-spaced bank and compact banks built for
 * tolerances 1e-2 .. 1e-9:
 *   - the number of states,
 *   - the kernel's max relative error on [dt, T]
 *     (fd_frac_maxwell_kernel_error),
 *   - the frequency response's max relative error |G(w) / (iw)^a - 1| over the
 *     paper's noise band w in [0.05, 25].
 * docs/accuracy.md plots and discusses the table.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define DT 0.002
#define HORIZON 200.0
#define PI 3.14159265358979323846

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "accuracy_study: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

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

static void row(const char *name, double tol, const fd_frac *op, double a)
{
    size_t n;
    double kernel;
    check(fd_frac_states(op, &n), "states");
    check(fd_frac_maxwell_kernel_error(op, DT, HORIZON, &kernel), "kernel error");
    if (tol > 0.0)
        printf("%4.1f  %-8s %8.0e %6zu %12.3e %12.3e\n", a, name, tol, n, kernel, band_error(op, a));
    else
        printf("%4.1f  %-8s %8s %6zu %12.3e %12.3e\n", a, name, "-", n, kernel, band_error(op, a));
}

int main(void)
{
    printf("# a     bank          tol states kernel_error   band_error\n");
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        const double a = as[ia];
        fd_frac *op = NULL;
        check(fd_frac_create_maxwell_grid(&op, a, FD_FRAC_GRID_PAPER, NULL), "paper grid");
        row("paper", 0.0, op, a);
        fd_frac_free(&op);
        check(fd_frac_create_maxwell_log(&op, a, 48, 1e-4, 35.0, NULL), "log bank");
        row("log48", 0.0, op, a);
        fd_frac_free(&op);
        for (int k = 2; k <= 9; ++k) {
            const double tol = pow(10.0, -k);
            check(fd_frac_create_maxwell_compact(&op, a, DT, HORIZON, tol, NULL), "compact bank");
            row("compact", tol, op, a);
            fd_frac_free(&op);
        }
    }
    return 0;
}
