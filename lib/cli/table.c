/* SPDX-License-Identifier: MIT */
/* Two-column CSV files - --forcing file:PATH (a record "t,f") and
 * --psd file:PATH (a spectrum "w,S") - read strictly, line by line, with a
 * bounded line length, so that a huge or hostile file fails at its first
 * bad line (exit 2, line number) without being read whole. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define LINE_MAX_CHARS 4096
#define MAX_ROWS 50000000 /* 800 MB of samples: beyond, refuse */

/* Which file: the option it came from, its header, its columns' names. */
typedef struct csv_kind {
    const char *option, *header, *x, *y;
} csv_kind;

static const csv_kind RECORD = {"forcing", "t,f", "t", "f"};
static const csv_kind SPECTRUM = {"psd", "w,S", "w", "S"};

static int bad(const char *cmd, const csv_kind *kind, const char *path, size_t line,
               const char *what)
{
    if (line > 0)
        return cli_usage_error(cmd, kind->option, "%s:%zu: %s", path, line, what);
    return cli_usage_error(cmd, kind->option, "%s: %s", path, what);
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

/* Read rows (x, y), x strictly increasing, y * scale finite (and >= 0 if
 * `nonnegative`), at least two; on success the caller frees *xs and *ys. */
static int read_columns(const char *cmd, const csv_kind *kind, const char *path, double scale,
                        int nonnegative, size_t *rows, double **xs, double **ys)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return bad(cmd, kind, path, 0, strerror(errno));
    size_t cap = 1024, n = 0, line = 0;
    double *t = malloc(cap * sizeof *t), *f = malloc(cap * sizeof *f);
    char buf[LINE_MAX_CHARS + 2];
    int rc = CLI_EXIT_OK, header = 0;
    if (!t || !f) {
        rc = bad(cmd, kind, path, 0, "out of memory");
        goto done;
    }
    while (fgets(buf, sizeof buf, fp)) {
        ++line;
        /* No newline before the end of the file: the line is longer than the
         * buffer, or a NUL byte hid its end. Either way it is not a record. */
        if (!strchr(buf, '\n') && !feof(fp)) {
            rc = bad(cmd, kind, path, line, "line too long (over 4096 characters) or binary data");
            goto done;
        }
        char *s = trim(buf);
        if (*s == '\0' || *s == '#')
            continue;
        if (!header) {
            if (strcmp(s, kind->header) != 0) {
                char what[64];
                snprintf(what, sizeof what, "expected the header '%s'", kind->header);
                rc = bad(cmd, kind, path, line, what);
                goto done;
            }
            header = 1;
            continue;
        }
        char *comma = strchr(s, ',');
        if (!comma || strchr(comma + 1, ',')) {
            char what[64];
            snprintf(what, sizeof what, "expected two columns %s", kind->header);
            rc = bad(cmd, kind, path, line, what);
            goto done;
        }
        *comma = '\0';
        double tv, fv;
        if (!field_number(s, &tv) || !field_number(comma + 1, &fv)) {
            rc = bad(cmd, kind, path, line, "not two finite numbers");
            goto done;
        }
        if (n > 0 && !(tv > t[n - 1])) {
            char what[64];
            snprintf(what, sizeof what, "%s is not strictly increasing", kind->x);
            rc = bad(cmd, kind, path, line, what);
            goto done;
        }
        if (n == MAX_ROWS) {
            rc = bad(cmd, kind, path, line, "more than 50000000 rows");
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
                rc = bad(cmd, kind, path, line, "out of memory");
                goto done;
            }
        }
        const double value = fv * scale;
        if (!isfinite(value)) {
            rc = bad(cmd, kind, path, line, "the scaled value is not finite");
            goto done;
        }
        if (nonnegative && value < 0.0) {
            char what[64];
            snprintf(what, sizeof what, "%s is negative", kind->y);
            rc = bad(cmd, kind, path, line, what);
            goto done;
        }
        t[n] = tv;
        f[n++] = value;
    }
    if (ferror(fp)) {
        rc = bad(cmd, kind, path, 0, "read error");
        goto done;
    }
    if (!header) {
        char what[64];
        snprintf(what, sizeof what, "empty: no header '%s'", kind->header);
        rc = bad(cmd, kind, path, 0, what);
        goto done;
    }
    if (n < 2) {
        rc = bad(cmd, kind, path, 0, "fewer than two samples");
        goto done;
    }
done:
    fclose(fp);
    if (rc == CLI_EXIT_OK) {
        *rows = n;
        *xs = t;
        *ys = f;
    } else {
        free(t);
        free(f);
    }
    return rc;
}

int cli_load_table(const char *cmd, const char *path, double scale, int base, double t_end,
                   fd_forcing **forcing)
{
    size_t n;
    double *t, *f;
    int rc = read_columns(cmd, &RECORD, path, base ? -scale : scale, 0, &n, &t, &f);
    if (rc != CLI_EXIT_OK)
        return rc;
    if (t[0] > 0.0 || t[n - 1] < t_end) {
        char what[160];
        snprintf(what, sizeof what, "the record covers [%g, %g], not [0, t-end = %g]", t[0],
                 t[n - 1], t_end);
        rc = bad(cmd, &RECORD, path, 0, what);
    } else if (fd_forcing_create_table(forcing, n, t, f, FD_INTERP_LINEAR, NULL) != FD_OK) {
        rc = bad(cmd, &RECORD, path, 0, "could not build the load");
    }
    free(t);
    free(f);
    return rc;
}

int cli_load_psd(const char *cmd, const char *path, double w_min, double w_max,
                 fd_forcing **spectrum)
{
    size_t n;
    double *w, *S;
    int rc = read_columns(cmd, &SPECTRUM, path, 1.0, 1, &n, &w, &S);
    if (rc != CLI_EXIT_OK)
        return rc;
    if (w[0] > w_min || w[n - 1] < w_max) {
        char what[200];
        snprintf(what, sizeof what,
                 "the spectrum covers [%g, %g] rad/s, not the harmonics' [dw, M dw] = [%g, %g]",
                 w[0], w[n - 1], w_min, w_max);
        rc = bad(cmd, &SPECTRUM, path, 0, what);
    } else if (fd_forcing_create_table(spectrum, n, w, S, FD_INTERP_LINEAR, NULL) != FD_OK) {
        rc = bad(cmd, &SPECTRUM, path, 0, "could not build the spectrum");
    }
    free(w);
    free(S);
    return rc;
}
