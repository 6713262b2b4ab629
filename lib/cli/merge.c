/* SPDX-License-Identifier: MIT */
/* fracdamp merge: the files of one ensemble from its shards' partials
 * (docs/distributed.md); the ensemble itself is rebuilt from the options
 * in the partials' tag by fracdamp ensemble's own code. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static void merge_help(FILE *to)
{
    fprintf(to, "usage: fracdamp merge [outputs] PARTIAL...\n"
                "Combine the partials of 'fracdamp ensemble --shard I/N --partial FILE' - one\n"
                "per shard, in any order - into the files that one run of the same\n"
                "ensemble writes, byte for byte. The run's options travel in the partials.\n"
                "Outputs (as for fracdamp ensemble):\n"
                "  --out F  --pdf F  --stats F  --passage F  --peaks F  --crossings F\n"
                "Exit status: 0 success, 1 run-time failure, 2 invalid option, or a partial\n"
                "that is missing, repeated, damaged or from another run (named).\n");
}

/* The whole file; NULL (errno set) if it cannot be read. */
static void *read_file(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    size_t cap = 1 << 16, len = 0;
    unsigned char *buf = malloc(cap);
    while (buf) {
        len += fread(buf + len, 1, cap - len, fp);
        if (len < cap)
            break;
        unsigned char *more = cap < ((size_t)1 << 40) ? realloc(buf, 2 * cap) : NULL;
        if (!more) {
            free(buf);
            buf = NULL;
            errno = ENOMEM;
            break;
        }
        buf = more;
        cap *= 2;
    }
    const int err = ferror(fp);
    fclose(fp);
    if (buf && err) {
        free(buf);
        errno = EIO;
        return NULL;
    }
    *size = len;
    return buf;
}

int cli_merge(int argc, char **argv)
{
    static const char *const outputs[] = {"out", "pdf", "stats", "passage", "peaks",
                                          "crossings"};
    const size_t nout = sizeof outputs / sizeof outputs[0];
    for (int i = 2; i < argc; ++i)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            merge_help(stdout);
            return CLI_EXIT_OK;
        }
    /* Output options (with their values) and the partials' names. */
    char **opt = calloc((size_t)argc + 1, sizeof *opt), **files = calloc((size_t)argc + 1, sizeof *files);
    void **parts = calloc((size_t)argc + 1, sizeof *parts);
    size_t *sizes = calloc((size_t)argc + 1, sizeof *sizes);
    size_t nopt = 0, nfiles = 0;
    int rc = opt && files && parts && sizes ? CLI_EXIT_OK : CLI_EXIT_RUNTIME;
    for (int i = 2; i < argc && rc == CLI_EXIT_OK; ++i) {
        if (strncmp(argv[i], "--", 2) != 0) {
            files[nfiles++] = argv[i];
            continue;
        }
        const size_t len = strcspn(argv[i] + 2, "=");
        size_t k = 0;
        while (k < nout && !(strlen(outputs[k]) == len && !strncmp(outputs[k], argv[i] + 2, len)))
            ++k;
        if (k == nout) {
            cli_error("merge", "unknown option '%s' (see fracdamp merge --help)", argv[i]);
            rc = CLI_EXIT_USAGE;
        } else {
            opt[nopt++] = argv[i];
            if (!strchr(argv[i], '=')) {
                if (i + 1 >= argc) {
                    rc = cli_usage_error("merge", outputs[k], "needs a value");
                    break;
                }
                opt[nopt++] = argv[++i];
            }
        }
    }
    if (rc == CLI_EXIT_OK && nfiles == 0)
        rc = cli_usage_error("merge", "", "needs the partial files to merge") ;
    for (size_t f = 0; f < nfiles && rc == CLI_EXIT_OK; ++f) {
        parts[f] = read_file(files[f], &sizes[f]);
        if (!parts[f]) {
            cli_error("merge", "%s: cannot read it: %s", files[f], strerror(errno));
            rc = CLI_EXIT_USAGE;
        }
    }
    /* The run's options, from the first partial's tag. */
    const char *tag = NULL;
    size_t tag_len = 0;
    char *tag_text = NULL, **args = NULL;
    if (rc == CLI_EXIT_OK) {
        if (fd_ensemble_partial_tag(parts[0], sizes[0], &tag, &tag_len) != FD_OK ||
            tag_len < strlen(CLI_TAG_HEAD) || strncmp(tag, CLI_TAG_HEAD, strlen(CLI_TAG_HEAD)) != 0) {
            cli_error("merge", "%s: not a fracdamp ensemble partial, or damaged", files[0]);
            rc = CLI_EXIT_USAGE;
        }
    }
    if (rc == CLI_EXIT_OK) {
        tag_text = malloc(tag_len + 1);
        args = calloc(tag_len + nopt + 3, sizeof *args);
        rc = tag_text && args ? CLI_EXIT_OK : CLI_EXIT_RUNTIME;
    }
    if (rc == CLI_EXIT_OK) {
        memcpy(tag_text, tag, tag_len);
        tag_text[tag_len] = '\0';
        int n = 0;
        args[n++] = argv[0];
        args[n++] = (char *)"ensemble";
        char *copy = strdup(tag_text + strlen(CLI_TAG_HEAD));
        for (char *w = copy ? strtok(copy, "\n") : NULL; w; w = strtok(NULL, "\n"))
            args[n++] = w;
        for (size_t k = 0; k < nopt; ++k)
            args[n++] = opt[k];
        const cli_merge_input mi = {nfiles, (const void *const *)parts, sizes, files, tag_text};
        rc = copy ? cli_ensemble_merge(n, args, &mi) : CLI_EXIT_RUNTIME;
        free(copy);
    }
    if (rc == CLI_EXIT_RUNTIME && (!opt || !tag_text))
        cli_error("merge", "%s", fd_status_string(FD_ENOMEM));
    for (size_t f = 0; f < nfiles; ++f)
        free(parts[f]);
    free(args);
    free(tag_text);
    free(parts);
    free(sizes);
    free(files);
    free(opt);
    return rc;
}
