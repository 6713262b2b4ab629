/* SPDX-License-Identifier: MIT */
/* Gaussian closure (Roberts & Spanos): the equivalent linear stiffness and
 * damping of each nonlinear element for a zero-mean Gaussian deformation. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "moments_impl.h"
#include "../core/error.h"

fd_status fd__gauss_hermite(size_t n, double *x, double *w, const char *fn)
{
    /* Golub-Welsch: the probabilists' Hermite recurrence has the Jacobi
     * matrix with zero diagonal and off-diagonal sqrt(k); its eigenvalues
     * are the nodes, the squared first components of its eigenvectors the
     * weights (the measure has mass 1). */
    double off[FD_GH_NODES], z[FD_GH_NODES * FD_GH_NODES], work[2 * FD_GH_NODES];
    if (n < 2 || n > FD_GH_NODES)
        return fd__fail(FD_ESIZE, fn, "Gauss-Hermite rule of %zu nodes outside [2, %d]", n,
                        FD_GH_NODES);
    for (size_t k = 0; k < n; ++k) {
        x[k] = 0.0;
        off[k] = sqrt((double)(k + 1));
    }
    const lapack_int info =
        LAPACKE_dstev_work(LAPACK_COL_MAJOR, 'V', (lapack_int)n, x, off, z, (lapack_int)n, work);
    if (info != 0)
        return fd__fail(FD_EDOMAIN, fn, "the Gauss-Hermite rule's eigensolver (LAPACK dstev) "
                        "failed (info %d)", (int)info);
    for (size_t k = 0; k < n; ++k)
        w[k] = z[k * n] * z[k * n];
    return FD_OK;
}

/* E[df/dd], E[df/dd'] of a user element over (d, d') ~ N(0, [[vd, c],
 * [c, vv]]) by the tensor Gauss-Hermite rule on its Cholesky factor. */
static fd_status user_closure(const fd_moments *mo, size_t e, double vd, double vv, double cov,
                              double t, double *k_eq, double *c_eq, const char *fn)
{
    const fd_element *el = &mo->sys->element[e];
    const double sd = sqrt(fmax(vd, 0.0)), sv = sqrt(fmax(vv, 0.0));
    const double rho = sd > 0.0 && sv > 0.0 ? fmax(-1.0, fmin(1.0, cov / (sd * sv))) : 0.0;
    const double rest = sqrt(1.0 - rho * rho);
    double ek = 0.0, ec = 0.0;
    for (size_t i = 0; i < FD_GH_NODES; ++i)
        for (size_t j = 0; j < FD_GH_NODES; ++j) {
            const double d = sd * mo->gh_x[i];
            const double v = sv * (rho * mo->gh_x[i] + rest * mo->gh_x[j]);
            double f = 0.0, dfd = 0.0, dfv = 0.0;
            if (el->fn(d, v, t, &f, &dfd, &dfv, el->user) != 0)
                return fd__fail(FD_ECANCELLED, fn, "element %zu's callback stopped (returned "
                                "non-zero) at d = %g, v = %g, t = %g", e, d, v, t);
            if (!isfinite(dfd) || !isfinite(dfv))
                return fd__fail(FD_ENOTFINITE, fn, "element %zu's slopes at d = %g, v = %g are "
                                "NaN or infinite (df/dd = %g, df/dv = %g)", e, d, v, dfd, dfv);
            const double w = mo->gh_w[i] * mo->gh_w[j];
            ek += w * dfd;
            ec += w * dfv;
        }
    *k_eq = ek;
    *c_eq = ec;
    return FD_OK;
}

fd_status fd__closure(fd_moments *mo, const double *var, double t, const char *fn)
{
    mo->clamped = 0;
    for (size_t c = 0; c < mo->nonlinear; ++c) {
        const size_t e = mo->nl_el[c];
        const fd_element *el = &mo->sys->element[e];
        const double vd = var[3 * c], vv = var[3 * c + 1], cov = var[3 * c + 2];
        if (el->kind == FD_ELEMENT_SPRING) {
            const double k = el->k + 3.0 * el->e3 * vd;
            mo->clamped |= k < 0.0;
            mo->elem_k[e] = k < 0.0 ? 0.0 : k;
            continue;
        }
        fd_status st = user_closure(mo, e, vd, vv, cov, t, &mo->elem_k[e], &mo->elem_c[e], fn);
        if (st != FD_OK)
            return st;
    }
    return FD_OK;
}
