/* SPDX-License-Identifier: MIT */
/* Private: the structural model as the integrators read it. */
#ifndef FD_SYSTEM_IMPL_H
#define FD_SYSTEM_IMPL_H

#include "../core/alloc_internal.h"
#include "fracdamp/duffing.h"
#include "fracdamp/system.h"
#include "fracdamp/frac.h"

/* A springpot on a split bank (fd_frac_create_maxwell_split) carries, after
 * its bank's n states, the step before the current one: its deformation
 * rate as q0 + q1 s + q2 s^2 (s from that step's start) and its length. */
#define FD_SPLIT_LOCAL 4

/* The model states a springpot's operator adds: n, + FD_SPLIT_LOCAL if split. */
static inline size_t fd__springpot_states(const fd_frac *op)
{
    size_t n = 0;
    double lag = 0.0;
    fd_frac_states(op, &n);
    fd_frac_maxwell_split_lag(op, &lag);
    return lag > 0.0 ? n + FD_SPLIT_LOCAL : n;
}

typedef enum fd_element_kind {
    FD_ELEMENT_SPRING,
    FD_ELEMENT_DASHPOT,
    FD_ELEMENT_SPRINGPOT,
    FD_ELEMENT_USER,
} fd_element_kind;

typedef struct fd_element {
    fd_element_kind kind;
    size_t a, b;      /* DOFs; b may be FD_GROUND */
    double k, e3, c;  /* spring k, e3; dashpot and springpot c */
    fd_frac *op;      /* springpot: owned copy */
    fd_element_fn fn; /* user */
    void *user;
} fd_element;

struct fd_system {
    fd_alloc_fns alloc;
    size_t n;
    double *mass, *x0, *v0, *load; /* one block of 4 n */
    fd_element *element;
    size_t elements, element_cap;
    size_t *observed; /* pairs (a, b) */
    size_t observed_count, observed_cap;
};

/* The deformation x_a - x_b of an element or observed quantity, in `x`. */
static inline double fd__system_deformation(const double *x, size_t a, size_t b)
{
    return b == FD_GROUND ? x[a] : x[a] - x[b];
}

/* The order in which the integrators evaluate (and sum) element forces:
 * by kind, springpots first, then springs, dashpots, user elements, each
 * kind in declaration order. A system's results then do not depend on the
 * order its elements were declared in, and its one-DOF case performs the
 * Duffing model's operations (x'' = s f - c D^a x - q(x)), bit for bit. */
static const fd_element_kind FD_EVALUATION_ORDER[4] = {FD_ELEMENT_SPRINGPOT, FD_ELEMENT_SPRING,
                                                       FD_ELEMENT_DASHPOT, FD_ELEMENT_USER};

/* The one-DOF system of a Duffing model: mass 1, its springpot c D^a x
 * (the model's operator) and its spring omega0^2 x + eps x^3 to the ground,
 * in that order, load p = the model's load scale, its initial state. The
 * integrators run Duffing models through this, so that there is one
 * integration path. */
fd_status fd__system_from_duffing(const fd_duffing *model, const fd_alloc_fns *fns,
                                  fd_system **out);

/* X = Z(omega)^-1 p, Z = -omega^2 M + sum_e B_e k_e(omega): springs with
 * their linear k (or elem_k[e], indexed by element, if not NULL: an
 * equivalent linearisation), dashpots i omega c, springpots c (i omega)^a
 * (exact) or their bank's response, user elements elem_k[e] + i omega
 * elem_c[e] (both arrays needed then). Z: n x n work, x: n outputs. 0 if
 * Z is singular or X is not finite. */
int fd__system_solve(const fd_system *s, double omega, int exact, const double *elem_k,
                     const double *elem_c, _Complex double *Z, _Complex double *x);

#endif /* FD_SYSTEM_IMPL_H */
