/* SPDX-License-Identifier: MIT */
/*
 * ETD-RK4 (Cox & Matthews, J. Comput. Phys. 176, 2002) on z' = L z + N(t, z)
 * with L = diag(0, 0, -r_1 .. -r_n). For a component with L = lambda and
 * z = lambda h:
 *     a = e^(z/2) u + Q N(u),        b = e^(z/2) u + Q N(a),
 *     c = e^(z/2) a + Q (2 N(b) - N(u)),
 *     u+ = e^z u + f1 N(u) + 2 f2 (N(a) + N(b)) + f3 N(c),
 * Q = (h/2) phi_1(z/2), f1 = h (phi_1 - 3 phi_2 + 4 phi_3),
 * f2 = h (phi_2 - 2 phi_3), f3 = h (-phi_2 + 4 phi_3), all at z.
 * At lambda = 0: Q = h/2 and f1 = f2 = f3 = h/6, which is classic RK4; so
 * x and x' follow classic RK4, and for the states N is simply x'.
 *
 * The step itself is system_kernel.c's, for the Duffing model (its one-DOF
 * system) and any fd_system alike.
 *
 * Fused form (as for RK4, bank_kernel.h): N does not depend on u, and
 * E2^2 = E, so the stage states are
 *     a = E2 u + Q v,  b = E2 u + Q v_a,  c = E u + (E2 Q - Q) v + 2 Q v_b,
 * and the bank forces are dot products of u with w, w E2, w E plus the
 * scalars sum w Q and sum w (E2 Q - Q) times stage velocities; the update is
 * u <- E u + f1 v + 2 f2 (v_a + v_b) + f3 v_c.
 */
#include <math.h>
#include <string.h>

#include "../model/duffing_impl.h"
#include "fracdamp/etd4.h"
#include "system_kernel.h"
#include "../core/error.h"

struct fd_etd4 {
    fd_alloc_fns alloc;
    fd_syskernel *sys;
};

static fd_status etd4_for_system(fd_etd4 **out, const fd_system *system, fd_forcing *forcing,
                                 const fd_alloc_fns *fns, const char *fn)
{
    fd_etd4 *s = fns->malloc_fn(sizeof *s, fns->user);
    if (!s)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    s->alloc = *fns;
    fd_status st = fd__syskernel_create(&s->sys, system, FD_SK_ETD4, forcing, fns);
    if (st != FD_OK) {
        fns->free_fn(s, fns->user);
        return fd__fail_as(st, fn);
    }
    *out = s;
    return FD_OK;
}

fd_status fd_etd4_create(fd_etd4 **out, const fd_duffing *model, fd_forcing *forcing,
                         const fd_allocator *alloc)
{
    if (!out || !model)
        return FD_FAIL_NULLS(out, model);
    fd_frac_backend backend = FD_FRAC_GL;
    fd_frac_get_backend(model->op, &backend);
    if (backend != FD_FRAC_MAXWELL)
        return FD_FAIL(FD_EBACKEND, "model's operator is not a Maxwell bank (backend is GL): "
                                    "use fd_newmark");
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_system *system = NULL;
    fd_status st = fd__system_from_duffing(model, &fns, &system);
    if (st != FD_OK)
        st = st == FD_ENOMEM ? FD_FAIL_NOMEM() : fd__fail_as(st, __func__);
    else
        st = etd4_for_system(out, system, forcing, &fns, __func__);
    fd_system_free(&system);
    return st;
}

fd_status fd_etd4_create_system(fd_etd4 **out, const fd_system *system, fd_forcing *forcing,
                                const fd_allocator *alloc)
{
    if (!out || !system)
        return FD_FAIL_NULLS(out, system);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    return etd4_for_system(out, system, forcing, &fns, __func__);
}

void fd_etd4_free(fd_etd4 **stepper)
{
    if (!stepper || !*stepper)
        return;
    fd_etd4 *s = *stepper;
    const fd_alloc_fns fns = s->alloc;
    fd__syskernel_free(&s->sys);
    fns.free_fn(s, fns.user);
    *stepper = NULL;
}

fd_status fd_etd4_step(fd_etd4 *stepper, double t, double h, double *z)
{
    if (!stepper || !z)
        return FD_FAIL_NULLS(stepper, z);
    if (!isfinite(t))
        return FD_FAIL(FD_ENOTFINITE, "t is NaN or infinite (%g)", t);
    if (!isfinite(h))
        return FD_FAIL(FD_ENOTFINITE, "h is NaN or infinite (%g)", h);
    if (!(h > 0.0))
        return FD_FAIL(FD_EDOMAIN, "h = %g must be > 0", h);
    return fd__fail_as(fd__syskernel_step(stepper->sys, t, h, z), __func__);
}
