/* SPDX-License-Identifier: MIT */
/* The viscous oscillator shape - one DOF, no springpot, springs and
 * dashpots only - stepped by straight-line scalar code that performs the
 * general kernel's operations in the same order (system_kernel.c:
 * first_stage, advance, accelerations, combine), so both give the same
 * bits. Without banks ETD-RK4's x and v follow classic RK4 with the same
 * operations (etd4_fused), so this one step serves both schemes. */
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
