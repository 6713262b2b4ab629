/* SPDX-License-Identifier: MIT */
/* Private: the statistics of a run of consecutive samples, and their
 * combination in one fixed binary tree over blocks of FD_ENSEMBLE_BLOCK
 * samples, so that an ensemble's results are the same bits however its
 * samples are split among threads, processes or shards.
 *
 * A block's accumulators take its samples in sample order (Welford per
 * row, Chan's formula for the window, integer counts). Node (level l,
 * index i) of the tree holds blocks [i 2^l, (i + 1) 2^l): the Chan
 * combination of its two children in that order, or its left child alone
 * where the right one holds no block. The result is the root. Whoever
 * holds the blocks of an aligned node can compute it, so a shard keeps
 * the few aligned nodes that tile its range (the greedy stack below), and
 * any set of shards tiling [0, blocks) rebuilds the same root. */
#ifndef FD_ENSEMBLE_ACCUM_H
#define FD_ENSEMBLE_ACCUM_H

#include <stddef.h>
#include <stdint.h>

#include "../core/alloc_internal.h"
#include "fracdamp/status.h"
#include "stats.h"

/* Samples per block: a constant of the results (and of the partial-file
 * format), not of a run. Up to 64 samples the results are those of one
 * Welford pass in sample order. */
#define FD_ENSEMBLE_BLOCK 64
/* Tree levels: enough for 2^64 blocks. */
#define FD_ACCUM_DEPTH 65

typedef struct fd_accum_shape {
    size_t rows, quantities, bins, barriers;
} fd_accum_shape;

typedef struct fd_accum {
    double samples;
    fd_welford *row;   /* rows x Q */
    fd_welford *win;   /* Q: the stationary window */
    uint64_t *count;   /* Q x bins */
    uint64_t *outside; /* Q */
    uint64_t *passage; /* barriers x rows: first passages per row */
    fd_welford *dot;   /* barriers: the window moments of the barrier's rate */
} fd_accum;

/* Bytes of one set of accumulators, 8-aligned. */
size_t fd__accum_bytes(const fd_accum_shape *s);
/* Point a's arrays into mem (fd__accum_bytes(s) bytes) and clear them. */
void fd__accum_attach(fd_accum *a, const fd_accum_shape *s, void *mem);
void fd__accum_clear(fd_accum *a, const fd_accum_shape *s);
/* into <- into (+) part: Chan per moment, sums of counts. */
void fd__accum_merge(fd_accum *into, const fd_accum *part, const fd_accum_shape *s);
void fd__accum_copy(fd_accum *dst, const fd_accum *src, const fd_accum_shape *s);

typedef struct fd_accum_node {
    unsigned level;
    uint64_t index;
    fd_accum acc;
    void *mem;
} fd_accum_node;

/* Aligned nodes in block order, siblings combined as they meet. */
typedef struct fd_accum_tree {
    fd_accum_shape shape;
    const fd_alloc_fns *alloc;
    size_t depth;
    fd_accum_node node[FD_ACCUM_DEPTH];
} fd_accum_tree;

void fd__accum_tree_init(fd_accum_tree *t, const fd_accum_shape *s, const fd_alloc_fns *alloc);
void fd__accum_tree_free(fd_accum_tree *t);
/* Append node (level, index) - the next one in block order - holding a
 * copy of acc. FD_ESTATE if it does not follow the last one; FD_ENOMEM. */
fd_status fd__accum_tree_push(fd_accum_tree *t, unsigned level, uint64_t index,
                              const fd_accum *acc);
/* The first block after the last node (0 when empty). */
uint64_t fd__accum_tree_end(const fd_accum_tree *t);
/* The root over every node pushed, into out: the right-to-left fold of
 * the stack (the tree's ragged right edge). Consumes the nodes: free the
 * tree next. */
void fd__accum_tree_fold(fd_accum_tree *t, fd_accum *out);

#endif /* FD_ENSEMBLE_ACCUM_H */
