/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the checkpoint reader of fracdamp ensemble --checkpoint
 * --resume (cli_checkpoint_parse, lib/cli/checkpoint.h) for one fixed run -
 * fuzz_partial.c's, 3 chunks - then, as a resumed run does, cli_checkpoint_check_chunks
 * does before any work, the merge of the chunks it loaded into that run's
 * ensemble.
 *
 * Seeds (corpus/checkpoint): the real checkpoints of that run saved at
 * SIGTERM (`--checkpoint F --checkpoint-every 1e9 --progress`, signalled
 * once the bar showed; 0, 1 and 2 of 3 chunks); and crafted ones, the
 * checksums recomputed: all 3 chunks, chunks out of order, a count of
 * 1000 (issue 26, finding 10), format 01, a chunk with a NaN mean, one
 * shard's partial in two chunks, one in another chunk's slot.
 *
 * Whatever the bytes: no crash or sanitizer report; exit code 0, 1 or 2;
 * on a refusal the chunks left as they were (none); on success 3 chunks,
 * each a partial carrying the run's tag. The custom mutator knows the
 * layout (magic, count, done, tag hash, then per chunk index, size and
 * partial, then the FNV-1a of all before) and reseals every checksum - of
 * each partial it finds and of the file - so that mutations reach the
 * checks behind them. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fracdamp/fracdamp.h>

#include "checkpoint.h"
#include "cli.h"
#include "fuzz_run.h"
#include "fuzz_words.h"

#define CHUNKS 3     /* the run's: 130 samples, 3 blocks */
#define MAX_SEEN 8   /* chunks the mutator takes apart */

/* Where the shard (index, count) is in a partial of the run's
 * configuration (2 quantities, 1 barrier: lib/ensemble/partial.h). */
enum { WORD_SHARD = 4 + 9 + 4 + 2 * 2 + 2 * 1 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    cli_chunks c;
    if (cli_chunks_init(&c, CHUNKS) != CLI_EXIT_OK)
        abort();
    const int rc = cli_checkpoint_parse("ensemble", "fuzz.ckpt", data, size, tag, &c);
    if (verbose)
        fprintf(stderr, "parse: exit %d\n", rc);
    if (rc != CLI_EXIT_OK && rc != CLI_EXIT_USAGE && rc != CLI_EXIT_RUNTIME)
        abort();
    if (c.count != CHUNKS)
        abort();
    for (size_t k = 0; k < CHUNKS; ++k) {
        const char *t = NULL;
        size_t tl = 0;
        if (c.part[k] && (rc != CLI_EXIT_OK ||
                          fd_ensemble_partial_tag(c.part[k], c.size[k], &t, &tl) != FD_OK ||
                          tl != strlen(tag) || memcmp(t, tag, tl) != 0))
            abort(); /* a refusal loads nothing; what is loaded has the tag */
    }
    if (rc == CLI_EXIT_OK) {
        /* The check a resumed run makes before any work (lib/cli/chunked.c). */
        const int checked = cli_checkpoint_check_chunks("ensemble", "fuzz.ckpt", ens, tag, &c);
        if (verbose)
            fprintf(stderr, "check: exit %d: %s\n", checked, fd_last_error_message());
        if (checked != CLI_EXIT_OK && checked != CLI_EXIT_USAGE && checked != CLI_EXIT_RUNTIME)
            abort();
        /* What it takes, the run completes: chunk k holds the samples of
         * shard k of CHUNKS (the words s0, s1 after the shard's index and
         * count; another split's shard with those blocks is the same data),
         * else the chunks still to run would repeat blocks and the final
         * merge fail after all the work. 130 samples: 3 blocks, 1 a chunk. */
        for (size_t k = 0; checked == CLI_EXIT_OK && k < CHUNKS; ++k) {
            const uint8_t *p = c.part[k];
            const uint64_t s0 = 64 * k, s1 = k + 1 < CHUNKS ? 64 * (k + 1) : 130;
            if (p && (fz_get(p + 8 * (WORD_SHARD + 2)) != s0 ||
                      fz_get(p + 8 * (WORD_SHARD + 3)) != s1))
                abort();
        }
    }
    cli_chunks_free(&c);
    return 0;
}

/* ---- The structured mutator ---- */

enum { HEAD = 32 }; /* magic, count, done, tag hash */

typedef struct ckpt {
    uint8_t head[HEAD];
    size_t n;
    uint64_t index[MAX_SEEN], size[MAX_SEEN]; /* as the file says */
    int sized[MAX_SEEN];                      /* size = the partial's length */
    uint8_t *b[MAX_SEEN];                     /* the partials */
    size_t len[MAX_SEEN];
    const uint8_t *tail; /* what follows the chunks found, before the checksum */
    size_t tail_len;
} ckpt;

static void ckpt_free(ckpt *k)
{
    for (size_t i = 0; i < k->n; ++i)
        free(k->b[i]);
    k->n = 0;
}

static int ckpt_add(ckpt *k, uint64_t index, const uint8_t *p, size_t len, size_t cap)
{
    if (k->n == MAX_SEEN)
        return 0;
    uint8_t *b = malloc(cap > len ? cap : len ? len : 1);
    if (!b)
        return -1;
    memcpy(b, p, len);
    k->index[k->n] = index;
    k->size[k->n] = len;
    k->sized[k->n] = 1;
    k->b[k->n] = b;
    k->len[k->n++] = len;
    return 0;
}

/* The chunks found in order (as the reader walks them); -1 if none can
 * be (too short for a header). */
static int ckpt_of(ckpt *k, const uint8_t *data, size_t size, size_t cap)
{
    k->n = 0;
    if (size < HEAD + 8)
        return -1;
    memcpy(k->head, data, HEAD);
    const size_t end = size - 8;
    size_t at = HEAD;
    while (k->n < MAX_SEEN && end - at >= 16) {
        const uint64_t len = fz_get(data + at + 8);
        if (len > end - at - 16)
            break;
        if (ckpt_add(k, fz_get(data + at), data + at + 16, (size_t)len, cap) != 0) {
            ckpt_free(k);
            return -1;
        }
        at += 16 + (size_t)len;
    }
    k->tail = data + at;
    k->tail_len = end - at;
    return 0;
}

/* Sealed (most often: each partial and the file) and written; 0 if it
 * does not fit. The tail may point into `out`: moved first. */
static size_t ckpt_put(ckpt *k, fz_rng *r, uint8_t *out, size_t max)
{
    size_t need = HEAD + k->tail_len + 8;
    for (size_t i = 0; i < k->n; ++i)
        need += 16 + k->len[i];
    if (need > max)
        return 0;
    const size_t tail_at = need - 8 - k->tail_len;
    memmove(out + tail_at, k->tail, k->tail_len);
    memcpy(out, k->head, HEAD);
    size_t at = HEAD;
    for (size_t i = 0; i < k->n; ++i) {
        if (fz_below(r, 32) != 0)
            fz_seal(k->b[i], k->len[i]);
        fz_put(out + at, k->index[i]);
        fz_put(out + at + 8, k->sized[i] ? k->len[i] : k->size[i]);
        memcpy(out + at + 16, k->b[i], k->len[i]);
        at += 16 + k->len[i];
    }
    if (fz_below(r, 32) != 0)
        fz_seal(out, need);
    return need;
}

size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max_size, unsigned seed)
{
    fz_rng r = fz_rng_of(seed);
    ckpt k;
    if (fz_below(&r, 16) == 0 || ckpt_of(&k, data, size, max_size) != 0) {
        /* Bytes as they come, then resealed as far as they are a layout. */
        size = LLVMFuzzerMutate(data, size, max_size);
        if (ckpt_of(&k, data, size, max_size) != 0)
            return size;
        const size_t out = ckpt_put(&k, &r, data, max_size);
        ckpt_free(&k);
        return out ? out : size;
    }
    const size_t c = k.n ? fz_below(&r, k.n) : 0;
    switch (k.n ? fz_below(&r, 8) : 5 + fz_below(&r, 3)) {
    case 0:
    case 1: /* libFuzzer's mutations of one chunk's partial */
        k.len[c] = LLVMFuzzerMutate(k.b[c], k.len[c],
                                    max_size > size ? max_size - size + k.len[c] : k.len[c]);
        k.sized[c] = fz_below(&r, 8) != 0;
        break;
    case 2:
    case 3: /* words of a chunk's partial, its header most often */
        for (size_t m = 1 + fz_below(&r, 4); m-- > 0;)
            fz_perturb(&r, k.b[c], k.len[c], 48);
        break;
    case 4: /* a chunk's index or size word */
        if (fz_below(&r, 2) == 0) {
            k.index[c] = fz_below(&r, 2) == 0 ? fz_below(&r, 5) : fz_interesting(&r, k.index[c]);
        } else {
            k.size[c] = fz_interesting(&r, k.len[c]);
            k.sized[c] = 0;
        }
        break;
    case 5: /* the count or the done word (the tag hash now and then) */
    case 6: {
        const size_t w = 1 + fz_below(&r, fz_below(&r, 8) == 0 ? 3 : 2);
        uint8_t *p = k.head + 8 * w;
        fz_put(p, fz_below(&r, 2) == 0 ? fz_below(&r, 5) : fz_interesting(&r, fz_get(p)));
        break;
    }
    default: /* the chunks: one dropped, repeated or moved, done kept or not */
        if (k.n == 0)
            break;
        switch (fz_below(&r, 3)) {
        case 0:
            free(k.b[c]);
            for (size_t i = c; i + 1 < k.n; ++i) {
                k.index[i] = k.index[i + 1];
                k.size[i] = k.size[i + 1];
                k.sized[i] = k.sized[i + 1];
                k.b[i] = k.b[i + 1];
                k.len[i] = k.len[i + 1];
            }
            --k.n;
            break;
        case 1:
            (void)ckpt_add(&k, k.index[c], k.b[c], k.len[c], k.len[c]);
            break;
        default: {
            const size_t j = fz_below(&r, k.n);
            const uint64_t index = k.index[c];
            k.index[c] = k.index[j];
            k.index[j] = index;
        }
        }
        if (fz_below(&r, 4) != 0)
            fz_put(k.head + 16, k.n); /* done: the chunks there */
    }
    const size_t out = ckpt_put(&k, &r, data, max_size);
    ckpt_free(&k);
    return out ? out : size;
}

/* The header of one input, chunks of both. */
size_t LLVMFuzzerCustomCrossOver(const uint8_t *data1, size_t size1, const uint8_t *data2,
                                 size_t size2, uint8_t *out, size_t max_out, unsigned seed)
{
    fz_rng r = fz_rng_of(seed);
    ckpt a, b;
    if (ckpt_of(&a, data1, size1, 0) != 0)
        return 0;
    if (ckpt_of(&b, data2, size2, 0) != 0) {
        ckpt_free(&a);
        return 0;
    }
    ckpt mix = a;
    mix.n = 0;
    mix.tail_len = 0;
    for (size_t i = 0; i < a.n + b.n; ++i) {
        if (fz_below(&r, 2) == 0)
            continue;
        const ckpt *from = i < a.n ? &a : &b;
        const size_t j = i < a.n ? i : i - a.n;
        if (ckpt_add(&mix, from->index[j], from->b[j], from->len[j], 0) != 0)
            break;
    }
    fz_put(mix.head + 16, mix.n);
    const size_t n = ckpt_put(&mix, &r, out, max_out);
    ckpt_free(&mix);
    ckpt_free(&a);
    ckpt_free(&b);
    return n;
}
