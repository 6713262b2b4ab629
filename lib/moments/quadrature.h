/* SPDX-License-Identifier: MIT */
/* Private: global adaptive Gauss-Kronrod (7-15) quadrature of a vector
 * integrand on [0, 1], every component to a relative tolerance. */
#ifndef FD_QUADRATURE_H
#define FD_QUADRATURE_H

#include <stddef.h>

#include "../core/alloc_internal.h"
#include "fracdamp/status.h"

/* f(u, out[0..dim-1], user): FD_OK, or a status that stops the quadrature. */
typedef fd_status (*fd_quad_fn)(double u, double *out, void *user);

/* Integrate f over [0, 1] into result[dim], splitting the interval whose
 * error (|K15 - G7| per component, relative to the component's integral)
 * is largest until every component's summed error is <= rel_tol of it, at
 * most max_intervals intervals. *rel_err: the largest relative error
 * estimate reached. FD_ENOCONVERGE if the tolerance was not reached,
 * FD_EDIVERGED as soon as a component's total is not finite (result[]
 * then holds the totals so far, *rel_err NaN). Its
 * own failures are reported under `fn` (the public function); f reports
 * its own. */
fd_status fd__quad_adaptive(fd_quad_fn f, void *user, size_t dim, double rel_tol,
                            size_t max_intervals, const fd_alloc_fns *fns, double *result,
                            double *rel_err, const char *fn);

#endif /* FD_QUADRATURE_H */
