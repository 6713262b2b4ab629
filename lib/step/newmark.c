/* SPDX-License-Identifier: MIT */
/*
 * Linear-acceleration Newmark on the GL equation of motion (eq. 8):
 *     x''_i + c h^(-a) S_i + q(x_i) = s f_i,   S_i = sum_{k=0..i} g_k d_{i-k},
 * with d_i = x_i - x_0 (Caputo) and h = dt.
 *
 * One history sum per step. Split S_i = g_0 d_i + R_i, where the memory
 *     R_i = sum_{k=1..i} g_k d_{i-k}
 * uses only samples before t_i. The paper's pseudo-force (eq. 10) is
 *     P_i = sum_{k=1..i} g_k (d_{i+1-k} - d_{i-k})
 *         = [R_{i+1} - g_{i+1} d_0] - [S_i - g_0 d_i] = R_{i+1} - R_i
 * (d_0 = 0), and the acceleration x''_i needs S_i = g_0 d_i + R_i. So at
 * step i -> i+1 we compute the single sum R_{i+1} (known before x_{i+1}),
 * get P_i = R_{i+1} - R_i from the R_i kept from the previous step, and
 * after the solve reuse R_{i+1} for x''_{i+1}. The paper's two sums per
 * step (P_i and S_i) become one.
 */
#include <math.h>

#include "../forcing/forcing_impl.h"
#include "../frac/frac_impl.h"
#include "../model/duffing_impl.h"
#include "fracdamp/newmark.h"
#include "step_internal.h"

struct fd_newmark {
    fd_alloc_fns alloc;
    fd_duffing model; /* copy of the parameters; model.op is not used */
    fd_frac *gl;      /* owned GL operator: coefficients and history */
    fd_forcing *forcing;
    double h, ch; /* dt and c dt^(-a) */
    unsigned newton_iter;
    double newton_tol;
    /* State at t_i = i h. */
    size_t i;
    double x, v, a, load, memory; /* load = s f(t_i), memory = R_i */
};

/* s f at the node t_i = i h. */
static double load_at(const fd_newmark *s, size_t i)
{
    return s->forcing ? s->model.load_scale * fd__forcing_node_load(s->forcing, i, s->h) : 0.0;
}

static void newmark_start(fd_newmark *s)
{
    fd_frac_stream_begin(s->gl, s->h, s->model.x0); /* validated at creation */
    s->i = 0;
    s->x = s->model.x0;
    s->v = s->model.v0;
    s->load = load_at(s, 0);
    s->memory = 0.0; /* R_0: no history */
    /* Equation of motion at t = 0, where S_0 = g_0 d_0 = 0. */
    s->a = s->load - fd__duffing_spring(&s->model, s->x);
}

fd_status fd_newmark_create(fd_newmark **out, const fd_duffing *model, fd_forcing *forcing,
                            double dt, const fd_allocator *alloc)
{
    if (!out || !model)
        return FD_ENULL;
    if (!isfinite(dt))
        return FD_ENOTFINITE;
    if (!(dt > 0.0))
        return FD_EDOMAIN;
    if (model->op->ops->backend != FD_FRAC_GL)
        return FD_EBACKEND;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_newmark *s = fns.malloc_fn(sizeof *s, fns.user);
    if (!s)
        return FD_ENOMEM;
    /* The history lives in our own GL operator, made with our allocator. */
    fd_status st = fd_frac_create_gl(&s->gl, model->op->alpha, alloc);
    if (st != FD_OK) {
        fns.free_fn(s, fns.user);
        return st;
    }
    s->alloc = fns;
    s->model = *model;
    s->model.op = NULL;
    s->forcing = forcing;
    s->h = dt;
    s->ch = model->c * pow(dt, -model->op->alpha);
    s->newton_iter = 0;
    s->newton_tol = 1e-12;
    newmark_start(s);
    *out = s;
    return FD_OK;
}

void fd_newmark_free(fd_newmark **stepper)
{
    if (!stepper || !*stepper)
        return;
    fd_newmark *s = *stepper;
    const fd_alloc_fns fns = s->alloc;
    fd_frac_free(&s->gl);
    fns.free_fn(s, fns.user);
    *stepper = NULL;
}

fd_status fd__newton_status(unsigned max_iter, double tol)
{
    if (!isfinite(tol))
        return FD_ENOTFINITE;
    if (max_iter > 0 && !(tol > 0.0))
        return FD_EDOMAIN;
    return FD_OK;
}

fd_status fd__bound_status(double bound)
{
    if (!isfinite(bound))
        return FD_ENOTFINITE;
    if (!(bound > 0.0))
        return FD_EDOMAIN;
    return FD_OK;
}

fd_status fd_newmark_set_newton(fd_newmark *stepper, unsigned max_iter, double tol)
{
    if (!stepper)
        return FD_ENULL;
    fd_status st = fd__newton_status(max_iter, tol);
    if (st != FD_OK)
        return st;
    stepper->newton_iter = max_iter;
    stepper->newton_tol = tol;
    return FD_OK;
}

fd_status fd_newmark_reset(fd_newmark *stepper)
{
    if (!stepper)
        return FD_ENULL;
    newmark_start(stepper);
    return FD_OK;
}

fd_status fd_newmark_step(fd_newmark *s)
{
    if (!s)
        return FD_ENULL;
    fd_status st = fd__gl_reserve(s->gl);
    if (st != FD_OK)
        return st;
    const double h = s->h, ch = s->ch, g0 = 1.0;
    const fd_duffing *m = &s->model;
    const double memory_next = fd__gl_memory(s->gl); /* R_{i+1}: the one sum */
    const double pseudo_force = memory_next - s->memory; /* P_i, eq. (10) */
    const double load_next = load_at(s, s->i + 1);
    const double dload = load_next - s->load;

    /* Eqs. (11)-(13): one solve with the tangent stiffness at x_i. */
    const double inertia = 6.0 / (h * h) + ch * g0;
    const double dp = dload - ch * pseudo_force + 6.0 * s->v / h + 3.0 * s->a;
    double dx = dp / (fd__duffing_stiffness(m, s->x) + inertia);

    /* Optional Newton correction: the residual of eq. (9) with the exact
     * spring increment q(x_i + dx) - q(x_i) instead of k_i dx. */
    if (s->newton_iter > 0) {
        const double q_i = fd__duffing_spring(m, s->x);
        for (unsigned it = 0; it < s->newton_iter; ++it) {
            const double r = inertia * dx + fd__duffing_spring(m, s->x + dx) - q_i - dp;
            const double delta = r / (inertia + fd__duffing_stiffness(m, s->x + dx));
            dx -= delta;
            if (fabs(delta) <= s->newton_tol * fabs(dx))
                break;
        }
    }

    const double dv = 3.0 * dx / h - 3.0 * s->v - 0.5 * h * s->a; /* eq. (14) */
    const double x_next = s->x + dx;
    /* Acceleration from the equation of motion at t_{i+1}, with
     * S_{i+1} = g_0 d_{i+1} + R_{i+1}. */
    const double d_next = x_next - m->x0;
    const double a_next =
        load_next - ch * (g0 * d_next + memory_next) - fd__duffing_spring(m, x_next);

    fd__gl_append(s->gl, x_next);
    s->i += 1;
    s->x = x_next;
    s->v += dv;
    s->a = a_next;
    s->load = load_next;
    s->memory = memory_next;
    return FD_OK;
}

fd_status fd_newmark_state(const fd_newmark *stepper, double *t, double *x, double *v,
                           double *a)
{
    if (!stepper)
        return FD_ENULL;
    if (t)
        *t = (double)stepper->i * stepper->h;
    if (x)
        *x = stepper->x;
    if (v)
        *v = stepper->v;
    if (a)
        *a = stepper->a;
    return FD_OK;
}
