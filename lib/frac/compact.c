/* SPDX-License-Identifier: MIT */
/*
 * Compact Maxwell banks: few exponentials for the Caputo kernel.
 *
 *     t^(-a) / Gamma(1-a) = (sin(a pi) / pi) int e^(-r t) r^(a-1) dr
 *                         = (sin(a pi) / pi) int exp(a s - e^s t) ds,  r = e^s.
 *
 * 1. The trapezoid rule in s (step h) converges geometrically, ~e^(-pi^2/h),
 *    because the integrand is analytic in the strip |Im s| < pi/2. It starts
 *    at r_hi = c / dt (faster states are invisible on t >= dt; their mass
 *    goes into the viscous tail) and runs down until the remainder below is
 *    negligible.
 * 2. Most of those nodes have r T << 1, where e^(-r t) is a slowly varying
 *    function of r over the whole horizon. All nodes with r T <= rho, plus
 *    the analytic remainder below the last one (an atom at r = 0), form a
 *    discrete measure that is replaced by its L-point Gauss rule (matching
 *    2L moments): the error for e^(-r t) falls like (rho t / T)^(2L) / (2L)!,
 *    and Gauss weights are positive, so the bank stays passive. This is the
 *    "Prony reduction" of exponential-sum approximations, done by the
 *    discrete Stieltjes procedure and a small tridiagonal eigenproblem.
 * 3. A deterministic search over (h, c, rho, L) keeps the smallest bank
 *    whose relative kernel error, checked on a dense grid of [dt, T], meets
 *    the tolerance.
 */
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "frac_impl.h"
#include "../core/error.h"

#define MEASURE_MAX 6000  /* trapezoid nodes merged by the Gauss rule, at most */
#define GAUSS_MAX 8       /* L */
#define COARSE_POINTS 240 /* error check while searching */
#define DENSE_POINTS 4000 /* error check of the bank that is kept */

/* Symmetric tridiagonal eigenproblem by the implicit QL method with Wilkinson
 * shifts: eigenvalues in d, the first components of the eigenvectors in z0.
 * n <= GAUSS_MAX; e[0..n-2] off-diagonal (destroyed). */
static void tridiag_eigen(size_t n, double *d, double *e, double *z0)
{
    double q[GAUSS_MAX][GAUSS_MAX];
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j)
            q[i][j] = i == j ? 1.0 : 0.0;
    e[n - 1] = 0.0;
    for (size_t l = 0; l < n; ++l) {
        for (int iter = 0; iter < 60; ++iter) {
            size_t m = l;
            while (m + 1 < n && fabs(e[m]) > 1e-17 * (fabs(d[m]) + fabs(d[m + 1])))
                ++m;
            if (m == l)
                break;
            double g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            double r = hypot(g, 1.0);
            g = d[m] - d[l] + e[l] / (g + (g >= 0.0 ? r : -r));
            double s = 1.0, c = 1.0, p = 0.0;
            size_t i = m;
            int deflated = 0;
            while (i-- > l) {
                const double f = s * e[i], b = c * e[i];
                r = hypot(f, g);
                e[i + 1] = r;
                if (r == 0.0) {
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    deflated = 1;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
                for (size_t k = 0; k < n; ++k) {
                    const double t = q[k][i + 1];
                    q[k][i + 1] = s * q[k][i] + c * t;
                    q[k][i] = c * q[k][i] - s * t;
                }
            }
            if (deflated)
                continue;
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    for (size_t j = 0; j < n; ++j)
        z0[j] = q[0][j];
}

/* L-point Gauss rule of the discrete measure sum_i mu_i delta(x - x_i) by the
 * discrete Stieltjes procedure; p holds 3 N doubles of scratch. */
static void discrete_gauss(size_t N, const double *x, const double *mu, size_t L, double *node,
                           double *weight, double *p)
{
    double *p_prev = p, *p_cur = p + N, *p_next = p + 2 * N;
    double alpha[GAUSS_MAX], beta[GAUSS_MAX];
    double mass = 0.0;
    for (size_t i = 0; i < N; ++i) {
        p_prev[i] = 0.0;
        p_cur[i] = 1.0;
        mass += mu[i];
    }
    double norm = mass, norm_prev = 1.0;
    for (size_t k = 0; k < L; ++k) {
        double num = 0.0;
        for (size_t i = 0; i < N; ++i)
            num += mu[i] * x[i] * p_cur[i] * p_cur[i];
        alpha[k] = num / norm;
        beta[k] = k == 0 ? mass : norm / norm_prev;
        double next_norm = 0.0;
        for (size_t i = 0; i < N; ++i) {
            p_next[i] = (x[i] - alpha[k]) * p_cur[i] - (k == 0 ? 0.0 : beta[k]) * p_prev[i];
            next_norm += mu[i] * p_next[i] * p_next[i];
        }
        double *t = p_prev;
        p_prev = p_cur;
        p_cur = p_next;
        p_next = t;
        norm_prev = norm;
        norm = next_norm;
    }
    /* Jacobi matrix: alpha on the diagonal, sqrt(beta_k) off it. */
    double d[GAUSS_MAX], e[GAUSS_MAX], z0[GAUSS_MAX];
    for (size_t k = 0; k < L; ++k) {
        d[k] = alpha[k];
        e[k] = k + 1 < L ? sqrt(beta[k + 1]) : 0.0;
    }
    tridiag_eigen(L, d, e, z0);
    for (size_t k = 0; k < L; ++k) {
        node[k] = d[k];
        weight[k] = mass * z0[k] * z0[k];
    }
}

typedef struct compact_problem {
    double a, dt, T, tol;
    double *x, *mu, *scratch; /* MEASURE_MAX + 1, MEASURE_MAX + 1, 3 (MEASURE_MAX + 1) */
} compact_problem;

typedef struct compact_bank {
    size_t n;
    double rate[FD_FRAC_COMPACT_MAX_STATES + GAUSS_MAX];
    double weight[FD_FRAC_COMPACT_MAX_STATES + GAUSS_MAX];
    double k_viscous;
} compact_bank;

/* Count of trapezoid nodes above rho / T for step h from r_hi down. */
static size_t high_nodes(const compact_problem *p, double h, double c, double rho)
{
    const double span = log(c / p->dt) - log(rho / p->T);
    return span > 0.0 ? (size_t)floor(span / h) + 1 : 0;
}

/* Build the bank for one parameter choice; 0 if the measure does not fit. */
static int compact_build(const compact_problem *p, double h, double c, double rho, size_t L,
                         compact_bank *bank)
{
    const double a = p->a, sa = sin(a * FD_PI) / FD_PI;
    /* Lowest node: the analytic remainder below it, (sa/a) (r T)^a / T^a,
     * is then below ~1e-10 tol of the kernel's scale. */
    double x_min = pow(1e-10 * p->tol * a, 1.0 / a);
    if (x_min < 1e-280)
        x_min = 1e-280;
    const double s_top = log(c / p->dt), s_min = log(x_min / p->T);
    size_t n = 0, N = 0;
    for (size_t j = 0;; ++j) {
        const double s = s_top - (double)j * h;
        if (s < s_min)
            break;
        const double r = exp(s), w = sa * h * exp(a * s);
        if (r * p->T > rho) {
            if (n == FD_FRAC_COMPACT_MAX_STATES)
                return 0;
            bank->rate[n] = r;
            bank->weight[n++] = w;
        } else {
            if (N == MEASURE_MAX)
                return 0;
            p->x[N] = r * p->T; /* scaled: Gauss on [0, rho] */
            p->mu[N++] = w;
        }
    }
    if (N < L)
        return 0;
    /* The rest below the last node, from its cell's lower edge: an atom at 0. */
    const double s_last = log(p->x[N - 1] / p->T) - 0.5 * h;
    p->x[N] = 0.0;
    p->mu[N++] = sa * exp(a * s_last) / a;
    double node[GAUSS_MAX], weight[GAUSS_MAX];
    discrete_gauss(N, p->x, p->mu, L, node, weight, p->scratch);
    for (size_t k = 0; k < L; ++k) {
        if (!(node[k] > 0.0) || !(weight[k] > 0.0))
            return 0; /* an atom-dominated rule: not a usable state */
        bank->rate[n] = node[k] / p->T;
        bank->weight[n++] = weight[k];
    }
    bank->n = n;
    /* Rates above the top cell: quasi-static, a viscous term. */
    bank->k_viscous = sa * exp((a - 1.0) * (s_top + 0.5 * h)) / (1.0 - a);
    return 1;
}

/* Max relative error of sum_j w_j e^(-r_j t) against t^(-a)/Gamma(1-a) on
 * `points` log-spaced t in [t0, t1], or the first error above `limit` (the
 * search only needs to know that a bank fails). The ends, where a bank
 * usually fails first, are checked first. */
static double kernel_error(double a, size_t n, const double *rate, const double *weight,
                           double t0, double t1, size_t points, double limit)
{
    const double g = tgamma(1.0 - a), l0 = log(t0), l1 = log(t1);
    double worst = 0.0;
    for (size_t k = 0; k < points; ++k) {
        /* k = 0, 1 -> the two ends; then the interior in order. */
        const size_t i = k == 0 ? 0 : k == 1 ? points - 1 : k - 1;
        const double t = exp(l0 + (l1 - l0) * (double)i / (double)(points - 1));
        double sum = 0.0;
        for (size_t j = 0; j < n; ++j)
            sum += weight[j] * exp(-rate[j] * t);
        const double err = fabs(sum * g * pow(t, a) - 1.0);
        if (!(err <= worst))
            worst = err; /* NaN propagates as a failure */
        if (!(worst <= limit))
            return worst;
    }
    return worst;
}

/* The compact search: the fewest states (rates, weights, viscous tail) for
 * validated arguments. FD_ESIZE if none meets tol. */
static fd_status compact_fit(double alpha, double dt, double horizon, double tol,
                             const fd_alloc_fns *fns, compact_bank *out, const char *fn)
{
    double *scratch = fd__alloc_array(fns, 5 * (MEASURE_MAX + 1), sizeof(double));
    compact_bank *trial = fns->malloc_fn(sizeof(compact_bank), fns->user);
    if (!scratch || !trial) {
        fd__free(fns, scratch);
        fd__free(fns, trial);
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    }
    compact_problem p = {alpha, dt, horizon, tol, scratch, scratch + MEASURE_MAX + 1,
                         scratch + 2 * (MEASURE_MAX + 1)};
    /* Search from coarse (few nodes) to fine; any bank not smaller than the
     * best so far is skipped before it is built. c = r_hi dt grows with
     * the accuracy asked for; rho and L trade merged range against nodes. */
    const double cs[] = {6.0, 8.0, 12.0, 16.0, 22.0};
    const double rhos[] = {1.0, 2.0, 4.0};
    size_t best_n = SIZE_MAX;
    /* The trapezoid rule alone needs h ~ pi^2 / ln(2 / tol); the Gauss
     * merge never allows a much coarser h, so start a little above it. */
    const double h_start = 1.3 * FD_PI * FD_PI / log(2.0 / tol);
    for (double h = h_start; h >= 0.2; h -= 0.05) {
        for (size_t ic = 0; ic < sizeof cs / sizeof cs[0]; ++ic)
            for (size_t ir = 0; ir < sizeof rhos / sizeof rhos[0]; ++ir)
                for (size_t L = 2; L <= GAUSS_MAX - 1; ++L) {
                    if (high_nodes(&p, h, cs[ic], rhos[ir]) + L >= best_n)
                        break; /* larger L only adds states */
                    if (!compact_build(&p, h, cs[ic], rhos[ir], L, trial))
                        continue;
                    const double coarse =
                        kernel_error(alpha, trial->n, trial->rate, trial->weight, dt, horizon,
                                     COARSE_POINTS, 0.7 * tol);
                    if (!(coarse <= 0.7 * tol))
                        continue;
                    const double dense = kernel_error(alpha, trial->n, trial->rate, trial->weight,
                                                      dt, horizon, DENSE_POINTS, tol);
                    if (dense <= tol && trial->n < best_n) {
                        best_n = trial->n;
                        *out = *trial;
                        break;
                    }
                }
    }
    fd__free(fns, scratch);
    fd__free(fns, trial);
    if (best_n == SIZE_MAX) /* more states than allowed */
        return fd__fail(FD_ESIZE, fn, "tol = %g needs more than %d states on [dt, horizon]",
                        tol, FD_FRAC_COMPACT_MAX_STATES);
    return FD_OK;
}

static fd_status compact_status(const char *fn, fd_frac **out, double alpha, double dt,
                                double horizon, double tol)
{
    if (!out)
        return fd__fail(FD_ENULL, fn, "out is NULL");
    const double value[4] = {alpha, dt, horizon, tol};
    static const char *const name[4] = {"alpha", "dt", "horizon", "tol"};
    for (int i = 0; i < 4; ++i)
        if (!isfinite(value[i]))
            return fd__fail(FD_ENOTFINITE, fn, "%s is NaN or infinite (%g)", name[i], value[i]);
    if (!(alpha >= FD_FRAC_COMPACT_MIN_ALPHA && alpha <= FD_FRAC_COMPACT_MAX_ALPHA))
        return fd__fail(FD_EDOMAIN, fn, "alpha = %g outside [%g, %g]", alpha,
                        FD_FRAC_COMPACT_MIN_ALPHA, FD_FRAC_COMPACT_MAX_ALPHA);
    if (!(dt > 0.0))
        return fd__fail(FD_EDOMAIN, fn, "dt = %g must be > 0", dt);
    if (!(horizon > dt))
        return fd__fail(FD_EDOMAIN, fn, "horizon = %g must be > dt = %g", horizon, dt);
    if (!(tol >= FD_FRAC_COMPACT_MIN_TOL && tol < 1.0))
        return fd__fail(FD_EDOMAIN, fn, "tol = %g outside [%g, 1)", tol,
                        FD_FRAC_COMPACT_MIN_TOL);
    if (horizon / dt > 1e9)
        return fd__fail(FD_ESIZE, fn, "horizon / dt = %g exceeds 1e9", horizon / dt);
    return FD_OK;
}

/* The handle of a fitted bank: y = sqrt(r), dy from w = mu_a dy y^(2a-1). */
static fd_status compact_handle(fd_frac **out, double alpha, const compact_bank *bank,
                                const fd_allocator *alloc, const char *fn)
{
    const double mu = 2.0 * sin(alpha * FD_PI) / FD_PI;
    double y[FD_FRAC_COMPACT_MAX_STATES + GAUSS_MAX], dy[FD_FRAC_COMPACT_MAX_STATES + GAUSS_MAX];
    for (size_t j = 0; j < bank->n; ++j) {
        y[j] = sqrt(bank->rate[j]);
        dy[j] = bank->weight[j] / (mu * pow(y[j], 2.0 * alpha - 1.0));
    }
    return fd__fail_as(fd_frac_create_maxwell_nodes(out, alpha, bank->n, y, dy, alloc), fn);
}

/* Fit and wrap: `split` keeps the kernel's first step exact (no viscous tail). */
static fd_status compact_create(fd_frac **out, double alpha, double dt, double horizon,
                                double tol, int split, const fd_allocator *alloc,
                                const char *fn)
{
    fd_status st = compact_status(fn, out, alpha, dt, horizon, tol);
    if (st != FD_OK)
        return st;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    compact_bank *best = fns.malloc_fn(sizeof *best, fns.user);
    if (!best)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    st = compact_fit(alpha, dt, horizon, tol, &fns, best, fn);
    if (st == FD_OK)
        st = compact_handle(out, alpha, best, alloc, fn);
    if (st == FD_OK) {
        if (split)
            (*out)->b.mw.split_lag = dt;
        else
            (*out)->b.mw.k_viscous = best->k_viscous;
    }
    fd__free(&fns, best);
    return st;
}

fd_status fd_frac_create_maxwell_compact(fd_frac **out, double alpha, double dt, double horizon,
                                         double tol, const fd_allocator *alloc)
{
    return compact_create(out, alpha, dt, horizon, tol, 0, alloc, __func__);
}

fd_status fd_frac_create_maxwell_split(fd_frac **out, double alpha, double dt, double horizon,
                                       double tol, const fd_allocator *alloc)
{
    return compact_create(out, alpha, dt, horizon, tol, 1, alloc, __func__);
}

fd_status fd_frac_maxwell_kernel_error(const fd_frac *op, double t_min, double t_max,
                                       double *max_rel_err)
{
    if (!op || !max_rel_err)
        return FD_FAIL_NULLS(op, max_rel_err);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_FAIL(FD_EBACKEND, "not a Maxwell-bank operator (backend is GL)");
    if (!isfinite(t_min))
        return FD_FAIL(FD_ENOTFINITE, "t_min is NaN or infinite (%g)", t_min);
    if (!isfinite(t_max))
        return FD_FAIL(FD_ENOTFINITE, "t_max is NaN or infinite (%g)", t_max);
    if (!(t_min > 0.0))
        return FD_FAIL(FD_EDOMAIN, "t_min = %g must be > 0", t_min);
    if (!(t_max > t_min))
        return FD_FAIL(FD_EDOMAIN, "t_max = %g must be > t_min = %g", t_max, t_min);
    const fd_maxwell *mw = &op->b.mw;
    /* The elastic tail is a zero-rate term of the kernel; the viscous tail
     * acts at t = 0 only and does not appear on [t_min, t_max]. */
    const double g = tgamma(1.0 - op->alpha), l0 = log(t_min), l1 = log(t_max);
    double worst = 0.0;
    for (size_t i = 0; i < DENSE_POINTS; ++i) {
        const double t = exp(l0 + (l1 - l0) * (double)i / (double)(DENSE_POINTS - 1));
        double sum = mw->k_elastic;
        for (size_t j = 0; j < mw->n; ++j)
            sum += mw->weight[j] * exp(-mw->rate[j] * t);
        const double err = fabs(sum * g * pow(t, op->alpha) - 1.0);
        if (!(err <= worst))
            worst = err;
    }
    *max_rel_err = worst;
    return FD_OK;
}
