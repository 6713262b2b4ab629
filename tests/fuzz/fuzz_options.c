/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the option parser and the checks of `fracdamp sample`
 * and `fracdamp ensemble`'s shared options (cli_parse, cli_wants_help,
 * cli_apply_preset, cli_check), with argv taken from the input split at
 * NUL bytes. Nothing is run and no file is read: the target is the parsing. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define MAX_INPUT 4096
#define MAX_ARGS 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT)
        return 0;
    char *buf = malloc(size + 1);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    char *argv[MAX_ARGS + 3] = {"fracdamp", "sample"};
    int argc = 2;
    for (char *p = buf; p <= buf + size && argc < MAX_ARGS + 2; p += strlen(p) + 1)
        argv[argc++] = p;
    argv[argc] = NULL;

    cli_run run;
    cli_option opts[40];
    cli_run_defaults(&run);
    const size_t nopts = cli_run_options(&run, opts, 40);
    (void)cli_wants_help(argc, argv, 2, opts, nopts);
    if (cli_apply_preset("fuzz", argc, argv, 2, &run) == CLI_EXIT_OK &&
        cli_parse("fuzz", argc, argv, 2, opts, nopts) == CLI_EXIT_OK) {
        cli_specs specs;
        if (cli_check("fuzz", &run, &specs) == CLI_EXIT_OK) {
            if (!(run.alpha > 0.0 && run.alpha < 1.0) || !(run.dt > 0.0) || run.every < 1)
                abort();
        }
        cli_specs_free(&specs);
    }
    free(buf);
    return 0;
}
