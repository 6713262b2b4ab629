/* SPDX-License-Identifier: MIT */
/* The viscous oscillator shape - one DOF, no springpot, springs and
 * dashpots only - stepped by straight-line scalar code that performs the
 * general kernel's operations in the same order (system_kernel.c:
 * first_stage, advance, accelerations, combine), so both give the same
 * bits. Without banks ETD-RK4's x and v follow classic RK4 with the same
 * operations (etd4_fused), so this one step serves both schemes. */
#include "lanes_kernel.h"
#include "system_kernel.h"

int fd__oscillator_shape(const fd_syskernel *k, size_t *springs)
{
    *springs = 0;
    if (k->n != 1 || k->banks != 0)
        return 0;
    /* The elements are in evaluation order: springs, then dashpots. */
    for (size_t e = 0; e < k->elements; ++e) {
        const fd_element_kind kind = k->element[e].kind;
        if (kind != FD_ELEMENT_SPRING && kind != FD_ELEMENT_DASHPOT)
            return 0;
        *springs += kind == FD_ELEMENT_SPRING;
    }
    return 1;
}

/* x'' of the one DOF: accelerations()'s operations - the load, each
 * element's force subtracted in turn (every element joins DOF 0 to the
 * ground: a system refuses a == b, so d = x and d' = v), the mass. */
static inline double oscillator_accel(const fd_syskernel *k, size_t springs, size_t elements,
                                      double w, double x, double v)
{
    const fd_sk_element *el = k->element;
    double acc = k->load_p[0] * w;
    size_t e = 0;
    for (; e < springs; ++e)
        acc -= (el[e].k + el[e].e3 * x * x) * x;
    for (; e < elements; ++e)
        acc -= el[e].c * v;
    return acc / k->mass[0];
}

/* The step for `springs` springs of `elements`: inlined with constants for
 * the common shape, its loops vanish. */
static inline void oscillator_step(const fd_syskernel *k, size_t springs, size_t elements,
                                   double h, const double w[3], double *z)
{
    const double x = z[0], v = z[1], half = 0.5 * h;
    const double a1 = oscillator_accel(k, springs, elements, w[0], x, v);
    const double x2 = x + half * v, v2 = v + half * a1;
    const double a2 = oscillator_accel(k, springs, elements, w[1], x2, v2);
    const double x3 = x + half * v2, v3 = v + half * a2;
    const double a3 = oscillator_accel(k, springs, elements, w[1], x3, v3);
    const double x4 = x + h * v3, v4 = v + h * a3;
    const double a4 = oscillator_accel(k, springs, elements, w[2], x4, v4);
    const double sixth = h / 6.0;
    z[0] = x + sixth * (v + 2.0 * (v2 + v3) + v4);
    z[1] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4);
}

void fd__oscillator_rk4(const fd_syskernel *k, double h, const double w[3], double *z)
{
    if (k->springs == 1 && k->elements == 2) /* one spring, one dashpot */
        oscillator_step(k, 1, 2, h, w, z);
    else
        oscillator_step(k, k->springs, k->elements, h, w, z);
}

/* W <= FD_LANES_MAX samples at once (lanes_kernel.h's layout without a
 * bank: x[W], v[W]; loads w[s W + l]): each lane performs oscillator_step's
 * operations in its order, so its bits are those of the unbatched step,
 * and the stage loops over the lanes let the W independent dependency
 * chains overlap (the scalar step is latency-bound). */
static inline void oscillator_lanes(const fd_syskernel *k, size_t springs, size_t elements,
                                    size_t W, double h, const double *w, double *Z)
{
    double x2[FD_LANES_MAX], v2[FD_LANES_MAX], x3[FD_LANES_MAX], v3[FD_LANES_MAX];
    double x4[FD_LANES_MAX], v4[FD_LANES_MAX], a1[FD_LANES_MAX], a2[FD_LANES_MAX];
    double a3[FD_LANES_MAX], a4[FD_LANES_MAX];
    const double half = 0.5 * h, sixth = h / 6.0;
    double *x = Z, *v = Z + W;
    for (size_t l = 0; l < W; ++l)
        a1[l] = oscillator_accel(k, springs, elements, w[l], x[l], v[l]);
    for (size_t l = 0; l < W; ++l) {
        x2[l] = x[l] + half * v[l];
        v2[l] = v[l] + half * a1[l];
        a2[l] = oscillator_accel(k, springs, elements, w[W + l], x2[l], v2[l]);
    }
    for (size_t l = 0; l < W; ++l) {
        x3[l] = x[l] + half * v2[l];
        v3[l] = v[l] + half * a2[l];
        a3[l] = oscillator_accel(k, springs, elements, w[W + l], x3[l], v3[l]);
    }
    for (size_t l = 0; l < W; ++l) {
        x4[l] = x[l] + h * v3[l];
        v4[l] = v[l] + h * a3[l];
        a4[l] = oscillator_accel(k, springs, elements, w[2 * W + l], x4[l], v4[l]);
    }
    for (size_t l = 0; l < W; ++l) {
        const double xl = x[l], vl = v[l];
        x[l] = xl + sixth * (vl + 2.0 * (v2[l] + v3[l]) + v4[l]);
        v[l] = vl + sixth * (a1[l] + 2.0 * (a2[l] + a3[l]) + a4[l]);
    }
}

void fd__oscillator_lanes(const fd_syskernel *k, size_t W, double h, const double *w,
                          double *Z)
{
    if (k->springs == 1 && k->elements == 2)
        oscillator_lanes(k, 1, 2, W, h, w, Z);
    else
        oscillator_lanes(k, k->springs, k->elements, W, h, w, Z);
}
