/* SPDX-License-Identifier: MIT */
#include <math.h>

#include "forcing_impl.h"

static fd_status forcing_new(fd_forcing **out, fd_forcing_kind kind, const fd_allocator *alloc)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f = fns.malloc_fn(sizeof *f, fns.user);
    if (!f)
        return FD_ENOMEM;
    f->kind = kind;
    f->alloc = fns;
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_create_callback(fd_forcing **out, fd_forcing_fn fn, void *user,
                                     const fd_allocator *alloc)
{
    if (!out || !fn)
        return FD_ENULL;
    fd_forcing *f;
    fd_status st = forcing_new(&f, FD_FORCING_CALLBACK, alloc);
    if (st != FD_OK)
        return st;
    f->p.callback.fn = fn;
    f->p.callback.user = user;
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_create_harmonic(fd_forcing **out, double amplitude, double omega,
                                     const fd_allocator *alloc)
{
    if (!out)
        return FD_ENULL;
    if (!isfinite(amplitude) || !isfinite(omega))
        return FD_ENOTFINITE;
    if (omega < 0.0)
        return FD_EDOMAIN;
    fd_forcing *f;
    fd_status st = forcing_new(&f, FD_FORCING_HARMONIC, alloc);
    if (st != FD_OK)
        return st;
    f->p.harmonic.amplitude = amplitude;
    f->p.harmonic.omega = omega;
    *out = f;
    return FD_OK;
}

void fd_forcing_free(fd_forcing **forcing)
{
    if (!forcing || !*forcing)
        return;
    const fd_alloc_fns fns = (*forcing)->alloc;
    fns.free_fn(*forcing, fns.user);
    *forcing = NULL;
}

double fd__forcing_value(fd_forcing *forcing, double t)
{
    switch (forcing->kind) {
    case FD_FORCING_CALLBACK:
        return forcing->p.callback.fn(t, forcing->p.callback.user);
    case FD_FORCING_HARMONIC:
        return forcing->p.harmonic.amplitude * cos(forcing->p.harmonic.omega * t);
    }
    return NAN; /* unreachable: kinds are set only by the constructors */
}

fd_status fd_forcing_eval(fd_forcing *forcing, double t, double *value)
{
    if (!forcing || !value)
        return FD_ENULL;
    if (!isfinite(t))
        return FD_ENOTFINITE;
    *value = fd__forcing_value(forcing, t);
    return FD_OK;
}
