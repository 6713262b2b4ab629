/* SPDX-License-Identifier: MIT */
#include <math.h>

#include <string.h>

#include "duffing_impl.h"
#include "system_impl.h"
#include "../core/error.h"

static fd_status duffing_new(fd_duffing **out, double c, double omega0, double eps,
                             double load_scale, const fd_frac *op, const fd_allocator *alloc,
                             const char *fn)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_duffing *m = fns.malloc_fn(sizeof *m, fns.user);
    if (!m)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    fd_status st = fd_frac_clone(op, &m->op);
    if (st != FD_OK) {
        fns.free_fn(m, fns.user);
        return fd__fail_as(st, fn);
    }
    m->alloc = fns;
    m->c = c;
    m->omega0 = omega0;
    m->eps = eps;
    m->load_scale = load_scale;
    m->x0 = 0.0;
    m->v0 = 0.0;
    *out = m;
    return FD_OK;
}

fd_status fd_duffing_create(fd_duffing **out, double c, double omega0, double eps,
                            const fd_frac *op, const fd_allocator *alloc)
{
    if (!out || !op)
        return FD_FAIL_NULLS(out, op);
    if (!isfinite(c))
        return FD_FAIL(FD_ENOTFINITE, "c is NaN or infinite (%g)", c);
    if (!isfinite(omega0))
        return FD_FAIL(FD_ENOTFINITE, "omega0 is NaN or infinite (%g)", omega0);
    if (!isfinite(eps))
        return FD_FAIL(FD_ENOTFINITE, "eps is NaN or infinite (%g)", eps);
    if (c < 0.0)
        return FD_FAIL(FD_EDOMAIN, "c = %g must be >= 0", c);
    if (omega0 < 0.0)
        return FD_FAIL(FD_EDOMAIN, "omega0 = %g must be >= 0", omega0);
    return duffing_new(out, c, omega0, eps, 1.0, op, alloc, __func__);
}

fd_status fd_duffing_create_physical(fd_duffing **out, double m, double C, double k,
                                     double eps_phys, const fd_frac *op,
                                     const fd_allocator *alloc)
{
    if (!out || !op)
        return FD_FAIL_NULLS(out, op);
    if (!isfinite(m))
        return FD_FAIL(FD_ENOTFINITE, "m is NaN or infinite (%g)", m);
    if (!isfinite(C))
        return FD_FAIL(FD_ENOTFINITE, "C is NaN or infinite (%g)", C);
    if (!isfinite(k))
        return FD_FAIL(FD_ENOTFINITE, "k is NaN or infinite (%g)", k);
    if (!isfinite(eps_phys))
        return FD_FAIL(FD_ENOTFINITE, "eps_phys is NaN or infinite (%g)", eps_phys);
    if (!(m > 0.0))
        return FD_FAIL(FD_EDOMAIN, "m = %g must be > 0", m);
    if (C < 0.0)
        return FD_FAIL(FD_EDOMAIN, "C = %g must be >= 0", C);
    if (k < 0.0)
        return FD_FAIL(FD_EDOMAIN, "k = %g must be >= 0", k);
    /* Dividing by a tiny mass can overflow; such a model is not usable. */
    const double c = C / m, omega0 = sqrt(k / m), eps = eps_phys / m;
    if (!isfinite(c) || !isfinite(omega0) || !isfinite(eps) || !isfinite(1.0 / m))
        return FD_FAIL(FD_EDOMAIN, "m = %g is too small: C/m, sqrt(k/m), eps_phys/m or 1/m "
                                   "overflows", m);
    return duffing_new(out, c, omega0, eps, 1.0 / m, op, alloc, __func__);
}

void fd_duffing_free(fd_duffing **model)
{
    if (!model || !*model)
        return;
    fd_duffing *m = *model;
    const fd_alloc_fns fns = m->alloc;
    fd_frac_free(&m->op);
    fns.free_fn(m, fns.user);
    *model = NULL;
}

fd_status fd_duffing_set_initial(fd_duffing *model, double x0, double v0)
{
    if (!model)
        return FD_FAIL_NULLS(model);
    if (!isfinite(x0))
        return FD_FAIL(FD_ENOTFINITE, "x0 is NaN or infinite (%g)", x0);
    if (!isfinite(v0))
        return FD_FAIL(FD_ENOTFINITE, "v0 is NaN or infinite (%g)", v0);
    model->x0 = x0;
    model->v0 = v0;
    return FD_OK;
}

fd_status fd_duffing_initial(const fd_duffing *model, double *x0, double *v0)
{
    if (!model || !x0 || !v0)
        return FD_FAIL_NULLS(model, x0, v0);
    *x0 = model->x0;
    *v0 = model->v0;
    return FD_OK;
}

fd_status fd_duffing_parameters(const fd_duffing *model, double *c, double *omega0, double *eps,
                                double *load_scale)
{
    if (!model)
        return FD_FAIL_NULLS(model);
    if (c)
        *c = model->c;
    if (omega0)
        *omega0 = model->omega0;
    if (eps)
        *eps = model->eps;
    if (load_scale)
        *load_scale = model->load_scale;
    return FD_OK;
}

fd_status fd_duffing_operator(const fd_duffing *model, const fd_frac **op)
{
    if (!model || !op)
        return FD_FAIL_NULLS(model, op);
    *op = model->op;
    return FD_OK;
}

fd_status fd_duffing_state_size(const fd_duffing *model, size_t *dim)
{
    if (!model || !dim)
        return FD_FAIL_NULLS(model, dim);
    *dim = 2 + fd__springpot_states(model->op);
    return FD_OK;
}

fd_status fd_duffing_initial_state(const fd_duffing *model, size_t dim, double *z)
{
    if (!model || !z)
        return FD_FAIL_NULLS(model, z);
    size_t expect = 0;
    fd_duffing_state_size(model, &expect);
    if (dim != expect)
        return FD_FAIL(FD_ESIZE, "dim = %zu must be %zu (fd_duffing_state_size)", dim, expect);
    z[0] = model->x0;
    z[1] = model->v0;
    for (size_t j = 2; j < dim; ++j)
        z[j] = 0.0;
    return FD_OK;
}
