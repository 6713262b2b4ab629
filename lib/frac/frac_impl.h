/* SPDX-License-Identifier: MIT */
/* Private: the fd_frac handle and the backend table behind it. The table is
 * never exposed, so backends can be added or changed without an soname bump. */
#ifndef FD_FRAC_IMPL_H
#define FD_FRAC_IMPL_H

#include <stddef.h>

#include "../core/alloc_internal.h"
#include "fracdamp/frac.h"

typedef struct fd_maxwell {
    size_t n;
    /* One block of 7n doubles: the bank (y, dy, rate, weight) and the stream
     * state (u, decay, gain), so a handle is one allocation and a stream
     * never allocates. */
    double *y, *dy, *rate, *weight;
    double *u, *decay, *gain;
    double x_prev;
    /* Analytic tails of the y-integral outside the nodes:
     * D^a x += k_elastic (x - x_0) + k_viscous x'. Zero when not set. */
    double k_elastic, k_viscous;
    double x0; /* first sample of the current stream */
} fd_maxwell;

typedef struct fd_gl {
    /* hist[i] = x_i - x_0 and coef[k] = g_k grow together (same capacity):
     * the sum at sample i needs exactly i + 1 of each. */
    double *hist, *coef;
    size_t cap;
    double dt_pow; /* dt^(-alpha) of the current stream */
    double x0;
} fd_gl;

typedef struct fd_frac_ops {
    fd_frac_backend backend;
    /* Free backend storage (not the handle). */
    void (*release)(fd_frac *op);
    /* Give `dst` (alloc and alpha already set) its own copy of src's bank. */
    fd_status (*copy)(const fd_frac *src, fd_frac *dst);
    /* Reset the stream; arguments are validated. Cannot fail. */
    void (*begin)(fd_frac *op, double dt, double x0);
    /* Advance the stream by one validated sample (and count it). */
    fd_status (*push)(fd_frac *op, double x, double *dax);
    /* Bulk evaluation with arguments validated. */
    fd_status (*apply)(const fd_frac *op, double dt, size_t n, const double *x, double *dax);
} fd_frac_ops;

struct fd_frac {
    const fd_frac_ops *ops;
    fd_alloc_fns alloc;
    double alpha;
    double dt;
    size_t stream_len; /* samples in the current stream; 0 = none begun */
    union {
        fd_maxwell mw;
        fd_gl gl;
    } b;
};

extern const fd_frac_ops fd__maxwell_ops;
extern const fd_frac_ops fd__gl_ops;

/* Allocate a bank of n states in `op` (alpha set) and fill it from y and dy,
 * both validated; FD_EDOMAIN if a rate or weight is not finite. */
fd_status fd__maxwell_init(fd_frac *op, size_t n, const double *y, const double *dy);
/* Set the tails for validated cut-offs (0 = no tail on that side). */
void fd__maxwell_set_tails(fd_frac *op, double y_low, double y_high);
fd_status fd__gl_init(fd_frac *op);

/* GL internals for the Newmark stepper, which needs the memory term
 * R = sum_{k=1..len} g_k (x_{len-k} - x_0) of the next sample before that
 * sample is known. Call order per sample: reserve, memory, append. */
fd_status fd__gl_reserve(fd_frac *op); /* room for one more sample */
double fd__gl_memory(const fd_frac *op);
void fd__gl_append(fd_frac *op, double x);

#endif /* FD_FRAC_IMPL_H */
