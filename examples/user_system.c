/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 10: your own system on the library's RK4, loaded through a
 * forcing callback.
 *
 * fd_rk4_create steps any first-order system z' = F(t, z) that you write as
 * a callback; fd_forcing_create_callback wraps a load function of yours so
 * that it is a fd_forcing like the library's own (evaluated with
 * fd_forcing_eval, or handed to the library's drivers). Here: a classical
 * viscously damped oscillator x'' + 2 zeta x' + x = f(t), f(t) = cos(W t),
 * whose steady-state amplitude is exactly |H(W)| = 1 / |1 - W^2 + 2i zeta W|.
 * A callback can also stop a step: returning non-zero makes the step
 * return FD_ECANCELLED with the state unchanged.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define ZETA 0.05
#define W 0.8
#define DT 0.01

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "user_system: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

/* The load, as a plain function of t. */
static double harmonic(double t, void *user)
{
    (void)user;
    return cos(W * t);
}

typedef struct oscillator {
    fd_forcing *load;
    double stop_after; /* the right-hand side refuses t beyond this */
} oscillator;

/* z = (x, v): x' = v, v' = f(t) - 2 zeta v - x. */
static int rhs(double t, const double *z, double *dzdt, void *user)
{
    oscillator *o = user;
    if (t > o->stop_after)
        return 1;
    double f = 0.0;
    if (fd_forcing_eval(o->load, t, &f) != FD_OK)
        return 1;
    dzdt[0] = z[1];
    dzdt[1] = f - 2.0 * ZETA * z[1] - z[0];
    return 0;
}

int main(void)
{
    oscillator o = {NULL, INFINITY};
    check(fd_forcing_create_callback(&o.load, harmonic, NULL, NULL), "load");
    fd_rk4 *rk = NULL;
    check(fd_rk4_create(&rk, 2, rhs, &o, NULL), "stepper");

    /* 300 s: the transient has decayed by e^(-zeta 300) = 3e-7; the
     * amplitude is the largest |x| over the last 50 s. */
    double z[2] = {0.0, 0.0}, amplitude = 0.0;
    const long steps = lround(300.0 / DT);
    for (long i = 0; i < steps; ++i) {
        const double t = (double)i * DT;
        check(fd_rk4_step(rk, t, DT, z), "step");
        if (t >= 250.0)
            amplitude = fmax(amplitude, fabs(z[0]));
    }
    const double exact = 1.0 / hypot(1.0 - W * W, 2.0 * ZETA * W);
    printf("x'' + 2 (%.2f) x' + x = cos(%.1f t), RK4 at dt = %.2f:\n", ZETA, W, DT);
    printf("  steady-state amplitude %.6f, exact |H(W)| = %.6f, relative error %.1e\n",
           amplitude, exact, fabs(amplitude - exact) / exact);
    printf("  (the largest |x| on a grid of dt = %.2f: within (W dt)^2 / 8 = %.0e of the peak)\n",
           DT, W * DT * W * DT / 8.0);

    /* The callback stops the step: the state is left as it was. */
    o.stop_after = 300.0;
    const double before[2] = {z[0], z[1]};
    const fd_status st = fd_rk4_step(rk, 300.0, DT, z);
    printf("a step whose right-hand side returns non-zero: %s, state %s\n",
           fd_status_string(st),
           z[0] == before[0] && z[1] == before[1] ? "unchanged" : "CHANGED");

    fd_rk4_free(&rk);
    fd_forcing_free(&o.load);
    return st == FD_ECANCELLED ? 0 : 1;
}
