/* SPDX-License-Identifier: MIT */
/* Private: the fd_forcing handle, its kinds, and the per-step interface
 * the steppers use. */
#ifndef FD_FORCING_IMPL_H
#define FD_FORCING_IMPL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/alloc_internal.h"
#include "../core/fft.h"
#include "../rng/rng.h"
#include "fracdamp/forcing.h"

typedef enum fd_forcing_kind {
    FD_FORCING_CALLBACK,
    FD_FORCING_HARMONIC,
    FD_FORCING_SPECTRAL,
    FD_FORCING_WHITE,
    FD_FORCING_TABLE,
    FD_FORCING_MODULATED,
} fd_forcing_kind;

/* Values of the spectral sum on a uniform grid t_n = n delta are made in
 * blocks that start at multiples of the block length, so the value at n is a
 * function of n, not of the order of the calls. Two ways to fill a block:
 * - the rotation recurrence z_k <- z_k e^(i w_k delta) (7 flops per harmonic
 *   and point), re-anchored with direct cos/sin at every block start, for
 *   few harmonics and as the reference (FRACDAMP_KERNEL=reference);
 * - Bluestein's chirp-z transform: with w_k = k dw the block is
 *   y_m = sum_k a_k zeta^(k m), zeta = e^(i dw delta), a polynomial in zeta^m,
 *   and k m = (k^2 + m^2 - (m - k)^2) / 2 turns it into one convolution
 *   done by two FFTs of length P, which give two half-blocks of real values
 *   at once: ~80 flops per point instead of 7 M. */
#define FD_SPECTRAL_BLOCK 1024
#define FD_SPECTRAL_FFT_MIN 64     /* fewer harmonics: the recurrence is cheaper */
#define FD_SPECTRAL_FFT_MAX 65536  /* more: the FFT's memory (~7 P doubles) grows too big */
#define FD_SPECTRAL_SMALL 32       /* e^(i k theta0) = big_(k / 32) small_(k % 32) */

typedef struct fd_spectral {
    double amp;    /* sqrt(4 S0 dw) */
    double dw;     /* frequency step; w_k = k dw, k = 1..M */
    double period; /* 2 pi / dw: the sample repeats with it */
    size_t M;
    double *phase; /* M phases; one block with the arrays below */
    double *amp_k; /* per-harmonic amplitudes, or NULL: all equal to amp */
    double *base_k; /* Gaussian sums: the random-phase A_k = sqrt(2 S(w_k) dw); else NULL */
    int use_fft;
    fd_simd simd;
    size_t block;  /* grid points per block: FD_SPECTRAL_BLOCK or 2 (P - 2M) */
    /* Grid cache. */
    double delta;  /* grid step; 0 = no grid yet */
    uint64_t n0;   /* first grid index held in values[] */
    int filled;    /* values[] holds the block starting at n0 */
    double *values; /* `block` entries */
    /* Recurrence. */
    double *z_re, *z_im;     /* e^(i(w_k t + phi_k)) while generating */
    double *rot_re, *rot_im; /* e^(i w_k delta) */
    /* Chirp-z. */
    size_t P;
    fd_fft fft;
    int pre_ready;           /* pre[] matches the phases and delta */
    double *pre_re, *pre_im; /* A_k e^(i phi_k) zeta^(k^2/2), k = 1..M */
    double *prem_re, *prem_im; /* A_k e^(-i phi_k) zeta^(k^2/2) */
    double *bh_re, *bh_im;   /* FFT of the chirp zeta^(-j^2/2), divided by P */
    double *ch_re, *ch_im;   /* zeta^(m^2/2), m < block / 2 */
    double *x_re, *x_im, *y_re, *y_im; /* FFT data and work, P each */
    double *small_re[2], *small_im[2], *big_re[2], *big_im[2]; /* per half-block */
} fd_spectral;

/* The amplitudes of a spectral sum (fd__spectral_init). */
enum {
    FD_SPECTRAL_FLAT = 0,     /* one amplitude amp (white noise) */
    FD_SPECTRAL_COLOURED = 1, /* amp_k per harmonic, random phases */
    FD_SPECTRAL_GAUSSIAN = 2, /* amp_k and phase from two normals per harmonic, base_k */
};

/* Allocate the arrays for M harmonics of `mode` (above); the caller then
 * sets amp or fills amp_k (base_k), and draws the phases. */
fd_status fd__spectral_init(fd_spectral *sp, const fd_alloc_fns *fns, double dw, size_t M,
                            int mode);
void fd__spectral_release(fd_spectral *sp, const fd_alloc_fns *fns);
/* A copy of src with its own arrays (caches empty). */
fd_status fd__spectral_copy(fd_spectral *dst, const fd_spectral *src, const fd_alloc_fns *fns);
/* The sample (seed, sample): phases 2 pi u_k from the stream
 * fd__rng_seed(seed, sample), or for a Gaussian sum harmonic k from
 * fd__rng_normal_pair(fd__rng_key(seed, sample), k). */
void fd__spectral_draw(fd_spectral *sp, uint64_t seed, uint64_t sample);
/* A Gaussian harmonic's amplitude sqrt(S dw) hypot(a, b) from A = sqrt(2 S dw):
 * the random-phase load's A, so both report the same spectrum, bit for
 * bit (fd__forcing_spectrum, hence fd_moments_stationary_spectral). */
static inline double fd__gaussian_amplitude(double A, double a, double b)
{
    return A * (hypot(a, b) * 0.70710678118654752440);
}
/* Harmonic k of a Gaussian sum from its two normals: sqrt(S dw) (a cos +
 * b sin) as amp_k = fd__gaussian_amplitude, phase = atan2(-b, a). The caller empties
 * the caches (fd__spectral_changed). */
void fd__spectral_gaussian_harmonic(fd_spectral *sp, size_t k, double a, double b);
/* New phases or amplitudes: the grid cache and the chirp's inputs are stale. */
void fd__spectral_changed(fd_spectral *sp);
/* The direct sum at any t (reduced modulo the period first). */
double fd__spectral_direct(const fd_spectral *sp, double t);
/* The value at the grid point n delta, from the block cache: inline, as
 * steppers read three per step and a call that may refill cost ~30 % of
 * the noise (measured); the refill is out of line. */
double fd__spectral_refill(fd_spectral *sp, double delta, uint64_t n);
static inline double fd__spectral_grid(fd_spectral *sp, double delta, uint64_t n)
{
    if (delta == sp->delta && sp->filled && n >= sp->n0 && n - sp->n0 < sp->block)
        return sp->values[n - sp->n0];
    return fd__spectral_refill(sp, delta, n);
}

/* Lane batches (fd__spectral_fill_lanes): up to this many sums at once
 * (FD_LANES_MAX). */
#define FD_SPECTRAL_LANES_MAX 16

/* Doubles of scratch fd__spectral_fill_lanes needs for W sums like sp; 0
 * where sp does not use the chirp-z transform (nothing to batch). */
size_t fd__spectral_lanes_scratch(const fd_spectral *sp, size_t W);

/* For each of the W <= FD_SPECTRAL_LANES_MAX sums sp[] (each using the
 * chirp-z transform, all with the same M, dw and kernel: the lanes of an
 * ensemble), the block of grid step delta that holds point n, made in one
 * batched pair of transforms. Each sum's values are the bits
 * fd__spectral_refill gives it alone. */
void fd__spectral_fill_lanes(fd_spectral *const *sp, size_t W, double delta, uint64_t n,
                             double *scratch);

typedef struct fd_white {
    double sigma; /* sqrt(2 pi S0 / dt) */
    double dt;
    fd_rng_key key;
} fd_white;

typedef struct fd_table {
    size_t n;
    double *t, *f, *m; /* one block; m: spline second derivatives (cubic) */
    fd_interp interp;
    size_t last; /* interval of the previous lookup: steppers read in order */
} fd_table;

typedef enum fd_envelope_kind {
    FD_ENVELOPE_CALLBACK,
    FD_ENVELOPE_SHINOZUKA_SATO,
    FD_ENVELOPE_TRAPEZOID,
} fd_envelope_kind;

typedef struct fd_modulated {
    fd_forcing *inner; /* owned copy of the modulated load */
    fd_envelope_kind envelope;
    double prm[3]; /* preset parameters */
    fd_envelope_fn fn;
    void *user;
} fd_modulated;

/* The theta a white or spectral load was set to (fd_forcing_set_theta):
 * kept so fd_forcing_theta can give it back; the buffer stays for the
 * next set (no allocation while cap suffices). set = 0: the seeded sample. */
typedef struct fd_theta {
    double *v;
    size_t n, cap;
    int set;
} fd_theta;

struct fd_forcing {
    fd_forcing_kind kind;
    fd_alloc_fns alloc;
    uint64_t seed, sample; /* random kinds */
    fd_theta theta;        /* white and spectral kinds; a modulated load's is its inner's */
    union {
        struct {
            fd_forcing_fn fn;
            void *user;
        } callback;
        struct {
            double amplitude, omega;
        } harmonic;
        fd_spectral spectral;
        fd_white white;
        fd_table table;
        fd_modulated modulated;
    } p;
};

/* A modulated load's envelope g(t). */
double fd__envelope_value(const fd_modulated *md, double t);

/* A lane batch's loads, for fd__forcing_lanes_loads: the batching scratch
 * and which block every lane's noise holds (the lanes refill together). */
typedef struct fd_lanes_noise {
    size_t W;
    double *scratch; /* NULL: no batching, each lane reads its own load */
    const double *values[FD_SPECTRAL_LANES_MAX];
    uint64_t n0, end; /* grid points [n0, end) of every lane's values; end = 0: none */
    int modulated;    /* some lane's load is modulated noise */
} fd_lanes_noise;

/* Start a run of W <= FD_SPECTRAL_LANES_MAX lanes under loads[]; `scratch`
 * holds fd__forcing_lanes_scratch(loads, W) doubles, or is NULL. */
void fd__lanes_noise_init(fd_lanes_noise *nz, fd_forcing *const *loads, size_t W,
                          double *scratch);

/* The loads of step i of the lanes, lane l under loads[l] (NULL: none),
 * into w[s W + l]: each lane's are those fd__forcing_step_loads_at gives
 * (bit for bit); spectral blocks are made in batches, and read without a
 * per-lane cache check while every lane holds the same block. */
void fd__forcing_lanes_loads(fd_lanes_noise *nz, fd_forcing *const *loads, uint64_t i,
                             double h, double *w);
/* The scratch the lanes' loads can use: > 0 where they are all chirp-z
 * spectral sums (or modulated ones) of one shape, else 0. */
size_t fd__forcing_lanes_scratch(fd_forcing *const *loads, size_t W);

/* The harmonics of a spectral load, or of the load a modulated one
 * modulates: their number in *M and, where the arrays are not NULL, w_k and
 * the one-sided power S(w_k) dw = A_k^2 / 2 of each. FD_EBACKEND for any
 * other load. */
fd_status fd__forcing_spectrum(const fd_forcing *forcing, size_t *M, double *omega,
                               double *power);

/* A copy of src's theta state into dst (whose own is overwritten, not
 * freed): FD_OK or FD_ENOMEM (dst then holds none), `fn` naming the caller. */
fd_status fd__theta_copy(fd_forcing *dst, const fd_forcing *src, const char *fn);

/* An empty handle of `kind` on `fns`; `fn` names the public caller in an
 * out-of-memory message. */
fd_status fd__forcing_new(fd_forcing **out, fd_forcing_kind kind, const fd_alloc_fns *fns,
                          const char *fn);

/* A table's value at t (table.c): interpolated, 0 outside its times. */
double fd__table_value(fd_table *tb, double t);

/* f(t) anywhere, exact (the public fd_forcing_eval without checks). */
double fd__forcing_value(fd_forcing *forcing, double t);

/* The loads one RK4 step [t, t + h] needs: at t, t + h/2 and t + h. White
 * noise is held over the step: all three are the value of the step that
 * starts at t. Spectral noise on the grid t = i h comes from the grid cache. */
void fd__forcing_step_loads(fd_forcing *forcing, double t, double h, double out[3]);

/* The load at the node t_i = i h (Newmark). White noise: the value of step i. */
double fd__forcing_node_load(fd_forcing *forcing, uint64_t i, double h);

/* fd__forcing_step_loads at t = i h, the start of step i, without
 * recovering i from t: inline for the spectral load, which lane-batched
 * ensembles read W times per step. round((i h) / h) == i below 2^52, so
 * the values are those fd__forcing_step_loads reads. */
/* The value of white noise's step i, sigma theta_i: theta_i a pure
 * function of (seed, sample, i), or the theta set (0 past its end). */
static inline double fd__white_step(const fd_forcing *f, uint64_t i)
{
    const fd_white *w = &f->p.white;
    if (f->theta.set)
        return i < f->theta.n ? w->sigma * f->theta.v[i] : 0.0;
    double n0, n1;
    fd__rng_normal_pair(w->key, i / 2, &n0, &n1);
    return w->sigma * ((i & 1) ? n1 : n0);
}

static inline void fd__forcing_step_loads_at(fd_forcing *forcing, uint64_t i, double h,
                                             double out[3])
{
    /* White noise held over the step: its index is i itself where the step
     * is the noise's (floor(i h / h + 1e-6) == i exactly for i < 4e9:
     * i h / h is within i 2^-52 of i), without the division. */
    if (forcing->kind == FD_FORCING_WHITE && h == forcing->p.white.dt && i < (uint64_t)4e9) {
        out[0] = out[1] = out[2] = fd__white_step(forcing, i);
        return;
    }
    if (forcing->kind == FD_FORCING_SPECTRAL && i < (uint64_t)4e15) {
        fd_spectral *sp = &forcing->p.spectral;
        out[0] = fd__spectral_grid(sp, 0.5 * h, 2 * i);
        out[1] = fd__spectral_grid(sp, 0.5 * h, 2 * i + 1);
        out[2] = fd__spectral_grid(sp, 0.5 * h, 2 * i + 2);
        return;
    }
    fd__forcing_step_loads(forcing, (double)i * h, h, out);
}

#endif /* FD_FORCING_IMPL_H */
