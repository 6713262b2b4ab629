/* SPDX-License-Identifier: MIT */
/* The merge one partial at a time (ensemble.h, issue 26 item 3):
 * fd_ensemble_merge_begin/_add/_end give the bytes of
 * fd_ensemble_merge_partials and of the whole run for 1/1, 3/3 and 10/10
 * shards of 130 samples with barriers, each partial freed once added; a
 * partial out of block order, repeated, past a gap, of another
 * configuration or tag, damaged or truncated is refused with its status
 * and changes nothing; fd_ensemble_partial_span reads a header from a
 * prefix and asks for more bytes where the prefix is short; the merge is
 * refused during a run and survives every allocation failure. */
#include <string.h>

#include "shard_rig.h"

#define SAMPLES 130 /* 3 blocks: 64 + 64 + 2 */

/* 130 samples on 101 rows, a barrier on x and one on x'. */
static fd_ensemble *configured_with(const rig *r, uint64_t seed, const fd_allocator *alloc)
{
    return rig_ensemble(r, SAMPLES, seed, 10, 2, alloc);
}

static fd_ensemble *configured(const rig *r, uint64_t seed)
{
    return configured_with(r, seed, NULL);
}

/* Shard `index` of `count` as a partial image tagged `tag`. */
static void *shard(const rig *r, uint64_t seed, size_t index, size_t count, const char *tag,
                   size_t *size)
{
    return rig_partial(configured(r, seed), index, count, 1 + index % 2, tag, 0, size);
}

/* Every getter's numbers, one after the other. */
static snapshot take_snapshot(const fd_ensemble *e) { return rig_snapshot(e, SAMPLES, 0); }

static void assert_same(const snapshot *a, const snapshot *b, const char *what)
{
    assert_int_equal(a->n, b->n);
    if (memcmp(a->v, b->v, a->n * sizeof *a->v) != 0)
        fail_msg("%s: not the same bytes", what);
}

/* The header of a partial read through a prefix, as a caller would: 4 KB
 * at most, then what fd_ensemble_partial_span asks for. */
static void span_of(const void *part, size_t size, uint64_t *s0, uint64_t *s1)
{
    size_t have = size < 4096 ? size : 4096, need = 0;
    uint64_t samples = 0;
    const char *tag = NULL;
    size_t len = 0;
    fd_status st;
    while ((st = fd_ensemble_partial_span(part, have, &need, &samples, s0, s1, &tag, &len)) ==
           FD_ESIZE) {
        assert_true(need > have && need <= size);
        have = need;
    }
    assert_ok(st);
    assert_int_equal(samples, SAMPLES);
    assert_int_equal(len, 3);
    assert_memory_equal(tag, "cfg", 3);
}

static void streamed_merges_are_the_bytes_of_merge_partials(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    fd_ensemble *e = configured(&r, 7);
    assert_ok(fd_ensemble_run(e));
    snapshot whole = take_snapshot(e);
    fd_ensemble_free(&e);
    static const size_t counts[] = {1, 3, 10};
    for (size_t c = 0; c < 3; ++c) {
        const size_t n = counts[c];
        void *parts[10];
        size_t sizes[10];
        uint64_t s0[10], s1[10];
        for (size_t i = 0; i < n; ++i) {
            parts[i] = shard(&r, 7, i, n, "cfg", &sizes[i]);
            span_of(parts[i], sizes[i], &s0[i], &s1[i]);
        }
        /* The set in memory, in reverse order. */
        const void *reversed[10];
        size_t rsizes[10], bad = 99;
        for (size_t i = 0; i < n; ++i)
            reversed[i] = parts[n - 1 - i], rsizes[i] = sizes[n - 1 - i];
        e = configured(&r, 7);
        assert_ok(fd_ensemble_merge_partials(e, "cfg", reversed, rsizes, n, &bad));
        snapshot at_once = take_snapshot(e);
        /* One at a time, by first sample (the spans): the empty shards
         * last, each partial freed as soon as it is added. */
        assert_ok(fd_ensemble_merge_begin(e, "cfg"));
        double mean = 0.0;
        assert_status(fd_ensemble_stationary(e, &mean, NULL, NULL, NULL), FD_ESTATE);
        size_t added = 0;
        for (int empties = 0; empties < 2; ++empties)
            for (uint64_t next = 0; next <= SAMPLES; ++next)
                for (size_t i = 0; i < n; ++i)
                    if (parts[i] && s0[i] == next && (s0[i] == s1[i]) == empties) {
                        assert_ok(fd_ensemble_merge_add(e, parts[i], sizes[i]));
                        free(parts[i]);
                        parts[i] = NULL;
                        ++added;
                    }
        assert_int_equal(added, n);
        assert_ok(fd_ensemble_merge_end(e));
        snapshot streamed = take_snapshot(e);
        fd_ensemble_free(&e);
        assert_same(&streamed, &at_once, "streamed and merge_partials");
        assert_same(&streamed, &whole, "streamed and the whole run");
        free(at_once.v);
        free(streamed.v);
    }
    free(whole.v);
    print_message("# 1/1, 3/3 and 10/10 shards of 130 samples merged one at a time: the bytes "
                  "of fd_ensemble_merge_partials and of the whole run\n");
    rig_free(&r);
}

static int contains(const char *hay, const char *needle) { return strstr(hay, needle) != NULL; }

static void a_streamed_merge_refuses_what_does_not_fit(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    void *p[3];
    size_t sizes[3];
    for (size_t i = 0; i < 3; ++i)
        p[i] = shard(&r, 7, i, 3, "cfg", &sizes[i]);
    size_t foreign_size = 0, empty_size = 0;
    void *foreign = shard(&r, 8, 1, 3, "cfg", &foreign_size); /* another seed */
    void *empty = shard(&r, 7, 0, 10, "cfg", &empty_size);    /* shard 1 of 10: no block */
    fd_ensemble *e = configured(&r, 7);
    /* No merge under way. */
    assert_status(fd_ensemble_merge_add(e, p[0], sizes[0]), FD_ESTATE);
    assert_true(contains(fd_last_error_message(), "call fd_ensemble_merge_begin first"));
    assert_status(fd_ensemble_merge_end(e), FD_ESTATE);
    assert_status(fd_ensemble_merge_begin(NULL, "cfg"), FD_ENULL);
    assert_status(fd_ensemble_merge_begin(e, NULL), FD_ENULL);
    assert_status(fd_ensemble_merge_end(NULL), FD_ENULL);
    assert_ok(fd_ensemble_merge_begin(e, "cfg"));
    assert_status(fd_ensemble_merge_add(NULL, p[0], sizes[0]), FD_ENULL);
    assert_status(fd_ensemble_merge_add(e, NULL, sizes[0]), FD_ENULL);
    /* Out of order: shard 2 first (block 0 missing before it). */
    assert_status(fd_ensemble_merge_add(e, p[1], sizes[1]), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_add: parts[0] starts at sample 64: the samples from 0 "
                        "are missing before it (add the partials in block order)");
    assert_ok(fd_ensemble_merge_add(e, empty, empty_size)); /* anywhere */
    assert_ok(fd_ensemble_merge_add(e, p[0], sizes[0]));
    /* A repeat, and a gap (block 1 missing before shard 3). */
    assert_status(fd_ensemble_merge_add(e, p[0], sizes[0]), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_add: parts[2] starts at sample 0: it repeats a block of "
                        "the partials before it (they end at sample 64)");
    assert_status(fd_ensemble_merge_add(e, p[2], sizes[2]), FD_EMISMATCH);
    assert_true(contains(fd_last_error_message(), "the samples from 64 are missing"));
    /* Blocks missing at the end: the merge stays open. */
    assert_status(fd_ensemble_merge_end(e), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_end: no part holds block 1 (of 3)");
    /* Another configuration, damaged, truncated: refused, nothing changed. */
    assert_status(fd_ensemble_merge_add(e, foreign, foreign_size), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_add: parts[2] has another configuration");
    unsigned char *bytes = p[1];
    bytes[sizes[1] / 2] ^= 0x10;
    assert_status(fd_ensemble_merge_add(e, p[1], sizes[1]), FD_EFORMAT);
    assert_true(contains(fd_last_error_message(), "checksum mismatch"));
    bytes[sizes[1] / 2] ^= 0x10;
    assert_status(fd_ensemble_merge_add(e, p[1], sizes[1] - 8), FD_EFORMAT);
    assert_ok(fd_ensemble_merge_add(e, p[1], sizes[1]));
    assert_ok(fd_ensemble_merge_add(e, p[2], sizes[2]));
    assert_ok(fd_ensemble_merge_add(e, empty, empty_size)); /* again: no block */
    assert_ok(fd_ensemble_merge_end(e));
    snapshot merged = take_snapshot(e);
    /* Over: another add or end needs a new begin. */
    assert_status(fd_ensemble_merge_add(e, p[0], sizes[0]), FD_ESTATE);
    assert_status(fd_ensemble_merge_end(e), FD_ESTATE);
    fd_ensemble *whole = configured(&r, 7);
    assert_ok(fd_ensemble_run(whole));
    snapshot w = take_snapshot(whole);
    assert_same(&merged, &w, "the refusals' merge and the whole run");
    free(merged.v);
    free(w.v);
    fd_ensemble_free(&whole);
    /* Another tag; a new begin drops the results; a setter ends a merge. */
    assert_ok(fd_ensemble_merge_begin(e, "other"));
    double mean = 0.0;
    assert_status(fd_ensemble_stationary(e, &mean, NULL, NULL, NULL), FD_ESTATE);
    assert_status(fd_ensemble_merge_add(e, p[0], sizes[0]), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_merge_add: parts[0] has another tag");
    assert_ok(fd_ensemble_merge_begin(e, "cfg"));
    assert_ok(fd_ensemble_merge_add(e, p[0], sizes[0]));
    assert_ok(fd_ensemble_set_bins(e, 20));
    assert_status(fd_ensemble_merge_add(e, p[1], sizes[1]), FD_ESTATE);
    /* Nor does the merge of a set in memory leave one open. */
    assert_ok(fd_ensemble_merge_begin(e, "cfg"));
    size_t bad = 99;
    assert_ok(fd_ensemble_merge_partials(e, "cfg", (const void *const *)p, sizes, 3, &bad));
    assert_status(fd_ensemble_merge_add(e, p[0], sizes[0]), FD_ESTATE);
    fd_ensemble_free(&e);
    free(empty);
    free(foreign);
    for (size_t i = 0; i < 3; ++i)
        free(p[i]);
    rig_free(&r);
}

/* The header's layout (docs/distributed.md) for this rig: 17 words, the
 * ranges (2 Q), the barriers (2 B), the shard's 6 words, the tag "cfg"
 * in one word. */
enum { Q_ = 2, B_ = 2, SHARD_AT = 8 * (17 + 2 * Q_ + 2 * B_), HEADER = SHARD_AT + 8 * 6 + 8 };

static void span_reads_a_header_from_a_prefix(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    size_t size = 0, empty_size = 0;
    unsigned char *part = shard(&r, 7, 1, 3, "cfg", &size);
    void *empty = shard(&r, 7, 0, 10, "cfg", &empty_size);
    size_t need = 0, len = 0;
    uint64_t samples = 0, s0 = 0, s1 = 0;
    const char *tag = NULL;
    assert_ok(fd_ensemble_partial_span(part, size, &need, &samples, &s0, &s1, &tag, &len));
    assert_int_equal(need, HEADER);
    assert_true(samples == SAMPLES && s0 == 64 && s1 == 128 && len == 3 && tag == (char *)part + SHARD_AT + 48);
    /* Every prefix shorter than the header asks for more, never more than
     * the header, and three rounds at most reach it. */
    for (size_t have = 0; have < HEADER; ++have) {
        need = 0;
        assert_status(fd_ensemble_partial_span(part, have, &need, &samples, &s0, &s1, &tag, &len),
                      FD_ESIZE);
        assert_true(need > have && need <= HEADER);
        size_t rounds = 1, at = need;
        fd_status st;
        while ((st = fd_ensemble_partial_span(part, at, &need, &samples, &s0, &s1, &tag, &len)) ==
               FD_ESIZE)
            at = need, ++rounds;
        assert_ok(st);
        assert_true(rounds <= 3 && need == HEADER);
    }
    assert_ok(fd_ensemble_partial_span(part, HEADER, &need, &samples, &s0, &s1, &tag, &len));
    /* An empty shard: s0 = s1; the header only, so a damaged body passes
     * (the merge refuses it). */
    assert_ok(fd_ensemble_partial_span(empty, empty_size, &need, &samples, &s0, &s1, &tag, &len));
    assert_true(s0 == 0 && s1 == 0);
    part[size - 1] ^= 1;
    assert_ok(fd_ensemble_partial_span(part, size, &need, &samples, &s0, &s1, &tag, &len));
    part[size - 1] ^= 1;
    /* Not a partial's header. */
    static const char text[] = "t,mean_x,var_x\n";
    assert_status(fd_ensemble_partial_span(text, 3, &need, &samples, &s0, &s1, &tag, &len),
                  FD_EFORMAT);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_partial_span: buf is not a partial's header: no FDPARTL magic");
    static const struct {
        size_t at;
        uint64_t value;
        const char *why; /* NULL: the layout */
    } cases[] = {
        {8, 2, "another version"},                         /* version */
        {8 * 3, 32, "another version"},                    /* block size */
        {8 * 6, 0, NULL},                                  /* quantities */
        {8 * 6, UINT64_C(1) << 61, NULL},                  /* quantities: no buffer holds it */
        {SHARD_AT, 3, "shard 3 of 3"},                     /* index */
        {SHARD_AT + 16, 65, "not whole blocks"},           /* s0 */
        {SHARD_AT + 24, 127, "not whole blocks"},          /* s1 */
        {SHARD_AT + 24, 131, NULL},                        /* s1 past the samples */
        {SHARD_AT + 32, 0, "not whole blocks"},            /* no node for 64 samples */
        {SHARD_AT + 40, UINT64_MAX, NULL},                 /* tag length */
        {SHARD_AT + 40, 2, NULL},                          /* "g" is no padding */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        unsigned char *copy = malloc(size);
        assert_non_null(copy);
        memcpy(copy, part, size);
        put_word(copy, cases[c].at, &cases[c].value);
        assert_status(fd_ensemble_partial_span(copy, size, &need, &samples, &s0, &s1, &tag, &len),
                      FD_EFORMAT);
        const char *msg = fd_last_error_message();
        if (!contains(msg, cases[c].why ? cases[c].why : "no run writes"))
            fail_msg("case %zu: \"%s\"", c, msg);
        free(copy);
    }
    assert_status(fd_ensemble_partial_span(NULL, size, &need, &samples, &s0, &s1, &tag, &len),
                  FD_ENULL);
    assert_status(fd_ensemble_partial_span(part, size, &need, &samples, &s0, &s1, &tag, NULL),
                  FD_ENULL);
    free(empty);
    free(part);
    rig_free(&r);
}

/* From the progress callback of its own run: no merge starts, adds or
 * ends, and the run's results are those of an undisturbed one. */
static void try_in_run(busy *b)
{
    b->refused += fd_ensemble_merge_begin(b->e, "cfg") == FD_ESTATE;
    b->refused += fd_ensemble_merge_add(b->e, b->part, b->size) == FD_ESTATE;
    b->refused += fd_ensemble_merge_end(b->e) == FD_ESTATE;
    b->refused += contains(fd_last_error_message(), "fd_ensemble_merge_end: called during a run");
}

static void merges_wait_for_the_run(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    size_t size = 0;
    void *part = shard(&r, 7, 0, 1, "cfg", &size);
    fd_ensemble *plain = configured(&r, 7), *e = configured(&r, 7);
    busy b = {e, part, size, 0, try_in_run};
    assert_ok(fd_ensemble_set_progress(e, call_back_in, &b));
    assert_ok(fd_ensemble_run(plain));
    assert_ok(fd_ensemble_merge_begin(e, "cfg")); /* the run ends it */
    assert_ok(fd_ensemble_run(e));
    assert_int_equal(b.refused, 4);
    assert_status(fd_ensemble_merge_add(e, part, size), FD_ESTATE);
    snapshot x = take_snapshot(plain), y = take_snapshot(e);
    assert_same(&x, &y, "a run called back into and an undisturbed one");
    free(x.v);
    free(y.v);
    fd_ensemble_free(&plain);
    fd_ensemble_free(&e);
    free(part);
    rig_free(&r);
}

/* The k-th allocation from fd_ensemble_merge_begin on fails, for every k:
 * FD_OK or FD_ENOMEM, an add after a failed one is FD_ESTATE (the merge
 * ended), and no block is left once the handle is freed. */
static void a_streamed_merge_survives_every_allocation_failure(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    void *p[3];
    size_t sizes[3];
    for (size_t i = 0; i < 3; ++i)
        p[i] = shard(&r, 7, i, 3, "cfg", &sizes[i]);
    long k;
    for (k = 0;; ++k) {
        fd_test_heap heap = {0, 0, -1, 0};
        fd_allocator *a = NULL;
        assert_ok(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free, &heap));
        fd_ensemble *e = configured_with(&r, 7, a);
        heap.fail_at = heap.calls + k;
        const long start = heap.calls;
        fd_status st = fd_ensemble_merge_begin(e, "cfg");
        for (size_t i = 0; i < 3 && st == FD_OK; ++i) {
            st = fd_ensemble_merge_add(e, p[i], sizes[i]);
            if (st == FD_ENOMEM)
                assert_status(fd_ensemble_merge_add(e, p[i], sizes[i]), FD_ESTATE);
        }
        if (st == FD_OK)
            st = fd_ensemble_merge_end(e);
        const int reached = heap.calls - start > k;
        fd_ensemble_free(&e);
        fd_allocator_free(&a);
        if (heap.live != 0)
            fail_msg("failure at allocation %ld leaked %ld block(s)", k, heap.live);
        if (st == FD_OK && !reached)
            break;
        if (st != FD_ENOMEM)
            fail_msg("failure at allocation %ld gave %s", k, fd_status_string(st));
    }
    /* begin (state, tag), the results, the tree, a node, the folds. */
    assert_true(k >= 6);
    print_message("# %ld allocation sites in a streamed merge, each failure FD_ENOMEM\n", k);
    for (size_t i = 0; i < 3; ++i)
        free(p[i]);
    rig_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(streamed_merges_are_the_bytes_of_merge_partials),
        cmocka_unit_test(a_streamed_merge_refuses_what_does_not_fit),
        cmocka_unit_test(span_reads_a_header_from_a_prefix),
        cmocka_unit_test(merges_wait_for_the_run),
        cmocka_unit_test(a_streamed_merge_survives_every_allocation_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
