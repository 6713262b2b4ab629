/* SPDX-License-Identifier: MIT */
/* Private: an ordered parallel loop over samples [0, end).
 *
 * Workers claim sample indices from a shared counter and compute them
 * independently. A finished sample waits in a small reorder buffer and is
 * merged only when every smaller index has been: the merge order is the
 * sample order, whatever thread finished first, so floating-point sums are
 * the same bits on 1 or 64 threads, and no worker idles waiting for a
 * slower one. A worker claims sample i only while i < next_merge + slots,
 * so memory is bounded by the number of result buffers, not by `end`. */
#ifndef FD_ENSEMBLE_ENGINE_H
#define FD_ENSEMBLE_ENGINE_H

#include <stddef.h>

#include "../core/alloc_internal.h"
#include "fracdamp/status.h"

typedef struct fd_engine_job {
    const fd_alloc_fns *alloc; /* for the loop's bookkeeping */
    void *ctx;
    size_t workers;       /* >= 1; worker 0 is the calling thread */
    void **worker_state;  /* one per worker, set up by the caller */
    size_t slots;         /* result buffers, >= workers */
    void **results;       /* `slots` buffers owned by the caller */
    /* Compute `sample` into `result` on some worker (no lock held). */
    fd_status (*compute)(void *ctx, void *worker, size_t sample, void *result);
    /* Merge `result` of `sample`, in sample order, one call at a time.
     * Non-zero cancels the loop. */
    int (*merge)(void *ctx, size_t sample, const void *result);
    /* Optional: the index to report for a failed `sample` (an item may
     * stand for several samples, of which one failed first); NULL: the
     * item's own index. Called under the lock. */
    size_t (*failed_index)(void *ctx, size_t sample, const void *result);
} fd_engine_job;

/* Run samples [0, end). FD_OK; FD_ECANCELLED (merge asked); or the status
 * of the smallest sample that failed, whose index (or failed_index's) goes
 * to *failed (the samples before it are merged, none after; SIZE_MAX when
 * none failed).
 * FD_ENOMEM if the loop's own bookkeeping cannot be allocated. */
fd_status fd__engine_run(const fd_engine_job *job, size_t end, size_t *failed);

#endif /* FD_ENSEMBLE_ENGINE_H */
