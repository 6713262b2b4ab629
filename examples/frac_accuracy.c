/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 2: how accurate is each operator?
 *
 * For x(t) = t^p (p = 1, 1.5, 2) the Caputo derivative is known exactly,
 *     D^a t^p = Gamma(p+1) / Gamma(p+1-a) t^(p-a),
 * so the relative error of an operator is a number, not an impression. This
 * program prints it at t = 1, 10, 100 (step dt = 0.01) for
 *   gl     Grunwald-Letnikov (first order in dt: error ~ dt / t),
 *   log    a Maxwell bank of 400 nodes, log-spaced on y in [1e-22, 1e22]
 *          (fd_frac_create_maxwell_log, which adds the analytic tails),
 *   paper  the seed paper's 300-node grid.
 * docs/operator-accuracy.md discusses the table.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define DT 0.01

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "frac_accuracy: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

int main(void)
{
    const double alphas[] = {0.1, 0.3, 0.5, 0.6, 0.9};
    const double powers[] = {1.0, 1.5, 2.0};
    const double times[] = {1.0, 10.0, 100.0};
    const size_t n = (size_t)llround(times[2] / DT) + 1;
    double *x = malloc(n * sizeof *x), *d[3];
    for (int b = 0; b < 3; ++b)
        d[b] = malloc(n * sizeof *d[b]);
    if (!x || !d[0] || !d[1] || !d[2])
        check(FD_ENOMEM, "signal arrays");

    printf("# relative error of D^a t^p, dt = %g\n", DT);
    printf("%4s %4s %6s %10s %10s %10s\n", "a", "p", "t", "gl", "log", "paper");
    for (size_t ia = 0; ia < 5; ++ia) {
        const double a = alphas[ia];
        fd_frac *op[3] = {NULL, NULL, NULL};
        check(fd_frac_create_gl(&op[0], a, NULL), "GL");
        check(fd_frac_create_maxwell_log(&op[1], a, 400, 1e-22, 1e22, NULL), "log bank");
        check(fd_frac_create_maxwell_grid(&op[2], a, FD_FRAC_GRID_PAPER, NULL), "paper grid");
        for (size_t ip = 0; ip < 3; ++ip) {
            const double p = powers[ip];
            for (size_t i = 0; i < n; ++i)
                x[i] = pow((double)i * DT, p);
            for (int b = 0; b < 3; ++b)
                check(fd_frac_apply(op[b], DT, n, x, d[b]), "apply");
            for (size_t k = 0; k < 3; ++k) {
                const size_t i = (size_t)llround(times[k] / DT);
                const double t = (double)i * DT;
                const double exact = tgamma(p + 1.0) / tgamma(p + 1.0 - a) * pow(t, p - a);
                printf("%4.1f %4.1f %6.0f %+10.2e %+10.2e %+10.2e\n", a, p, t,
                       d[0][i] / exact - 1.0, d[1][i] / exact - 1.0, d[2][i] / exact - 1.0);
            }
        }
        for (int b = 0; b < 3; ++b)
            fd_frac_free(&op[b]);
    }
    free(x);
    for (int b = 0; b < 3; ++b)
        free(d[b]);
    return 0;
}
