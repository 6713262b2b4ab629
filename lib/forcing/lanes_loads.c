/* SPDX-License-Identifier: MIT */
/* The loads of W lanes' steps (fd__forcing_lanes_loads): where every lane's
 * load is a spectral sum, or a modulated one, its blocks are made for all
 * lanes in one batched pair of transforms (the lanes of an ensemble reach
 * a block's end at the same step), which vectorises the FFT's short
 * strides and shares its passes. */
#include "forcing_impl.h"

/* The chirp-z spectral sum behind a load, or NULL. */
static fd_spectral *spectral_of(fd_forcing *f)
{
    if (f && f->kind == FD_FORCING_MODULATED)
        f = f->p.modulated.inner;
    return f && f->kind == FD_FORCING_SPECTRAL && f->p.spectral.use_fft ? &f->p.spectral : NULL;
}

size_t fd__forcing_lanes_scratch(fd_forcing *const *loads, size_t W)
{
    if (W < 2 || W > FD_SPECTRAL_LANES_MAX)
        return 0;
    const fd_spectral *first = spectral_of(loads[0]);
    if (!first)
        return 0;
    for (size_t l = 1; l < W; ++l) {
        const fd_spectral *sp = spectral_of(loads[l]);
        if (!sp || sp->P != first->P || sp->M != first->M || sp->block != first->block ||
            sp->dw != first->dw || sp->simd != first->simd)
            return 0;
    }
    return fd__spectral_lanes_scratch(first, W);
}

static int covers(const fd_spectral *sp, double delta, uint64_t n)
{
    return delta == sp->delta && sp->filled && n >= sp->n0 && n - sp->n0 < sp->block;
}

void fd__lanes_noise_init(fd_lanes_noise *nz, fd_forcing *const *loads, size_t W,
                          double *scratch)
{
    nz->W = W;
    nz->scratch = scratch;
    nz->n0 = nz->end = 0;
    nz->modulated = 0;
    for (size_t l = 0; scratch && l < W; ++l)
        nz->modulated |= loads[l]->kind == FD_FORCING_MODULATED;
}

/* The lanes' blocks for points n .. n + 2, filled where missing, read
 * point by point as fd__spectral_grid reads them: a step whose last point
 * opens the next block reads its first two from the current one. */
static void batched_loads(fd_lanes_noise *nz, fd_forcing *const *loads, uint64_t i, double h,
                          double *w)
{
    const size_t W = nz->W;
    fd_spectral *sp[FD_SPECTRAL_LANES_MAX];
    for (size_t l = 0; l < W; ++l)
        sp[l] = spectral_of(loads[l]);
    const double delta = 0.5 * h;
    for (size_t s = 0; s < 3; ++s) {
        const uint64_t n = 2 * i + s;
        fd_spectral *need[FD_SPECTRAL_LANES_MAX];
        size_t count = 0;
        for (size_t l = 0; l < W; ++l)
            if (!covers(sp[l], delta, n))
                need[count++] = sp[l];
        if (count)
            fd__spectral_fill_lanes(need, count, delta, n, nz->scratch);
        for (size_t l = 0; l < W; ++l)
            w[s * W + l] = sp[l]->values[n - sp[l]->n0];
    }
    /* The fast path's view: every lane holds the same block (they refill
     * together), else none. */
    nz->n0 = sp[0]->n0;
    nz->end = nz->n0 + sp[0]->block;
    for (size_t l = 0; l < W; ++l) {
        nz->values[l] = sp[l]->values;
        if (sp[l]->n0 != nz->n0)
            nz->end = 0;
    }
}

void fd__forcing_lanes_loads(fd_lanes_noise *nz, fd_forcing *const *loads, uint64_t i,
                             double h, double *w)
{
    const size_t W = nz->W;
    if (!nz->scratch || i >= (uint64_t)4e15) {
        for (size_t l = 0; l < W; ++l) {
            double wl[3] = {0.0, 0.0, 0.0};
            if (loads[l])
                fd__forcing_step_loads_at(loads[l], i, h, wl);
            for (size_t s = 0; s < 3; ++s)
                w[s * W + l] = wl[s];
        }
        return;
    }
    const uint64_t n = 2 * i;
    if (n >= nz->n0 && n + 2 < nz->end) {
        const size_t m = (size_t)(n - nz->n0);
        for (size_t l = 0; l < W; ++l) {
            const double *v = nz->values[l] + m;
            w[l] = v[0];
            w[W + l] = v[1];
            w[2 * W + l] = v[2];
        }
    } else {
        batched_loads(nz, loads, i, h, w);
    }
    if (!nz->modulated)
        return;
    /* fd__forcing_step_loads's modulation, at the same times. */
    const double t = (double)i * h;
    for (size_t l = 0; l < W; ++l)
        if (loads[l]->kind == FD_FORCING_MODULATED) {
            const fd_modulated *md = &loads[l]->p.modulated;
            w[l] *= fd__envelope_value(md, t);
            w[W + l] *= fd__envelope_value(md, t + 0.5 * h);
            w[2 * W + l] *= fd__envelope_value(md, t + h);
        }
}
