/* SPDX-License-Identifier: MIT */
/* Output files appear whole or not at all: rows go to a temporary file
 * beside the target, renamed over it only when the run succeeded. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

/* Rows are small and many: a large buffer keeps writes cheap. */
#define OUTPUT_BUFFER (1 << 20)

int cli_output_open(cli_output *out, const char *cmd, const char *option, const char *path)
{
    memset(out, 0, sizeof *out);
    if (!path || strcmp(path, "-") == 0) {
        out->fp = stdout;
        setvbuf(stdout, NULL, _IOFBF, OUTPUT_BUFFER);
        return CLI_EXIT_OK;
    }
    const size_t len = strlen(path);
    if (len == 0)
        return cli_usage_error(cmd, option, "needs a file name (or - for standard output)");
    out->final_path = malloc(len + 1);
    out->temp_path = malloc(len + sizeof ".tmp.XXXXXX");
    if (!out->final_path || !out->temp_path) {
        cli_output_discard(out);
        return cli_usage_error(cmd, option, "out of memory");
    }
    memcpy(out->final_path, path, len + 1);
    memcpy(out->temp_path, path, len);
    memcpy(out->temp_path + len, ".tmp.XXXXXX", sizeof ".tmp.XXXXXX");
    const int fd = mkstemp(out->temp_path);
    if (fd < 0) {
        const int err = errno;
        free(out->temp_path);
        out->temp_path = NULL;
        cli_output_discard(out);
        return cli_usage_error(cmd, option, "cannot create '%s': %s", path, strerror(err));
    }
    out->fp = fdopen(fd, "w");
    if (!out->fp) {
        close(fd);
        cli_output_discard(out);
        return cli_usage_error(cmd, option, "cannot write '%s'", path);
    }
    setvbuf(out->fp, NULL, _IOFBF, OUTPUT_BUFFER);
    return CLI_EXIT_OK;
}

int cli_output_commit(cli_output *out, const char *cmd)
{
    if (!out->final_path) {
        if (fflush(stdout) != 0) {
            fprintf(stderr, "fracdamp %s: writing standard output: %s\n", cmd, strerror(errno));
            return CLI_EXIT_RUNTIME;
        }
        return CLI_EXIT_OK;
    }
    const int failed = ferror(out->fp) | fclose(out->fp);
    out->fp = NULL;
    if (failed || rename(out->temp_path, out->final_path) != 0) {
        fprintf(stderr, "fracdamp %s: writing '%s': %s\n", cmd, out->final_path,
                strerror(errno));
        cli_output_discard(out);
        return CLI_EXIT_RUNTIME;
    }
    free(out->temp_path);
    free(out->final_path);
    out->temp_path = out->final_path = NULL;
    return CLI_EXIT_OK;
}

void cli_output_discard(cli_output *out)
{
    if (out->fp == stdout)
        fflush(stdout); /* nothing to remove: what is written is written */
    if (out->fp && out->fp != stdout)
        fclose(out->fp);
    out->fp = NULL;
    if (out->temp_path)
        remove(out->temp_path);
    free(out->temp_path);
    free(out->final_path);
    out->temp_path = out->final_path = NULL;
}
