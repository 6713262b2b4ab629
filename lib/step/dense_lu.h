/* SPDX-License-Identifier: MIT */
#ifndef FD_STEP_DENSE_LU_H
#define FD_STEP_DENSE_LU_H

#include <stddef.h>

/* Factor the n x n row-major A in place (P A = L U, L's unit diagonal not
 * stored), the row swaps in piv. Returns 0 for a zero or non-finite pivot
 * (a singular A), 1 otherwise. */
int fd__lu_factor(double *A, size_t *piv, size_t n);

/* x = A^-1 x in place, A and piv from fd__lu_factor. */
void fd__lu_solve(const double *A, const size_t *piv, size_t n, double *x);

#endif /* FD_STEP_DENSE_LU_H */
