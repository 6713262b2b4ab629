/* SPDX-License-Identifier: MIT */
#include <math.h>

#include "../core/constants.h"
#include "rng.h"

/* SplitMix64's finaliser: a bijection of 64-bit words with full avalanche. */
static uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void fd__rng_seed(fd_rng *rng, uint64_t seed, uint64_t stream)
{
    const uint64_t a = mix64(seed ^ 0x9E3779B97F4A7C15u);
    const uint64_t b = mix64(stream ^ 0xD1B54A32D192ED03u);
    /* (a, b) determines (seed, stream); s[0], s[1] keep it in the state. */
    rng->s[0] = a;
    rng->s[1] = b;
    rng->s[2] = mix64(a + b + 0x8CB92BA72F3D8DD7u);
    rng->s[3] = mix64(a ^ rotl(b, 29) ^ 0xA0761D6478BD642Fu);
    if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0)
        rng->s[3] = 1; /* the all-zero state is xoshiro's only fixed point */
    /* The first outputs of a freshly mixed state are already good; a few
     * rounds more separate neighbouring streams further at no real cost. */
    for (int i = 0; i < 8; ++i)
        (void)fd__rng_next(rng);
}

uint64_t fd__rng_next(fd_rng *rng)
{
    uint64_t *s = rng->s;
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double fd__rng_uniform(fd_rng *rng)
{
    return (double)(fd__rng_next(rng) >> 11) * 0x1.0p-53;
}

fd_rng_key fd__rng_key(uint64_t seed, uint64_t stream)
{
    fd_rng_key key = {mix64(seed ^ 0x243F6A8885A308D3u), mix64(stream ^ 0x13198A2E03707344u)};
    return key;
}

void fd__rng_normal_pair(fd_rng_key key, uint64_t pair, double *n0, double *n1)
{
    /* Two rounds of mixing over (k0, k1, counter): a keyed hash whose
     * outputs for different counters are independent for practical use. */
    const uint64_t h = mix64(key.k0 ^ mix64(pair + key.k1));
    const uint64_t g = mix64(h ^ key.k1 ^ 0xA4093822299F31D0u);
    /* u1 in (0, 1] so that log(u1) is finite. */
    const double u1 = (double)((h >> 11) + 1) * 0x1.0p-53;
    const double u2 = (double)(g >> 11) * 0x1.0p-53;
    const double r = sqrt(-2.0 * log(u1));
    *n0 = r * cos(2.0 * FD_PI * u2);
    *n1 = r * sin(2.0 * FD_PI * u2);
}
