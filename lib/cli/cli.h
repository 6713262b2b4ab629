/* SPDX-License-Identifier: MIT */
/* The fracdamp program: shared pieces of its subcommands. It uses only the
 * public API (it is linked against the shared library, whose internals are
 * hidden). Exit codes are a public contract. */
#ifndef FRACDAMP_CLI_H
#define FRACDAMP_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <fracdamp/fracdamp.h>

enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_RUNTIME = 1,  /* I/O or internal failure while running */
    CLI_EXIT_USAGE = 2,    /* invalid option or value */
    CLI_EXIT_DIVERGED = 3, /* the integration diverged */
};

/* ---- Option parsing ---- */

typedef enum cli_kind {
    CLI_DOUBLE, /* finite number */
    CLI_COUNT,  /* integer >= 0, as size_t */
    CLI_U64,    /* integer >= 0, as uint64_t */
    CLI_TEXT,   /* any string */
    CLI_FLAG,   /* no value: sets an int to 1 */
} cli_kind;

typedef struct cli_option {
    const char *name; /* without the leading "--" */
    cli_kind kind;
    void *target;
    const char *help;
} cli_option;

/* Parse argv[first..argc-1] as --name VALUE or --name=VALUE against `opts`.
 * Returns CLI_EXIT_OK, or CLI_EXIT_USAGE after printing one line naming the
 * offending option. */
int cli_parse(const char *cmd, int argc, char **argv, int first, const cli_option *opts,
              size_t nopts);

/* Print "fracdamp CMD: --NAME: MESSAGE" and return CLI_EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* True if argv[first..] contains --help or -h. */
int cli_wants_help(int argc, char **argv, int first);

/* ---- Oscillator runs (sample; ensembles later) ---- */

typedef struct cli_run {
    const char *preset, *method, *grid, *forcing, *out, *psd, *envelope;
    double alpha, c, omega0, eps, x0, v0;
    double dt, t_end, amp, omega, S0, dw, bound, scale;
    size_t every, M, newton;
    uint64_t seed;
    int base; /* --base: the record is a ground acceleration; load = -a_g */
} cli_run;

/* Defaults of the paper's first parameter set. */
void cli_run_defaults(cli_run *run);

/* The options of `fracdamp sample`; `run` receives the values. */
size_t cli_run_options(cli_run *run, cli_option *opts, size_t cap);

/* Apply --preset (scanned first, so that explicit options override it). */
int cli_apply_preset(const char *cmd, int argc, char **argv, int first, cli_run *run);

/* Check every value and build the model and load. On failure prints one
 * line naming the option and returns CLI_EXIT_USAGE; nothing is left
 * allocated. */
int cli_bench(int argc, char **argv);

int cli_build(const char *cmd, const cli_run *run, fd_duffing **model, fd_forcing **forcing);

/* Read --forcing file:PATH (CSV "t,f"); exit code, with one line naming
 * --forcing and the line number on error. */
int cli_load_table(const char *cmd, const char *path, double scale, int base, double t_end,
                   fd_forcing **forcing);

/* Read --psd file:PATH (CSV "w,S": a one-sided PSD, w strictly increasing,
 * S >= 0) into a table that interpolates it linearly; it must cover
 * [w_min, w_max]. Exit code, one line naming --psd and the line on error. */
int cli_load_psd(const char *cmd, const char *path, double w_min, double w_max,
                 fd_forcing **spectrum);

/* Print the help of the run options to `to`. */
void cli_run_help(FILE *to);

/* ---- Output that never leaves a partial file ---- */

typedef struct cli_output {
    FILE *fp;
    char *final_path; /* NULL: standard output */
    char *temp_path;
} cli_output;

/* Open `path` (NULL or "-": stdout) by creating a temporary file beside it.
 * Prints one line naming `option` and returns CLI_EXIT_USAGE on failure. */
int cli_output_open(cli_output *out, const char *cmd, const char *option, const char *path);
/* Flush and, for a file, rename it into place. CLI_EXIT_OK or CLI_EXIT_RUNTIME. */
int cli_output_commit(cli_output *out, const char *cmd);
/* Remove the temporary file, if any (the run failed). */
void cli_output_discard(cli_output *out);

/* Subcommands. */
int cli_sample(int argc, char **argv);
int cli_ensemble(int argc, char **argv);

#endif /* FRACDAMP_CLI_H */
