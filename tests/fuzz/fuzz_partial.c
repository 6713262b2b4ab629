/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the partial reader and the merge's validation
 * (fd_ensemble_partial_tag, fd_ensemble_merge_partials) on the partials of
 * one fixed run - the seeds', so that a mutated partial gets as far as the
 * checks of its data and of the tiling.
 *
 * Seeds (corpus/partial): the real partials of `fracdamp ensemble RUN
 * --shard I/N --partial F` (RUN below) for N = 1, 3 and 10 (7 of the 10
 * empty: 130 samples are 3 blocks), in order, reversed, with one missing
 * or repeated; and the crafted cases of issue 26 (tests/cli/craft.py's
 * way: a field changed, the checksum recomputed): a node's sample count
 * -5, a Welford count -64, a NaN mean, a histogram count 2^64 - 1, more
 * first passages than samples, an infinite peak, --out appended to the
 * tag; and means of +-1e308 in two shards, each valid, whose merge is not
 * finite (the CLI's writers refuse that: exit 1).
 *
 * Input: up to MAX_PARTS partials, each a length word L (native order)
 * then L bytes, zero-padded to a multiple of 8 (a last L past the end: the
 * bytes left). Each partial is copied into a buffer of its exact size, so
 * that a read past its end is a sanitizer report.
 *
 * Whatever the bytes: no crash or sanitizer report; a status the header
 * documents, with a message; the inputs never written; a partial the
 * reader refuses never merged; "blocks missing" only for a set that can
 * be completed (no block twice). The custom mutator works on the partials
 * (libFuzzer's mutations, interesting words, partials dropped, repeated,
 * swapped or taken from another input) and reseals each one's checksum,
 * so that mutations reach the validation behind it. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fracdamp/fracdamp.h>

#include "cli.h"
#include "fuzz_run.h"
#include "fuzz_words.h"

#define MAX_PARTS 16

/* ---- The input's partials ---- */

typedef struct piece {
    size_t at, len; /* in the input */
} piece;

static size_t padded(size_t n) { return n + (8 - n % 8) % 8; }

static size_t split(const uint8_t *data, size_t size, piece *p)
{
    size_t n = 0, at = 0;
    while (n < MAX_PARTS && size - at >= 8) {
        const uint64_t len = fz_get(data + at);
        at += 8;
        const size_t left = size - at;
        p[n].at = at;
        p[n].len = len < left ? (size_t)len : left;
        at += padded(p[n].len) < left ? padded(p[n].len) : left;
        ++n;
    }
    return n;
}

/* Where the shard's samples [s0, s1) are in a partial of the run's
 * configuration (2 quantities, 1 barrier: partial.h's layout). */
enum { WORD_S0 = 4 + 9 + 4 + 2 * 2 + 2 * 1 + 2, WORD_S1 };

/* "Blocks missing" (bad = count) says the set can be completed (fracdamp
 * ensemble --resume goes on from it): every partial passed its checks,
 * so each holds the blocks of its [s0, s1), and those do not overlap. */
static int completable(void *const *part, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < i; ++j) {
            const uint8_t *a = part[i], *b = part[j];
            const uint64_t a0 = fz_get(a + 8 * WORD_S0), a1 = fz_get(a + 8 * WORD_S1),
                           b0 = fz_get(b + 8 * WORD_S0), b1 = fz_get(b + 8 * WORD_S1);
            if (a0 < a1 && b0 < b1 && a0 < b1 && b0 < a1)
                return 0;
        }
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    piece pc[MAX_PARTS];
    const size_t n = split(data, size, pc);
    if (n == 0)
        return 0;
    void *part[MAX_PARTS];
    size_t sizes[MAX_PARTS];
    uint64_t sums[MAX_PARTS];
    int readable = 1;
    for (size_t i = 0; i < n; ++i) {
        sizes[i] = pc[i].len;
        part[i] = malloc(sizes[i] ? sizes[i] : 1);
        if (!part[i])
            abort();
        memcpy(part[i], data + pc[i].at, sizes[i]);
        sums[i] = fz_fnv1a(part[i], sizes[i]);
        /* The reader: a tag inside the buffer, or FD_EFORMAT. */
        const char *t = NULL;
        size_t tl = 0;
        const fd_status st = fd_ensemble_partial_tag(part[i], sizes[i], &t, &tl);
        if (st == FD_OK) {
            const char *b = part[i];
            if (t < b || tl > sizes[i] || (size_t)(t - b) > sizes[i] - tl)
                abort();
            (void)fz_fnv1a((const uint8_t *)t, tl); /* every byte readable */
        } else if (st != FD_EFORMAT) {
            abort();
        } else {
            readable = 0;
        }
    }
    size_t bad = SIZE_MAX;
    const fd_status st =
        fd_ensemble_merge_partials(ens, tag, (const void *const *)part, sizes, n, &bad);
    if (st != FD_OK && st != FD_EFORMAT && st != FD_EMISMATCH && st != FD_ENOMEM)
        abort();
    if (verbose)
        fprintf(stderr, "merge of %zu: %s, bad %zu: %s\n", n, fd_status_string(st), bad,
                st == FD_OK ? "" : fd_last_error_message());
    if (bad > n || (st == FD_OK && !readable))
        abort();
    if (st != FD_OK && fd_last_error_message()[0] == '\0')
        abort();
    if (st == FD_EMISMATCH && bad == n && !completable(part, n))
        abort();
    if (st == FD_OK) {
        /* The results are there, of the run's shape. */
        double t[5], mean[5], var[5];
        size_t rows = 0;
        if (fd_ensemble_rows(ens, &rows) != FD_OK || rows != 5 ||
            fd_ensemble_moments(ens, rows, t, mean, var, NULL, NULL) != FD_OK)
            abort();
        double c[4], pdf[4], gauss[4], mx, vx, rate, se, rice;
        double peaks[130];
        if (fd_ensemble_stationary(ens, &mx, &vx, NULL, NULL) != FD_OK ||
            fd_ensemble_pdf(ens, 4, c, pdf, gauss, NULL, NULL, NULL) != FD_OK ||
            fd_ensemble_passage(ens, 0, rows, mean, NULL, NULL) != FD_OK ||
            fd_ensemble_peaks(ens, 0, 130, peaks, NULL, NULL) != FD_OK ||
            fd_ensemble_crossings(ens, 0, &rate, &se, &rice) != FD_OK)
            abort();
    }
    for (size_t i = 0; i < n; ++i) {
        if (fz_fnv1a(part[i], sizes[i]) != sums[i]) /* read only */
            abort();
        free(part[i]);
    }
    return 0;
}

/* ---- The structured mutator ---- */

typedef struct parts {
    size_t n;
    uint8_t *b[MAX_PARTS];
    size_t len[MAX_PARTS];
} parts;

static void parts_free(parts *s)
{
    for (size_t i = 0; i < s->n; ++i)
        free(s->b[i]);
    s->n = 0;
}

/* Room for `cap` bytes (mutations grow a partial). */
static int parts_add(parts *s, const uint8_t *p, size_t len, size_t cap)
{
    if (s->n == MAX_PARTS)
        return 0;
    uint8_t *b = malloc(cap > len ? cap : len ? len : 1);
    if (!b)
        return -1;
    memcpy(b, p, len);
    s->b[s->n] = b;
    s->len[s->n++] = len;
    return 0;
}

static int parts_of(parts *s, const uint8_t *data, size_t size, size_t cap)
{
    piece pc[MAX_PARTS];
    const size_t n = split(data, size, pc);
    s->n = 0;
    for (size_t i = 0; i < n; ++i)
        if (parts_add(s, data + pc[i].at, pc[i].len, cap) != 0) {
            parts_free(s);
            return -1;
        }
    return 0;
}

/* Sealed (most often) and written back; 0 if they do not fit. */
static size_t parts_put(parts *s, fz_rng *r, uint8_t *out, size_t max)
{
    size_t need = 0;
    for (size_t i = 0; i < s->n; ++i)
        need += 8 + padded(s->len[i]);
    if (need > max || need == 0)
        return 0;
    size_t at = 0;
    for (size_t i = 0; i < s->n; ++i) {
        if (fz_below(r, 32) != 0) /* now and then a bad checksum: its check stays covered */
            fz_seal(s->b[i], s->len[i]);
        fz_put(out + at, s->len[i]);
        memcpy(out + at + 8, s->b[i], s->len[i]);
        memset(out + at + 8 + s->len[i], 0, padded(s->len[i]) - s->len[i]);
        at += 8 + padded(s->len[i]);
    }
    return at;
}

size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max_size, unsigned seed)
{
    fz_rng r = fz_rng_of(seed);
    parts s;
    if (fz_below(&r, 16) == 0 || parts_of(&s, data, size, max_size) != 0 || s.n == 0) {
        /* The container itself (lengths, padding), bytes as they come. */
        size = LLVMFuzzerMutate(data, size, max_size);
        if (parts_of(&s, data, size, max_size) != 0)
            return size;
        const size_t out = parts_put(&s, &r, data, max_size);
        parts_free(&s);
        return out ? out : size;
    }
    const size_t k = fz_below(&r, s.n);
    switch (fz_below(&r, 8)) {
    case 0:
    case 1:
    case 2: /* libFuzzer's mutations of one partial's bytes */
        /* within what the other partials leave of max_size */
        s.len[k] = LLVMFuzzerMutate(s.b[k], s.len[k],
                                    max_size > size + 8 ? max_size - size - 8 + s.len[k]
                                                        : s.len[k]);
        break;
    case 3:
    case 4:
    case 5: /* one to four words of a partial: its header (45 words and
             * the tag before the nodes) most often */
        for (size_t m = 1 + fz_below(&r, 4); m-- > 0;)
            fz_perturb(&r, s.b[k], s.len[k], 48);
        break;
    default: /* the set: one dropped, repeated or moved */
        switch (fz_below(&r, 3)) {
        case 0:
            if (s.n > 1) {
                free(s.b[k]);
                memmove(s.b + k, s.b + k + 1, (s.n - k - 1) * sizeof s.b[0]);
                memmove(s.len + k, s.len + k + 1, (s.n - k - 1) * sizeof s.len[0]);
                --s.n;
            }
            break;
        case 1:
            (void)parts_add(&s, s.b[k], s.len[k], s.len[k]);
            break;
        default: {
            const size_t j = fz_below(&r, s.n);
            uint8_t *b = s.b[k];
            const size_t len = s.len[k];
            s.b[k] = s.b[j];
            s.len[k] = s.len[j];
            s.b[j] = b;
            s.len[j] = len;
        }
        }
    }
    size_t out = parts_put(&s, &r, data, max_size);
    parts_free(&s);
    return out ? out : size;
}

/* Partials of both inputs: a set that tiles differently. */
size_t LLVMFuzzerCustomCrossOver(const uint8_t *data1, size_t size1, const uint8_t *data2,
                                 size_t size2, uint8_t *out, size_t max_out, unsigned seed)
{
    fz_rng r = fz_rng_of(seed);
    parts a, b, mix = {0, {NULL}, {0}};
    if (parts_of(&a, data1, size1, 0) != 0)
        return 0;
    if (parts_of(&b, data2, size2, 0) != 0) {
        parts_free(&a);
        return 0;
    }
    for (size_t i = 0; i < a.n + b.n; ++i) {
        if (fz_below(&r, 2) == 0)
            continue;
        const parts *from = i < a.n ? &a : &b;
        const size_t j = i < a.n ? i : i - a.n;
        if (parts_add(&mix, from->b[j], from->len[j], 0) != 0)
            break;
    }
    const size_t n = parts_put(&mix, &r, out, max_out);
    parts_free(&mix);
    parts_free(&a);
    parts_free(&b);
    return n;
}
