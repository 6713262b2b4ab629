/* SPDX-License-Identifier: MIT */
/* Private: the partial-file format (ensemble.h, docs/distributed.md),
 * shared by its writer (partial.c), its merge (merge.c), its reader
 * (partial_read.c) and the check of the data it carries (partial_check.c).
 *
 * 8-byte words in the writer's byte order, in this order:
 *   header   "FDPARTL\0", version 1, byte-order mark 0x0102030405060708,
 *            block size 64;
 *   config   samples, rows, quantities Q, bins, barriers B, every, seed,
 *            one-sided, peak window (whole run), then the reals dt, t_end,
 *            t_stat, crossing window;
 *   ranges   lo[Q], hi[Q]; per barrier its quantity and level;
 *   shard    index, count, samples [s0, s1), node count, tag length;
 *   tag      its bytes, zero-padded to a multiple of 8;
 *   nodes    per node: level, index, sample count (a double), then the
 *            accumulators (accum.h): rows x Q + Q + B Welford triples
 *            (n, mean, m2: doubles), Q x bins + Q + B x rows counts;
 *   values   per barrier: the peaks, then the up-crossing rates, of
 *            samples s0 .. s1 - 1 (doubles);
 *   checksum FNV-1a 64 of every byte before it. */
#ifndef FD_ENSEMBLE_PARTIAL_H
#define FD_ENSEMBLE_PARTIAL_H

#include <stddef.h>
#include <stdint.h>

#include "ensemble_impl.h"

#define FD_PARTIAL_VERSION 1
#define FD_PARTIAL_BYTE_ORDER 0x0102030405060708ull
#define FD_PARTIAL_MAGIC "FDPARTL" /* with its NUL: 8 bytes */

/* The configuration words, written and compared alike: counts, then
 * reals. */
enum { FD_PC_SAMPLES, FD_PC_ROWS, FD_PC_QUANTITIES, FD_PC_BINS, FD_PC_BARRIERS, FD_PC_EVERY,
       FD_PC_SEED, FD_PC_ONE_SIDED, FD_PC_WHOLE_RUN, FD_PC_COUNTS };
enum { FD_PC_DT, FD_PC_T_END, FD_PC_T_STAT, FD_PC_WINDOW, FD_PC_REALS };
typedef struct fd_partial_config {
    uint64_t u[FD_PC_COUNTS];
    double f[FD_PC_REALS];
} fd_partial_config;

/* A partial that passed fd__partial_parse: its header, and where its
 * parts lie in the buffer (unaligned: read them with memcpy). */
typedef struct fd_partial {
    fd_partial_config g;
    const unsigned char *lo, *hi;  /* Q doubles each */
    const unsigned char *barriers; /* B x (u64 q, f64 b) */
    uint64_t shard_index, shard_count, s0, s1, nodes;
    const char *tag;
    uint64_t tag_len;
    const unsigned char *node; /* nodes x node_bytes */
    size_t node_bytes;         /* 24 + the accumulators' bytes */
    const unsigned char *values; /* B x 2 x (s1 - s0) doubles */
} fd_partial;

uint64_t fd__partial_fnv1a(const unsigned char *p, size_t n);

/* The header alone, from the first `size` bytes of a partial: magic,
 * version, byte order, block size, the sizes it names (at least one
 * quantity, row and bin; s0 <= s1 <= samples; at most FD_ACCUM_DEPTH
 * nodes; a tag of at most 2^30 bytes, zero-padded), up to the tag's end.
 * No checksum: it is the file's last word. FD_OK with *need the header's
 * bytes; FD_ESIZE with *need (> size) the bytes to read before asking
 * again (the sizes are read in three steps); FD_EFORMAT with *why. */
fd_status fd__partial_head(const void *buf, size_t size, fd_partial *p, size_t *need,
                           const char **why);

/* The format only: magic, version, byte order, block size, checksum, and
 * a layout whose every size fits `size` exactly (overflow-checked: any
 * bytes are safe). FD_OK, or FD_EFORMAT with *why saying what is wrong. */
fd_status fd__partial_parse(const void *buf, size_t size, fd_partial *p, const char **why);

/* The configuration words a run of e writes (and a merge compares). */
fd_partial_config fd__partial_config(const fd_ensemble *e);

/* The data of partial `i` (parsed, of e's configuration and barriers;
 * first_row: the window's, fd__ensemble_first_row) as a run of e can
 * write it: its nodes tile its samples [s0, s1) in block order, each
 * node's counts are those of its samples, its statistics finite, its
 * ranges, peaks and rates possible. FD_OK, or FD_EFORMAT with the error
 * detail set under the name `fn`. */
fd_status fd__partial_check(const fd_ensemble *e, size_t first_row, const fd_partial *p,
                            size_t i, const char *fn);

#endif /* FD_ENSEMBLE_PARTIAL_H */
