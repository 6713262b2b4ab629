/* SPDX-License-Identifier: MIT */
/*
 * The moves of subset simulation's chains. Each candidate's random numbers
 * come from a xoshiro stream seeded by (level seed, chain L + step), drawn
 * component by component in a fixed order: a pure function of (seed,
 * level, chain, step, component), whatever the batching or the threads.
 */
#include <math.h>

#include "../rng/rng.h"
#include "sus.h"

uint64_t fd__sus_level_seed(uint64_t seed, size_t level)
{
    /* Level 0's samples use the counter-based streams (seed, i), i < 2^32;
     * the moves' generators are seeded from a key no sample index gives. */
    const fd_rng_key k = fd__rng_key(seed, UINT64_MAX - (uint64_t)level);
    return k.k0 ^ (k.k1 * 0x9E3779B97F4A7C15u);
}

/* Normals from one stream, in pairs: Marsaglia's polar method (a log and
 * a square root a pair, no sine or cosine; the rejections are the
 * stream's own, so the numbers stay a pure function of it). */
typedef struct normals {
    fd_rng rng;
    double spare;
    int have_spare;
} normals;

static double next_normal(normals *g)
{
    if (g->have_spare) {
        g->have_spare = 0;
        return g->spare;
    }
    double u, v, q;
    do {
        u = 2.0 * fd__rng_uniform(&g->rng) - 1.0;
        v = 2.0 * fd__rng_uniform(&g->rng) - 1.0;
        q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    const double f = sqrt(-2.0 * log(q) / q);
    g->spare = v * f;
    g->have_spare = 1;
    return u * f;
}

void fd__sus_mma(const double *u, double *v, size_t dim, uint64_t level_seed, uint64_t stream)
{
    normals g = {.have_spare = 0};
    fd__rng_seed(&g.rng, level_seed, stream);
    for (size_t i = 0; i < dim; ++i) {
        /* xi ~ N(u_i, 1), kept with probability min(1, phi(xi) / phi(u_i)):
         * u < exp((u_i^2 - xi^2) / 2), which is +inf rather than a trap when
         * the ratio is huge. The uniform is drawn in every case, so the
         * stream's position never depends on the values. */
        const double xi = u[i] + next_normal(&g);
        const double a = fd__rng_uniform(&g.rng);
        v[i] = a < exp(0.5 * (u[i] * u[i] - xi * xi)) ? xi : u[i];
    }
}

void fd__sus_acs(const double *u, double *v, size_t dim, double sigma, double rho,
                 uint64_t level_seed, uint64_t stream)
{
    /* Componentwise N(rho u_i, sigma^2) with rho^2 + sigma^2 = 1: an AR(1)
     * step that leaves N(0, 1) invariant, so accepting exactly the
     * candidates in the level's event keeps the conditional law. */
    normals g = {.have_spare = 0};
    fd__rng_seed(&g.rng, level_seed, stream);
    for (size_t i = 0; i < dim; ++i)
        v[i] = rho * u[i] + sigma * next_normal(&g);
}
