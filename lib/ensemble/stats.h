/* SPDX-License-Identifier: MIT */
/* Private: the ensemble's accumulators. Every update is a fixed sequence of
 * floating-point operations, so results merged in a fixed order are the same
 * bits on any number of threads. */
#ifndef FD_ENSEMBLE_STATS_H
#define FD_ENSEMBLE_STATS_H

#include <stddef.h>
#include <stdint.h>

/* Running mean and sum of squared deviations (Welford / Chan). */
typedef struct fd_welford {
    double n, mean, m2;
} fd_welford;

static inline void fd__welford_add(fd_welford *m, double x)
{
    m->n += 1.0;
    const double d = x - m->mean;
    m->mean += d / m->n;
    m->m2 += d * (x - m->mean);
}

/* Chan et al.'s pairwise combination: exact in exact arithmetic, and
 * applied in sample order, so deterministic. */
static inline void fd__welford_merge(fd_welford *into, const fd_welford *part)
{
    if (part->n == 0.0)
        return;
    const double n = into->n + part->n;
    const double d = part->mean - into->mean;
    into->mean += d * part->n / n;
    into->m2 += part->m2 + d * d * into->n * part->n / n;
    into->n = n;
}

/* Unbiased variance (divisor n - 1; 0 for n <= 1). */
static inline double fd__welford_var(const fd_welford *m)
{
    return m->n > 1.0 ? m->m2 / (m->n - 1.0) : 0.0;
}

/* Counts of `bins` bins of `width` from `lo`; values elsewhere: outside. */
typedef struct fd_histogram {
    double lo, width;
    uint64_t *count;
    uint64_t outside;
} fd_histogram;

static inline void fd__histogram_add(fd_histogram *h, size_t bins, double value)
{
    const double pos = (value - h->lo) / h->width;
    if (pos >= 0.0 && pos < (double)bins)
        ++h->count[(size_t)pos];
    else
        ++h->outside;
}

/* Bin centres, the histogram as a pdf (count / (all values * width)) and the
 * Gaussian pdf of the moments `m`; any output may be NULL. */
void fd__histogram_pdf(const fd_histogram *h, const fd_welford *m, size_t bins, double *centre,
                       double *pdf, double *gauss);

#endif /* FD_ENSEMBLE_STATS_H */
