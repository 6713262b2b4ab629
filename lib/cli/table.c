/* SPDX-License-Identifier: MIT */
/* --forcing file:PATH: a CSV record "t,f" read strictly, line by line, with
 * a bounded line length, so that a huge or hostile file fails at its first
 * bad line (exit 2, line number) without being read whole. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define LINE_MAX_CHARS 4096
#define MAX_ROWS 50000000 /* 800 MB of samples: beyond, refuse */

static int bad(const char *cmd, const char *path, size_t line, const char *what)
{
    if (line > 0)
        return cli_usage_error(cmd, "forcing", "%s:%zu: %s", path, line, what);
    return cli_usage_error(cmd, "forcing", "%s: %s", path, what);
}

/* Strip the line end and surrounding blanks in place; returns the start. */
static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        ++s;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* A whole field as a finite number. */
static int field_number(char *text, double *out)
{
    text = trim(text);
    if (!*text)
        return 0;
    char *end;
    errno = 0;
    const double v = strtod(text, &end);
    if (*end != '\0' || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

int cli_load_table(const char *cmd, const char *path, double scale, int base, double t_end,
                   fd_forcing **forcing)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return bad(cmd, path, 0, strerror(errno));
    size_t cap = 1024, n = 0, line = 0;
    double *t = malloc(cap * sizeof *t), *f = malloc(cap * sizeof *f);
    char buf[LINE_MAX_CHARS + 2];
    int rc = CLI_EXIT_OK, header = 0;
    if (!t || !f) {
        rc = bad(cmd, path, 0, "out of memory");
        goto done;
    }
    while (fgets(buf, sizeof buf, fp)) {
        ++line;
        /* No newline before the end of the file: the line is longer than the
         * buffer, or a NUL byte hid its end. Either way it is not a record. */
        if (!strchr(buf, '\n') && !feof(fp)) {
            rc = bad(cmd, path, line, "line too long (over 4096 characters) or binary data");
            goto done;
        }
        char *s = trim(buf);
        if (*s == '\0' || *s == '#')
            continue;
        if (!header) {
            if (strcmp(s, "t,f") != 0) {
                rc = bad(cmd, path, line, "expected the header 't,f'");
                goto done;
            }
            header = 1;
            continue;
        }
        char *comma = strchr(s, ',');
        if (!comma || strchr(comma + 1, ',')) {
            rc = bad(cmd, path, line, "expected two columns t,f");
            goto done;
        }
        *comma = '\0';
        double tv, fv;
        if (!field_number(s, &tv) || !field_number(comma + 1, &fv)) {
            rc = bad(cmd, path, line, "not two finite numbers");
            goto done;
        }
        if (n > 0 && !(tv > t[n - 1])) {
            rc = bad(cmd, path, line, "t is not strictly increasing");
            goto done;
        }
        if (n == MAX_ROWS) {
            rc = bad(cmd, path, line, "more than 50000000 rows");
            goto done;
        }
        if (n == cap) {
            cap *= 2;
            double *nt = realloc(t, cap * sizeof *t);
            if (nt)
                t = nt;
            double *nf = nt ? realloc(f, cap * sizeof *f) : NULL;
            if (nf)
                f = nf;
            if (!nt || !nf) {
                rc = bad(cmd, path, line, "out of memory");
                goto done;
            }
        }
        const double value = (base ? -fv : fv) * scale;
        if (!isfinite(value)) {
            rc = bad(cmd, path, line, "the scaled value is not finite");
            goto done;
        }
        t[n] = tv;
        f[n++] = value;
    }
    if (ferror(fp)) {
        rc = bad(cmd, path, 0, "read error");
        goto done;
    }
    if (!header) {
        rc = bad(cmd, path, 0, "empty: no header 't,f'");
        goto done;
    }
    if (n < 2) {
        rc = bad(cmd, path, 0, "fewer than two samples");
        goto done;
    }
    if (t[0] > 0.0 || t[n - 1] < t_end) {
        char what[160];
        snprintf(what, sizeof what, "the record covers [%g, %g], not [0, t-end = %g]", t[0],
                 t[n - 1], t_end);
        rc = bad(cmd, path, 0, what);
        goto done;
    }
    if (fd_forcing_create_table(forcing, n, t, f, FD_INTERP_LINEAR, NULL) != FD_OK)
        rc = bad(cmd, path, 0, "could not build the load");
done:
    fclose(fp);
    free(t);
    free(f);
    return rc;
}
