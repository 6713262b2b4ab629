/* SPDX-License-Identifier: MIT */
/* The spec parsers of spec.h. */
#include "spec.h"

#include <math.h>
#include <string.h>

#include "cli.h"
#include "number.h"

/* Default log grid: N nodes from YMIN; YMAX from dt (run.c). */
#define LOG_GRID_N 48
#define LOG_GRID_YMIN 1e-4
#define LOG_GRID_MAX_N 100000

/* `text` starts with `prefix`; *rest is what follows it. */
static int starts(const char *text, const char *prefix, const char **rest)
{
    const size_t n = strlen(prefix);
    if (strncmp(text, prefix, n) != 0)
        return 0;
    *rest = text + n;
    return 1;
}

/* `list` as exactly n reals separated by `sep`; names[k] names field k in
 * messages. */
static int reals(const char *cmd, const char *option, const char *spec, const char *list,
                 char sep, size_t n, const char *const *names, double *out)
{
    const char *p = list;
    for (size_t k = 0; k < n; ++k) {
        const char *end = strchr(p, sep);
        if (!end)
            end = p + strlen(p);
        if (k + 1 < n && *end != sep)
            return cli_usage_error(cmd, option, "'%s': expected %zu values, got %zu", spec, n,
                                   k + 1);
        if (k + 1 == n && *end != '\0')
            return cli_usage_error(cmd, option, "'%s': expected %zu values, got more", spec, n);
        const cli_num why = cli_real(p, (size_t)(end - p), &out[k]);
        if (why != CLI_NUM_OK)
            return cli_usage_error(cmd, option, "'%s': %s '%.*s' %s", spec, names[k],
                                   (int)(end - p), p, cli_num_reason(why));
        p = end + 1;
    }
    return CLI_EXIT_OK;
}

/* ---- --psd ---- */

static int psd_range(const char *cmd, const char *spec, const char *what)
{
    return cli_usage_error(cmd, "psd", "'%s': %s", spec, what);
}

static int parse_iso8608(const char *cmd, const char *spec, const char *list, cli_psd *p)
{
    static const char *const names[] = {"G_d(n0)", "V"};
    double v[2];
    const char c = list[0];
    if (((c >= 'A' && c <= 'H') || (c >= 'a' && c <= 'h')) && list[1] == ',') {
        p->gd = fd_iso8608_class_gd(c);
        const int rc = reals(cmd, "psd", spec, list + 2, ',', 1, names + 1, &v[1]);
        if (rc != CLI_EXIT_OK)
            return rc;
    } else {
        if (c >= 'I' && c <= 'Z' && list[1] == ',')
            return psd_range(cmd, spec, "the ISO 8608 classes are A .. H");
        const int rc = reals(cmd, "psd", spec, list, ',', 2, names, v);
        if (rc != CLI_EXIT_OK)
            return rc;
        p->gd = v[0];
    }
    p->speed = v[1];
    if (!(p->gd > 0.0))
        return psd_range(cmd, spec, "G_d(n0) must be > 0 (or a class A .. H)");
    if (!(p->speed > 0.0))
        return psd_range(cmd, spec, "the speed V must be > 0");
    return CLI_EXIT_OK;
}

int cli_spec_psd(const char *cmd, const char *spec, cli_psd *p)
{
    static const char *const filter[] = {"WG", "ZG", "WF", "ZF"};
    const char *rest = "";
    double v[4];
    int rc;
    p->kind = CLI_PSD_WHITE;
    if (strcmp(spec, "white") == 0)
        return CLI_EXIT_OK;
    if (starts(spec, "iso8608:", &rest)) {
        p->kind = CLI_PSD_ISO8608;
        return parse_iso8608(cmd, spec, rest, p);
    }
    if (starts(spec, "file:", &rest)) {
        p->kind = CLI_PSD_FILE;
        p->path = rest;
        return *rest ? CLI_EXIT_OK : psd_range(cmd, spec, "file: needs a path");
    }
    if (starts(spec, "kanai-tajimi:", &rest)) {
        p->kind = CLI_PSD_KANAI_TAJIMI;
        rc = reals(cmd, "psd", spec, rest, ',', 2, filter, v);
    } else if (starts(spec, "clough-penzien:", &rest)) {
        p->kind = CLI_PSD_CLOUGH_PENZIEN;
        rc = reals(cmd, "psd", spec, rest, ',', 4, filter, v);
    } else {
        return psd_range(cmd, spec,
                         "expected white, kanai-tajimi:WG,ZG, clough-penzien:WG,ZG,WF,ZF, "
                         "iso8608:CLASS,V or file:PATH");
    }
    if (rc != CLI_EXIT_OK)
        return rc;
    p->wg = v[0];
    p->zg = v[1];
    if (!(p->wg > 0.0) || !(p->zg >= 0.0))
        return psd_range(cmd, spec, "needs WG > 0 and ZG >= 0");
    if (p->kind == CLI_PSD_CLOUGH_PENZIEN) {
        p->wf = v[2];
        p->zf = v[3];
        if (!(p->wf > 0.0) || !(p->zf >= 0.0))
            return psd_range(cmd, spec, "needs WF > 0 and ZF >= 0");
    }
    return CLI_EXIT_OK;
}

double cli_psd_value(double w, void *user)
{
    const cli_psd *p = user;
    const double level = 2.0 * p->S0; /* one-sided */
    switch (p->kind) {
    case CLI_PSD_KANAI_TAJIMI:
        return fd_psd_kanai_tajimi(w, level, p->wg, p->zg);
    case CLI_PSD_CLOUGH_PENZIEN:
        return fd_psd_clough_penzien(w, level, p->wg, p->zg, p->wf, p->zf);
    case CLI_PSD_FILE: {
        double S = NAN;
        fd_forcing_eval(p->table, w, &S);
        return S;
    }
    case CLI_PSD_ISO8608:
        return fd_psd_iso8608(w, p->gd, p->speed, 2); /* acceleration under the wheel */
    case CLI_PSD_WHITE:
        break;
    }
    return level;
}

/* ---- --envelope ---- */

int cli_spec_envelope(const char *cmd, const char *spec, cli_envelope *e)
{
    static const char *const ss[] = {"B1", "B2"}, *const tz[] = {"T1", "T2", "T3"};
    const char *rest = "";
    e->kind = CLI_ENVELOPE_NONE;
    if (strcmp(spec, "none") == 0)
        return CLI_EXIT_OK;
    if (starts(spec, "shinozuka-sato:", &rest)) {
        e->kind = CLI_ENVELOPE_SHINOZUKA_SATO;
        const int rc = reals(cmd, "envelope", spec, rest, ',', 2, ss, e->prm);
        if (rc == CLI_EXIT_OK && !(e->prm[0] > 0.0 && e->prm[1] > e->prm[0]))
            return cli_usage_error(cmd, "envelope", "'%s': needs 0 < B1 < B2", spec);
        return rc;
    }
    if (starts(spec, "trapezoid:", &rest)) {
        e->kind = CLI_ENVELOPE_TRAPEZOID;
        const int rc = reals(cmd, "envelope", spec, rest, ',', 3, tz, e->prm);
        if (rc == CLI_EXIT_OK &&
            !(e->prm[0] >= 0.0 && e->prm[1] >= e->prm[0] && e->prm[2] > e->prm[1]))
            return cli_usage_error(cmd, "envelope", "'%s': needs 0 <= T1 <= T2 < T3", spec);
        return rc;
    }
    return cli_usage_error(cmd, "envelope",
                           "'%s': expected none, shinozuka-sato:B1,B2 (0 < B1 < B2) or "
                           "trapezoid:T1,T2,T3 (0 <= T1 <= T2 < T3)",
                           spec);
}

/* ---- --grid ---- */

static int parse_log(const char *cmd, const char *spec, const char *rest, cli_grid *g)
{
    static const char *const names[] = {"YMIN", "YMAX"};
    const char *colon = strchr(rest, ':');
    const size_t len = colon ? (size_t)(colon - rest) : strlen(rest);
    uint64_t n = 0;
    const cli_num why = cli_count(rest, len, &n);
    if (why != CLI_NUM_OK)
        return cli_usage_error(cmd, "grid", "'%s': N '%.*s' is not a whole number", spec,
                               (int)len, rest);
    if (n < 2 || n > LOG_GRID_MAX_N)
        return cli_usage_error(cmd, "grid", "'%s': needs 2 <= N <= %d", spec, LOG_GRID_MAX_N);
    g->n = (size_t)n;
    if (!colon)
        return CLI_EXIT_OK;
    double y[2];
    const int rc = reals(cmd, "grid", spec, colon + 1, ':', 2, names, y);
    if (rc != CLI_EXIT_OK)
        return rc;
    if (!(y[0] > 0.0 && y[1] > y[0]))
        return cli_usage_error(cmd, "grid", "'%s': needs 0 < YMIN < YMAX", spec);
    g->ymin = y[0];
    g->ymax = y[1];
    return CLI_EXIT_OK;
}

int cli_spec_grid(const char *cmd, const char *spec, cli_grid *g)
{
    static const char *const tol[] = {"TOL"};
    const char *rest = "";
    *g = (cli_grid){CLI_GRID_PAPER, 1e-6, 0, LOG_GRID_N, LOG_GRID_YMIN, 0.0};
    if (strcmp(spec, "paper") == 0)
        return CLI_EXIT_OK;
    const int tail = strcmp(spec, "compact-tail") == 0 || starts(spec, "compact-tail:", &rest);
    if (tail || strcmp(spec, "compact") == 0 || starts(spec, "compact:", &rest)) {
        g->kind = CLI_GRID_COMPACT;
        g->tail = tail;
        if (strcmp(spec, "compact") == 0 || strcmp(spec, "compact-tail") == 0)
            return CLI_EXIT_OK;
        const int rc = reals(cmd, "grid", spec, rest, ':', 1, tol, &g->tol);
        if (rc == CLI_EXIT_OK && !(g->tol >= FD_FRAC_COMPACT_MIN_TOL && g->tol < 1.0))
            return cli_usage_error(cmd, "grid", "'%s': needs %g <= TOL < 1", spec,
                                   FD_FRAC_COMPACT_MIN_TOL);
        return rc;
    }
    if (strcmp(spec, "log") == 0 || starts(spec, "log:", &rest)) {
        g->kind = CLI_GRID_LOG;
        return strcmp(spec, "log") == 0 ? CLI_EXIT_OK : parse_log(cmd, spec, rest, g);
    }
    return cli_usage_error(cmd, "grid",
                           "unknown grid '%s' (paper | compact[:TOL] | compact-tail[:TOL] | "
                           "log[:N[:YMIN:YMAX]])",
                           spec);
}

void cli_specs_free(cli_specs *specs)
{
    cli_columns_free(&specs->psd.rows);
    fd_forcing_free(&specs->psd.table);
}
