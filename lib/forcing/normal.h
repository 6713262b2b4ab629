/* SPDX-License-Identifier: MIT */
/* Private: the standard normal CDF on the grid of the RNG's uniforms
 * (u = j 2^-53, j = 0 .. 2^53 - 1) and its exact inverse there. No
 * dependency but <math.h>, so the unit test compiles this file itself
 * and checks the round trip on the functions the library uses. */
#ifndef FD_FORCING_NORMAL_H
#define FD_FORCING_NORMAL_H

#include <stdint.h>

/* Number of grid cells: the uniforms are j / FD_NORMAL_CELLS. */
#define FD_NORMAL_CELLS ((uint64_t)1 << 53)

/* j = floor(Phi(t) 2^53), clamped to [0, 2^53 - 1], with Phi from the
 * smaller tail, 0.5 erfc(|t| / sqrt 2), so both tails resolve. t finite. */
uint64_t fd__normal_cell(double t);

/* A t with fd__normal_cell(t) == j, for j < 2^53: a rational first guess
 * refined by Halley's method on erfc towards the cell's middle, then moved
 * by single ulps (nextafter) into the cell. */
double fd__normal_cell_inverse(uint64_t j);

#endif /* FD_FORCING_NORMAL_H */
