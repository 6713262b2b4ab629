/* SPDX-License-Identifier: MIT */
/*
 * The moves of subset simulation's chains. Each candidate's random numbers
 * come from a xoshiro stream seeded by (level seed, chain L + step), drawn
 * component by component in a fixed order: a pure function of (seed,
 * level, chain, step, component), whatever the batching or the threads.
 */
#include <math.h>

#include "../core/parallel.h"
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

/* ---- One step of all chains ---- */

typedef struct propose_job {
    const double *cur;
    double *next;
    size_t dim, len, step;
    int acs;
    double sigma, rho;
    uint64_t level_seed;
} propose_job;

static void propose_range(void *ctx, size_t begin, size_t end, size_t part)
{
    (void)part;
    const propose_job *j = ctx;
    for (size_t c = begin; c < end; ++c) {
        const uint64_t stream = (uint64_t)c * j->len + j->step;
        const double *u = j->cur + c * j->dim;
        double *v = j->next + c * j->dim;
        if (j->acs)
            fd__sus_acs(u, v, j->dim, j->sigma, j->rho, j->level_seed, stream);
        else
            fd__sus_mma(u, v, j->dim, j->level_seed, stream);
    }
}

void fd__sus_propose(const double *cur, double *next, size_t chains, size_t dim, size_t len,
                     size_t step, int acs, double sigma, double rho, uint64_t level_seed,
                     size_t threads)
{
    /* Each chain's candidate is a function of its own stream: the split
     * over threads changes the speed only (1500 normals a candidate were a
     * tenth of a run on one thread). */
    propose_job job = {cur, next, dim, len, step, acs, sigma, rho, level_seed};
    fd__parallel_ranges(chains, threads, chains * dim, propose_range, &job);
}
