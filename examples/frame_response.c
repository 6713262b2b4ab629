/* SPDX-License-Identifier: MIT */
/* A two-storey frame with a fractional damper in each storey, shaken by a
 * harmonic force on the first floor: the steady-state amplitude of each
 * floor from a time integration, beside the exact frequency response
 * X = Z(W)^-1 p.
 *
 * What it shows: building a structure with fd_system (masses, storey
 * springs, springpots with their own orders, a load vector), integrating it
 * with the driver (a compact bank per damper, stepped by ETD-RK4), reading
 * every DOF through fd_driver_set_system_output, and checking the result
 * against fd_system_response - the exact linear answer, with the true
 * (iW)^a of each damper. */
#include <math.h>
#include <stdio.h>

#include <fracdamp/fracdamp.h>

#define PI 3.14159265358979323846
#define CHECK(call)                                                                   \
    do {                                                                              \
        fd_status st_ = (call);                                                       \
        if (st_ != FD_OK) {                                                           \
            fprintf(stderr, "%s failed: %s\n", #call, fd_status_string(st_));         \
            return 1;                                                                 \
        }                                                                             \
    } while (0)

/* Least squares of each floor's x(t) on cos(Wt), sin(Wt) over the last
 * periods: the steady-state amplitude. */
typedef struct fit {
    double omega, t_from;
    double xc[2], xs[2], cc, ss, cs;
} fit;

static int fit_floors(double t, const double *x, const double *v, const double *obs, void *user)
{
    (void)v;
    (void)obs;
    fit *f = user;
    if (t < f->t_from)
        return 0;
    const double c = cos(f->omega * t), s = sin(f->omega * t);
    for (int i = 0; i < 2; ++i) {
        f->xc[i] += x[i] * c;
        f->xs[i] += x[i] * s;
    }
    f->cc += c * c;
    f->ss += s * s;
    f->cs += c * s;
    return 0;
}

static double amplitude(const fit *f, int i)
{
    const double det = f->cc * f->ss - f->cs * f->cs;
    const double a = (f->xc[i] * f->ss - f->xs[i] * f->cs) / det;
    const double b = (f->xs[i] * f->cc - f->xc[i] * f->cs) / det;
    return hypot(a, b);
}

int main(void)
{
    const double dt = 0.0025, t_end = 400.0;
    /* The frame: floor masses 1 and 0.5, storey stiffnesses 4 and 2, dampers
     * 0.3 D^0.5 (first storey) and 0.2 D^0.3 (second); undamped modes
     * 1.414 and 2.828 rad/s. Each damper is a compact Maxwell bank fitted
     * for this step and horizon. */
    fd_frac *damper1 = NULL, *damper2 = NULL;
    CHECK(fd_frac_create_maxwell_compact(&damper1, 0.5, dt, t_end, 1e-8, NULL));
    CHECK(fd_frac_create_maxwell_compact(&damper2, 0.3, dt, t_end, 1e-8, NULL));
    fd_system *frame = NULL;
    CHECK(fd_system_create(&frame, 2, NULL));
    CHECK(fd_system_set_mass(frame, 1, 0.5));
    CHECK(fd_system_add_spring(frame, 0, FD_GROUND, 4.0, 0.0));
    CHECK(fd_system_add_spring(frame, 1, 0, 2.0, 0.0));
    CHECK(fd_system_add_springpot(frame, 0, FD_GROUND, 0.3, damper1));
    CHECK(fd_system_add_springpot(frame, 1, 0, 0.2, damper2));
    CHECK(fd_system_add_load(frame, 0, 1.0)); /* f_1 = w(t), f_2 = 0 */

    printf("Two-storey frame, harmonic force cos(W t) on floor 1, compact banks (ETD-RK4),\n"
           "dt = %g, amplitudes fitted over the last 8 periods of %g s:\n\n", dt, t_end);
    printf("   W    | floor 1: exact  simulated | floor 2: exact  simulated\n");
    const double W[] = {0.7, 1.41, 2.1, 2.83, 4.0};
    double worst = 0.0;
    for (size_t k = 0; k < sizeof W / sizeof W[0]; ++k) {
        fd_forcing *load = NULL;
        CHECK(fd_forcing_create_harmonic(&load, 1.0, W[k], NULL));
        fd_driver *driver = NULL;
        CHECK(fd_driver_create_system(&driver, frame, dt, NULL));
        fit f = {.omega = W[k], .t_from = t_end - 8.0 * 2.0 * PI / W[k]};
        CHECK(fd_driver_set_system_output(driver, 1, fit_floors, &f));
        CHECK(fd_driver_run(driver, load, t_end));
        double re[2], im[2];
        CHECK(fd_system_response(frame, W[k], 1, 2, re, im));
        printf("  %4.2f  |      %.5f  %.5f    |      %.5f  %.5f\n", W[k], hypot(re[0], im[0]),
               amplitude(&f, 0), hypot(re[1], im[1]), amplitude(&f, 1));
        for (int i = 0; i < 2; ++i)
            worst = fmax(worst, fabs(amplitude(&f, i) / hypot(re[i], im[i]) - 1.0));
        fd_driver_free(&driver);
        fd_forcing_free(&load);
    }
    printf("\nlargest relative difference below 1e-4: %s\n", worst < 1e-4 ? "yes" : "no");
    fd_system_free(&frame);
    fd_frac_free(&damper1);
    fd_frac_free(&damper2);
    return worst < 1e-4 ? 0 : 1;
}
