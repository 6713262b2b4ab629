/* SPDX-License-Identifier: MIT */
/* Private: random numbers. No global state: every stream is a value.
 *
 * A stream is identified by (seed, stream index); in an ensemble the
 * stream index is the sample index, so sample i of seed s is the same
 * numbers whatever thread computes it, in whatever order. */
#ifndef FD_RNG_H
#define FD_RNG_H

#include <stdint.h>

/* xoshiro256** (Blackman & Vigna): 256-bit state, period 2^256 - 1. */
typedef struct fd_rng {
    uint64_t s[4];
} fd_rng;

/* Seed from (seed, stream). Distinct pairs give distinct states: the state
 * is built from two bijective mixes of the two words. */
void fd__rng_seed(fd_rng *rng, uint64_t seed, uint64_t stream);
uint64_t fd__rng_next(fd_rng *rng);
/* Uniform in [0, 1), 53 random bits. */
double fd__rng_uniform(fd_rng *rng);

/* Counter-based draws: a pure function of (key, counter), for random
 * access (white noise at step i). The key comes from (seed, stream). */
typedef struct fd_rng_key {
    uint64_t k0, k1;
} fd_rng_key;

fd_rng_key fd__rng_key(uint64_t seed, uint64_t stream);
/* Two independent standard normal deviates for counter `pair` (Box-Muller
 * on two uniforms hashed from key and counter). */
void fd__rng_normal_pair(fd_rng_key key, uint64_t pair, double *n0, double *n1);

#endif /* FD_RNG_H */
