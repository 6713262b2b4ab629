/* SPDX-License-Identifier: MIT */
#include <inttypes.h>
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "forcing_impl.h"
#include "../core/error.h"

/* A white-noise step index absorbs the rounding of t = i dt. */
#define WHITE_INDEX_SLACK 1e-6

fd_status fd__forcing_new(fd_forcing **out, fd_forcing_kind kind, const fd_alloc_fns *fns,
                          const char *fn)
{
    fd_forcing *f = fns->malloc_fn(sizeof *f, fns->user);
    if (!f)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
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
        return FD_FAIL_NULLS(out, fn);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f;
    fd_status st = fd__forcing_new(&f, FD_FORCING_CALLBACK, &fns, __func__);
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
        return FD_FAIL_NULLS(out);
    if (!isfinite(amplitude))
        return FD_FAIL(FD_ENOTFINITE, "amplitude is NaN or infinite (%g)", amplitude);
    if (!isfinite(omega))
        return FD_FAIL(FD_ENOTFINITE, "omega is NaN or infinite (%g)", omega);
    if (omega < 0.0)
        return FD_FAIL(FD_EDOMAIN, "omega = %g must be >= 0", omega);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f;
    fd_status st = fd__forcing_new(&f, FD_FORCING_HARMONIC, &fns, __func__);
    if (st != FD_OK)
        return st;
    f->p.harmonic.amplitude = amplitude;
    f->p.harmonic.omega = omega;
    *out = f;
    return FD_OK;
}

/* ---- Spectral representation, eq. (29): arrays and grid in spectral.c ---- */

fd_status fd_forcing_create_spectral(fd_forcing **out, double S0, double dw, size_t M,
                                     uint64_t seed, uint64_t sample, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    if (!isfinite(S0))
        return FD_FAIL(FD_ENOTFINITE, "S0 is NaN or infinite (%g)", S0);
    if (!isfinite(dw))
        return FD_FAIL(FD_ENOTFINITE, "dw is NaN or infinite (%g)", dw);
    if (!(S0 > 0.0))
        return FD_FAIL(FD_EDOMAIN, "S0 = %g must be > 0", S0);
    if (!(dw > 0.0))
        return FD_FAIL(FD_EDOMAIN, "dw = %g must be > 0", dw);
    if (M == 0 || M > FD_FORCING_MAX_HARMONICS)
        return FD_FAIL(FD_ESIZE, "M = %zu outside [1, %zu]", M, FD_FORCING_MAX_HARMONICS);
    if (!isfinite(sqrt(4.0 * S0 * dw)))
        return FD_FAIL(FD_EDOMAIN, "S0 = %g with dw = %g overflows the amplitude sqrt(4 S0 dw)",
                       S0, dw);
    if (!isfinite((double)M * dw))
        return FD_FAIL(FD_EDOMAIN, "M dw = %zu * %g overflows", M, dw);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_spectral sp;
    fd_status st = fd__spectral_init(&sp, &fns, dw, M, FD_SPECTRAL_FLAT);
    if (st != FD_OK)
        return FD_FAIL(st, "out of memory"); /* its only failure */
    fd_forcing *f;
    st = fd__forcing_new(&f, FD_FORCING_SPECTRAL, &fns, __func__);
    if (st != FD_OK) {
        fd__spectral_release(&sp, &fns);
        return st;
    }
    sp.amp = sqrt(4.0 * S0 * dw);
    fd__spectral_draw(&sp, seed, sample);
    f->p.spectral = sp;
    f->seed = seed;
    f->sample = sample;
    *out = f;
    return FD_OK;
}

/* A spectral load of PSD psd with A_k = sqrt(2 S dw): random phases (mode
 * FD_SPECTRAL_COLOURED, amp_k = A_k) or Gaussian amplitudes
 * (FD_SPECTRAL_GAUSSIAN, base_k = A_k); api names the public caller. */
static fd_status spectral_psd_new(fd_forcing **out, fd_psd_fn psd, void *user, double dw,
                                  size_t M, uint64_t seed, uint64_t sample,
                                  const fd_allocator *alloc, int mode, const char *api)
{
    if (!isfinite(dw))
        return fd__fail(FD_ENOTFINITE, api, "dw is NaN or infinite (%g)", dw);
    if (!(dw > 0.0))
        return fd__fail(FD_EDOMAIN, api, "dw = %g must be > 0", dw);
    if (M == 0 || M > FD_FORCING_MAX_HARMONICS)
        return fd__fail(FD_ESIZE, api, "M = %zu outside [1, %zu]", M, FD_FORCING_MAX_HARMONICS);
    if (!isfinite((double)M * dw))
        return fd__fail(FD_EDOMAIN, api, "M dw = %zu * %g overflows", M, dw);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_spectral sp;
    fd_status st = fd__spectral_init(&sp, &fns, dw, M, mode);
    if (st != FD_OK)
        return fd__fail(st, api, "out of memory"); /* its only failure */
    double *amp = mode == FD_SPECTRAL_GAUSSIAN ? sp.base_k : sp.amp_k;
    for (size_t k = 0; k < M; ++k) {
        const double w = (double)(k + 1) * dw, S = psd(w, user);
        amp[k] = sqrt(2.0 * S * dw);
        if (!(S >= 0.0) || !isfinite(amp[k])) {
            fd__spectral_release(&sp, &fns);
            return fd__fail(FD_EDOMAIN, api, "psd(%g) = %g must be finite and >= 0", w, S);
        }
    }
    fd_forcing *f;
    st = fd__forcing_new(&f, FD_FORCING_SPECTRAL, &fns, api);
    if (st != FD_OK) {
        fd__spectral_release(&sp, &fns);
        return st;
    }
    sp.amp = 0.0;
    fd__spectral_draw(&sp, seed, sample);
    f->p.spectral = sp;
    f->seed = seed;
    f->sample = sample;
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_create_spectral_psd(fd_forcing **out, fd_psd_fn psd, void *user, double dw,
                                         size_t M, uint64_t seed, uint64_t sample,
                                         const fd_allocator *alloc)
{
    if (!out || !psd)
        return FD_FAIL_NULLS(out, psd);
    return spectral_psd_new(out, psd, user, dw, M, seed, sample, alloc, FD_SPECTRAL_COLOURED,
                            __func__);
}

fd_status fd_forcing_create_spectral_gaussian(fd_forcing **out, fd_psd_fn psd, void *user,
                                              double dw, size_t M, uint64_t seed,
                                              uint64_t sample, const fd_allocator *alloc)
{
    if (!out || !psd)
        return FD_FAIL_NULLS(out, psd);
    return spectral_psd_new(out, psd, user, dw, M, seed, sample, alloc, FD_SPECTRAL_GAUSSIAN,
                            __func__);
}

/* ---- Band-limited white noise ---- */

fd_status fd_forcing_create_white(fd_forcing **out, double S0, double dt, uint64_t seed,
                                  uint64_t sample, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    if (!isfinite(S0))
        return FD_FAIL(FD_ENOTFINITE, "S0 is NaN or infinite (%g)", S0);
    if (!isfinite(dt))
        return FD_FAIL(FD_ENOTFINITE, "dt is NaN or infinite (%g)", dt);
    if (!(S0 > 0.0))
        return FD_FAIL(FD_EDOMAIN, "S0 = %g must be > 0", S0);
    if (!(dt > 0.0))
        return FD_FAIL(FD_EDOMAIN, "dt = %g must be > 0", dt);
    if (!isfinite(sqrt(2.0 * FD_PI * S0 / dt)))
        return FD_FAIL(FD_EDOMAIN, "S0 / dt = %g / %g overflows sigma = sqrt(2 pi S0 / dt)", S0,
                       dt);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *f;
    fd_status st = fd__forcing_new(&f, FD_FORCING_WHITE, &fns, __func__);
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

static uint64_t white_index(const fd_white *w, double t)
{
    const double s = floor(t / w->dt + WHITE_INDEX_SLACK);
    return s > 0.0 ? (uint64_t)s : 0;
}

/* ---- Uniformly modulated loads ---- */

static fd_status forcing_clone(const fd_forcing *src, const fd_alloc_fns *fns,
                               fd_forcing **out, const char *api);

/* api: the public function, for a failure's message. */
static fd_status modulated_new(fd_forcing **out, const fd_forcing *inner,
                               fd_envelope_kind envelope, const double prm[3], fd_envelope_fn fn,
                               void *user, const fd_allocator *alloc, const char *api)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_forcing *copy;
    fd_status st = forcing_clone(inner, &fns, &copy, api);
    if (st != FD_OK)
        return st;
    fd_forcing *f;
    st = fd__forcing_new(&f, FD_FORCING_MODULATED, &fns, api);
    if (st != FD_OK) {
        fd_forcing_free(&copy);
        return st;
    }
    fd_modulated *md = &f->p.modulated;
    md->inner = copy;
    md->envelope = envelope;
    memcpy(md->prm, prm, sizeof md->prm);
    md->fn = fn;
    md->user = user;
    f->seed = inner->seed;
    f->sample = inner->sample;
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_create_modulated(fd_forcing **out, const fd_forcing *inner,
                                      fd_envelope_fn fn, void *user, const fd_allocator *alloc)
{
    if (!out || !inner || !fn)
        return FD_FAIL_NULLS(out, inner, fn);
    const double none[3] = {0.0, 0.0, 0.0};
    return modulated_new(out, inner, FD_ENVELOPE_CALLBACK, none, fn, user, alloc, __func__);
}

fd_status fd_forcing_create_shinozuka_sato(fd_forcing **out, const fd_forcing *inner, double b1,
                                           double b2, const fd_allocator *alloc)
{
    if (!out || !inner)
        return FD_FAIL_NULLS(out, inner);
    if (!isfinite(b1))
        return FD_FAIL(FD_ENOTFINITE, "b1 is NaN or infinite (%g)", b1);
    if (!isfinite(b2))
        return FD_FAIL(FD_ENOTFINITE, "b2 is NaN or infinite (%g)", b2);
    if (!(b1 > 0.0))
        return FD_FAIL(FD_EDOMAIN, "b1 = %g must be > 0", b1);
    if (!(b2 > b1))
        return FD_FAIL(FD_EDOMAIN, "b2 = %g must be > b1 = %g", b2, b1);
    const double prm[3] = {b1, b2, 0.0};
    return modulated_new(out, inner, FD_ENVELOPE_SHINOZUKA_SATO, prm, NULL, NULL, alloc,
                         __func__);
}

fd_status fd_forcing_create_trapezoid(fd_forcing **out, const fd_forcing *inner, double t1,
                                      double t2, double t3, const fd_allocator *alloc)
{
    if (!out || !inner)
        return FD_FAIL_NULLS(out, inner);
    if (!isfinite(t1))
        return FD_FAIL(FD_ENOTFINITE, "t1 is NaN or infinite (%g)", t1);
    if (!isfinite(t2))
        return FD_FAIL(FD_ENOTFINITE, "t2 is NaN or infinite (%g)", t2);
    if (!isfinite(t3))
        return FD_FAIL(FD_ENOTFINITE, "t3 is NaN or infinite (%g)", t3);
    if (!(t1 >= 0.0))
        return FD_FAIL(FD_EDOMAIN, "t1 = %g must be >= 0", t1);
    if (!(t2 >= t1))
        return FD_FAIL(FD_EDOMAIN, "t2 = %g must be >= t1 = %g", t2, t1);
    if (!(t3 > t2))
        return FD_FAIL(FD_EDOMAIN, "t3 = %g must be > t2 = %g", t3, t2);
    const double prm[3] = {t1, t2, t3};
    return modulated_new(out, inner, FD_ENVELOPE_TRAPEZOID, prm, NULL, NULL, alloc, __func__);
}

double fd__envelope_value(const fd_modulated *md, double t)
{
    switch (md->envelope) {
    case FD_ENVELOPE_SHINOZUKA_SATO:
        return fd_envelope_shinozuka_sato(t, md->prm[0], md->prm[1]);
    case FD_ENVELOPE_TRAPEZOID:
        return fd_envelope_trapezoid(t, md->prm[0], md->prm[1], md->prm[2]);
    case FD_ENVELOPE_CALLBACK:
        break;
    }
    return md->fn(t, md->user);
}

/* ---- Common ---- */

void fd_forcing_free(fd_forcing **forcing)
{
    if (!forcing || !*forcing)
        return;
    fd_forcing *f = *forcing;
    const fd_alloc_fns fns = f->alloc;
    if (f->kind == FD_FORCING_SPECTRAL)
        fd__spectral_release(&f->p.spectral, &fns);
    if (f->kind == FD_FORCING_TABLE)
        fd__free(&fns, f->p.table.t);
    if (f->kind == FD_FORCING_MODULATED)
        fd_forcing_free(&f->p.modulated.inner);
    fd__free(&fns, f->theta.v);
    fns.free_fn(f, fns.user);
    *forcing = NULL;
}

/* A copy of src whose memory comes from `fns`; api names the public
 * function in a failure's message. */
static fd_status forcing_clone(const fd_forcing *src, const fd_alloc_fns *fns, fd_forcing **out,
                               const char *api)
{
    if (src->kind == FD_FORCING_MODULATED) {
        const fd_modulated *md = &src->p.modulated;
        fd_forcing *f;
        const fd_allocator hook = {*fns};
        fd_status st = modulated_new(&f, md->inner, md->envelope, md->prm, md->fn, md->user,
                                     &hook, api);
        if (st == FD_OK)
            *out = f;
        return st;
    }
    if (src->kind == FD_FORCING_SPECTRAL) {
        fd_spectral sp;
        fd_status st = fd__spectral_copy(&sp, &src->p.spectral, fns);
        if (st != FD_OK)
            return fd__fail(st, api, "out of memory"); /* its only failure */
        fd_forcing *f;
        st = fd__forcing_new(&f, src->kind, fns, api);
        if (st != FD_OK) {
            fd__spectral_release(&sp, fns);
            return st;
        }
        *f = *src;
        f->alloc = *fns;
        f->p.spectral = sp;
        st = fd__theta_copy(f, src, api);
        if (st != FD_OK) {
            fd_forcing_free(&f);
            return st;
        }
        *out = f;
        return FD_OK;
    }
    double *block = NULL;
    if (src->kind == FD_FORCING_TABLE) {
        block = fd__alloc_array(fns, src->p.table.n, 4 * sizeof(double));
        if (!block)
            return fd__fail(FD_ENOMEM, api, "out of memory");
    }
    fd_forcing *f;
    fd_status st = fd__forcing_new(&f, src->kind, fns, api);
    if (st != FD_OK) {
        fd__free(fns, block);
        return st;
    }
    *f = *src;
    f->alloc = *fns;
    if (block) {
        const size_t n = src->p.table.n;
        memcpy(block, src->p.table.t, 3 * n * sizeof(double)); /* t, f, m are contiguous */
        f->p.table.t = block;
        f->p.table.f = block + n;
        f->p.table.m = block + 2 * n;
        f->p.table.last = 0;
    }
    st = fd__theta_copy(f, src, api);
    if (st != FD_OK) {
        fd_forcing_free(&f);
        return st;
    }
    *out = f;
    return FD_OK;
}

fd_status fd_forcing_clone(const fd_forcing *src, fd_forcing **out)
{
    if (!src || !out)
        return FD_FAIL_NULLS(src, out);
    return forcing_clone(src, &src->alloc, out, __func__);
}

fd_status fd_forcing_reseed(fd_forcing *forcing, uint64_t seed, uint64_t sample)
{
    if (!forcing)
        return FD_FAIL_NULLS(forcing);
    forcing->seed = seed;
    forcing->sample = sample;
    forcing->theta.set = 0; /* back to the seeded stream; the buffer stays */
    if (forcing->kind == FD_FORCING_SPECTRAL)
        fd__spectral_draw(&forcing->p.spectral, seed, sample);
    else if (forcing->kind == FD_FORCING_WHITE)
        forcing->p.white.key = fd__rng_key(seed, sample);
    else if (forcing->kind == FD_FORCING_MODULATED)
        return fd_forcing_reseed(forcing->p.modulated.inner, seed, sample);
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
        return fd__spectral_direct(&forcing->p.spectral, t);
    case FD_FORCING_WHITE:
        return fd__white_step(forcing, white_index(&forcing->p.white, t));
    case FD_FORCING_TABLE:
        return fd__table_value(&forcing->p.table, t);
    case FD_FORCING_MODULATED:
        return fd__envelope_value(&forcing->p.modulated, t) *
               fd__forcing_value(forcing->p.modulated.inner, t);
    }
    return NAN; /* unreachable: kinds are set only by the constructors */
}

void fd__forcing_step_loads(fd_forcing *forcing, double t, double h, double out[3])
{
    if (forcing->kind == FD_FORCING_WHITE) {
        out[0] = out[1] = out[2] = fd__forcing_value(forcing, t);
        return;
    }
    if (forcing->kind == FD_FORCING_MODULATED) {
        /* The inner load on its own fast path, then g at the same times. */
        const fd_modulated *md = &forcing->p.modulated;
        fd__forcing_step_loads(md->inner, t, h, out);
        out[0] *= fd__envelope_value(md, t);
        out[1] *= fd__envelope_value(md, t + 0.5 * h);
        out[2] *= fd__envelope_value(md, t + h);
        return;
    }
    if (forcing->kind == FD_FORCING_SPECTRAL && t >= 0.0) {
        const double i = round(t / h);
        if (i * h == t && i < 4e15) {
            const uint64_t n = 2 * (uint64_t)i;
            fd_spectral *sp = &forcing->p.spectral;
            out[0] = fd__spectral_grid(sp, 0.5 * h, n);
            out[1] = fd__spectral_grid(sp, 0.5 * h, n + 1);
            out[2] = fd__spectral_grid(sp, 0.5 * h, n + 2);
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
        return fd__spectral_grid(&forcing->p.spectral, h, i);
    case FD_FORCING_WHITE:
        if (h == forcing->p.white.dt)
            return fd__white_step(forcing, i);
        break;
    case FD_FORCING_MODULATED:
        return fd__envelope_value(&forcing->p.modulated, (double)i * h) *
               fd__forcing_node_load(forcing->p.modulated.inner, i, h);
    case FD_FORCING_CALLBACK:
    case FD_FORCING_HARMONIC:
    case FD_FORCING_TABLE:
        break;
    }
    return fd__forcing_value(forcing, (double)i * h);
}

fd_status fd_forcing_eval(fd_forcing *forcing, double t, double *value)
{
    if (!forcing || !value)
        return FD_FAIL_NULLS(forcing, value);
    if (!isfinite(t))
        return FD_FAIL(FD_ENOTFINITE, "t is NaN or infinite (%g)", t);
    *value = fd__forcing_value(forcing, t);
    return FD_OK;
}

/* f(n delta) through the steppers' path: spectral sums from the grid cache,
 * modulated loads from their inner load's path. */
static double grid_value(fd_forcing *forcing, double delta, uint64_t n)
{
    if (forcing->kind == FD_FORCING_SPECTRAL)
        return fd__spectral_grid(&forcing->p.spectral, delta, n);
    if (forcing->kind == FD_FORCING_MODULATED)
        return fd__envelope_value(&forcing->p.modulated, (double)n * delta) *
               grid_value(forcing->p.modulated.inner, delta, n);
    return fd__forcing_value(forcing, (double)n * delta);
}

fd_status fd_forcing_values(fd_forcing *forcing, double delta, uint64_t first, size_t n,
                            double *values)
{
    if (!forcing || !values)
        return FD_FAIL_NULLS(forcing, values);
    if (!isfinite(delta))
        return FD_FAIL(FD_ENOTFINITE, "delta is NaN or infinite (%g)", delta);
    if (!(delta > 0.0))
        return FD_FAIL(FD_EDOMAIN, "delta = %g must be > 0", delta);
    if (n == 0)
        return FD_FAIL(FD_ESIZE, "n = 0 must be >= 1");
    if (first > UINT64_MAX - n)
        return FD_FAIL(FD_ESIZE, "first + n = %" PRIu64 " + %zu overflows uint64_t", first, n);
    for (size_t m = 0; m < n; ++m)
        values[m] = grid_value(forcing, delta, first + m);
    return FD_OK;
}

fd_status fd__forcing_spectrum(const fd_forcing *forcing, size_t *M, double *omega,
                               double *power)
{
    while (forcing->kind == FD_FORCING_MODULATED)
        forcing = forcing->p.modulated.inner;
    if (forcing->kind != FD_FORCING_SPECTRAL)
        return FD_EBACKEND;
    const fd_spectral *sp = &forcing->p.spectral;
    *M = sp->M;
    for (size_t k = 0; k < sp->M; ++k) {
        /* A Gaussian sum's process, not its sample: the random phase's A_k. */
        const double amp = sp->base_k ? sp->base_k[k] : sp->amp_k ? sp->amp_k[k] : sp->amp;
        if (omega)
            omega[k] = (double)(k + 1) * sp->dw;
        if (power)
            power[k] = 0.5 * amp * amp;
    }
    return FD_OK;
}
