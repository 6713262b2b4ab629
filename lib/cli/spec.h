/* SPDX-License-Identifier: MIT */
/* The small languages of option values: --psd, --envelope and --grid specs
 * such as "kanai-tajimi:15.6,0.6", "shinozuka-sato:0.13,0.5" or
 * "log:48:1e-4:30". Every number in them follows number.h; a bad spec is
 * reported in one line naming the option, the spec and the field. */
#ifndef FRACDAMP_CLI_SPEC_H
#define FRACDAMP_CLI_SPEC_H

#include <stddef.h>

#include "csv.h"

/* --psd: the spectral load's one-sided PSD. */
typedef enum cli_psd_kind {
    CLI_PSD_WHITE,
    CLI_PSD_KANAI_TAJIMI,
    CLI_PSD_CLOUGH_PENZIEN,
    CLI_PSD_ISO8608,
    CLI_PSD_FILE,
} cli_psd_kind;

typedef struct cli_psd {
    cli_psd_kind kind;
    double S0;             /* white level of the filters: one-sided 2 S0 */
    double wg, zg, wf, zf; /* Kanai-Tajimi and Clough-Penzien filters */
    double gd, speed;      /* ISO 8608: G_d(n0) in m^3, vehicle speed in m/s */
    const char *path;      /* file: the path */
    cli_columns rows;      /* file: its rows (w, S), with their line numbers */
    fd_forcing *table;     /* file: the rows as a linearly interpolated table */
} cli_psd;

/* Parse `spec` (syntax and ranges of its numbers; a file is only named). */
int cli_spec_psd(const char *cmd, const char *spec, cli_psd *out);

/* S(w) of a parsed PSD (a file: linear interpolation of its rows). */
double cli_psd_value(double w, void *psd);

/* --envelope: none, or a modulation g(t) with its parameters. */
typedef enum cli_envelope_kind {
    CLI_ENVELOPE_NONE,
    CLI_ENVELOPE_SHINOZUKA_SATO, /* b1, b2 */
    CLI_ENVELOPE_TRAPEZOID,      /* t1, t2, t3 */
} cli_envelope_kind;

typedef struct cli_envelope {
    cli_envelope_kind kind;
    double prm[3];
} cli_envelope;

int cli_spec_envelope(const char *cmd, const char *spec, cli_envelope *out);

/* --grid: the Maxwell bank's nodes. */
typedef enum cli_grid_kind { CLI_GRID_PAPER, CLI_GRID_COMPACT, CLI_GRID_LOG } cli_grid_kind;

typedef struct cli_grid {
    cli_grid_kind kind;
    double tol;        /* compact */
    int tail;          /* compact-tail: the classic bank, viscous tail, no split */
    size_t n;          /* log: nodes */
    double ymin, ymax; /* log; ymax <= 0: the RK4-stable default for dt */
} cli_grid;

int cli_spec_grid(const char *cmd, const char *spec, cli_grid *out);

/* Everything the specs of one run say; files read are kept here. */
typedef struct cli_specs {
    cli_grid grid;
    cli_psd psd;
    cli_envelope envelope;
} cli_specs;

void cli_specs_free(cli_specs *specs);

#endif /* FRACDAMP_CLI_SPEC_H */
