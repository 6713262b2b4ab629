/* SPDX-License-Identifier: MIT */
/* The oscillator options shared by the run subcommands: defaults, presets,
 * validation, and the model and load they describe. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* A run may not exceed this many steps (the counter and the output would
 * stop meaning anything long before), nor GL this many: its history costs
 * 16 bytes and its sums O(N^2) work (1e7 steps: 160 MB, ~5e13 operations). */
#define CLI_MAX_STEPS 1e10
#define CLI_MAX_GL_STEPS 1e7
/* A spectral load costs 7 flops per harmonic per grid point and 40 bytes per
 * harmonic: a million is already 40 MB and ~1e12 operations per 200 s run. */
#define CLI_MAX_HARMONICS 1000000
/* RK4 is stable while r dt <= 2.785; the default log grid stays below. */
#define RK4_LIMIT 2.785
#define LOG_GRID_RDT 2.5
#define LOG_GRID_N 48
#define LOG_GRID_YMIN 1e-4

void cli_run_defaults(cli_run *run)
{
    *run = (cli_run){
        .preset = "paper1",
        .method = "maxwell",
        .grid = "paper",
        .forcing = "spectral",
        .psd = "white",
        .envelope = "none",
        .out = NULL,
        .alpha = 0.3,
        .c = 1.0,
        .omega0 = 1.0,
        .eps = 2.0,
        .dt = 0.002,
        .t_end = 200.0,
        .amp = 1.0,
        .omega = 1.0,
        .S0 = 1.0 / (2.0 * 3.14159265358979323846),
        .dw = 0.05,
        .bound = 1e10,
        .scale = 1.0,
        .every = 1,
        .M = 500,
        .seed = 1,
    };
}

size_t cli_run_options(cli_run *run, cli_option *opts, size_t cap)
{
    const cli_option all[] = {
        {"preset", CLI_TEXT, &run->preset, "paper1 | paper2: the paper's parameter sets"},
        {"alpha", CLI_DOUBLE, &run->alpha, "order a of D^a, 0 < a < 1"},
        {"c", CLI_DOUBLE, &run->c, "fractional damping coefficient, >= 0"},
        {"omega0", CLI_DOUBLE, &run->omega0, "natural frequency, >= 0"},
        {"eps", CLI_DOUBLE, &run->eps, "cubic stiffness e0 (< 0: softening)"},
        {"x0", CLI_DOUBLE, &run->x0, "initial displacement"},
        {"v0", CLI_DOUBLE, &run->v0, "initial velocity"},
        {"method", CLI_TEXT, &run->method, "maxwell (RK4 on a Maxwell bank) | gl (GL-Newmark)"},
        {"grid", CLI_TEXT, &run->grid,
         "paper | compact[:TOL] | log[:N[:YMIN:YMAX]] (Maxwell bank nodes)"},
        {"dt", CLI_DOUBLE, &run->dt, "time step, > 0"},
        {"t-end", CLI_DOUBLE, &run->t_end, "end time, >= 0"},
        {"every", CLI_COUNT, &run->every, "write every K-th step, >= 1"},
        {"forcing", CLI_TEXT, &run->forcing,
         "harmonic | spectral (eq. 29: S0, dw, M) | white (variance 2 pi S0 / dt) |\n"
         "             file:PATH (CSV 't,f', linear interpolation, must cover [0, t-end])"},
        {"scale", CLI_DOUBLE, &run->scale, "file loads: multiply the values (e.g. 9.81: g to m/s^2)"},
        {"base", CLI_FLAG, &run->base, "file loads: the record is a ground acceleration; load = -a_g"},
        {"amp", CLI_DOUBLE, &run->amp, "harmonic amplitude A of A cos(W t)"},
        {"omega", CLI_DOUBLE, &run->omega, "harmonic frequency W, >= 0"},
        {"S0", CLI_DOUBLE, &run->S0, "two-sided density of the underlying white noise, > 0"},
        {"psd", CLI_TEXT, &run->psd,
         "spectral load's shape: white | kanai-tajimi:WG,ZG |\n"
         "             clough-penzien:WG,ZG,WF,ZF (one-sided PSD 2 S0 x filter) |\n"
         "             iso8608:CLASS,V (road acceleration under a wheel at V m/s;\n"
         "             CLASS A..H or G_d(n0) in m^3; --S0 unused) |\n"
         "             file:PATH (CSV 'w,S': one-sided PSD, linear interpolation,\n"
         "             must cover [dw, M dw]; --S0 unused)"},
        {"envelope", CLI_TEXT, &run->envelope,
         "modulation g(t) of the load: none | shinozuka-sato:B1,B2 (0 < B1 < B2,\n"
         "             peak 1) | trapezoid:T1,T2,T3 (0 <= T1 <= T2 < T3: rise, hold, end)"},
        {"dw", CLI_DOUBLE, &run->dw, "spectral frequency step, > 0"},
        {"M", CLI_COUNT, &run->M, "number of spectral harmonics, 1 .. 1000000"},
        {"seed", CLI_U64, &run->seed, "random seed (sample i of an ensemble uses (seed, i))"},
        {"bound", CLI_DOUBLE, &run->bound, "divergence bound on |x| and |v|, > 0"},
        {"newton", CLI_COUNT, &run->newton, "GL only: Newton iterations per step (0 = paper)"},
        {"out", CLI_TEXT, &run->out, "output CSV file (default: standard output)"},
    };
    const size_t n = sizeof all / sizeof all[0];
    for (size_t i = 0; i < n && i < cap; ++i)
        opts[i] = all[i];
    return n;
}

void cli_run_help(FILE *to)
{
    cli_run defaults;
    cli_option opts[32];
    cli_run_defaults(&defaults);
    const size_t n = cli_run_options(&defaults, opts, 32);
    for (size_t i = 0; i < n; ++i)
        fprintf(to, "  --%-8s %s\n", opts[i].name, opts[i].help);
    fprintf(to, "Defaults (preset paper1): --alpha 0.3 --c 1 --omega0 1 --eps 2 --x0 0 --v0 0\n"
                "  --method maxwell --grid paper --dt 0.002 --t-end 200 --every 1\n"
                "  --forcing spectral --S0 1/(2 pi) --dw 0.05 --M 500 --seed 1\n"
                "  --amp 1 --omega 1 --bound 1e10 --newton 0. paper2: --alpha 0.6 --eps 4.\n"
                "Grid compact: the fewest states whose kernel is within TOL (default 1e-6)\n"
                "  of t^-a / Gamma(1-a) on [dt, t-end]; stepped by ETD-RK4.\n"
                "Grid log: N nodes log-spaced on [YMIN, YMAX] with analytic tails; defaults\n"
                "  N = 48, YMIN = 1e-4, YMAX = sqrt(2.5 / dt) (RK4-stable).\n");
}

static const char *preset_value(int argc, char **argv, int first)
{
    const char *value = NULL;
    for (int i = first; i < argc; ++i) {
        if (strcmp(argv[i], "--preset") == 0 && i + 1 < argc)
            value = argv[++i];
        else if (strncmp(argv[i], "--preset=", 9) == 0)
            value = argv[i] + 9;
    }
    return value;
}

int cli_apply_preset(const char *cmd, int argc, char **argv, int first, cli_run *run)
{
    const char *p = preset_value(argc, argv, first);
    if (!p || strcmp(p, "paper1") == 0)
        return CLI_EXIT_OK; /* the defaults are paper1 */
    if (strcmp(p, "paper2") == 0) {
        run->alpha = 0.6;
        run->eps = 4.0;
        return CLI_EXIT_OK;
    }
    return cli_usage_error(cmd, "preset", "unknown preset '%s' (paper1 | paper2)", p);
}

/* Parse "log[:N[:YMIN:YMAX]]". */
static int parse_log_grid(const char *spec, double dt, size_t *n, double *ymin, double *ymax)
{
    *n = LOG_GRID_N;
    *ymin = LOG_GRID_YMIN;
    *ymax = sqrt(LOG_GRID_RDT / dt);
    if (strcmp(spec, "log") == 0)
        return 1;
    if (strncmp(spec, "log:", 4) != 0)
        return 0;
    char *end;
    const char *p = spec + 4;
    if (*p < '0' || *p > '9')
        return 0;
    const unsigned long long count = strtoull(p, &end, 10);
    if (count < 2 || count > 100000)
        return 0;
    *n = (size_t)count;
    if (*end == '\0')
        return 1;
    if (*end != ':')
        return 0;
    *ymin = strtod(end + 1, &end);
    if (*end != ':')
        return 0;
    *ymax = strtod(end + 1, &end);
    return *end == '\0' && isfinite(*ymin) && isfinite(*ymax) && *ymin > 0.0 && *ymax > *ymin;
}

/* Parse "compact[:TOL]"; the default tolerance is 1e-6. */
static int parse_compact_grid(const char *spec, double *tol)
{
    *tol = 1e-6;
    if (strcmp(spec, "compact") == 0)
        return 1;
    if (strncmp(spec, "compact:", 8) != 0 || spec[8] == '\0')
        return 0;
    char *end;
    *tol = strtod(spec + 8, &end);
    return *end == '\0' && isfinite(*tol) && *tol >= FD_FRAC_COMPACT_MIN_TOL && *tol < 1.0;
}

static int build_operator(const char *cmd, const cli_run *run, fd_frac **op)
{
    fd_status st;
    double tol;
    if (strcmp(run->method, "gl") == 0) {
        st = fd_frac_create_gl(op, run->alpha, NULL);
    } else if (strcmp(run->grid, "paper") == 0) {
        st = fd_frac_create_maxwell_grid(op, run->alpha, FD_FRAC_GRID_PAPER, NULL);
    } else if (strncmp(run->grid, "compact", 7) == 0) {
        if (!parse_compact_grid(run->grid, &tol))
            return cli_usage_error(cmd, "grid", "'%s': expected compact or compact:TOL with "
                                                "1e-10 <= TOL < 1", run->grid);
        if (!(run->t_end > run->dt))
            return cli_usage_error(cmd, "grid", "a compact bank needs --t-end > --dt");
        st = fd_frac_create_maxwell_compact(op, run->alpha, run->dt, run->t_end, tol, NULL);
        if (st == FD_EDOMAIN)
            return cli_usage_error(cmd, "alpha", "a compact bank needs 0.02 <= a <= 0.98, got %g",
                                   run->alpha);
        if (st == FD_ESIZE)
            return cli_usage_error(cmd, "grid", "'%s' needs more than %d states for this "
                                                "--t-end / --dt", run->grid, FD_FRAC_COMPACT_MAX_STATES);
    } else {
        size_t n;
        double ymin, ymax;
        if (!parse_log_grid(run->grid, run->dt, &n, &ymin, &ymax))
            return cli_usage_error(cmd, "grid",
                                   "unknown grid '%s' (paper | compact[:TOL] | "
                                   "log[:N[:YMIN:YMAX]], 2 <= N <= 100000, 0 < YMIN < YMAX)",
                                   run->grid);
        st = fd_frac_create_maxwell_log(op, run->alpha, n, ymin, ymax, NULL);
    }
    if (st != FD_OK) {
        fprintf(stderr, "fracdamp %s: operator: %s\n", cmd, fd_status_string(st));
        return st == FD_ENOMEM ? CLI_EXIT_RUNTIME : CLI_EXIT_USAGE;
    }
    return CLI_EXIT_OK;
}

/* RK4's step limit for the bank, to name --dt when it is exceeded. */
static double rk4_dt_limit(const fd_frac *op)
{
    size_t n = 0;
    fd_frac_states(op, &n);
    double *rate = malloc(n * sizeof *rate);
    double r_max = 0.0;
    if (rate && fd_frac_maxwell_coefficients(op, n, rate, NULL) == FD_OK)
        for (size_t j = 0; j < n; ++j)
            r_max = fmax(r_max, rate[j]);
    free(rate);
    return r_max > 0.0 ? RK4_LIMIT / r_max : INFINITY;
}

/* --psd presets: parameters parsed once; the PSD callback reads them. */
enum { PSD_WHITE, PSD_KANAI_TAJIMI, PSD_CLOUGH_PENZIEN, PSD_ISO8608, PSD_FILE };
typedef struct cli_psd {
    int kind;
    double S0, wg, zg, wf, zf;
    double gd, speed;     /* ISO 8608: G_d(n0) in m^3, vehicle speed in m/s */
    fd_forcing *spectrum; /* file: S(w) as a table, interpolated linearly */
} cli_psd;

/* "CLASS,V": a class letter A..H or a number G_d(n0) > 0, then V > 0. */
static int parse_iso8608(const char *spec, cli_psd *p)
{
    char tail;
    if (((spec[0] >= 'A' && spec[0] <= 'H') || (spec[0] >= 'a' && spec[0] <= 'h')) &&
        spec[1] == ',') {
        p->gd = fd_iso8608_class_gd(spec[0]);
        if (sscanf(spec + 2, "%lf%c", &p->speed, &tail) != 1)
            return 0;
    } else if (sscanf(spec, "%lf,%lf%c", &p->gd, &p->speed, &tail) != 2) {
        return 0;
    }
    return isfinite(p->gd) && isfinite(p->speed) && p->gd > 0.0 && p->speed > 0.0;
}

static int parse_psd(const char *spec, cli_psd *p)
{
    char tail;
    if (strcmp(spec, "white") == 0) {
        p->kind = PSD_WHITE;
        return 1;
    }
    if (strncmp(spec, "iso8608:", 8) == 0) {
        p->kind = PSD_ISO8608;
        return parse_iso8608(spec + 8, p);
    }
    if (strncmp(spec, "file:", 5) == 0) {
        p->kind = PSD_FILE;
        return spec[5] != '\0';
    }
    if (strncmp(spec, "kanai-tajimi:", 13) == 0) {
        p->kind = PSD_KANAI_TAJIMI;
        return sscanf(spec + 13, "%lf,%lf%c", &p->wg, &p->zg, &tail) == 2 && isfinite(p->wg) &&
               isfinite(p->zg) && p->wg > 0.0 && p->zg >= 0.0;
    }
    if (strncmp(spec, "clough-penzien:", 15) == 0) {
        p->kind = PSD_CLOUGH_PENZIEN;
        return sscanf(spec + 15, "%lf,%lf,%lf,%lf%c", &p->wg, &p->zg, &p->wf, &p->zf, &tail) ==
                   4 &&
               isfinite(p->wg) && isfinite(p->zg) && isfinite(p->wf) && isfinite(p->zf) &&
               p->wg > 0.0 && p->zg >= 0.0 && p->wf > 0.0 && p->zf >= 0.0;
    }
    return 0;
}

static double psd_value(double w, void *user)
{
    const cli_psd *p = user;
    const double level = 2.0 * p->S0; /* one-sided */
    switch (p->kind) {
    case PSD_KANAI_TAJIMI:
        return fd_psd_kanai_tajimi(w, level, p->wg, p->zg);
    case PSD_CLOUGH_PENZIEN:
        return fd_psd_clough_penzien(w, level, p->wg, p->zg, p->wf, p->zf);
    case PSD_FILE: {
        double S = NAN;
        fd_forcing_eval(p->spectrum, w, &S);
        return S;
    }
    default:
        return fd_psd_iso8608(w, p->gd, p->speed, 2); /* acceleration under the wheel */
    }
}

/* --envelope: 0 none, 1 Shinozuka-Sato (b1, b2), 2 trapezoid (t1, t2, t3). */
typedef struct cli_envelope {
    int kind;
    double prm[3];
} cli_envelope;

static int parse_envelope(const char *spec, cli_envelope *e)
{
    char tail;
    if (strcmp(spec, "none") == 0) {
        e->kind = 0;
        return 1;
    }
    if (strncmp(spec, "shinozuka-sato:", 15) == 0) {
        e->kind = 1;
        return sscanf(spec + 15, "%lf,%lf%c", &e->prm[0], &e->prm[1], &tail) == 2 &&
               isfinite(e->prm[0]) && isfinite(e->prm[1]) && e->prm[0] > 0.0 &&
               e->prm[1] > e->prm[0];
    }
    if (strncmp(spec, "trapezoid:", 10) == 0) {
        e->kind = 2;
        return sscanf(spec + 10, "%lf,%lf,%lf%c", &e->prm[0], &e->prm[1], &e->prm[2], &tail) ==
                   3 &&
               isfinite(e->prm[0]) && isfinite(e->prm[1]) && isfinite(e->prm[2]) &&
               e->prm[0] >= 0.0 && e->prm[1] >= e->prm[0] && e->prm[2] > e->prm[1];
    }
    return 0;
}

/* Wrap *forcing in the envelope, if any (the handle copies the load). */
static fd_status apply_envelope(const cli_envelope *e, fd_forcing **forcing)
{
    if (e->kind == 0)
        return FD_OK;
    fd_forcing *modulated = NULL;
    const fd_status st =
        e->kind == 1
            ? fd_forcing_create_shinozuka_sato(&modulated, *forcing, e->prm[0], e->prm[1], NULL)
            : fd_forcing_create_trapezoid(&modulated, *forcing, e->prm[0], e->prm[1], e->prm[2],
                                          NULL);
    fd_forcing_free(forcing);
    *forcing = modulated;
    return st;
}

static fd_status cli_build_load(const cli_run *run, fd_forcing *spectrum, fd_forcing **forcing)
{
    cli_psd psd = {PSD_WHITE, run->S0, 0, 0, 0, 0, 0, 0, spectrum};
    if (strcmp(run->forcing, "spectral") == 0 && parse_psd(run->psd, &psd) &&
        psd.kind != PSD_WHITE)
        return fd_forcing_create_spectral_psd(forcing, psd_value, &psd, run->dw, run->M,
                                              run->seed, 0, NULL);
    if (strcmp(run->forcing, "spectral") == 0)
        return fd_forcing_create_spectral(forcing, run->S0, run->dw, run->M, run->seed, 0, NULL);
    if (strcmp(run->forcing, "white") == 0)
        return fd_forcing_create_white(forcing, run->S0, run->dt, run->seed, 0, NULL);
    return fd_forcing_create_harmonic(forcing, run->amp, run->omega, NULL);
}

int cli_build(const char *cmd, const cli_run *run, fd_duffing **model, fd_forcing **forcing)
{
    /* Values first, each naming its option; then the objects. */
    if (!(run->alpha > 0.0 && run->alpha < 1.0))
        return cli_usage_error(cmd, "alpha", "must be in (0, 1), got %g", run->alpha);
    if (run->c < 0.0)
        return cli_usage_error(cmd, "c", "must be >= 0, got %g", run->c);
    if (run->omega0 < 0.0)
        return cli_usage_error(cmd, "omega0", "must be >= 0, got %g", run->omega0);
    if (strcmp(run->method, "maxwell") != 0 && strcmp(run->method, "gl") != 0)
        return cli_usage_error(cmd, "method", "unknown method '%s' (maxwell | gl)", run->method);
    if (!(run->dt > 0.0))
        return cli_usage_error(cmd, "dt", "must be > 0, got %g", run->dt);
    if (run->t_end < 0.0)
        return cli_usage_error(cmd, "t-end", "must be >= 0, got %g", run->t_end);
    if (run->every < 1)
        return cli_usage_error(cmd, "every", "must be >= 1");
    if (!(run->bound > 0.0))
        return cli_usage_error(cmd, "bound", "must be > 0, got %g", run->bound);
    if (run->omega < 0.0)
        return cli_usage_error(cmd, "omega", "must be >= 0, got %g", run->omega);
    if (!(run->S0 > 0.0))
        return cli_usage_error(cmd, "S0", "must be > 0, got %g", run->S0);
    if (!(run->dw > 0.0))
        return cli_usage_error(cmd, "dw", "must be > 0, got %g", run->dw);
    if (run->M < 1)
        return cli_usage_error(cmd, "M", "must be >= 1");
    const int is_gl = strcmp(run->method, "gl") == 0;
    if (run->newton > 0 && !is_gl)
        return cli_usage_error(cmd, "newton", "applies to --method gl only");
    if (run->newton > 1000)
        return cli_usage_error(cmd, "newton", "at most 1000 iterations, got %zu", run->newton);
    const double steps = run->t_end / run->dt;
    if (!(steps <= CLI_MAX_STEPS))
        return cli_usage_error(cmd, "t-end", "%g / dt = %.3g steps exceeds the limit of %.0e",
                               run->t_end, steps, CLI_MAX_STEPS);
    if (is_gl && steps > CLI_MAX_GL_STEPS)
        return cli_usage_error(cmd, "t-end",
                               "%.3g GL steps exceed the limit of %.0e (GL needs O(N) memory "
                               "and O(N^2) work; use --method maxwell)",
                               steps, CLI_MAX_GL_STEPS);
    const int from_file = strncmp(run->forcing, "file:", 5) == 0;
    if (strcmp(run->forcing, "harmonic") != 0 && strcmp(run->forcing, "spectral") != 0 &&
        strcmp(run->forcing, "white") != 0 && !from_file)
        return cli_usage_error(cmd, "forcing",
                               "unknown forcing '%s' (harmonic | spectral | white | file:PATH)",
                               run->forcing);
    if (from_file && run->forcing[5] == '\0')
        return cli_usage_error(cmd, "forcing", "file: needs a path");
    if (!(run->scale != 0.0))
        return cli_usage_error(cmd, "scale", "must not be 0");
    cli_psd psd_check;
    if (!parse_psd(run->psd, &psd_check))
        return cli_usage_error(cmd, "psd",
                               "'%s': expected white, kanai-tajimi:WG,ZG, "
                               "clough-penzien:WG,ZG,WF,ZF (WG, WF > 0; ZG, ZF >= 0), "
                               "iso8608:CLASS,V (CLASS A..H or G_d(n0) > 0; V > 0) or "
                               "file:PATH",
                               run->psd);
    if (psd_check.kind != PSD_WHITE && strcmp(run->forcing, "spectral") != 0)
        return cli_usage_error(cmd, "psd", "applies to --forcing spectral only");
    cli_run defaults;
    cli_run_defaults(&defaults);
    if (psd_check.kind == PSD_ISO8608 && run->S0 != defaults.S0)
        return cli_usage_error(cmd, "S0", "does not apply to --psd iso8608 (the road class "
                                          "sets the level)");
    if (psd_check.kind == PSD_FILE && run->S0 != defaults.S0)
        return cli_usage_error(cmd, "S0", "does not apply to --psd file: (the file sets the "
                                          "level)");
    cli_envelope envelope;
    if (!parse_envelope(run->envelope, &envelope))
        return cli_usage_error(cmd, "envelope",
                               "'%s': expected none, shinozuka-sato:B1,B2 (0 < B1 < B2) or "
                               "trapezoid:T1,T2,T3 (0 <= T1 <= T2 < T3)",
                               run->envelope);
    if ((run->base || run->scale != 1.0) && !from_file)
        return cli_usage_error(cmd, run->base ? "base" : "scale", "applies to --forcing file:PATH only");
    if (strcmp(run->forcing, "spectral") == 0 && run->M > CLI_MAX_HARMONICS)
        return cli_usage_error(cmd, "M", "at most %d harmonics, got %zu", CLI_MAX_HARMONICS,
                               run->M);

    /* A file is read before anything else is built: its errors are the
     * user's to fix and name --forcing with a line number. */
    fd_forcing *record = NULL, *spectrum = NULL;
    if (from_file) {
        int rc_file = cli_load_table(cmd, run->forcing + 5, run->scale, run->base, run->t_end,
                                     &record);
        if (rc_file != CLI_EXIT_OK)
            return rc_file;
    }
    if (psd_check.kind == PSD_FILE) {
        int rc_file = cli_load_psd(cmd, run->psd + 5, run->dw, (double)run->M * run->dw,
                                   &spectrum);
        if (rc_file != CLI_EXIT_OK)
            return rc_file;
    }
    fd_frac *op = NULL;
    int rc = build_operator(cmd, run, &op);
    if (rc != CLI_EXIT_OK) {
        fd_forcing_free(&record);
        fd_forcing_free(&spectrum);
        return rc;
    }
    /* The paper grid is the paper's method, RK4: refuse a dt it cannot take.
     * Other banks are stepped by ETD-RK4 where RK4 would be unstable. */
    if (!is_gl && strcmp(run->grid, "paper") == 0 && run->dt > rk4_dt_limit(op)) {
        rc = cli_usage_error(cmd, "dt",
                             "%g is beyond RK4's stability limit %.3g for this grid "
                             "(fastest Maxwell state); use a smaller --dt or another --grid",
                             run->dt, rk4_dt_limit(op));
        fd_frac_free(&op);
        fd_forcing_free(&record);
        fd_forcing_free(&spectrum);
        return rc;
    }
    fd_status st = fd_duffing_create(model, run->c, run->omega0, run->eps, op, NULL);
    fd_frac_free(&op);
    if (st == FD_OK)
        st = fd_duffing_set_initial(*model, run->x0, run->v0);
    if (st == FD_OK && record) {
        *forcing = record;
        record = NULL;
    } else if (st == FD_OK) {
        st = cli_build_load(run, spectrum, forcing);
    }
    fd_forcing_free(&spectrum); /* the load has sampled it */
    if (st == FD_OK)
        st = apply_envelope(&envelope, forcing);
    if (st != FD_OK) {
        fd_forcing_free(&record);
        fd_duffing_free(model);
        fprintf(stderr, "fracdamp %s: %s\n", cmd, fd_status_string(st));
        return CLI_EXIT_RUNTIME;
    }
    return CLI_EXIT_OK;
}
