/* SPDX-License-Identifier: MIT */
/* Dense LU with partial pivoting for Newmark's small effective-stiffness
 * systems. Hand-written rather than LAPACK's dgetrf: for one DOF it is
 * exactly x = b / k, the paper's operation, so the Duffing model keeps its
 * bits; systems have at most a few hundred DOFs. */
#include "dense_lu.h"

#include <math.h>

int fd__lu_factor(double *A, size_t *piv, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        size_t p = k;
        for (size_t i = k + 1; i < n; ++i)
            if (fabs(A[i * n + k]) > fabs(A[p * n + k]))
                p = i;
        piv[k] = p;
        if (!(A[p * n + k] != 0.0) || !isfinite(A[p * n + k]))
            return 0;
        if (p != k)
            for (size_t j = 0; j < n; ++j) {
                const double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
        for (size_t i = k + 1; i < n; ++i) {
            const double f = A[i * n + k] / A[k * n + k];
            A[i * n + k] = f;
            for (size_t j = k + 1; j < n; ++j)
                A[i * n + j] -= f * A[k * n + j];
        }
    }
    return 1;
}

/* x = A^-1 b in place, with A factored by fd__lu_factor. For n = 1: x = b / A. */
void fd__lu_solve(const double *A, const size_t *piv, size_t n, double *x)
{
    for (size_t k = 0; k < n; ++k) {
        if (piv[k] != k) {
            const double t = x[k];
            x[k] = x[piv[k]];
            x[piv[k]] = t;
        }
        for (size_t i = k + 1; i < n; ++i)
            x[i] -= A[i * n + k] * x[k];
    }
    for (size_t k = n; k-- > 0;) {
        double acc = x[k];
        for (size_t j = k + 1; j < n; ++j)
            acc -= A[k * n + j] * x[j];
        x[k] = acc / A[k * n + k];
    }
}
