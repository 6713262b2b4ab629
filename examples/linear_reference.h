/* SPDX-License-Identifier: MIT */
/*
 * The exact response of the linear fractional oscillator
 *     x'' + c D^a x + w0^2 x = F cos(W t),   x(0) = x'(0) = 0,
 * by inverting its Laplace transform X(s) = F s / ((s^2 + W^2) P(s)),
 * P(s) = s^2 + c s^a + w0^2, on the principal sheet (branch cut on the
 * negative real axis):
 *     x(t) = F Re[H(W) e^(iWt)]                       the steady state,
 *          + 2 Re[F s_p e^(s_p t) / ((s_p^2 + W^2) P'(s_p))]   the pole pair
 *            of P (found by Newton from the light-damping estimate),
 *          - (F c sin(a pi) / pi) int_0^inf e^(-r t) r^(1+a) dr /
 *                ((r^2 + W^2) |P(r e^(i pi))|^2)       the branch cut.
 * The cut integral is taken by the trapezoid rule in u = ln r on
 * [-50, 15]: its integrand is analytic in a strip |Im u| < ~pi/2 and decays
 * exponentially at both ends, so the rule converges geometrically; with step
 * 0.05 it agrees with step 0.025 to the last digit. Checks: the formula
 * gives |x(0)|, |x'(0)| ~ 1e-16 (it has to vanish, and does only with the
 * right pole count and signs).
 *
 * Used by the accuracy study (examples/accuracy_study.c) and the tests.
 */
#ifndef FD_LINEAR_REFERENCE_H
#define FD_LINEAR_REFERENCE_H

#include <complex.h>
#include <math.h>

typedef struct linear_reference {
    double a, c, w0, F, W;
    double complex pole, residue, H;
} linear_reference;

static double complex linear_reference_P(const linear_reference *p, double complex s)
{
    return s * s + p->c * cpow(s, p->a) + p->w0 * p->w0;
}

/* Find the pole pair and the steady state; 0 if Newton failed. */
static int linear_reference_init(linear_reference *p)
{
    const double complex iw0 = I * p->w0;
    double complex s = iw0 - p->c * cpow(iw0, p->a) / (2.0 * iw0);
    for (int i = 0; i < 100; ++i) {
        const double complex dP = 2.0 * s + p->c * p->a * cpow(s, p->a - 1.0);
        const double complex step = linear_reference_P(p, s) / dP;
        s -= step;
        if (cabs(step) < 1e-16 * cabs(s))
            break;
    }
    const double complex dP = 2.0 * s + p->c * p->a * cpow(s, p->a - 1.0);
    p->pole = s;
    p->residue = p->F * s / ((s * s + p->W * p->W) * dP);
    p->H = 1.0 / linear_reference_P(p, I * p->W);
    return cabs(linear_reference_P(p, s)) < 1e-13 && creal(s) < 0.0;
}

/* x(t) (derivative = 0) or x'(t) (derivative = 1). */
static double linear_reference_eval(const linear_reference *p, double t, int derivative)
{
    const double pi = 3.14159265358979323846, step = 0.05;
    const double complex steady = p->F * p->H * cexp(I * p->W * t);
    const double complex pole = p->residue * cexp(p->pole * t);
    double x = derivative ? creal(I * p->W * steady) + 2.0 * creal(p->pole * pole)
                          : creal(steady) + 2.0 * creal(pole);
    const double sa = sin(p->a * pi), ca = cos(p->a * pi);
    double cut = 0.0;
    for (int i = 0; i <= 1300; ++i) {
        const double r = exp(-50.0 + step * i), ra = pow(r, p->a);
        const double re = r * r + p->c * ra * ca + p->w0 * p->w0, im = p->c * ra * sa;
        const double g = exp(-r * t) * r * r * ra / ((r * r + p->W * p->W) * (re * re + im * im));
        cut += derivative ? -r * g : g;
    }
    return x - p->F * p->c * sa / pi * cut * step;
}

#endif /* FD_LINEAR_REFERENCE_H */
