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

void fd__forcing_lanes_loads(fd_forcing *const *loads, size_t W, uint64_t i, double h,
                             double *w, double *scratch)
{
    if (!scratch || i >= (uint64_t)4e15) {
        for (size_t l = 0; l < W; ++l) {
            double wl[3] = {0.0, 0.0, 0.0};
            if (loads[l])
                fd__forcing_step_loads_at(loads[l], i, h, wl);
            for (size_t s = 0; s < 3; ++s)
                w[s * W + l] = wl[s];
        }
        return;
    }
    fd_spectral *sp[FD_SPECTRAL_LANES_MAX];
    for (size_t l = 0; l < W; ++l)
        sp[l] = spectral_of(loads[l]);
    const double delta = 0.5 * h;
    /* Point by point, as fd__spectral_grid reads them: a step whose last
     * point opens the next block reads its first two from the current one. */
    for (size_t s = 0; s < 3; ++s) {
        const uint64_t n = 2 * i + s;
        fd_spectral *need[FD_SPECTRAL_LANES_MAX];
        size_t count = 0;
        for (size_t l = 0; l < W; ++l)
            if (!covers(sp[l], delta, n))
                need[count++] = sp[l];
        if (count)
            fd__spectral_fill_lanes(need, count, delta, n, scratch);
        for (size_t l = 0; l < W; ++l)
            w[s * W + l] = sp[l]->values[n - sp[l]->n0];
    }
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
