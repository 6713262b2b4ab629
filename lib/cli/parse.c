/* SPDX-License-Identifier: MIT */
/* Strict option parsing: a value is a number only if all of it is. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_usage_error(const char *cmd, const char *name, const char *fmt, ...)
{
    fprintf(stderr, "fracdamp %s: --%s: ", cmd, name);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return CLI_EXIT_USAGE;
}

static int parse_double(const char *text, double *out)
{
    if (!*text || isspace((unsigned char)*text))
        return 0;
    char *end;
    errno = 0;
    const double v = strtod(text, &end);
    if (*end != '\0' || !isfinite(v) || (errno == ERANGE && fabs(v) > 1.0))
        return 0;
    *out = v;
    return 1;
}

static int parse_u64(const char *text, uint64_t *out)
{
    /* strtoull accepts "-1" and leading blanks; we do not. */
    if (!isdigit((unsigned char)*text))
        return 0;
    char *end;
    errno = 0;
    const unsigned long long v = strtoull(text, &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return 0;
    *out = (uint64_t)v;
    return 1;
}

static int assign(const char *cmd, const cli_option *opt, const char *value)
{
    uint64_t u;
    switch (opt->kind) {
    case CLI_DOUBLE:
        if (!parse_double(value, opt->target))
            return cli_usage_error(cmd, opt->name, "'%s' is not a finite number", value);
        return CLI_EXIT_OK;
    case CLI_COUNT:
        if (!parse_u64(value, &u) || u > SIZE_MAX)
            return cli_usage_error(cmd, opt->name, "'%s' is not a whole number in 0 .. %zu", value,
                                   (size_t)SIZE_MAX);
        *(size_t *)opt->target = (size_t)u;
        return CLI_EXIT_OK;
    case CLI_U64:
        if (!parse_u64(value, &u))
            return cli_usage_error(cmd, opt->name, "'%s' is not a whole number in [0, 2^64)",
                                   value);
        *(uint64_t *)opt->target = u;
        return CLI_EXIT_OK;
    case CLI_TEXT:
        *(const char **)opt->target = value;
        return CLI_EXIT_OK;
    case CLI_FLAG:
        break;
    }
    return CLI_EXIT_USAGE;
}

int cli_parse(const char *cmd, int argc, char **argv, int first, const cli_option *opts,
              size_t nopts)
{
    for (int i = first; i < argc; ++i) {
        const char *arg = argv[i];
        if (strncmp(arg, "--", 2) != 0 || arg[2] == '\0') {
            fprintf(stderr, "fracdamp %s: unexpected argument '%s' (options start with --)\n",
                    cmd, arg);
            return CLI_EXIT_USAGE;
        }
        const char *name = arg + 2;
        const char *eq = strchr(name, '=');
        const size_t len = eq ? (size_t)(eq - name) : strlen(name);
        const cli_option *opt = NULL;
        for (size_t k = 0; k < nopts && !opt; ++k)
            if (strlen(opts[k].name) == len && strncmp(opts[k].name, name, len) == 0)
                opt = &opts[k];
        if (!opt) {
            fprintf(stderr, "fracdamp %s: unknown option '--%.*s' (see fracdamp %s --help)\n",
                    cmd, (int)len, name, cmd);
            return CLI_EXIT_USAGE;
        }
        if (opt->kind == CLI_FLAG) {
            if (eq)
                return cli_usage_error(cmd, opt->name, "takes no value");
            *(int *)opt->target = 1;
            continue;
        }
        const char *value;
        if (eq) {
            value = eq + 1;
        } else if (i + 1 < argc) {
            value = argv[++i];
        } else {
            return cli_usage_error(cmd, opt->name, "needs a value");
        }
        int rc = assign(cmd, opt, value);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    return CLI_EXIT_OK;
}

int cli_wants_help(int argc, char **argv, int first)
{
    for (int i = first; i < argc; ++i)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return 1;
    return 0;
}
