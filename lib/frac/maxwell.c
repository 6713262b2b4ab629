/* SPDX-License-Identifier: MIT */
/* Maxwell-bank backend: D^a x ~= sum_j w_j u_j with u_j' = x' - r_j u_j. */
#include <math.h>
#include <string.h>

#include "../core/caputo.h"
#include "../core/constants.h"
#include "../core/error.h"
#include "frac_impl.h"

static void maxwell_set_block(fd_maxwell *mw, double *block, size_t n)
{
    mw->n = n;
    mw->y = block;
    mw->dy = block + n;
    mw->rate = block + 2 * n;
    mw->weight = block + 3 * n;
    mw->u = block + 4 * n;
    mw->decay = block + 5 * n;
    mw->gain = block + 6 * n;
    mw->lag_weight = block + 7 * n;
    mw->gain1 = block + 8 * n;
}

fd_status fd__maxwell_init(fd_frac *op, size_t n, const double *y, const double *dy,
                           const char *fn)
{
    const double a = op->alpha;
    const double mu = 2.0 * sin(a * FD_PI) / FD_PI;
    fd_maxwell *mw = &op->b.mw;
    double *block = fd__alloc_array(&op->alloc, n, 9 * sizeof(double));
    if (!block)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    maxwell_set_block(mw, block, n);
    for (size_t j = 0; j < n; ++j) {
        mw->y[j] = y[j];
        mw->dy[j] = dy[j];
        mw->rate[j] = y[j] * y[j];
        mw->weight[j] = mu * dy[j] * pow(y[j], 2.0 * a - 1.0);
        /* y^2 overflows for y > ~1e154 and underflows to 0 for y < ~1e-154
         * (the update divides by it); y^(2a-1) can overflow for tiny y and
         * small a. Such a node cannot be represented: reject it. */
        if (!(mw->rate[j] > 0.0) || !isfinite(mw->rate[j]) || !isfinite(mw->weight[j])) {
            fd__free(&op->alloc, block);
            return fd__fail(FD_EDOMAIN, fn,
                            "y[%zu] = %g gives rate %g, weight %g: not representable", j,
                            y[j], y[j] * y[j], mu * dy[j] * pow(y[j], 2.0 * a - 1.0));
        }
    }
    memset(mw->u, 0, 5 * n * sizeof(double));
    mw->x_prev = mw->x_prev2 = 0.0;
    mw->split_lag = 0.0;
    mw->local[0] = mw->local[1] = 0.0;
    mw->x0 = 0.0;
    mw->k_elastic = 0.0;
    mw->k_viscous = 0.0;
    return FD_OK;
}

static void maxwell_release(fd_frac *op) { fd__free(&op->alloc, op->b.mw.y); }

static fd_status maxwell_copy(const fd_frac *src, fd_frac *dst, const char *fn)
{
    fd_status st = fd__maxwell_init(dst, src->b.mw.n, src->b.mw.y, src->b.mw.dy, fn);
    if (st == FD_OK) {
        dst->b.mw.k_elastic = src->b.mw.k_elastic;
        dst->b.mw.k_viscous = src->b.mw.k_viscous;
        dst->b.mw.split_lag = src->b.mw.split_lag;
    }
    return st;
}

/* Exact update over one step of a state driven by a constant x' = s:
 * u(t + dt) = e^(-r dt) u(t) + s (1 - e^(-r dt)) / r. expm1 keeps the gain
 * accurate (-> dt) for r dt << 1; for r dt >> 1 the state relaxes to s / r,
 * so stiff nodes are unconditionally stable. */
static void maxwell_prepare(size_t n, const double *rate, double dt, double *decay,
                            double *gain)
{
    for (size_t j = 0; j < n; ++j) {
        decay[j] = exp(-rate[j] * dt);
        gain[j] = -expm1(-rate[j] * dt) / rate[j];
    }
}

/* Advance all states by one step with slope s and return sum_j w_j u_j. One
 * fixed summation order, shared by streaming and bulk, so they agree bit for
 * bit. */
static double maxwell_step(size_t n, double *u, const double *decay, const double *gain,
                           const double *weight, double slope)
{
    double acc = 0.0;
    for (size_t j = 0; j < n; ++j) {
        u[j] = decay[j] * u[j] + gain[j] * slope;
        acc += weight[j] * u[j];
    }
    return acc;
}

/* A split bank's stream. Over the step [t_(m-1), t_m] that ends at sample m,
 * x is the parabola through samples m-2, m-1, m (the line through m-1, m on
 * the first step), so x' = q0 + q1 s there (s from t_(m-1)). Then
 *     D^a x(t_m) = sum_j w_j e^(-r_j dt) u_j(t_(m-1))
 *                  + q0 int_0^dt k(dt - s) ds + q1 int_0^dt k(dt - s) s ds,
 * the history read from the states one step back (lags >= dt, where the
 * bank is fitted) and the last step with the exact kernel k; afterwards each
 * state takes the step exactly, u_j <- e^(-r_j dt) u_j + M0_j q0 + M1_j q1.
 * This is the L1-2 scheme of Gao, Sun & Zhang (J. Comput. Phys. 259, 2014)
 * with the history in exponentials: error O(dt^(3-a)) for smooth x. */
static void split_prepare(fd_maxwell *mw, double alpha, double dt)
{
    for (size_t j = 0; j < mw->n; ++j) {
        double M[3];
        fd__exp_moments(mw->rate[j], dt, M);
        mw->decay[j] = exp(-mw->rate[j] * dt);
        mw->lag_weight[j] = mw->weight[j] * mw->decay[j];
        mw->gain[j] = M[0];
        mw->gain1[j] = M[1];
    }
    fd__caputo_moments(alpha, dt, 0.0, 1, mw->local);
}

/* The history at one step back, then the step taken by the states. One
 * order of operations for stream and bulk. */
static double split_step(const fd_maxwell *mw, double *u, const double *decay,
                         const double *gain, const double *gain1, const double *lag_weight,
                         double q0, double q1)
{
    double acc = 0.0;
    for (size_t j = 0; j < mw->n; ++j) {
        acc += lag_weight[j] * u[j];
        u[j] = decay[j] * u[j] + gain[j] * q0 + gain1[j] * q1;
    }
    return acc + (mw->local[0] * q0 + mw->local[1] * q1);
}

/* x' on the step ending at x: the slope and curvature of the parabola
 * through the last three samples (first: the line through two). */
static void split_slope(double dt, int first, double x2, double x1, double x, double *q0,
                        double *q1)
{
    if (first) {
        *q0 = (x - x1) / dt;
        *q1 = 0.0;
    } else {
        *q0 = (x - x2) / (2.0 * dt);
        *q1 = (x - 2.0 * x1 + x2) / (dt * dt);
    }
}

static void maxwell_begin(fd_frac *op, double dt, double x0)
{
    fd_maxwell *mw = &op->b.mw;
    if (mw->split_lag > 0.0)
        split_prepare(mw, op->alpha, dt);
    else
        maxwell_prepare(mw->n, mw->rate, dt, mw->decay, mw->gain);
    memset(mw->u, 0, mw->n * sizeof(double));
    mw->x_prev = mw->x_prev2 = x0;
    mw->x0 = x0;
}

/* The tails' share of D^a at a sample: the stream reads x' as the slope of
 * the step that ends there. */
static double maxwell_tails(const fd_maxwell *mw, double x, double x0, double slope)
{
    return mw->k_elastic * (x - x0) + mw->k_viscous * slope;
}

static fd_status maxwell_push(fd_frac *op, double x, double *dax, const char *fn)
{
    (void)fn; /* cannot fail */
    fd_maxwell *mw = &op->b.mw;
    if (mw->split_lag > 0.0) {
        double q0, q1;
        split_slope(op->dt, op->stream_len == 1, mw->x_prev2, mw->x_prev, x, &q0, &q1);
        *dax = split_step(mw, mw->u, mw->decay, mw->gain, mw->gain1, mw->lag_weight, q0, q1) +
               mw->k_elastic * (x - mw->x0);
        mw->x_prev2 = mw->x_prev;
        mw->x_prev = x;
        ++op->stream_len;
        return FD_OK;
    }
    const double slope = (x - mw->x_prev) / op->dt;
    *dax = maxwell_step(mw->n, mw->u, mw->decay, mw->gain, mw->weight, slope) +
           maxwell_tails(mw, x, mw->x0, slope);
    mw->x_prev = x;
    ++op->stream_len;
    return FD_OK;
}

static fd_status split_apply(const fd_frac *op, double dt, size_t n, const double *x,
                             double *dax, const char *fn)
{
    fd_maxwell mw = op->b.mw; /* a copy: local[] is the apply's own */
    double *scratch = fd__alloc_array(&op->alloc, mw.n, 5 * sizeof(double));
    if (!scratch)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    mw.u = scratch;
    mw.decay = scratch + mw.n;
    mw.gain = scratch + 2 * mw.n;
    mw.gain1 = scratch + 3 * mw.n;
    mw.lag_weight = scratch + 4 * mw.n;
    split_prepare(&mw, op->alpha, dt);
    memset(mw.u, 0, mw.n * sizeof(double));
    dax[0] = 0.0;
    for (size_t i = 1; i < n; ++i) {
        double q0, q1;
        split_slope(dt, i == 1, i >= 2 ? x[i - 2] : x[0], x[i - 1], x[i], &q0, &q1);
        dax[i] = split_step(&mw, mw.u, mw.decay, mw.gain, mw.gain1, mw.lag_weight, q0, q1) +
                 mw.k_elastic * (x[i] - x[0]);
    }
    fd__free(&op->alloc, scratch);
    return FD_OK;
}

static fd_status maxwell_apply(const fd_frac *op, double dt, size_t n, const double *x,
                               double *dax, const char *fn)
{
    const fd_maxwell *mw = &op->b.mw;
    if (mw->split_lag > 0.0)
        return split_apply(op, dt, n, x, dax, fn);
    double *scratch = fd__alloc_array(&op->alloc, mw->n, 3 * sizeof(double));
    if (!scratch)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    double *u = scratch, *decay = scratch + mw->n, *gain = scratch + 2 * mw->n;
    maxwell_prepare(mw->n, mw->rate, dt, decay, gain);
    memset(u, 0, mw->n * sizeof(double));
    dax[0] = 0.0;
    for (size_t i = 1; i < n; ++i) {
        const double slope = (x[i] - x[i - 1]) / dt;
        dax[i] = maxwell_step(mw->n, u, decay, gain, mw->weight, slope) +
                 maxwell_tails(mw, x[i], x[0], slope);
    }
    fd__free(&op->alloc, scratch);
    return FD_OK;
}

void fd__maxwell_set_tails(fd_frac *op, double y_low, double y_high)
{
    const double a = op->alpha;
    const double mu = 2.0 * sin(a * FD_PI) / FD_PI;
    /* Below y_low, y^2 t << 1 and u_y ~= x - x_0: the integral of
     * mu y^(2a-1) over [0, y_low] is mu y_low^(2a) / (2a). Above y_high the
     * state is quasi-static, u_y ~= x'/y^2: the integral of mu y^(2a-3) over
     * [y_high, inf) is mu y_high^(2a-2) / (2-2a). */
    op->b.mw.k_elastic = y_low > 0.0 ? mu * pow(y_low, 2.0 * a) / (2.0 * a) : 0.0;
    op->b.mw.k_viscous = y_high > 0.0 ? mu * pow(y_high, 2.0 * a - 2.0) / (2.0 - 2.0 * a) : 0.0;
}

const fd_frac_ops fd__maxwell_ops = {
    .backend = FD_FRAC_MAXWELL,
    .release = maxwell_release,
    .copy = maxwell_copy,
    .begin = maxwell_begin,
    .push = maxwell_push,
    .apply = maxwell_apply,
};
