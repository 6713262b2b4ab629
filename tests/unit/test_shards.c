/* SPDX-License-Identifier: MIT */
/* Shards and partials (ensemble.h, issue 18): the statistics are combined
 * in a fixed tree of 64-sample blocks, so shards 1 of 1, 2 of 2, 5 of 5
 * and 7 of 7 (two of them empty), run on 1 or 2 threads and merged, give
 * the bytes of one whole run; and a merge refuses a missing, repeated,
 * corrupt, truncated or foreign partial with its own status. */
#include <string.h>

#include "fd_test.h"

#define SAMPLES 300 /* 5 blocks: 4 x 64 + 44 */
#define ROWS 101

typedef struct report {
    double mom[4][ROWS], t[ROWS];
    double pdf[6][20];
    double stat[4];
    uint64_t outside[2];
    double passage[3][ROWS];
    double peaks[SAMPLES], gumbel[2], crossings[3];
} report;

typedef struct rig {
    fd_frac *op;
    fd_duffing *model;
    fd_forcing *load;
} rig;

static void rig_make(rig *r)
{
    assert_ok(fd_frac_create_maxwell_log(&r->op, 0.5, 16, 1e-3, 15.0, NULL));
    assert_ok(fd_duffing_create(&r->model, 1.0, 1.0, 1.0, r->op, NULL));
    assert_ok(fd_forcing_create_spectral(&r->load, 0.05, 0.2, 80, 0, 0, NULL));
}

static void rig_free(rig *r)
{
    fd_forcing_free(&r->load);
    fd_duffing_free(&r->model);
    fd_frac_free(&r->op);
}

static fd_ensemble *configured(const rig *r, uint64_t seed)
{
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, r->model, r->load, 0.01, 10.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, SAMPLES));
    assert_ok(fd_ensemble_set_seed(e, seed));
    assert_ok(fd_ensemble_set_every(e, 10));
    assert_ok(fd_ensemble_set_bins(e, 20));
    assert_ok(fd_ensemble_add_barrier(e, 0, 0.3));
    return e;
}

static void read_report(const fd_ensemble *e, report *out)
{
    memset(out, 0, sizeof *out);
    assert_ok(fd_ensemble_moments(e, ROWS, out->t, out->mom[0], out->mom[1], out->mom[2],
                                  out->mom[3]));
    assert_ok(fd_ensemble_pdf(e, 20, out->pdf[0], out->pdf[1], out->pdf[2], out->pdf[3],
                              out->pdf[4], out->pdf[5]));
    assert_ok(fd_ensemble_stationary(e, &out->stat[0], &out->stat[1], &out->stat[2],
                                     &out->stat[3]));
    assert_ok(fd_ensemble_outside(e, &out->outside[0], &out->outside[1]));
    assert_ok(fd_ensemble_passage(e, 0, ROWS, out->passage[0], out->passage[1],
                                  out->passage[2]));
    assert_ok(fd_ensemble_peaks(e, 0, SAMPLES, out->peaks, &out->gumbel[0], &out->gumbel[1]));
    assert_ok(fd_ensemble_crossings(e, 0, &out->crossings[0], &out->crossings[1],
                                    &out->crossings[2]));
}

/* Shard `index` of `count` on `threads` threads, as a partial image. */
static void *shard(const rig *r, size_t index, size_t count, size_t threads, uint64_t seed,
                   const char *tag, size_t *size)
{
    fd_ensemble *e = configured(r, seed);
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_shard(e, index, count));
    assert_ok(fd_ensemble_run(e));
    double mean;
    assert_status(fd_ensemble_stationary(e, &mean, NULL, NULL, NULL), FD_ESTATE);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_stationary: a shard's run: see "
                                                 "fd_ensemble_partial_write");
    assert_ok(fd_ensemble_partial_size(e, strlen(tag), size));
    void *buf = malloc(*size);
    assert_non_null(buf);
    assert_status(fd_ensemble_partial_write(e, tag, buf, *size - 1), FD_ESIZE);
    assert_ok(fd_ensemble_partial_write(e, tag, buf, *size));
    fd_ensemble_free(&e);
    return buf;
}

static fd_status merge(const rig *r, uint64_t seed, const char *tag, void **parts,
                       const size_t *sizes, size_t count, size_t *bad, report *out)
{
    fd_ensemble *e = configured(r, seed);
    const fd_status st = fd_ensemble_merge_partials(e, tag, (const void *const *)parts, sizes,
                                                    count, bad);
    if (st == FD_OK && out)
        read_report(e, out);
    fd_ensemble_free(&e);
    return st;
}

static void merged_shards_give_the_bytes_of_one_run(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    static report whole, merged;
    fd_ensemble *e = configured(&r, 7);
    assert_ok(fd_ensemble_set_threads(e, 2));
    assert_ok(fd_ensemble_run(e));
    read_report(e, &whole);
    fd_ensemble_free(&e);
    static const size_t counts[] = {1, 2, 5, 7};
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; ++c) {
        void *parts[7];
        size_t sizes[7];
        for (size_t i = 0; i < counts[c]; ++i)
            parts[i] = shard(&r, i, counts[c], 1 + i % 2, 7, "cfg", &sizes[i]);
        size_t bad = 99;
        /* In any order: the merge sorts the nodes. */
        if (counts[c] > 1) {
            void *tp = parts[0];
            size_t ts = sizes[0];
            parts[0] = parts[counts[c] - 1], sizes[0] = sizes[counts[c] - 1];
            parts[counts[c] - 1] = tp, sizes[counts[c] - 1] = ts;
        }
        assert_ok(merge(&r, 7, "cfg", parts, sizes, counts[c], &bad, &merged));
        if (memcmp(&whole, &merged, sizeof whole) != 0)
            fail_msg("%zu shards merged differ from the whole run", counts[c]);
        for (size_t i = 0; i < counts[c]; ++i)
            free(parts[i]);
    }
    print_message("# 1, 2, 5 and 7 shards merged: the bytes of the whole run (var x at t_end "
                  "%.6f)\n",
                  whole.mom[1][ROWS - 1]);
    assert_true(whole.mom[1][ROWS - 1] > 0.0);
    rig_free(&r);
}

static void a_merge_refuses_what_does_not_belong(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    void *parts[4];
    size_t sizes[4], bad = 99;
    for (size_t i = 0; i < 3; ++i)
        parts[i] = shard(&r, i, 3, 1, 7, "cfg", &sizes[i]);
    /* Missing: shard 1 of 3 left out. */
    void *missing[2] = {parts[0], parts[2]};
    size_t missing_sizes[2] = {sizes[0], sizes[2]};
    assert_status(merge(&r, 7, "cfg", missing, missing_sizes, 2, &bad, NULL), FD_EMISMATCH);
    assert_int_equal(bad, 2); /* no partial at fault: blocks missing */
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_partials: no part holds block 1 (of 5)");
    /* Repeated: shard 1 twice. */
    parts[3] = parts[1];
    sizes[3] = sizes[1];
    assert_status(merge(&r, 7, "cfg", parts, sizes, 4, &bad, NULL), FD_EMISMATCH);
    assert_true(bad == 1 || bad == 3);
    /* Corrupt: one byte flipped in shard 2's accumulators. */
    unsigned char *bytes = parts[2];
    bytes[sizes[2] / 2] ^= 0x10;
    assert_status(merge(&r, 7, "cfg", parts, sizes, 3, &bad, NULL), FD_EFORMAT);
    assert_int_equal(bad, 2);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_partials: parts[2] is not a partial: checksum "
                        "mismatch (damaged or truncated)");
    bytes[sizes[2] / 2] ^= 0x10;
    /* Truncated, and not a partial at all. */
    size_t cut[3] = {sizes[0], sizes[1] - 8, sizes[2]};
    assert_status(merge(&r, 7, "cfg", parts, cut, 3, &bad, NULL), FD_EFORMAT);
    assert_int_equal(bad, 1);
    static const char text[64] = "t,mean_x,var_x,mean_v,var_v\n";
    void *junk[3] = {parts[0], (void *)text, parts[2]};
    size_t junk_sizes[3] = {sizes[0], sizeof text, sizes[2]};
    assert_status(merge(&r, 7, "cfg", junk, junk_sizes, 3, &bad, NULL), FD_EFORMAT);
    assert_int_equal(bad, 1);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_partials: parts[1] is not a partial: too short or "
                        "no FDPARTL magic");
    /* Another configuration: a merge under another seed, or another tag. */
    assert_status(merge(&r, 8, "cfg", parts, sizes, 3, &bad, NULL), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_partials: parts[0] has another configuration");
    assert_status(merge(&r, 7, "other", parts, sizes, 3, &bad, NULL), FD_EMISMATCH);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_merge_partials: parts[0] has another tag");
    /* A partial of another seed among them. */
    void *foreign = shard(&r, 1, 3, 1, 8, "cfg", &sizes[3]);
    void *mixed[3] = {parts[0], foreign, parts[2]};
    size_t mixed_sizes[3] = {sizes[0], sizes[3], sizes[2]};
    assert_status(merge(&r, 7, "cfg", mixed, mixed_sizes, 3, &bad, NULL), FD_EMISMATCH);
    assert_int_equal(bad, 1);
    /* And the three together are fine; the tag reads back. */
    assert_ok(merge(&r, 7, "cfg", parts, sizes, 3, &bad, NULL));
    const char *tag = NULL;
    size_t tag_len = 0;
    assert_ok(fd_ensemble_partial_tag(parts[0], sizes[0], &tag, &tag_len));
    assert_int_equal(tag_len, 3);
    assert_memory_equal(tag, "cfg", 3);
    assert_status(fd_ensemble_partial_tag(text, sizeof text, &tag, &tag_len), FD_EFORMAT);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_partial_tag: buf is not a "
                                                 "partial: too short or no FDPARTL magic");
    free(foreign);
    for (size_t i = 0; i < 3; ++i)
        free(parts[i]);
    rig_free(&r);
}

static void shard_arguments_are_checked(void **state)
{
    (void)state;
    rig r;
    rig_make(&r);
    fd_ensemble *e = configured(&r, 1);
    assert_status(fd_ensemble_set_shard(NULL, 0, 1), FD_ENULL);
    assert_status(fd_ensemble_set_shard(e, 0, 0), FD_ESIZE);
    assert_status(fd_ensemble_set_shard(e, 3, 3), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_set_shard: index = 3 must be < count = 3");
    size_t size = 0;
    assert_status(fd_ensemble_partial_size(e, 0, &size), FD_ESTATE); /* no run yet */
    assert_string_equal(fd_last_error_message(),
                        "fd_ensemble_partial_size: no partial: call fd_ensemble_run first");
    assert_status(fd_ensemble_merge_partials(e, "", NULL, NULL, 0, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_ensemble_merge_partials: parts is NULL");
    const void *none[1] = {NULL};
    const size_t zero[1] = {0};
    assert_status(fd_ensemble_merge_partials(e, "", none, zero, 0, NULL), FD_ESIZE);
    fd_ensemble_free(&e);
    rig_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(merged_shards_give_the_bytes_of_one_run),
        cmocka_unit_test(a_merge_refuses_what_does_not_belong),
        cmocka_unit_test(shard_arguments_are_checked),
    };
    return cmocka_run_group_tests_name("shards", tests, NULL, NULL);
}
