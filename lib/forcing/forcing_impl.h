/* SPDX-License-Identifier: MIT */
/* Private: the fd_forcing handle, its kinds, and the per-step interface
 * the steppers use. */
#ifndef FD_FORCING_IMPL_H
#define FD_FORCING_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "../core/alloc_internal.h"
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
 * blocks of this many points by an exact rotation recurrence, re-anchored
 * with direct cos/sin at every block start so rounding cannot build up
 * beyond one block. */
#define FD_SPECTRAL_BLOCK 1024

typedef struct fd_spectral {
    double amp;    /* sqrt(4 S0 dw) */
    double dw;     /* frequency step; w_k = k dw, k = 1..M */
    double period; /* 2 pi / dw: the sample repeats with it */
    size_t M;
    double *phase; /* M phases in [0, 2 pi); one block with the arrays below */
    double *amp_k; /* per-harmonic amplitudes, or NULL: all equal to amp */
    /* Grid cache. */
    double delta;  /* grid step; 0 = no grid yet */
    uint64_t n0;   /* first grid index held in values[] */
    int filled;    /* values[] holds the block starting at n0 */
    double *values;             /* FD_SPECTRAL_BLOCK entries */
    double *z_re, *z_im;        /* e^(i(w_k t + phi_k)) while generating */
    double *rot_re, *rot_im;    /* e^(i w_k delta) */
} fd_spectral;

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

struct fd_forcing {
    fd_forcing_kind kind;
    fd_alloc_fns alloc;
    uint64_t seed, sample; /* random kinds */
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

/* f(t) anywhere, exact (the public fd_forcing_eval without checks). */
double fd__forcing_value(fd_forcing *forcing, double t);

/* The loads one RK4 step [t, t + h] needs: at t, t + h/2 and t + h. White
 * noise is held over the step: all three are the value of the step that
 * starts at t. Spectral noise on the grid t = i h comes from the grid cache. */
void fd__forcing_step_loads(fd_forcing *forcing, double t, double h, double out[3]);

/* The load at the node t_i = i h (Newmark). White noise: the value of step i. */
double fd__forcing_node_load(fd_forcing *forcing, uint64_t i, double h);

#endif /* FD_FORCING_IMPL_H */
