/* SPDX-License-Identifier: MIT */
/* Private: W samples of one Duffing-shaped model stepped at once, one per
 * vector lane (lanes_kernel.c). Samples of an ensemble differ only in
 * their loads, so one step of W of them is the scalar step's operations on
 * vectors of W values: the serial stage chain of one sample runs W at a
 * time, and the bank's passes share their coefficient loads among lanes.
 *
 * Layout (W lanes): x[W], v[W], then the bank's states lane by lane,
 * U[w n + j] for state j of lane w (each lane's bank is contiguous, as the
 * scalar passes want it, and the AVX-512 passes load one coefficient block
 * for four lanes), then for a split bank its local block Q[i W + w],
 * i < FD_SPLIT_LOCAL. Every lane performs exactly the operations of
 * fd__duffing_rk4 / _etd4 / _split (duffing_kernel.c) in the same order -
 * the same 8 partial sums (state j into partial j mod 8) and the same tree
 * - so a lane's results are those of the unbatched step, bit
 * for bit, whatever W and the instruction set. */
#ifndef FD_LANES_KERNEL_H
#define FD_LANES_KERNEL_H

#include <stddef.h>

#include "system_kernel.h"

/* The widest batch: two AVX-512 vectors of lanes. */
#define FD_LANES_MAX 16
/* Banks of at most this many states step 16 lanes on AVX-512: the stage
 * chain is latency-bound, and two independent vectors of it fill the
 * pipes (-9 % time per compact-bank sample, measured); larger banks keep 8,
 * whose states stay in L1 (16 lanes of the paper grid's 300 were slower). */
#define FD_LANES_SMALL_BANK 64

/* Lanes a kernel of instruction set `simd` steps at once for a bank of
 * `states` states (16 or 8 for AVX-512, 4 for AVX2, 1 otherwise), or
 * FRACDAMP_LANES (1, 2, 4, 8 or 16) from the environment where set: a
 * knob for tests and measurements, read when an ensemble runs. */
size_t fd__lanes_width(fd_simd simd, size_t states);

/* Doubles of a batch's state: W times the system's. */
static inline size_t fd__lanes_dim(const fd_syskernel *k, size_t W)
{
    return k->dim * W;
}

/* The scalar state z (fd_system_initial_state) in every lane of Z. */
void fd__lanes_spread(const fd_syskernel *k, size_t W, const double *z, double *Z);

/* One step of all W lanes from t to t + h: the coefficients for h (and for
 * a split bank the previous step's length, the same in every lane) are set
 * as fd__syskernel_step sets them; w[3 W] holds the three stage loads per
 * lane, w[s W + lane]. Only for k->duffing and a kernel other than the
 * reference; FD_EDOMAIN if h is shorter than a split bank's lag. */
fd_status fd__lanes_step(fd_syskernel *k, size_t W, double h, const double *w, double *Z);

#endif /* FD_LANES_KERNEL_H */
