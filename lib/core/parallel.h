/* SPDX-License-Identifier: MIT */
/* Private: a loop over items split into contiguous ranges, one per thread,
 * for work whose every item is a pure function of its index (so the split
 * changes the speed only). */
#ifndef FD_PARALLEL_H
#define FD_PARALLEL_H

#include <stddef.h>

/* Most threads a split uses. */
#define FD_PARALLEL_MAX_THREADS 64

/* fn(ctx, begin, end, part) over [0, count) in min(threads, count,
 * FD_PARALLEL_MAX_THREADS) ranges, the calling thread taking range 0 (and
 * any range whose thread cannot start); `part` numbers the range. With
 * `work` (the items' total size, e.g. doubles written) below 65536 it all
 * runs on the calling thread: too little to share. Returns when all are
 * done. */
void fd__parallel_ranges(size_t count, size_t threads, size_t work,
                         void (*fn)(void *ctx, size_t begin, size_t end, size_t part),
                         void *ctx);

#endif /* FD_PARALLEL_H */
