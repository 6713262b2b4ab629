/* SPDX-License-Identifier: MIT */
/* Private: closed-form integrals that the split Maxwell banks (history in
 * exponentials, the last step exact) need, shared by the operator (lib/frac)
 * and the steppers (lib/step). k(t) = t^(-a) / Gamma(1-a) is the Caputo
 * kernel. */
#ifndef FD_CAPUTO_H
#define FD_CAPUTO_H

#include <stddef.h>

/* phi_1, phi_2, phi_3 at a real z <= 0: phi_k(z) = int_0^1 e^((1-s) z)
 * s^(k-1) / (k-1)! ds, accurate for small |z| too. */
void fd__phi123(double z, double *p1, double *p2, double *p3);

/* I[m] = int_0^len k(len + lag - s) s^m ds for m = 0..degree (degree <= 3):
 * the kernel against the monomials of an interval of length len >= 0 that
 * ended `lag` >= 0 before the evaluation time. All zero for len = 0. */
void fd__caputo_moments(double a, double len, double lag, size_t degree, double *I);

/* M[m] = int_0^len e^(-r (len - s)) s^m ds for m = 0..2 (r >= 0): the exact
 * response of a Maxwell state to the monomials over that interval. */
void fd__exp_moments(double r, double len, double M[3]);

#endif /* FD_CAPUTO_H */
