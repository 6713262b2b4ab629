/* SPDX-License-Identifier: MIT */
/* fracdamp merge: the files of one ensemble from its shards' partials
 * (docs/distributed.md). A partial is data: its tag is checked against
 * fracdamp ensemble's option table (tag.h) and only then turns into the
 * run's options; the outputs and the files the run read come from the
 * merge's own command line. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "tag.h"

static void merge_help(FILE *to)
{
    fprintf(to, "usage: fracdamp merge [outputs] [inputs] PARTIAL...\n"
                "Combine the partials of 'fracdamp ensemble --shard I/N --partial FILE' - one\n"
                "per shard, in any order - into the files that one run of the same\n"
                "ensemble writes, byte for byte. The run's options travel in the partials;\n"
                "a file it read travels as the SHA-256 of its content, and the merge\n"
                "needs that file again (the same content, any name).\n"
                "Outputs (as for fracdamp ensemble):\n"
                "  --out F  --pdf F  --stats F  --passage F  --peaks F  --crossings F\n"
                "Inputs (when the shards' run read them):\n"
                "  --model F  --forcing file:F  --psd file:F\n"
                "Exit status: 0 success, 1 run-time failure, 2 invalid option, an input\n"
                "that is not the shards' file, or a partial that is missing, repeated,\n"
                "damaged, not written by this program or from another run (named).\n");
}

/* The whole file; NULL (errno set) if it cannot be read. Regular files
 * only: a partial is never a device or a FIFO. */
static void *read_file(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        errno = EINVAL;
        return NULL;
    }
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

/* The option of argv word `arg` among `names`, or -1. */
static int which(const char *arg, const char *const *names, int n)
{
    const size_t len = strcspn(arg + 2, "=");
    for (int k = 0; k < n; ++k)
        if (strlen(names[k]) == len && strncmp(names[k], arg + 2, len) == 0)
            return k;
    return -1;
}

int cli_merge(int argc, char **argv)
{
    static const char *const outputs[] = {"out", "pdf", "stats", "passage", "peaks",
                                          "crossings"};
    static const char *const inputs[] = {"model", "forcing", "psd"};
    enum { NOUT = sizeof outputs / sizeof outputs[0], NIN = sizeof inputs / sizeof inputs[0] };
    for (int i = 2; i < argc; ++i)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            merge_help(stdout);
            return CLI_EXIT_OK;
        }
    /* Output options (with their values), inputs and the partials' names. */
    char **opt = calloc((size_t)argc + 1, sizeof *opt), **files = calloc((size_t)argc + 1, sizeof *files);
    void **parts = calloc((size_t)argc + 1, sizeof *parts);
    size_t *sizes = calloc((size_t)argc + 1, sizeof *sizes);
    const char *input[NIN] = {NULL, NULL, NULL};
    int nopt = 0;
    size_t nfiles = 0;
    int rc = opt && files && parts && sizes ? CLI_EXIT_OK : CLI_EXIT_RUNTIME;
    for (int i = 2; i < argc && rc == CLI_EXIT_OK; ++i) {
        if (strncmp(argv[i], "--", 2) != 0) {
            files[nfiles++] = argv[i];
            continue;
        }
        const int out = which(argv[i], outputs, NOUT), in = which(argv[i], inputs, NIN);
        const char *name = out >= 0 ? outputs[out] : in >= 0 ? inputs[in] : NULL;
        if (!name) {
            cli_error("merge", "unknown option '%s' (see fracdamp merge --help)", argv[i]);
            rc = CLI_EXIT_USAGE;
            break;
        }
        const char *eq = strchr(argv[i], '=');
        if (!eq && (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0)) {
            rc = cli_usage_error("merge", name, "needs a value");
            break;
        }
        const char *value = eq ? eq + 1 : argv[i + 1];
        if (out >= 0) {
            opt[nopt++] = argv[i];
            if (!eq)
                opt[nopt++] = argv[++i];
        } else if (input[in]) {
            rc = cli_usage_error("merge", name, "given twice");
        } else {
            input[in] = value;
            i += !eq;
        }
    }
    if (rc == CLI_EXIT_OK && nfiles == 0)
        rc = cli_usage_error("merge", "", "needs the partial files to merge");
    for (size_t f = 0; f < nfiles && rc == CLI_EXIT_OK; ++f) {
        parts[f] = read_file(files[f], &sizes[f]);
        if (!parts[f]) {
            cli_error("merge", "%s: cannot read it: %s", files[f],
                      errno == EINVAL ? "not a regular file" : strerror(errno));
            rc = CLI_EXIT_USAGE;
        }
    }
    /* The run, from the first partial's tag (every other must carry the
     * same: the library's merge checks). */
    const char *tag = NULL;
    size_t tag_len = 0;
    char *tag_text = NULL;
    if (rc == CLI_EXIT_OK && fd_ensemble_partial_tag(parts[0], sizes[0], &tag, &tag_len) != FD_OK) {
        cli_error("merge", "%s: not a fracdamp ensemble partial, or damaged", files[0]);
        rc = CLI_EXIT_USAGE;
    }
    if (rc == CLI_EXIT_OK && (tag_text = malloc(tag_len + 1)) == NULL)
        rc = CLI_EXIT_RUNTIME;
    if (rc == CLI_EXIT_OK) {
        memcpy(tag_text, tag, tag_len);
        tag_text[tag_len] = '\0';
        if (strlen(tag_text) != tag_len) {
            cli_error("merge", "%s: not a partial of this program (a NUL byte in its tag)",
                      files[0]);
            rc = CLI_EXIT_USAGE;
        }
    }
    if (rc == CLI_EXIT_OK) {
        const cli_tag_files given = {input[0], input[1], input[2]};
        const cli_merge_input mi = {nfiles, (const void *const *)parts, sizes, files, tag_text};
        rc = cli_ensemble_merge(argv[0], nopt, opt, &given, &mi);
    }
    if (rc == CLI_EXIT_RUNTIME && (!opt || !files || !parts || !sizes || !tag_text))
        cli_error("merge", "%s", fd_status_string(FD_ENOMEM));
    for (size_t f = 0; f < nfiles; ++f)
        free(parts[f]);
    free(tag_text);
    free(parts);
    free(sizes);
    free(files);
    free(opt);
    return rc;
}
