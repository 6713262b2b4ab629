/* SPDX-License-Identifier: MIT */
/*
 * Subset simulation (Au & Beck 2001) over a response Y(theta), and the
 * calls both estimators share (the response, level 0's samples, progress).
 *
 * Level j holds N samples. Level 0's are independent; the Ns = p0 N
 * largest responses of level j are the seeds of level j + 1, each the
 * state 0 of a chain of L = 1 / p0 states that stays in {Y > y_(j+1)}.
 * A level's samples are kept step-major: state k of chain c is row
 * k Ns + c, so the candidates of one step (one per chain) are one
 * contiguous block evaluated in ONE call of the response, a model's lanes
 * batching the chains. Memory: two copies of N x dim doubles (this level
 * and the next), the ranking (16 N bytes) and O(Ns).
 *
 * Ties. The next threshold is the midpoint of the Ns-th and (Ns+1)-th
 * largest responses a > b (b where a and b are neighbouring doubles): then
 * exactly the Ns largest are above it and p_j = p0. Where they are equal
 * (a == b == v: a step response, or the repeated states of a chain whose
 * moves were rejected), no threshold separates Ns samples. The level then
 * conditions on {Y >= v} (threshold the double below v, p_j = #(Y >= v) /
 * N > p0), unless every sample is >= v (it would condition on what the
 * level already holds): then on {Y > v} (threshold v, p_j = #(Y > v) / N <
 * p0) if a sample is above v, else (all N equal) still on {Y >= v} with
 * p_j = 1 (the chains may walk out of the flat region; max_levels ends the
 * run otherwise). Either way p_j is the exact fraction of the level's
 * samples in the next conditioning event, and Pf = prod_j p_j N_F / N.
 * Measured over 300 seeds (Y linear in 10 normals, Pf = 1e-4, N = 500,
 * p0 = 0.5, MMA, where rejected chains tie often): mean Pf / exact 1.11
 * +- 0.03 with this rule, 1.33 +- 0.04 with {Y > v} always, 1.17 with
 * the nearer p_j of the two; the rest is the O(1/N) bias of thresholds
 * taken from the samples (1.07 at N = 1000, 1.01 at N = 4000, p0 = 0.1,
 * Pf = 1e-6). The n_s samples above the threshold seed the Ns chains:
 * chain c starts from the one at rank floor(c n_s / Ns) (n_s == Ns: seed
 * c is chain c; n_s > Ns: a subsample spread evenly over the ranks; n_s <
 * Ns: seeds shared by several chains, whose correlation the chains' gamma
 * does not see: the c.o.v. is then optimistic).
 *
 * The c.o.v. of a level costs O(N L) (fd_subset_chain_cov), negligible
 * beside N model evaluations for any practical p0.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/error.h"
#include "../rng/rng.h"
#include "sus.h"

/* ---- What both estimators share ---- */

fd_status fd__rare_respond(fd_rare_run *r, size_t count, const double *theta, double *y)
{
    fd_subset *s = r->s;
    if (s->model) {
        const fd_status st = fd__rare_model_evaluate(s->model, s->threads, count, theta, y);
        if (st != FD_OK)
            return fd__fail_as(st, r->fn);
    } else {
        const fd_status st = s->fn(count, s->dim, theta, y, s->user);
        if (st != FD_OK)
            return fd__fail(st, r->fn, "the response returned status %d (%s)", (int)st,
                            fd_status_string(st));
    }
    for (size_t i = 0; i < count; ++i)
        if (isnan(y[i]) || y[i] == -INFINITY)
            return fd__fail(FD_ENOTFINITE, r->fn,
                            "the response gave %g (evaluation %zu of the run): Y must be finite "
                            "or +inf",
                            y[i], r->done + i);
    r->done += count;
    return FD_OK;
}

fd_status fd__rare_initial(fd_rare_run *r, size_t first, size_t count, double *theta)
{
    const fd_subset *s = r->s;
    if (s->model)
        return fd__fail_as(fd__rare_model_initial(s->model, s->threads, s->seed, first, count, theta), r->fn);
    const size_t dim = s->dim;
    for (size_t i = 0; i < count; ++i) {
        /* Sample i's components are the counter-based normals of the
         * stream (seed, i): the same numbers in any batch. */
        const fd_rng_key key = fd__rng_key(s->seed, (uint64_t)(first + i));
        double *x = theta + i * dim;
        for (size_t c = 0; c < dim; c += 2) {
            double n0, n1;
            fd__rng_normal_pair(key, (uint64_t)(c / 2), &n0, &n1);
            x[c] = n0;
            if (c + 1 < dim)
                x[c + 1] = n1;
        }
    }
    return FD_OK;
}

fd_status fd__rare_progress(fd_rare_run *r)
{
    const fd_subset *s = r->s;
    if (s->progress && s->progress(r->done, r->total, s->progress_user) != 0)
        return fd__fail(FD_ECANCELLED, r->fn, "cancelled by the progress callback after %zu of "
                        "at most %zu evaluations", r->done, r->total);
    return FD_OK;
}

size_t fd__rare_batch(size_t dim)
{
    const size_t by_memory = FD_SUBSET_BATCH_DOUBLES / dim;
    return by_memory < 1 ? 1 : by_memory < FD_SUBSET_BATCH ? by_memory : FD_SUBSET_BATCH;
}

fd_status fd__sus_shape(const fd_subset *s, size_t *chains, size_t *length, const char *fn)
{
    const double p0 = s->p0, inv = 1.0 / p0;
    const size_t n = s->level_samples;
    const double len = round(inv);
    if (!(fabs(inv - len) <= 1e-9 * len))
        return fd__fail(FD_EDOMAIN, fn,
                        "p0 = %g: 1 / p0 = %.10g must be an integer (the chains' length; N = %zu)",
                        p0, inv, n);
    const double q = p0 * (double)n, ns = round(q);
    if (!(fabs(q - ns) <= 1e-9 * q) || (size_t)ns * (size_t)len != n)
        return fd__fail(FD_EDOMAIN, fn,
                        "p0 N = %g x %zu = %.10g must be an integer (the chains' count) and N "
                        "a multiple of 1 / p0",
                        p0, n, q);
    if (ns < 10.0)
        return fd__fail(FD_EDOMAIN, fn, "N = %zu samples per level must be >= 10 / p0 = %g "
                        "(p0 = %g)", n, 10.0 / p0, p0);
    if ((uint64_t)n > FD_SUBSET_MAX_LEVEL_DOUBLES / s->dim)
        return fd__fail(FD_ESIZE, fn, "N x dim = %zu x %zu exceeds 2^30 doubles (a level's "
                        "copy)", n, s->dim);
    *chains = (size_t)ns;
    *length = (size_t)len;
    return FD_OK;
}

/* ---- Subset simulation ---- */

typedef struct ranked {
    double y;
    size_t i;
} ranked;

/* Descending y, ties by ascending index: a total order, so the ranking is
 * the same whatever qsort does. */
static int by_response(const void *pa, const void *pb)
{
    const ranked *a = pa, *b = pb;
    if (a->y != b->y)
        return a->y > b->y ? -1 : 1;
    return a->i < b->i ? -1 : a->i > b->i;
}

typedef struct ccdf_point {
    double y, p;
} ccdf_point;

typedef struct sus_work {
    double *theta[2], *y[2]; /* this level's and the next's, N x dim and N */
    ranked *rank;            /* N */
    unsigned char *ind;      /* N: [chain][state] */
    double *ynew;            /* Ns: one step's candidates' responses */
    size_t *moved;           /* Ns: the chains whose candidate moved */
    ccdf_point *pts;
    size_t npts, cap;
} sus_work;

static void work_free(const fd_alloc_fns *a, sus_work *w)
{
    for (int k = 0; k < 2; ++k) {
        fd__free(a, w->theta[k]);
        fd__free(a, w->y[k]);
    }
    fd__free(a, w->rank);
    fd__free(a, w->ind);
    fd__free(a, w->ynew);
    fd__free(a, w->moved);
    fd__free(a, w->pts);
}

/* The next threshold of a level ranked descending (rk, n samples, fewer
 * than ns at or above the failure threshold): *t, and the count above it.
 * The rule for ties is the file's comment. */
static void next_threshold(const ranked *rk, size_t n, size_t ns, double *t, size_t *above)
{
    const double a = rk[ns - 1].y, b = rk[ns].y;
    if (a > b) {
        const double m = 0.5 * a + 0.5 * b; /* no overflow: both finite */
        *t = m < a ? m : b;
        *above = ns;
        return;
    }
    size_t gt = ns - 1, ge = ns + 1; /* #(y > a), #(y >= a) */
    while (gt > 0 && rk[gt - 1].y == a)
        --gt;
    while (ge < n && rk[ge].y == a)
        ++ge;
    const int strict = ge == n && gt > 0;
    *t = strict ? a : nextafter(a, -INFINITY);
    *above = strict ? gt : ge;
}

static fd_status add_points(const fd_alloc_fns *a, sus_work *w, const ranked *rk, size_t from,
                            size_t n, double level_p, const char *fn)
{
    /* Ranks n .. from+1 (positions n-1 .. from), in increasing y. */
    const size_t add = n - from;
    if (w->npts + add > w->cap) {
        size_t cap = w->cap ? w->cap : n;
        while (cap < w->npts + add)
            cap *= 2;
        ccdf_point *p = fd__realloc_array(a, w->pts, cap, sizeof *p);
        if (!p)
            return fd__fail(FD_ENOMEM, fn, "out of memory");
        w->pts = p;
        w->cap = cap;
    }
    for (size_t pos = n; pos-- > from;)
        w->pts[w->npts++] = (ccdf_point){rk[pos].y, level_p * (double)(pos + 1) / (double)n};
    return FD_OK;
}

/* Grow level `level` (>= 1) into th1, y1 from the previous level's
 * samples th0, y0 ranked in rk, `above` of them above threshold t. */
static fd_status grow(fd_rare_run *r, sus_work *w, size_t ns, size_t len, size_t level,
                      const double *th0, const double *y0, size_t above, double t, double *th1,
                      double *y1, double *acceptance)
{
    const fd_subset *s = r->s;
    const size_t dim = s->dim, row_bytes = dim * sizeof(double);
    for (size_t c = 0; c < ns; ++c) {
        const size_t src = w->rank[(size_t)((uint64_t)c * above / ns)].i;
        memcpy(th1 + c * dim, th0 + src * dim, row_bytes);
        y1[c] = y0[src];
    }
    const int acs = s->move == FD_SUBSET_MOVE_ACS;
    /* aCS (Papaioannou et al. 2015, Algorithm 5) with the chains advancing
     * in parallel: the "group" after which lambda is adapted is one step
     * of all Ns chains, step k the k-th group (zeta_k = 1 / sqrt(k));
     * lambda restarts at 0.6 each level. sigma_i = min(lambda sigma_0i, 1)
     * with sigma_0i = 1, the ERA group's default ("option a" of their
     * aCS): the seeds' sample deviations ("option b") make the proposal a
     * function of the chains' own starting states, and on the Au & Beck
     * oscillator (1500 white-noise variables) that biased Pf low: mean
     * over 40 seeds 0.72 +- 0.05 of the reference at b = 2.1 (12 seeds:
     * 0.40 at b = 2.5), against 1.00 +- 0.05 (0.98) with sigma_0 = 1. */
    double lambda = 0.6;
    const size_t threads = fd__rare_online_threads(s->threads);
    const uint64_t level_seed = fd__sus_level_seed(s->seed, level);
    size_t accepted = 0;
    for (size_t k = 1; k < len; ++k) {
        const double sigma = fmin(lambda, 1.0), rho = sqrt((1.0 - sigma) * (1.0 + sigma));
        const double *cur = th1 + (k - 1) * ns * dim, *ycur = y1 + (k - 1) * ns;
        double *next = th1 + k * ns * dim, *ynext = y1 + k * ns;
        fd__sus_propose(cur, next, ns, dim, len, k, acs, sigma, rho, level_seed, threads);
        /* A candidate equal to its state (MMA rejected every component)
         * would give the same response: not evaluated, counted as a
         * rejection. */
        size_t moved = 0;
        for (size_t c = 0; c < ns; ++c)
            if (memcmp(cur + c * dim, next + c * dim, row_bytes) != 0)
                w->moved[moved++] = c;
        /* The moved candidates, in chain order, packed at the block's
         * start for one call; then put back (rows only move down when
         * packed, so unpacking from the end overwrites nothing pending). */
        for (size_t q = 0; q < moved; ++q)
            if (w->moved[q] != q)
                memcpy(next + q * dim, next + w->moved[q] * dim, row_bytes);
        if (moved > 0) {
            const fd_status st = fd__rare_respond(r, moved, next, w->ynew);
            if (st != FD_OK)
                return st;
        }
        for (size_t q = moved; q-- > 0;)
            if (w->moved[q] != q)
                memcpy(next + w->moved[q] * dim, next + q * dim, row_bytes);
        size_t step_accepted = 0;
        for (size_t c = 0, q = 0; c < ns; ++c) {
            if (q < moved && w->moved[q] == c) {
                if (w->ynew[q] > t) {
                    ynext[c] = w->ynew[q];
                    ++step_accepted;
                    ++q;
                    continue;
                }
                memcpy(next + c * dim, cur + c * dim, row_bytes);
                ++q;
            }
            ynext[c] = ycur[c];
        }
        accepted += step_accepted;
        if (acs)
            lambda = exp(log(lambda) + ((double)step_accepted / (double)ns - 0.44) /
                                           sqrt((double)k));
        const fd_status st = fd__rare_progress(r);
        if (st != FD_OK)
            return st;
    }
    *acceptance = (double)accepted / ((double)ns * (double)(len - 1));
    return FD_OK;
}

/* Pf and its interval from the levels (and N_F = 0's one-sided bound). */
static void finish_estimate(fd_subset *s, double p_last, size_t nf, size_t n, double sum_d2)
{
    s->pf = p_last * (double)nf / (double)n;
    if (nf == 0) {
        s->cov = INFINITY;
        s->lo = 0.0;
        s->hi = p_last * -expm1(log(0.05) / (double)n); /* p (1 - 0.05^(1/N)) */
        return;
    }
    s->cov = sqrt(sum_d2);
    const double w = 1.959963984540054 * sqrt(log1p(s->cov * s->cov));
    s->lo = s->pf * exp(-w);
    s->hi = s->pf * exp(w);
}

fd_status fd__sus_run(fd_subset *s, size_t ns, size_t len, const char *fn)
{
    const fd_alloc_fns *a = &s->alloc;
    const size_t n = s->level_samples, dim = s->dim, max_levels = s->max_levels;
    fd_rare_run r = {s, 0, n + (max_levels - 1) * (n - ns), fn};
    sus_work w = {{NULL, NULL}, {NULL, NULL}, NULL, NULL, NULL, NULL, NULL, 0, 0};
    for (int k = 0; k < 2; ++k) {
        w.theta[k] = fd__alloc_array(a, n * dim, sizeof(double));
        w.y[k] = fd__alloc_array(a, n, sizeof(double));
    }
    w.rank = fd__alloc_array(a, n, sizeof *w.rank);
    w.ind = fd__alloc_array(a, n, 1);
    w.ynew = fd__alloc_array(a, ns, sizeof(double));
    w.moved = fd__alloc_array(a, ns, sizeof(size_t));
    s->level = fd__alloc_array(a, max_levels, sizeof *s->level);
    fd_status st = FD_OK;
    if (!w.theta[0] || !w.theta[1] || !w.y[0] || !w.y[1] || !w.rank || !w.ind || !w.ynew ||
        !w.moved || !s->level)
        st = fd__fail(FD_ENOMEM, fn, "out of memory");
    const size_t batch = fd__rare_batch(dim);
    for (size_t first = 0; first < n && st == FD_OK; first += batch) {
        const size_t count = n - first < batch ? n - first : batch;
        st = fd__rare_initial(&r, first, count, w.theta[0] + first * dim);
        if (st == FD_OK)
            st = fd__rare_respond(&r, count, w.theta[0] + first * dim, w.y[0] + first);
        if (st == FD_OK)
            st = fd__rare_progress(&r);
    }
    const double thr = s->threshold;
    double p_level = 1.0, sum_d2 = 0.0, acceptance = NAN; /* P(level j's condition) */
    size_t nf = 0, j = 0;
    for (; st == FD_OK; ++j) {
        const double *th = w.theta[j & 1], *y = w.y[j & 1];
        for (size_t i = 0; i < n; ++i)
            w.rank[i] = (ranked){y[i], i};
        qsort(w.rank, n, sizeof *w.rank, by_response);
        nf = 0;
        while (nf < n && w.rank[nf].y >= thr)
            ++nf;
        const int last = nf >= ns || j + 1 == max_levels;
        double t = thr;
        size_t above = nf;
        if (!last)
            next_threshold(w.rank, n, ns, &t, &above);
        fd_subset_level_result *lv = &s->level[j];
        *lv = (fd_subset_level_result){t, (double)above / (double)n, 0.0, 0.0, acceptance};
        if (j == 0) { /* independent samples: gamma 0 */
            lv->cov = above == 0 ? INFINITY
                                 : sqrt((1.0 - lv->p) / ((double)n * lv->p));
        } else {
            for (size_t c = 0; c < ns; ++c)
                for (size_t k = 0; k < len; ++k) {
                    const double v = y[k * ns + c];
                    w.ind[c * len + k] = (unsigned char)(last ? v >= thr : v > t);
                }
            (void)fd_subset_chain_cov(w.ind, ns, len, &lv->p, &lv->gamma, &lv->cov);
        }
        sum_d2 += lv->cov * lv->cov;
        /* This level's CCDF points: its samples not in the next level's
         * event ({Y > t}), all of them at the last level. */
        st = add_points(a, &w, w.rank, last ? 0 : above, n, p_level, fn);
        if (st != FD_OK || last)
            break;
        p_level *= lv->p;
        st = grow(&r, &w, ns, len, j + 1, th, y, above, t, w.theta[(j + 1) & 1],
                  w.y[(j + 1) & 1], &acceptance);
    }
    if (st == FD_OK) {
        s->ccdf_y = fd__alloc_array(a, w.npts, 2 * sizeof(double));
        if (!s->ccdf_y)
            st = fd__fail(FD_ENOMEM, fn, "out of memory");
    }
    if (st == FD_OK) {
        s->ccdf_count = w.npts;
        s->ccdf_p = s->ccdf_y + w.npts;
        for (size_t i = 0; i < w.npts; ++i) {
            s->ccdf_y[i] = w.pts[i].y;
            s->ccdf_p[i] = w.pts[i].p;
        }
        s->levels = j + 1;
        s->evaluations = r.done;
        finish_estimate(s, p_level, nf, n, sum_d2);
        s->have_results = 1;
    }
    work_free(a, &w);
    return st;
}
