/* SPDX-License-Identifier: MIT */
/*
 * Plain Monte Carlo over level 0's samples (sample i = i): Pf = N_F / N,
 * c.o.v. sqrt((1 - Pf) / (N Pf)), the 95 % Wilson interval (as
 * fd_ensemble_passage's). Memory: one batch of samples (fd__rare_batch)
 * and the CCDF's largest responses (at most FD_SUBSET_MC_CCDF_MAX), kept
 * in a min-heap; never N x dim.
 */
#include <math.h>
#include <stdlib.h>

#include "../core/error.h"
#include "sus.h"

#define Z95 1.959963984540054 /* the normal quantile of 0.975 */

typedef struct kept {
    double y;
    size_t i;
} kept;

/* a ranks below b: lower y, or the same y and a later sample. The order
 * is total, so which samples are kept does not depend on the batching. */
static int below(const kept *a, const kept *b)
{
    return a->y < b->y || (a->y == b->y && a->i > b->i);
}

static void sift_down(kept *h, size_t n, size_t i)
{
    for (;;) {
        size_t m = i;
        const size_t l = 2 * i + 1, r = l + 1;
        if (l < n && below(&h[l], &h[m]))
            m = l;
        if (r < n && below(&h[r], &h[m]))
            m = r;
        if (m == i)
            return;
        const kept t = h[i];
        h[i] = h[m];
        h[m] = t;
        i = m;
    }
}

/* Descending: the ranks from the top. */
static int by_rank(const void *pa, const void *pb)
{
    const kept *a = pa, *b = pb;
    return below(b, a) ? -1 : below(a, b) ? 1 : 0;
}

fd_status fd__mc_run(fd_subset *s, const char *fn)
{
    const fd_alloc_fns *a = &s->alloc;
    const size_t n = s->mc_samples, dim = s->dim;
    const size_t batch = n < fd__rare_batch(dim) ? n : fd__rare_batch(dim);
    const size_t cap = n < FD_SUBSET_MC_CCDF_MAX ? n : FD_SUBSET_MC_CCDF_MAX;
    fd_rare_run r = {s, 0, n, fn};
    double *theta = fd__alloc_array(a, batch * dim, sizeof(double));
    double *y = fd__alloc_array(a, batch, sizeof(double));
    kept *heap = fd__alloc_array(a, cap, sizeof *heap);
    s->level = fd__alloc_array(a, 1, sizeof *s->level);
    fd_status st = FD_OK;
    if (!theta || !y || !heap || !s->level)
        st = fd__fail(FD_ENOMEM, fn, "out of memory");
    size_t nf = 0, held = 0;
    for (size_t first = 0; first < n && st == FD_OK; first += batch) {
        const size_t count = n - first < batch ? n - first : batch;
        st = fd__rare_initial(&r, first, count, theta);
        if (st == FD_OK)
            st = fd__rare_respond(&r, count, theta, y);
        if (st != FD_OK)
            break;
        for (size_t k = 0; k < count; ++k) {
            const kept e = {y[k], first + k};
            nf += y[k] >= s->threshold;
            if (held < cap) {
                heap[held++] = e;
                if (held == cap) /* full: heapify once, then replace the root */
                    for (size_t i = cap / 2; i-- > 0;)
                        sift_down(heap, cap, i);
            } else if (below(&heap[0], &e)) {
                heap[0] = e;
                sift_down(heap, cap, 0);
            }
        }
        st = fd__rare_progress(&r);
    }
    if (st == FD_OK) {
        s->ccdf_y = fd__alloc_array(a, held, 2 * sizeof(double));
        if (!s->ccdf_y)
            st = fd__fail(FD_ENOMEM, fn, "out of memory");
    }
    if (st == FD_OK) {
        /* Rank k from the top at P = k / N, returned in increasing y. */
        qsort(heap, held, sizeof *heap, by_rank);
        s->ccdf_count = held;
        s->ccdf_p = s->ccdf_y + held;
        for (size_t k = 0; k < held; ++k) {
            s->ccdf_y[held - 1 - k] = heap[k].y;
            s->ccdf_p[held - 1 - k] = (double)(k + 1) / (double)n;
        }
        const double nd = (double)n, ph = (double)nf / nd, z2 = Z95 * Z95;
        s->pf = ph;
        s->cov = nf == 0 ? INFINITY : nf == n ? 0.0 : sqrt((1.0 - ph) / (nd * ph));
        /* Wilson: (ph + z^2/2n +- z sqrt(ph (1 - ph)/n + z^2/4n^2)) / (1 + z^2/n);
         * exactly 0 and 1 at the ends. */
        const double centre = (ph + z2 / (2.0 * nd)) / (1.0 + z2 / nd);
        const double half = Z95 * sqrt(ph * (1.0 - ph) / nd + z2 / (4.0 * nd * nd)) /
                            (1.0 + z2 / nd);
        s->lo = nf == 0 ? 0.0 : fmax(0.0, centre - half);
        s->hi = nf == n ? 1.0 : fmin(1.0, centre + half);
        s->level[0] = (fd_subset_level_result){s->threshold, ph, s->cov, 0.0, NAN};
        s->levels = 1;
        s->evaluations = r.done;
        s->have_results = 1;
    }
    fd__free(a, theta);
    fd__free(a, y);
    fd__free(a, heap);
    return st;
}
