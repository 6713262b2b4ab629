/* SPDX-License-Identifier: MIT */
/* The run fuzz_partial and fuzz_checkpoint take their seeds from, set up
 * as fracdamp ensemble sets it up (lib/cli/ensemble.c configure): one
 * ensemble both targets merge into, and the tag the CLI writes for it. */
#ifndef FD_FUZZ_RUN_H
#define FD_FUZZ_RUN_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <fracdamp/fracdamp.h>

#include "cli.h"

/* The seeds' run: fracdamp ensemble RUN --samples 130 --bins 4
 * --barrier 0.5 (--shard I/N --partial F); its tag, as the CLI writes it
 * (lib/cli/tag.c). */
static char *run_argv[] = {"fracdamp", "ensemble", "--preset", "paper1", "--grid", "compact",
                           "--t-end", "400", "--dt", "0.005", "--every", "20000", NULL};
static const char tag[] = "fracdamp-ensemble 1\n--preset\npaper1\n--grid\ncompact\n--samples\n"
                          "130\n--t-end\n400\n--dt\n0.005\n--every\n20000\n--bins\n4\n"
                          "--barrier\n0.5\n";

static fd_ensemble *ens;
static fd_duffing *model;
static fd_forcing *load;

static void no_help(FILE *to) { (void)to; }

/* The ensemble as lib/cli/ensemble.c configures it for these options. */
static void make_ensemble(void)
{
    cli_run run;
    cli_run_defaults(&run);
    const int argc = (int)(sizeof run_argv / sizeof run_argv[0]) - 1;
    if (cli_parse_run("fuzz", argc, run_argv, &run, NULL, 0, no_help) != CLI_EXIT_OK ||
        cli_build("fuzz", &run, &model, &load) != CLI_EXIT_OK ||
        fd_ensemble_create(&ens, model, load, run.dt, run.t_end, NULL) != FD_OK ||
        fd_ensemble_set_samples(ens, 130) != FD_OK || fd_ensemble_set_threads(ens, 1) != FD_OK ||
        fd_ensemble_set_every(ens, run.every) != FD_OK || fd_ensemble_set_bins(ens, 4) != FD_OK ||
        fd_ensemble_set_seed(ens, run.seed) != FD_OK ||
        fd_ensemble_set_bound(ens, run.bound) != FD_OK ||
        fd_ensemble_add_barrier(ens, 0, 0.5) != FD_OK ||
        fd_ensemble_set_one_sided(ens, 0) != FD_OK || fd_ensemble_set_peak_window(ens, 0) != FD_OK)
        abort();
}

/* FD_FUZZ_VERBOSE set: each input's statuses on stderr (for a look at
 * what the seeds reach). */
static int verbose;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
size_t LLVMFuzzerCustomMutator(uint8_t *data, size_t size, size_t max_size, unsigned seed);
size_t LLVMFuzzerCustomCrossOver(const uint8_t *data1, size_t size1, const uint8_t *data2,
                                 size_t size2, uint8_t *out, size_t max_out, unsigned seed);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    verbose = getenv("FD_FUZZ_VERBOSE") != NULL;
    make_ensemble();
    return 0;
}

#endif /* FD_FUZZ_RUN_H */
