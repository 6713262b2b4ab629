/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "forcing_impl.h"

/* A white-noise step index absorbs the rounding of t = i dt. */
#define WHITE_INDEX_SLACK 1e-6

static fd_status forcing_new(fd_forcing **out, fd_forcing_kind kind, const fd_alloc_fns *fns)
{
    fd_forcing *f = fns->malloc_fn(sizeof *f, fns->user);
    if (!f)
        return FD_ENOMEM;
    memset(f, 0, sizeof *f);
    f->kind = kind;
    f->alloc = *fns;
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_create_callback(fd_forcing **out, fd_forcing_fn fn, void *user,
                                     const fd_allocator *alloc)
{
    if (!out || !fn)
        return FD_ENULL;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f;
    fd_status st = forcing_new(&f, FD_FORCING_CALLBACK, &fns);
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
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f;
    fd_status st = forcing_new(&f, FD_FORCING_HARMONIC, &fns);
    if (st != FD_OK)
        return st;
    f->p.harmonic.amplitude = amplitude;
    f->p.harmonic.omega = omega;
    *out = f;
    return FD_OK;
}

/* ---- Spectral representation, eq. (29) ---- */

static void spectral_set_block(fd_spectral *sp, double *block)
{
    const size_t M = sp->M;
    sp->phase = block;
    sp->z_re = block + M;
    sp->z_im = block + 2 * M;
    sp->rot_re = block + 3 * M;
    sp->rot_im = block + 4 * M;
    sp->values = block + 5 * M;
}

static size_t spectral_block_len(size_t M) { return 5 * M + FD_SPECTRAL_BLOCK; }

/* Phases from the sample's own stream, k = 1..M in order. */
static void spectral_draw(fd_spectral *sp, uint64_t seed, uint64_t sample)
{
    fd_rng rng;
    fd__rng_seed(&rng, seed, sample);
    for (size_t k = 0; k < sp->M; ++k)
        sp->phase[k] = 2.0 * FD_PI * fd__rng_uniform(&rng);
    sp->delta = 0.0;
    sp->filled = 0;
}

fd_status fd_forcing_create_spectral(fd_forcing **out, double S0, double dw, size_t M,
                                     uint64_t seed, uint64_t sample, const fd_allocator *alloc)
{
    if (!out)
        return FD_ENULL;
    if (!isfinite(S0) || !isfinite(dw))
        return FD_ENOTFINITE;
    if (!(S0 > 0.0) || !(dw > 0.0))
        return FD_EDOMAIN;
    if (M == 0 || M > FD_FORCING_MAX_HARMONICS)
        return FD_ESIZE;
    if (!isfinite(sqrt(4.0 * S0 * dw)) || !isfinite((double)M * dw))
        return FD_EDOMAIN;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    double *block = fd__alloc_array(&fns, spectral_block_len(M), sizeof(double));
    if (!block)
        return FD_ENOMEM;
    fd_forcing *f;
    fd_status st = forcing_new(&f, FD_FORCING_SPECTRAL, &fns);
    if (st != FD_OK) {
        fd__free(&fns, block);
        return st;
    }
    fd_spectral *sp = &f->p.spectral;
    sp->amp = sqrt(4.0 * S0 * dw);
    sp->dw = dw;
    sp->period = 2.0 * FD_PI / dw;
    sp->M = M;
    spectral_set_block(sp, block);
    f->seed = seed;
    f->sample = sample;
    spectral_draw(sp, seed, sample);
    *out = f;
    return FD_OK;
}

/* Direct sum, used off the grid. t is reduced modulo the period first: the
 * sum is exactly periodic and smaller arguments keep cos accurate. */
static double spectral_direct(const fd_spectral *sp, double t)
{
    const double tr = fmod(t, sp->period);
    double acc = 0.0;
    for (size_t k = 0; k < sp->M; ++k)
        acc += cos((double)(k + 1) * sp->dw * tr + sp->phase[k]);
    return sp->amp * acc;
}

/* Fill values[] with the grid points n0 .. n0 + BLOCK - 1. */
static void spectral_fill(fd_spectral *sp, uint64_t n0)
{
    const size_t M = sp->M;
    const double t0 = fmod((double)n0 * sp->delta, sp->period);
    for (size_t k = 0; k < M; ++k) {
        const double arg = (double)(k + 1) * sp->dw * t0 + sp->phase[k];
        sp->z_re[k] = cos(arg);
        sp->z_im[k] = sin(arg);
    }
    double *zr = sp->z_re, *zi = sp->z_im;
    const double *rr = sp->rot_re, *ri = sp->rot_im;
    for (size_t m = 0; m < FD_SPECTRAL_BLOCK; ++m) {
        /* Four partial sums in a fixed order: the same bits on every
         * machine, and room for the compiler to use vector adds. */
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        size_t k = 0;
        for (; k + 4 <= M; k += 4)
            for (size_t j = 0; j < 4; ++j)
                acc[j] += zr[k + j];
        for (; k < M; ++k)
            acc[0] += zr[k];
        sp->values[m] = sp->amp * ((acc[0] + acc[1]) + (acc[2] + acc[3]));
        for (k = 0; k < M; ++k) {
            const double re = zr[k] * rr[k] - zi[k] * ri[k];
            const double im = zr[k] * ri[k] + zi[k] * rr[k];
            zr[k] = re;
            zi[k] = im;
        }
    }
    sp->n0 = n0;
    sp->filled = 1;
}

static double spectral_grid(fd_spectral *sp, double delta, uint64_t n)
{
    if (delta != sp->delta) {
        sp->delta = delta;
        sp->filled = 0;
        for (size_t k = 0; k < sp->M; ++k) {
            const double arg = (double)(k + 1) * sp->dw * delta;
            sp->rot_re[k] = cos(arg);
            sp->rot_im[k] = sin(arg);
        }
    }
    if (!sp->filled || n < sp->n0 || n - sp->n0 >= FD_SPECTRAL_BLOCK) {
        /* Blocks start at multiples of the block length, so a given grid
         * point always comes out of the same recurrence: the value at n is
         * a function of n, not of the order of the calls. */
        spectral_fill(sp, n - n % FD_SPECTRAL_BLOCK);
    }
    return sp->values[n - sp->n0];
}

/* ---- Band-limited white noise ---- */

fd_status fd_forcing_create_white(fd_forcing **out, double S0, double dt, uint64_t seed,
                                  uint64_t sample, const fd_allocator *alloc)
{
    if (!out)
        return FD_ENULL;
    if (!isfinite(S0) || !isfinite(dt))
        return FD_ENOTFINITE;
    if (!(S0 > 0.0) || !(dt > 0.0) || !isfinite(sqrt(2.0 * FD_PI * S0 / dt)))
        return FD_EDOMAIN;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f;
    fd_status st = forcing_new(&f, FD_FORCING_WHITE, &fns);
    if (st != FD_OK)
        return st;
    f->p.white.sigma = sqrt(2.0 * FD_PI * S0 / dt);
    f->p.white.dt = dt;
    f->p.white.key = fd__rng_key(seed, sample);
    f->seed = seed;
    f->sample = sample;
    *out = f;
    return FD_OK;
}

/* The value of step i: a pure function of (seed, sample, i). */
static double white_step(const fd_white *w, uint64_t i)
{
    double n0, n1;
    fd__rng_normal_pair(w->key, i / 2, &n0, &n1);
    return w->sigma * ((i & 1) ? n1 : n0);
}

static uint64_t white_index(const fd_white *w, double t)
{
    const double s = floor(t / w->dt + WHITE_INDEX_SLACK);
    return s > 0.0 ? (uint64_t)s : 0;
}

/* ---- Common ---- */

void fd_forcing_free(fd_forcing **forcing)
{
    if (!forcing || !*forcing)
        return;
    fd_forcing *f = *forcing;
    const fd_alloc_fns fns = f->alloc;
    if (f->kind == FD_FORCING_SPECTRAL)
        fd__free(&fns, f->p.spectral.phase);
    fns.free_fn(f, fns.user);
    *forcing = NULL;
}

fd_status fd_forcing_clone(const fd_forcing *src, fd_forcing **out)
{
    if (!src || !out)
        return FD_ENULL;
    double *block = NULL;
    if (src->kind == FD_FORCING_SPECTRAL) {
        block = fd__alloc_array(&src->alloc, spectral_block_len(src->p.spectral.M),
                                sizeof(double));
        if (!block)
            return FD_ENOMEM;
    }
    fd_forcing *f;
    fd_status st = forcing_new(&f, src->kind, &src->alloc);
    if (st != FD_OK) {
        fd__free(&src->alloc, block);
        return st;
    }
    *f = *src;
    if (block) {
        spectral_set_block(&f->p.spectral, block);
        memcpy(f->p.spectral.phase, src->p.spectral.phase, src->p.spectral.M * sizeof(double));
        f->p.spectral.delta = 0.0;
        f->p.spectral.filled = 0;
    }
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_reseed(fd_forcing *forcing, uint64_t seed, uint64_t sample)
{
    if (!forcing)
        return FD_ENULL;
    forcing->seed = seed;
    forcing->sample = sample;
    if (forcing->kind == FD_FORCING_SPECTRAL)
        spectral_draw(&forcing->p.spectral, seed, sample);
    else if (forcing->kind == FD_FORCING_WHITE)
        forcing->p.white.key = fd__rng_key(seed, sample);
    return FD_OK;
}

double fd__forcing_value(fd_forcing *forcing, double t)
{
    switch (forcing->kind) {
    case FD_FORCING_CALLBACK:
        return forcing->p.callback.fn(t, forcing->p.callback.user);
    case FD_FORCING_HARMONIC:
        return forcing->p.harmonic.amplitude * cos(forcing->p.harmonic.omega * t);
    case FD_FORCING_SPECTRAL:
        return spectral_direct(&forcing->p.spectral, t);
    case FD_FORCING_WHITE:
        return white_step(&forcing->p.white, white_index(&forcing->p.white, t));
    }
    return NAN; /* unreachable: kinds are set only by the constructors */
}

void fd__forcing_step_loads(fd_forcing *forcing, double t, double h, double out[3])
{
    if (forcing->kind == FD_FORCING_WHITE) {
        out[0] = out[1] = out[2] = fd__forcing_value(forcing, t);
        return;
    }
    if (forcing->kind == FD_FORCING_SPECTRAL && t >= 0.0) {
        const double i = round(t / h);
        if (i * h == t && i < 4e15) {
            const uint64_t n = 2 * (uint64_t)i;
            fd_spectral *sp = &forcing->p.spectral;
            out[0] = spectral_grid(sp, 0.5 * h, n);
            out[1] = spectral_grid(sp, 0.5 * h, n + 1);
            out[2] = spectral_grid(sp, 0.5 * h, n + 2);
            return;
        }
    }
    out[0] = fd__forcing_value(forcing, t);
    out[1] = fd__forcing_value(forcing, t + 0.5 * h);
    out[2] = fd__forcing_value(forcing, t + h);
}

double fd__forcing_node_load(fd_forcing *forcing, uint64_t i, double h)
{
    switch (forcing->kind) {
    case FD_FORCING_SPECTRAL:
        return spectral_grid(&forcing->p.spectral, h, i);
    case FD_FORCING_WHITE:
        if (h == forcing->p.white.dt)
            return white_step(&forcing->p.white, i);
        break;
    case FD_FORCING_CALLBACK:
    case FD_FORCING_HARMONIC:
        break;
    }
    return fd__forcing_value(forcing, (double)i * h);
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

fd_status fd_forcing_values(fd_forcing *forcing, double delta, uint64_t first, size_t n,
                            double *values)
{
    if (!forcing || !values)
        return FD_ENULL;
    if (!isfinite(delta))
        return FD_ENOTFINITE;
    if (!(delta > 0.0))
        return FD_EDOMAIN;
    if (n == 0 || first > UINT64_MAX - n)
        return FD_ESIZE;
    for (size_t m = 0; m < n; ++m) {
        const uint64_t idx = first + m;
        values[m] = forcing->kind == FD_FORCING_SPECTRAL
                        ? spectral_grid(&forcing->p.spectral, delta, idx)
                        : fd__forcing_value(forcing, (double)idx * delta);
    }
    return FD_OK;
}
