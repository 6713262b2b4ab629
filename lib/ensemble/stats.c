/* SPDX-License-Identifier: MIT */
#include "stats.h"

#include <math.h>

#include "../core/constants.h"

void fd__histogram_pdf(const fd_histogram *h, const fd_welford *m, size_t bins, double *centre,
                       double *pdf, double *gauss)
{
    const double total = m->n > 0.0 ? m->n : 1.0;
    const double var = fd__welford_var(m);
    for (size_t b = 0; b < bins; ++b) {
        const double c = h->lo + ((double)b + 0.5) * h->width;
        if (centre)
            centre[b] = c;
        if (pdf)
            pdf[b] = (double)h->count[b] / (total * h->width);
        if (gauss)
            gauss[b] = var > 0.0 ? exp(-0.5 * (c - m->mean) * (c - m->mean) / var) /
                                       sqrt(2.0 * FD_PI * var)
                                 : 0.0;
    }
}
