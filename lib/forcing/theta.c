/* SPDX-License-Identifier: MIT */
/* Random loads as functions of standard-normal variables theta
 * (forcing.h, "Loads as functions of standard-normal variables"):
 *  - white noise: w_i = sigma theta_i, theta_i the normals of the stream;
 *  - spectral, random phase: phi_k = 2 pi U(theta_k), U = Phi on the
 *    uniforms' grid (normal.c), so the seed's theta gives its phases;
 *  - spectral, Gaussian amplitudes: two normals per harmonic;
 *  - modulated: its inner load's theta. */
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "../core/error.h"
#include "forcing_impl.h"
#include "normal.h"

/* The load whose theta a load's is (a modulated load's inner one). */
static fd_forcing *random_core(fd_forcing *f)
{
    while (f->kind == FD_FORCING_MODULATED)
        f = f->p.modulated.inner;
    return f;
}

static const char *kind_name(fd_forcing_kind kind)
{
    switch (kind) {
    case FD_FORCING_CALLBACK:
        return "callback";
    case FD_FORCING_HARMONIC:
        return "harmonic";
    case FD_FORCING_TABLE:
        return "tabulated";
    case FD_FORCING_SPECTRAL:
    case FD_FORCING_WHITE:
    case FD_FORCING_MODULATED:
        break;
    }
    return "random";
}

/* FD_OK for white and spectral loads, FD_EBACKEND for deterministic ones. */
static fd_status check_random(const fd_forcing *core, const char *fn)
{
    if (core->kind == FD_FORCING_SPECTRAL || core->kind == FD_FORCING_WHITE)
        return FD_OK;
    return fd__fail(FD_EBACKEND, fn, "a %s load is deterministic: no standard-normal variables",
                    kind_name(core->kind));
}

static fd_status check_t_end(double t_end, const char *fn)
{
    if (!isfinite(t_end))
        return fd__fail(FD_ENOTFINITE, fn, "t_end is NaN or infinite (%g)", t_end);
    if (t_end < 0.0)
        return fd__fail(FD_EDOMAIN, fn, "t_end = %g must be >= 0", t_end);
    return FD_OK;
}

/* d of a white or spectral load over [0, t_end] (t_end checked). */
static fd_status dimension(const fd_forcing *core, double t_end, size_t *dim, const char *fn)
{
    if (core->kind == FD_FORCING_SPECTRAL) {
        const fd_spectral *sp = &core->p.spectral;
        *dim = sp->base_k ? 2 * sp->M : sp->M;
        return FD_OK;
    }
    /* Steps 0 .. N, N = round(t_end / dt): RK4 reads 0 .. N - 1, Newmark's
     * nodes 0 .. N; any step t <= t_end reads falls in it. */
    const double n = round(t_end / core->p.white.dt);
    if (!(n < (double)FD_FORCING_MAX_THETA))
        return fd__fail(FD_ESIZE, fn, "t_end / dt = %g / %g needs more than %zu variables",
                        t_end, core->p.white.dt, FD_FORCING_MAX_THETA);
    *dim = (size_t)n + 1;
    return FD_OK;
}

fd_status fd_forcing_dimension(const fd_forcing *load, double t_end, size_t *dim)
{
    if (!load || !dim)
        return FD_FAIL_NULLS(load, dim);
    fd_status st = check_t_end(t_end, __func__);
    if (st != FD_OK)
        return st;
    const fd_forcing *core = random_core((fd_forcing *)load);
    st = check_random(core, __func__);
    return st != FD_OK ? st : dimension(core, t_end, dim, __func__);
}

/* The seeded sample's theta: the normals and uniforms the creators draw. */
static void seeded_theta(const fd_forcing *core, double *theta, size_t dim)
{
    if (core->kind == FD_FORCING_SPECTRAL && !core->p.spectral.base_k) {
        /* fd__spectral_draw's uniforms u = (next >> 11) 2^-53, cell by cell. */
        fd_rng rng;
        fd__rng_seed(&rng, core->seed, core->sample);
        for (size_t k = 0; k < dim; ++k)
            theta[k] = fd__normal_cell_inverse(fd__rng_next(&rng) >> 11);
        return;
    }
    /* White step i: normal i % 2 of pair i / 2; Gaussian harmonic k: pair k. */
    const fd_rng_key key = core->kind == FD_FORCING_WHITE
                               ? core->p.white.key
                               : fd__rng_key(core->seed, core->sample);
    for (size_t i = 0; i < dim; i += 2) {
        double n0, n1;
        fd__rng_normal_pair(key, i / 2, &n0, &n1);
        theta[i] = n0;
        if (i + 1 < dim)
            theta[i + 1] = n1;
    }
}

fd_status fd_forcing_theta(const fd_forcing *load, double t_end, double *theta, size_t dim)
{
    if (!load || !theta)
        return FD_FAIL_NULLS(load, theta);
    fd_status st = check_t_end(t_end, __func__);
    if (st != FD_OK)
        return st;
    const fd_forcing *core = random_core((fd_forcing *)load);
    st = check_random(core, __func__);
    size_t d = 0;
    if (st == FD_OK)
        st = dimension(core, t_end, &d, __func__);
    if (st != FD_OK)
        return st;
    if (dim != d)
        return FD_FAIL(FD_ESIZE, "dim = %zu, but the load has %zu variables over [0, %g]", dim,
                       d, t_end);
    if (!core->theta.set) {
        seeded_theta(core, theta, dim);
        return FD_OK;
    }
    /* White noise set with fewer values is 0 after them: theta 0 there. */
    const size_t n = core->theta.n < dim ? core->theta.n : dim;
    memcpy(theta, core->theta.v, n * sizeof(double));
    for (size_t i = n; i < dim; ++i)
        theta[i] = 0.0;
    return FD_OK;
}

/* FD_OK where the handle can take these dim values. */
static fd_status check_theta(const fd_forcing *core, const double *theta, size_t dim,
                             const char *fn)
{
    if (core->kind == FD_FORCING_SPECTRAL) {
        const fd_spectral *sp = &core->p.spectral;
        const size_t need = sp->base_k ? 2 * sp->M : sp->M;
        if (dim != need)
            return fd__fail(FD_ESIZE, fn, "dim = %zu, but the spectral load has %zu variables",
                            dim, need);
    } else if (dim == 0 || dim > FD_FORCING_MAX_THETA) {
        return fd__fail(FD_ESIZE, fn, "dim = %zu outside [1, %zu]", dim, FD_FORCING_MAX_THETA);
    }
    for (size_t i = 0; i < dim; ++i)
        if (!isfinite(theta[i]))
            return fd__fail(FD_ENOTFINITE, fn, "theta[%zu] is NaN or infinite (%g)", i,
                            theta[i]);
    if (core->kind == FD_FORCING_SPECTRAL && core->p.spectral.base_k) {
        const double *sd = core->p.spectral.base_k;
        for (size_t k = 0; 2 * k < dim; ++k)
            if (!isfinite(fd__gaussian_amplitude(sd[k], theta[2 * k], theta[2 * k + 1])))
                return fd__fail(FD_EDOMAIN, fn,
                                "theta[%zu], theta[%zu] = %g, %g overflow harmonic %zu's "
                                "amplitude",
                                2 * k, 2 * k + 1, theta[2 * k], theta[2 * k + 1], k + 1);
    }
    return FD_OK;
}

fd_status fd_forcing_set_theta(fd_forcing *load, const double *theta, size_t dim)
{
    if (!load || !theta)
        return FD_FAIL_NULLS(load, theta);
    fd_forcing *core = random_core(load);
    fd_status st = check_random(core, __func__);
    if (st == FD_OK)
        st = check_theta(core, theta, dim, __func__);
    if (st != FD_OK)
        return st;
    fd_theta *th = &core->theta;
    if (th->cap < dim) {
        /* The old values are not needed: a fresh buffer, the old one kept
         * until it succeeds so a failure leaves the handle as it was. */
        double *v = fd__alloc_array(&core->alloc, dim, sizeof(double));
        if (!v)
            return FD_FAIL_NOMEM();
        fd__free(&core->alloc, th->v);
        th->v = v;
        th->cap = dim;
    }
    memcpy(th->v, theta, dim * sizeof(double));
    th->n = dim;
    th->set = 1;
    if (core->kind != FD_FORCING_SPECTRAL)
        return FD_OK;
    fd_spectral *sp = &core->p.spectral;
    if (sp->base_k) {
        for (size_t k = 0; k < sp->M; ++k)
            fd__spectral_gaussian_harmonic(sp, k, theta[2 * k], theta[2 * k + 1]);
    } else {
        /* The expression fd__spectral_draw evaluates, on the same u. */
        for (size_t k = 0; k < sp->M; ++k)
            sp->phase[k] = 2.0 * FD_PI * ((double)fd__normal_cell(theta[k]) * 0x1.0p-53);
    }
    fd__spectral_changed(sp);
    return FD_OK;
}

fd_status fd__theta_copy(fd_forcing *dst, const fd_forcing *src, const char *fn)
{
    memset(&dst->theta, 0, sizeof dst->theta);
    if (!src->theta.set)
        return FD_OK;
    double *v = fd__alloc_array(&dst->alloc, src->theta.n, sizeof(double));
    if (!v)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    memcpy(v, src->theta.v, src->theta.n * sizeof(double));
    dst->theta.v = v;
    dst->theta.n = dst->theta.cap = src->theta.n;
    dst->theta.set = 1;
    return FD_OK;
}
