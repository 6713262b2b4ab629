/* SPDX-License-Identifier: MIT */
/* fracdamp: command-line front end of libfracdamp. */
#include <string.h>

#include "cli.h"

static void usage(FILE *to)
{
    fprintf(to, "usage: fracdamp COMMAND [options]\n"
                "Commands:\n"
                "  sample    integrate one response and write it as CSV\n"
                "  ensemble  Monte Carlo statistics over many random-load samples\n"
                "  bench     time the methods, the noise and ensembles on this machine\n"
                "Run 'fracdamp COMMAND --help' for its options; 'fracdamp --version'.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("fracdamp %s (libfracdamp %s)\n", FD_VERSION_STRING, fd_version_string());
        return CLI_EXIT_OK;
    }
    if (strcmp(cmd, "sample") == 0)
        return cli_sample(argc, argv);
    if (strcmp(cmd, "ensemble") == 0)
        return cli_ensemble(argc, argv);
    if (strcmp(cmd, "bench") == 0)
        return cli_bench(argc, argv);
    fprintf(stderr, "fracdamp: unknown command '%s' (see fracdamp --help)\n", cmd);
    return CLI_EXIT_USAGE;
}
