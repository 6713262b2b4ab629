/* SPDX-License-Identifier: MIT */
/* Lane-batched ensembles: W samples stepped in the lanes of one vector give
 * the bytes of the samples stepped one by one, whatever the lane width,
 * the instruction set (portable, AVX2, AVX-512) and the thread count; a
 * diverging lane is reported as the unbatched run reports it. The kernel
 * and the width come from FRACDAMP_KERNEL and FRACDAMP_LANES, which an
 * ensemble reads when it runs. */
#define _POSIX_C_SOURCE 200809L /* setenv */
#include <stdlib.h>
#include <string.h>

#include "fd_test.h"

enum { PAPER, COMPACT_TAIL, SPLIT, LOG_BANK, MODELS };
static const char *const model_names[] = {"paper grid, RK4", "compact-tail, ETD-RK4",
                                          "split compact bank", "log bank, ETD-RK4"};

static fd_frac *make_op(int model)
{
    fd_frac *op = NULL;
    switch (model) {
    case PAPER:
        assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
        break;
    case COMPACT_TAIL:
        assert_ok(fd_frac_create_maxwell_compact(&op, 0.6, 0.005, 20.0, 1e-6, NULL));
        break;
    case SPLIT:
        assert_ok(fd_frac_create_maxwell_split(&op, 0.3, 0.005, 20.0, 1e-6, NULL));
        break;
    default:
        assert_ok(fd_frac_create_maxwell_log(&op, 0.5, 16, 1e-3, 15.0, NULL));
        break;
    }
    return op;
}

#define RUN_SAMPLES 33

/* Everything an ensemble reports, with barriers, for byte comparison. */
typedef struct report {
    double mom[5][81];
    double pdf[6][16];
    double stat[4];
    uint64_t outside[2];
    double passage[3][81];
    double peaks[RUN_SAMPLES], gumbel[2], crossings[3];
} report;

static int with_env(const char *kernel, const char *lanes)
{
    setenv("FRACDAMP_KERNEL", kernel, 1);
    setenv("FRACDAMP_LANES", lanes, 1);
    return strcmp(fd_kernel_name(), kernel) == 0;
}

static void clear_env(void)
{
    unsetenv("FRACDAMP_KERNEL");
    unsetenv("FRACDAMP_LANES");
}

/* RUN_SAMPLES samples: batches of 16 + 16 + 1, 8 x 4 + 1, ... - a partial
 * last batch, and on 2 threads still 16 per batch. */
static fd_status run(fd_duffing *m, fd_forcing *load, size_t threads, report *out)
{
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create(&e, m, load, 0.005, 20.0, NULL));
    assert_ok(fd_ensemble_set_samples(e, RUN_SAMPLES));
    assert_ok(fd_ensemble_set_threads(e, threads));
    assert_ok(fd_ensemble_set_every(e, 50));
    assert_ok(fd_ensemble_set_bins(e, 16));
    assert_ok(fd_ensemble_add_barrier(e, 0, 0.4));
    const fd_status st = fd_ensemble_run(e);
    memset(out, 0, sizeof *out);
    if (st == FD_OK) {
        assert_ok(fd_ensemble_moments(e, 81, out->mom[0], out->mom[1], out->mom[2],
                                      out->mom[3], out->mom[4]));
        assert_ok(fd_ensemble_pdf(e, 16, out->pdf[0], out->pdf[1], out->pdf[2], out->pdf[3],
                                  out->pdf[4], out->pdf[5]));
        assert_ok(fd_ensemble_stationary(e, &out->stat[0], &out->stat[1], &out->stat[2],
                                         &out->stat[3]));
        assert_ok(fd_ensemble_outside(e, &out->outside[0], &out->outside[1]));
        assert_ok(fd_ensemble_passage(e, 0, 81, out->passage[0], out->passage[1],
                                      out->passage[2]));
        assert_ok(fd_ensemble_peaks(e, 0, RUN_SAMPLES, out->peaks, &out->gumbel[0], &out->gumbel[1]));
        assert_ok(fd_ensemble_crossings(e, 0, &out->crossings[0], &out->crossings[1],
                                        &out->crossings[2]));
    }
    fd_ensemble_free(&e);
    return st;
}

static void lanes_give_the_bytes_of_single_samples(void **state)
{
    (void)state;
    static const char *const kernels[] = {"generic", "avx2", "avx512"};
    static const char *const widths[] = {"1", "2", "4", "8", "16"};
    static report first, other;
    for (int model = 0; model < MODELS; ++model) {
        fd_frac *op = make_op(model);
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create(&m, 1.0, 1.0, 2.0, op, NULL));
        fd_forcing *load = NULL;
        assert_ok(fd_forcing_create_spectral(&load, 0.16, 0.05, 200, 5, 0, NULL));
        int have_first = 0, runs = 0;
        for (int k = 0; k < 3; ++k)
            for (int w = 0; w < 5; ++w)
                for (size_t threads = 1; threads <= 2; ++threads) {
                    if (!with_env(kernels[k], widths[w]))
                        continue;
                    report *r = have_first ? &other : &first;
                    assert_ok(run(m, load, threads, r));
                    clear_env();
                    ++runs;
                    if (have_first && memcmp(&first, &other, sizeof first) != 0)
                        fail_msg("%s: kernel %s, %s lanes, %zu threads differs from the "
                                 "first run",
                                 model_names[model], kernels[k], widths[w], threads);
                    have_first = 1;
                }
        clear_env();
        print_message("# %s: %d runs (kernels x lanes x threads), the same bytes; var x at "
                      "t_end %.6f\n",
                      model_names[model], runs, first.mom[2][80]);
        assert_true(runs >= 10); /* at least the portable kernel, 5 widths, 2 thread counts */
        assert_true(first.mom[2][80] > 0.0);
        fd_forcing_free(&load);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

/* A modulated spectral load (the earthquake shape): the lanes' noise blocks
 * are made in batches and then multiplied by the envelope, as each sample's
 * own load does - the same bytes at every width, and against the
 * unbatched samples (width 1). M = 500 as in the paper: batches of 4
 * transforms of length 4096 over several blocks. */
static void modulated_loads_give_the_same_bytes(void **state)
{
    (void)state;
    fd_frac *op = make_op(SPLIT);
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 2.0, op, NULL));
    fd_forcing *noise = NULL, *load = NULL;
    assert_ok(fd_forcing_create_spectral(&noise, 0.16, 0.05, 500, 5, 0, NULL));
    assert_ok(fd_forcing_create_shinozuka_sato(&load, noise, 0.5, 2.0, NULL));
    static const char *const widths[] = {"1", "2", "4", "8", "16"};
    static report first, other;
    for (int w = 0; w < 5; ++w) {
        setenv("FRACDAMP_LANES", widths[w], 1);
        assert_ok(run(m, load, 1 + (size_t)(w % 2), w ? &other : &first));
        unsetenv("FRACDAMP_LANES");
        if (w && memcmp(&first, &other, sizeof first) != 0)
            fail_msg("modulated load: %s lanes differ from 1 lane", widths[w]);
    }
    assert_true(first.mom[2][80] > 0.0);
    fd_forcing_free(&load);
    fd_forcing_free(&noise);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void a_diverging_lane_is_reported_as_alone(void **state)
{
    (void)state;
    /* A softening spring under noise: sample 10 is the first to escape,
     * inside a batch at every width (lane 10 of 16, 2 of 8, 2 of 4, 0 of 2). Every
     * width and thread count (1, 2) reports it, and the driver alone
     * diverges on it and on none before. (This replaces test_ensemble's
     * thread-count check, whose first diverging sample was sample 0.) */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_log(&op, 0.5, 16, 1e-3, 15.0, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 0.2, 1.0, -1.0, op, NULL));
    fd_forcing *load = NULL;
    assert_ok(fd_forcing_create_spectral(&load, 0.005, 0.2, 40, 0, 0, NULL));
    static const char *const widths[] = {"1", "2", "4", "8", "16"};
    size_t first[10];
    char why[10][200]; /* fd_ensemble_run's message: the same at every width */
    for (int k = 0; k < 10; ++k) {
        setenv("FRACDAMP_LANES", widths[k % 5], 1);
        fd_ensemble *e = NULL;
        assert_ok(fd_ensemble_create(&e, m, load, 0.01, 30.0, NULL));
        assert_ok(fd_ensemble_set_samples(e, 16));
        assert_ok(fd_ensemble_set_threads(e, 1 + (size_t)(k / 5)));
        assert_ok(fd_ensemble_set_range(e, -5, 5, -5, 5));
        assert_status(fd_ensemble_run(e), FD_EDIVERGED);
        snprintf(why[k], sizeof why[k], "%s", fd_last_error_message());
        assert_string_equal(why[k], why[0]);
        assert_ok(fd_ensemble_failed_sample(e, &first[k]));
        fd_ensemble_free(&e);
        unsetenv("FRACDAMP_LANES");
        assert_int_equal(first[k], first[0]);
    }
    print_message("# first diverging sample: %zu at every width and thread count\n", first[0]);
    assert_true(first[0] > 0); /* inside a batch, not at its first lane only */
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, m, 0.01, NULL));
    for (size_t i = 0; i <= first[0]; ++i) {
        assert_ok(fd_forcing_reseed(load, 1, i));
        assert_status(fd_driver_run(d, load, 30.0), i == first[0] ? FD_EDIVERGED : FD_OK);
    }
    /* The sample and the time the driver stopped at, on the calling thread. */
    double t_div = -1.0;
    assert_ok(fd_driver_state(d, &t_div, NULL, NULL));
    char expected[200];
    snprintf(expected, sizeof expected,
             "fd_ensemble_run: sample %zu diverged at t = %g (bound = 1e+10)", first[0], t_div);
    assert_string_equal(why[0], expected);
    fd_driver_free(&d);
    fd_forcing_free(&load);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lanes_give_the_bytes_of_single_samples),
        cmocka_unit_test(modulated_loads_give_the_same_bytes),
        cmocka_unit_test(a_diverging_lane_is_reported_as_alone),
    };
    return cmocka_run_group_tests_name("lanes", tests, NULL, NULL);
}
