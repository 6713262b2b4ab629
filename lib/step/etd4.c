/* SPDX-License-Identifier: MIT */
/*
 * ETD-RK4 (Cox & Matthews, J. Comput. Phys. 176, 2002) on z' = L z + N(t, z)
 * with L = diag(0, 0, -r_1 .. -r_n). For a component with L = lambda and
 * z = lambda h:
 *     a = e^(z/2) u + Q N(u),        b = e^(z/2) u + Q N(a),
 *     c = e^(z/2) a + Q (2 N(b) - N(u)),
 *     u+ = e^z u + f1 N(u) + 2 f2 (N(a) + N(b)) + f3 N(c),
 * Q = (h/2) phi_1(z/2), f1 = h (phi_1 - 3 phi_2 + 4 phi_3),
 * f2 = h (phi_2 - 2 phi_3), f3 = h (-phi_2 + 4 phi_3), all at z.
 * At lambda = 0: Q = h/2 and f1 = f2 = f3 = h/6, which is classic RK4; so
 * x and x' follow classic RK4, and for the states N is simply x'.
 *
 * Fused form (as for RK4, bank_kernel.h): N does not depend on u, and
 * E2^2 = E, so the stage states are
 *     a = E2 u + Q v,  b = E2 u + Q v_a,  c = E u + (E2 Q - Q) v + 2 Q v_b,
 * and the bank forces are dot products of u with w, w E2, w E plus the
 * scalars sum w Q and sum w (E2 Q - Q) times stage velocities; the update is
 * u <- E u + f1 v + 2 f2 (v_a + v_b) + f3 v_c.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../forcing/forcing_impl.h"
#include "../frac/frac_impl.h"
#include "../model/duffing_impl.h"
#include "bank_kernel.h"
#include "fracdamp/etd4.h"

struct fd_etd4 {
    fd_alloc_fns alloc;
    fd_bank_system sys;
    size_t n;
    fd_forcing *forcing;
    /* One block of 11 n: rate, weight; the per-h coefficients E, E2, Q,
     * f1, f2, f3; the stage states ua, ub, uc. */
    double *rate, *weight, *E, *E2, *Q, *f1, *f2, *f3, *ua, *ub, *uc;
    double h_cached; /* step the coefficients belong to; 0 = none */
    /* The fused step: [w, w E2, w E, 0, E, f1, 2 f2, f3] (8 n) and sums. */
    fd_simd simd;
    double *fused;
    double sum_wq, sum_weq;
};

/* phi_1, phi_2, phi_3 at z <= 0 (real). */
static void phi123(double z, double *p1, double *p2, double *p3)
{
    if (fabs(z) < 1.0) {
        /* phi_k(z) = sum_n z^n / (n + k)!; 20 terms give < 1e-19 at |z| < 1. */
        double s1 = 0.0, s2 = 0.0, s3 = 0.0;
        double term1 = 1.0, term2 = 0.5, term3 = 1.0 / 6.0; /* z^0 / k! */
        for (int n = 0; n < 20; ++n) {
            s1 += term1;
            s2 += term2;
            s3 += term3;
            term1 *= z / (double)(n + 2);
            term2 *= z / (double)(n + 3);
            term3 *= z / (double)(n + 4);
        }
        *p1 = s1;
        *p2 = s2;
        *p3 = s3;
        return;
    }
    /* phi_{k+1} = (phi_k - 1/k!) / z from phi_0 = e^z: for |z| >= 1 the
     * subtractions lose at most a few bits. */
    *p1 = expm1(z) / z;
    *p2 = (*p1 - 1.0) / z;
    *p3 = (*p2 - 0.5) / z;
}

static void etd4_prepare(fd_etd4 *s, double h)
{
    for (size_t j = 0; j < s->n; ++j) {
        const double z = -s->rate[j] * h;
        double p1, p2, p3, q1, q2, q3;
        phi123(z, &p1, &p2, &p3);
        phi123(0.5 * z, &q1, &q2, &q3);
        s->E[j] = exp(z);
        s->E2[j] = exp(0.5 * z);
        s->Q[j] = 0.5 * h * q1;
        s->f1[j] = h * (p1 - 3.0 * p2 + 4.0 * p3);
        s->f2[j] = h * (p2 - 2.0 * p3);
        s->f3[j] = h * (-p2 + 4.0 * p3);
    }
    const size_t n = s->n;
    double *c = s->fused, sum_wq = 0.0, sum_weq = 0.0;
    for (size_t j = 0; j < n; ++j) {
        const double w = s->weight[j];
        c[j] = w;
        c[n + j] = w * s->E2[j];
        c[2 * n + j] = w * s->E[j];
        c[3 * n + j] = 0.0;
        c[4 * n + j] = s->E[j];
        c[5 * n + j] = s->f1[j];
        c[6 * n + j] = 2.0 * s->f2[j];
        c[7 * n + j] = s->f3[j];
        sum_wq += w * s->Q[j];
        sum_weq += w * (s->E2[j] * s->Q[j] - s->Q[j]);
    }
    s->sum_wq = sum_wq;
    s->sum_weq = sum_weq;
    s->h_cached = h;
}

fd_status fd_etd4_create(fd_etd4 **out, const fd_duffing *model, fd_forcing *forcing,
                         const fd_allocator *alloc)
{
    if (!out || !model)
        return FD_ENULL;
    const fd_frac *op = model->op;
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    const size_t n = op->b.mw.n;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_etd4 *s = fns.malloc_fn(sizeof *s, fns.user);
    if (!s)
        return FD_ENOMEM;
    double *block = fd__alloc_array(&fns, n, 19 * sizeof(double));
    if (!block) {
        fns.free_fn(s, fns.user);
        return FD_ENOMEM;
    }
    *s = (fd_etd4){
        .alloc = fns,
        .n = n,
        .forcing = forcing,
        .rate = block,
        .weight = block + n,
        .E = block + 2 * n,
        .E2 = block + 3 * n,
        .Q = block + 4 * n,
        .f1 = block + 5 * n,
        .f2 = block + 6 * n,
        .f3 = block + 7 * n,
        .ua = block + 8 * n,
        .ub = block + 9 * n,
        .uc = block + 10 * n,
        .simd = fd__simd_select(),
        .fused = block + 11 * n,
    };
    fd__bank_system_init(&s->sys, model, s->rate, s->weight);
    *out = s;
    return FD_OK;
}

void fd_etd4_free(fd_etd4 **stepper)
{
    if (!stepper || !*stepper)
        return;
    fd_etd4 *s = *stepper;
    const fd_alloc_fns fns = s->alloc;
    fd__free(&fns, s->rate);
    fns.free_fn(s, fns.user);
    *stepper = NULL;
}

static double accel(const fd_etd4 *s, double load, double x, double v, const double *u)
{
    return fd__bank_accel(&s->sys, load, x, v, u);
}

fd_status fd_etd4_step(fd_etd4 *s, double t, double h, double *z)
{
    if (!s || !z)
        return FD_ENULL;
    if (!isfinite(t) || !isfinite(h))
        return FD_ENOTFINITE;
    if (!(h > 0.0))
        return FD_EDOMAIN;
    if (h != s->h_cached)
        etd4_prepare(s, h);
    double load[3] = {0.0, 0.0, 0.0};
    if (s->forcing) {
        fd__forcing_step_loads(s->forcing, t, h, load);
        for (int k = 0; k < 3; ++k)
            load[k] *= s->sys.load_scale;
    }
    const size_t n = s->n;
    const double half = 0.5 * h;
    double *u = z + 2, *ua = s->ua, *ub = s->ub, *uc = s->uc;
    const double x = z[0], v = z[1];
    if (s->simd != FD_SIMD_REFERENCE) {
        double d[4];
        fd__bank_dots(s->simd, n, u, s->fused, d);
        const fd_bank_system *sys = &s->sys;
        const double acc_u = fd__bank_stage_accel(sys, load[0], x, v, d[0]);
        const double xa = x + half * v, va = v + half * acc_u;
        const double acc_a = fd__bank_stage_accel(sys, load[1], xa, va, d[1] + v * s->sum_wq);
        const double xb = x + half * va, vb = v + half * acc_a;
        const double acc_b = fd__bank_stage_accel(sys, load[1], xb, vb, d[1] + va * s->sum_wq);
        const double xc = x + h * vb, vc = v + h * acc_b;
        const double sc = d[2] + v * s->sum_weq + 2.0 * vb * s->sum_wq;
        const double acc_c = fd__bank_stage_accel(sys, load[2], xc, vc, sc);
        const double sixth = h / 6.0;
        z[0] = x + sixth * (v + 2.0 * (va + vb) + vc);
        z[1] = v + sixth * (acc_u + 2.0 * (acc_a + acc_b) + acc_c);
        fd__bank_update(s->simd, n, u, s->fused, v, va + vb, vc, 0.0);
        return FD_OK;
    }
    /* The stage-by-stage form: the reference (FRACDAMP_KERNEL=reference). */

    const double acc_u = accel(s, load[0], x, v, u);
    const double xa = x + half * v, va = v + half * acc_u;
    for (size_t j = 0; j < n; ++j)
        ua[j] = s->E2[j] * u[j] + s->Q[j] * v;

    const double acc_a = accel(s, load[1], xa, va, ua);
    const double xb = x + half * va, vb = v + half * acc_a;
    for (size_t j = 0; j < n; ++j)
        ub[j] = s->E2[j] * u[j] + s->Q[j] * va;

    const double acc_b = accel(s, load[1], xb, vb, ub);
    const double xc = x + h * vb, vc = v + h * acc_b;
    const double drive_c = 2.0 * vb - v;
    for (size_t j = 0; j < n; ++j)
        uc[j] = s->E2[j] * ua[j] + s->Q[j] * drive_c;

    const double acc_c = accel(s, load[2], xc, vc, uc);
    const double sixth = h / 6.0;
    z[0] = x + sixth * (v + 2.0 * (va + vb) + vc);
    z[1] = v + sixth * (acc_u + 2.0 * (acc_a + acc_b) + acc_c);
    const double vab = va + vb;
    for (size_t j = 0; j < n; ++j)
        u[j] = s->E[j] * u[j] + s->f1[j] * v + 2.0 * s->f2[j] * vab + s->f3[j] * vc;
    return FD_OK;
}
