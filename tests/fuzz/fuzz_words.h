/* SPDX-License-Identifier: MIT */
/* Helpers of the structured mutators of fuzz_partial.c and
 * fuzz_checkpoint.c. Partials and checkpoints are 8-byte words sealed by an
 * FNV-1a 64 checksum (docs/distributed.md): a byte flipped by libFuzzer
 * alone is refused at the checksum, so the mutators reseal what they
 * change, and put "interesting" values into whole words, where the
 * format's counts, sizes and doubles are. */
#ifndef FD_FUZZ_WORDS_H
#define FD_FUZZ_WORDS_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* libFuzzer's own mutator, callable from a custom one. */
size_t LLVMFuzzerMutate(uint8_t *data, size_t size, size_t max_size);

static inline uint64_t fz_fnv1a(const uint8_t *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

/* The last word of p[0 .. n) becomes the FNV-1a of the bytes before it,
 * as the writers make it (too short: left alone). */
static inline void fz_seal(uint8_t *p, size_t n)
{
    if (n < 16)
        return;
    const uint64_t h = fz_fnv1a(p, n - 8);
    memcpy(p + n - 8, &h, 8);
}

static inline uint64_t fz_get(const uint8_t *p)
{
    uint64_t v;
    memcpy(&v, p, 8);
    return v;
}

static inline void fz_put(uint8_t *p, uint64_t v) { memcpy(p, &v, 8); }

/* xorshift64*: the mutators are deterministic in libFuzzer's seed. */
typedef struct fz_rng {
    uint64_t s;
} fz_rng;

static inline fz_rng fz_rng_of(unsigned seed)
{
    fz_rng r = {((uint64_t)seed << 1 | 1) * 0x9e3779b97f4a7c15ull};
    return r;
}

static inline uint64_t fz_next(fz_rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return r->s * 0x2545f4914f6cdd1dull;
}

/* Uniform enough in [0, n), n >= 1. */
static inline size_t fz_below(fz_rng *r, size_t n) { return (size_t)(fz_next(r) % n); }

static inline uint64_t fz_bits(double d)
{
    uint64_t v;
    memcpy(&v, &d, 8);
    return v;
}

static inline double fz_real(uint64_t v)
{
    double d;
    memcpy(&d, &v, 8);
    return d;
}

/* A value for a word that held `old`: the edges of the format's counts
 * (blocks of 64, the 130 samples of the seeds, wrap-around), of its
 * doubles (NaN, infinities, -0, huge, denormal, 2^53, counts gone
 * negative), and small changes of the old value as integer or double. */
static inline uint64_t fz_interesting(fz_rng *r, uint64_t old)
{
    static const uint64_t counts[] = {
        0, 1, 2, 3, 4, 5, 7, 8, 10, 63, 64, 65, 127, 128, 129, 130, 131, 192, 256,
        1000, (1u << 20), (1u << 20) + 1, (1ull << 30), (1ull << 30) + 1, 0x7fffffff, 0xffffffff,
        (1ull << 32), (1ull << 53), (1ull << 53) + 1, (1ull << 61), (1ull << 63), UINT64_MAX,
        UINT64_MAX - 1, UINT64_MAX - 63, UINT64_MAX / 8, UINT64_MAX / 24 + 1};
    const double old_f = fz_real(old);
    const double reals[] = {NAN, -NAN, INFINITY, -INFINITY, -0.0, 0.0, 1.0, -1.0, 0.5, 2.0,
                            64.0, -64.0, -5.0, 130.0, 3.0, 9007199254740992.0,
                            9007199254740994.0, 1e308, -1e308, DBL_MAX, -DBL_MAX, DBL_MIN,
                            4.9406564584124654e-324, 1e-300, -old_f, 2.0 * old_f,
                            old_f + 1.0, old_f - 1.0, nextafter(old_f, INFINITY),
                            nextafter(old_f, -INFINITY), old_f * 1e300};
    const size_t nc = sizeof counts / sizeof counts[0], nr = sizeof reals / sizeof reals[0];
    switch (fz_below(r, 4)) {
    case 0:
        return counts[fz_below(r, nc)];
    case 1:
        return fz_bits(reals[fz_below(r, nr)]);
    case 2: {
        static const int64_t steps[] = {-64, -2, -1, 1, 2, 64};
        return old + (uint64_t)steps[fz_below(r, sizeof steps / sizeof steps[0])];
    }
    default:
        return old ^ (1ull << fz_below(r, 64));
    }
}

/* One word of p[0 .. n) (whole words only; n >= 8) made interesting: most
 * often among the first `head` words, where the counts and sizes are. */
static inline void fz_perturb(fz_rng *r, uint8_t *p, size_t n, size_t head)
{
    const size_t words = n / 8;
    if (words == 0)
        return;
    const size_t limit = fz_below(r, 2) == 0 && head < words ? head : words;
    uint8_t *w = p + 8 * fz_below(r, limit);
    fz_put(w, fz_interesting(r, fz_get(w)));
}

#endif /* FD_FUZZ_WORDS_H */
