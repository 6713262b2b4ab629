/* SPDX-License-Identifier: MIT */
/* fracdamp ensemble: Monte Carlo moments over time and stationary pdfs. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#define CMD "ensemble"
#define NOT_GIVEN SIZE_MAX

typedef struct ensemble_opts {
    size_t samples, threads, bins;
    double t_stat; /* NAN: t_end / 2 */
    const char *pdf, *stats;
} ensemble_opts;

/* A progress bar on stderr, redrawn only when the shown percentage changes. */
typedef struct progress_bar {
    int last_percent;
} progress_bar;

static int show_progress(size_t done, size_t total, void *user)
{
    progress_bar *bar = user;
    const int percent = (int)(100.0 * (double)done / (double)total);
    if (percent != bar->last_percent || done == total) {
        bar->last_percent = percent;
        char fill[41];
        const int n = percent * 40 / 100;
        memset(fill, '#', (size_t)n);
        memset(fill + n, ' ', (size_t)(40 - n));
        fill[40] = '\0';
        fprintf(stderr, "\r[%s] %3d%% %zu/%zu samples", fill, percent, done, total);
        if (done == total)
            fputc('\n', stderr);
        fflush(stderr);
    }
    return 0;
}

static void ensemble_help(FILE *to)
{
    fprintf(to, "usage: fracdamp ensemble [options]\n"
                "Run --samples random-load samples of the oscillator and write, every K steps\n"
                "from t = 0, the mean and variance of x and v over the samples (CSV\n"
                "'t,mean_x,var_x,mean_v,var_v'), and the pdfs of x and v over the stationary\n"
                "window [t-stat, t-end] (CSV 'x,pdf_x,gauss_x,v,pdf_v,gauss_v').\n"
                "Results do not depend on --threads: the files are byte-identical.\n"
                "Options (the sample options, and):\n"
                "  --samples  number of samples, >= 1 (default 1000)\n"
                "  --threads  worker threads, >= 1 (default: all cores)\n"
                "  --t-stat   start of the stationary window (default t-end / 2)\n"
                "  --bins     histogram bins, 1 .. 1000000 (default 100)\n"
                "  --pdf      pdf CSV file (default: none)\n"
                "  --stats    CSV of the window's pooled statistics, one row: mean_x,var_x,\n"
                "             mean_v,var_v,samples,t_stat,t_end,outside_x,outside_v\n"
                "  --out      moments CSV file (default: standard output)\n");
    cli_run_help(to);
    fprintf(to, "Exit status: 0 success, 1 run-time failure, 2 invalid option or value,\n"
                "3 a sample diverged. A failed run leaves no output file.\n");
}

static int write_moments(const fd_ensemble *ens, FILE *fp)
{
    size_t rows = 0;
    fd_ensemble_rows(ens, &rows);
    double *buf = malloc(5 * rows * sizeof *buf);
    if (!buf)
        return -1;
    double *t = buf, *mx = buf + rows, *vx = buf + 2 * rows, *mv = buf + 3 * rows,
           *vv = buf + 4 * rows;
    fd_ensemble_moments(ens, rows, t, mx, vx, mv, vv);
    int bad = fputs("t,mean_x,var_x,mean_v,var_v\n", fp) < 0;
    for (size_t r = 0; r < rows && !bad; ++r)
        bad = fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", t[r], mx[r], vx[r], mv[r], vv[r]) < 0;
    free(buf);
    return bad ? -1 : 0;
}

static int write_pdf(const fd_ensemble *ens, size_t bins, FILE *fp)
{
    double *buf = malloc(6 * bins * sizeof *buf);
    if (!buf)
        return -1;
    double *x = buf, *px = buf + bins, *gx = buf + 2 * bins, *v = buf + 3 * bins,
           *pv = buf + 4 * bins, *gv = buf + 5 * bins;
    fd_ensemble_pdf(ens, bins, x, px, gx, v, pv, gv);
    int bad = fputs("x,pdf_x,gauss_x,v,pdf_v,gauss_v\n", fp) < 0;
    for (size_t b = 0; b < bins && !bad; ++b)
        bad = fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", x[b], px[b], gx[b], v[b],
                      pv[b], gv[b]) < 0;
    free(buf);
    return bad ? -1 : 0;
}

static int write_stats(const fd_ensemble *ens, size_t samples, double t_stat, double t_end,
                       FILE *fp)
{
    double mx, vx, mv, vv;
    uint64_t ox, ov;
    fd_ensemble_stationary(ens, &mx, &vx, &mv, &vv);
    fd_ensemble_outside(ens, &ox, &ov);
    if (fputs("mean_x,var_x,mean_v,var_v,samples,t_stat,t_end,outside_x,outside_v\n", fp) < 0)
        return -1;
    return fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%zu,%.17g,%.17g,%llu,%llu\n", mx, vx, mv, vv,
                   samples, t_stat, t_end, (unsigned long long)ox, (unsigned long long)ov) < 0
               ? -1
               : 0;
}

static int configure(const cli_run *run, const ensemble_opts *eo, fd_ensemble *ens)
{
    fd_status st = fd_ensemble_set_samples(ens, eo->samples);
    if (st == FD_OK)
        st = fd_ensemble_set_threads(ens, eo->threads == NOT_GIVEN ? 0 : eo->threads);
    if (st == FD_OK)
        st = fd_ensemble_set_every(ens, run->every);
    if (st == FD_OK)
        st = fd_ensemble_set_bins(ens, eo->bins);
    if (st == FD_OK)
        st = fd_ensemble_set_seed(ens, run->seed);
    if (st == FD_OK)
        st = fd_ensemble_set_bound(ens, run->bound);
    if (st == FD_OK && !isnan(eo->t_stat))
        st = fd_ensemble_set_window(ens, eo->t_stat);
    if (st == FD_OK && run->newton > 0)
        st = fd_ensemble_set_newton(ens, (unsigned)run->newton, 1e-12);
    return st;
}

int cli_ensemble(int argc, char **argv)
{
    if (cli_wants_help(argc, argv, 2)) {
        ensemble_help(stdout);
        return CLI_EXIT_OK;
    }
    cli_run run;
    ensemble_opts eo = {1000, NOT_GIVEN, 100, NAN, NULL, NULL};
    cli_option opts[40];
    cli_run_defaults(&run);
    int rc = cli_apply_preset(CMD, argc, argv, 2, &run);
    if (rc != CLI_EXIT_OK)
        return rc;
    size_t nopts = cli_run_options(&run, opts, 40);
    const cli_option extra[] = {
        {"samples", CLI_COUNT, &eo.samples, NULL},
        {"threads", CLI_COUNT, &eo.threads, NULL},
        {"t-stat", CLI_DOUBLE, &eo.t_stat, NULL},
        {"bins", CLI_COUNT, &eo.bins, NULL},
        {"pdf", CLI_TEXT, &eo.pdf, NULL},
        {"stats", CLI_TEXT, &eo.stats, NULL},
    };
    for (size_t k = 0; k < sizeof extra / sizeof extra[0]; ++k)
        opts[nopts++] = extra[k];
    rc = cli_parse(CMD, argc, argv, 2, opts, nopts);
    if (rc != CLI_EXIT_OK)
        return rc;
    if (eo.samples < 1)
        return cli_usage_error(CMD, "samples", "must be >= 1");
    if (eo.threads != NOT_GIVEN && (eo.threads < 1 || eo.threads > 4096))
        return cli_usage_error(CMD, "threads", "must be in 1 .. 4096");
    if (eo.bins < 1 || eo.bins > 1000000)
        return cli_usage_error(CMD, "bins", "must be in 1 .. 1000000");
    if (!isnan(eo.t_stat) && (eo.t_stat < 0.0 || eo.t_stat > run.t_end))
        return cli_usage_error(CMD, "t-stat", "must be in [0, t-end = %g], got %g", run.t_end,
                               eo.t_stat);

    fd_duffing *model = NULL;
    fd_forcing *load = NULL;
    rc = cli_build(CMD, &run, &model, &load);
    if (rc != CLI_EXIT_OK)
        return rc;
    fd_ensemble *ens = NULL;
    fd_status st = fd_ensemble_create(&ens, model, load, run.dt, run.t_end, NULL);
    if (st == FD_OK)
        st = configure(&run, &eo, ens);
    progress_bar bar = {-1};
    if (st == FD_OK && isatty(STDERR_FILENO))
        st = fd_ensemble_set_progress(ens, show_progress, &bar);
    if (st != FD_OK) {
        fprintf(stderr, "fracdamp " CMD ": %s\n", fd_status_string(st));
        rc = CLI_EXIT_USAGE;
        goto done;
    }

    /* Open every output before the run: a bad path fails at once, and a
     * failed run leaves none of them. */
    cli_output out, pdf, stats;
    memset(&pdf, 0, sizeof pdf);
    memset(&stats, 0, sizeof stats);
    rc = cli_output_open(&out, CMD, "out", run.out);
    if (rc == CLI_EXIT_OK && eo.pdf)
        rc = cli_output_open(&pdf, CMD, "pdf", eo.pdf);
    if (rc == CLI_EXIT_OK && eo.stats)
        rc = cli_output_open(&stats, CMD, "stats", eo.stats);
    if (rc != CLI_EXIT_OK)
        goto discard;
    st = fd_ensemble_run(ens);
    if (st == FD_OK) {
        const double t_stat = isnan(eo.t_stat) ? 0.5 * run.t_end : eo.t_stat;
        if (write_moments(ens, out.fp) != 0 || (eo.pdf && write_pdf(ens, eo.bins, pdf.fp) != 0) ||
            (eo.stats && write_stats(ens, eo.samples, t_stat, run.t_end, stats.fp) != 0)) {
            fprintf(stderr, "fracdamp " CMD ": writing the output failed\n");
            rc = CLI_EXIT_RUNTIME;
            goto discard;
        }
        rc = cli_output_commit(&out, CMD);
        if (rc == CLI_EXIT_OK && eo.pdf)
            rc = cli_output_commit(&pdf, CMD);
        if (rc == CLI_EXIT_OK && eo.stats)
            rc = cli_output_commit(&stats, CMD);
        if (rc != CLI_EXIT_OK)
            goto discard;
        goto done;
    }
    if (st == FD_EDIVERGED) {
        size_t failed = 0;
        fd_ensemble_failed_sample(ens, &failed);
        fprintf(stderr,
                "fracdamp " CMD ": sample %zu diverged (|x| or |v| above --bound %g, or not "
                "finite)\n",
                failed, run.bound);
        rc = CLI_EXIT_DIVERGED;
    } else if (st == FD_EDOMAIN) {
        rc = cli_usage_error(CMD, "dt", "%s", fd_status_string(st));
    } else {
        fprintf(stderr, "fracdamp " CMD ": %s\n", fd_status_string(st));
        rc = CLI_EXIT_RUNTIME;
    }
discard:
    cli_output_discard(&out);
    cli_output_discard(&pdf);
    cli_output_discard(&stats);
done:
    fd_ensemble_free(&ens);
    fd_forcing_free(&load);
    fd_duffing_free(&model);
    return rc;
}
