/* SPDX-License-Identifier: MIT */
/* fracdamp bench: the cost of one sample with each method, of the noise
 * alone, and of ensembles, against this core's FMA peak. Prints figures; it
 * is not a test (timings on a shared machine are noisy, hence medians). */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BENCH_X86 1
#endif

#include "bench.h"
#include "cli.h"
#include "output.h"

#define CMD "bench"

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- The core's FMA peak: independent FMA chains, widest vectors ---- */

#define PEAK_ITERS 10000000L /* per run: 12 x 1e7 vector FMAs, ~20 ms */
#define PEAK_CHAINS 12 /* > latency x throughput (4 x 2): the pipes stay full */

#ifdef BENCH_X86
__attribute__((target("avx512f"))) static double peak_avx512(long iters)
{
    __m512d acc[PEAK_CHAINS];
    for (int c = 0; c < PEAK_CHAINS; ++c)
        acc[c] = _mm512_set1_pd(1.0 + 1e-3 * c);
    const __m512d a = _mm512_set1_pd(0.999999), b = _mm512_set1_pd(1e-7);
    for (long i = 0; i < iters; ++i)
        for (int c = 0; c < PEAK_CHAINS; ++c)
            acc[c] = _mm512_fmadd_pd(acc[c], a, b);
    double sum = 0.0, lanes[8];
    for (int c = 0; c < PEAK_CHAINS; ++c) {
        _mm512_storeu_pd(lanes, acc[c]);
        for (int l = 0; l < 8; ++l)
            sum += lanes[l];
    }
    return sum;
}

__attribute__((target("avx2,fma"))) static double peak_avx2(long iters)
{
    __m256d acc[PEAK_CHAINS];
    for (int c = 0; c < PEAK_CHAINS; ++c)
        acc[c] = _mm256_set1_pd(1.0 + 1e-3 * c);
    const __m256d a = _mm256_set1_pd(0.999999), b = _mm256_set1_pd(1e-7);
    for (long i = 0; i < iters; ++i)
        for (int c = 0; c < PEAK_CHAINS; ++c)
            acc[c] = _mm256_fmadd_pd(acc[c], a, b);
    double sum = 0.0, lanes[4];
    for (int c = 0; c < PEAK_CHAINS; ++c) {
        _mm256_storeu_pd(lanes, acc[c]);
        for (int l = 0; l < 4; ++l)
            sum += lanes[l];
    }
    return sum;
}
#endif

/* GFLOP/s of the best of 5 runs (an FMA is 2 flops; a shared machine only
 * ever makes a run slower); *isa names the path. */
static double fma_peak(const char **isa)
{
    double best = 0.0;
    *isa = "none (not x86-64: peak not measured)";
#ifdef BENCH_X86
    __builtin_cpu_init();
    const int has512 = __builtin_cpu_supports("avx512f");
    const int has256 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    if (!has512 && !has256)
        return 0.0;
    *isa = has512 ? "AVX-512 FMA" : "AVX2 FMA";
    const double lanes = has512 ? 8.0 : 4.0;
    volatile double sink = 0.0;
    for (int r = 0; r < 5; ++r) {
        const double t0 = bench_now();
        sink += has512 ? peak_avx512(PEAK_ITERS) : peak_avx2(PEAK_ITERS);
        const double dt = bench_now() - t0;
        const double flops = 2.0 * lanes * PEAK_CHAINS * (double)PEAK_ITERS;
        if (flops / dt > best)
            best = flops / dt;
    }
    (void)sink;
#endif
    return best * 1e-9;
}

/* ---- One sample ---- */

fd_status bench_make_model(const bench_opts *o, double alpha, int kind, double t_end,
                           fd_duffing **model)
{
    fd_frac *op = NULL;
    fd_status st = kind == BENCH_GL ? fd_frac_create_gl(&op, alpha, NULL)
                   : kind == BENCH_COMPACT
                       ? fd_frac_create_maxwell_compact(&op, alpha, o->dt, t_end, 1e-6, NULL)
                   : kind == BENCH_SPLIT
                       ? fd_frac_create_maxwell_split(&op, alpha, o->dt, t_end, 1e-6, NULL)
                       : fd_frac_create_maxwell_grid(&op, alpha, FD_FRAC_GRID_PAPER, NULL);
    if (st == FD_OK)
        st = fd_duffing_create(model, 1.0, 1.0, alpha < 0.5 ? 2.0 : 4.0, op, NULL);
    fd_frac_free(&op);
    return st;
}

fd_status bench_make_noise(const bench_opts *o, fd_forcing **noise)
{
    return fd_forcing_create_spectral(noise, 1.0 / (2.0 * 3.14159265358979323846), o->dw, o->M,
                                      1, 0, NULL);
}

/* Median wall time of `reps` samples of t_end seconds (sample i: seed 1, i). */
fd_status bench_time_sample(const bench_opts *o, int kind, double t_end, size_t reps,
                            double *seconds)
{
    fd_duffing *model = NULL;
    fd_forcing *noise = NULL;
    fd_driver *drv = NULL;
    double times[BENCH_MAX_REPS];
    fd_status st = bench_make_model(o, 0.3, kind, t_end, &model);
    if (st == FD_OK)
        st = bench_make_noise(o, &noise);
    if (st == FD_OK)
        st = fd_driver_create(&drv, model, o->dt, NULL);
    for (size_t r = 0; r < reps && st == FD_OK; ++r) {
        st = fd_forcing_reseed(noise, 1, r);
        const double t0 = bench_now();
        if (st == FD_OK)
            st = fd_driver_run(drv, noise, t_end);
        times[r] = bench_now() - t0;
    }
    if (st == FD_OK)
        *seconds = bench_median(times, reps);
    fd_driver_free(&drv);
    fd_forcing_free(&noise);
    fd_duffing_free(&model);
    return st;
}

/* An n-storey shear frame on a moving base: unit masses, storey springs
 * 100 (1 - 0.5 (i / n)) and a compact bank (a = 0.3, 1e-6) per storey,
 * under the paper's noise as ground acceleration. Median seconds of `reps`
 * samples of t_end, and its state count. */
static fd_status time_structure(const bench_opts *o, size_t n, size_t reps, double *seconds,
                                size_t *states)
{
    fd_system *sys = NULL;
    fd_frac *op = NULL;
    fd_forcing *noise = NULL;
    fd_driver *drv = NULL;
    double times[BENCH_MAX_REPS];
    fd_status st = fd_frac_create_maxwell_split(&op, 0.3, o->dt, o->t_end, 1e-6, NULL);
    if (st == FD_OK)
        st = fd_system_create(&sys, n, NULL);
    for (size_t i = 0; i < n && st == FD_OK; ++i) {
        const size_t below = i == 0 ? FD_GROUND : i - 1;
        st = fd_system_add_spring(sys, i, below, 100.0 * (1.0 - 0.5 * (double)i / (double)n),
                                  0.0);
        if (st == FD_OK)
            st = fd_system_add_springpot(sys, i, below, 1.0, op);
    }
    if (st == FD_OK)
        st = fd_system_add_base(sys);
    if (st == FD_OK)
        st = fd_system_state_size(sys, states);
    if (st == FD_OK)
        st = bench_make_noise(o, &noise);
    if (st == FD_OK)
        st = fd_driver_create_system(&drv, sys, o->dt, NULL);
    for (size_t r = 0; r < reps && st == FD_OK; ++r) {
        st = fd_forcing_reseed(noise, 1, r);
        const double t0 = bench_now();
        if (st == FD_OK)
            st = fd_driver_run(drv, noise, o->t_end);
        times[r] = bench_now() - t0;
    }
    if (st == FD_OK)
        *seconds = bench_median(times, reps);
    fd_driver_free(&drv);
    fd_forcing_free(&noise);
    fd_system_free(&sys);
    fd_frac_free(&op);
    return st;
}

/* The noise alone: the values RK4 reads, on the half-step grid. */
static fd_status time_noise(const bench_opts *o, size_t reps, double *seconds)
{
    const size_t n = 2 * (size_t)llround(o->t_end / o->dt) + 1, chunk = 4096;
    double *buf = malloc(chunk * sizeof *buf);
    fd_forcing *noise = NULL;
    double times[BENCH_MAX_REPS];
    fd_status st = buf ? bench_make_noise(o, &noise) : FD_ENOMEM;
    for (size_t r = 0; r < reps && st == FD_OK; ++r) {
        st = fd_forcing_reseed(noise, 1, r);
        const double t0 = bench_now();
        for (size_t first = 0; first < n && st == FD_OK; first += chunk) {
            const size_t len = n - first < chunk ? n - first : chunk;
            st = fd_forcing_values(noise, 0.5 * o->dt, first, len, buf);
        }
        times[r] = bench_now() - t0;
    }
    if (st == FD_OK)
        *seconds = bench_median(times, reps);
    fd_forcing_free(&noise);
    free(buf);
    return st;
}

/* The paper's set 1 by statistical linearisation over its load's M
 * harmonics: median library time of reps calculations, the iterations. */
static fd_status time_moments(const bench_opts *o, size_t reps, double *seconds,
                              unsigned *iterations)
{
    fd_frac *op = NULL;
    fd_duffing *model = NULL;
    fd_forcing *noise = NULL;
    double times[BENCH_MAX_REPS];
    fd_status st = fd_frac_create_gl(&op, 0.3, NULL);
    if (st == FD_OK)
        st = fd_duffing_create(&model, 1.0, 1.0, 2.0, op, NULL);
    if (st == FD_OK)
        st = bench_make_noise(o, &noise);
    for (size_t r = 0; r < reps && st == FD_OK; ++r) {
        fd_moments *mo = NULL;
        const double t0 = bench_now();
        st = fd_moments_create_duffing(&mo, model, NULL);
        if (st == FD_OK)
            st = fd_moments_set_linearization(mo, 1e-10, 200);
        if (st == FD_OK)
            st = fd_moments_stationary_spectral(mo, noise);
        times[r] = bench_now() - t0;
        if (st == FD_OK)
            st = fd_moments_linearization_info(mo, iterations, NULL);
        fd_moments_free(&mo);
    }
    if (st == FD_OK)
        *seconds = bench_median(times, reps);
    fd_forcing_free(&noise);
    fd_duffing_free(&model);
    fd_frac_free(&op);
    return st;
}

/* Median wall time of `fracdamp moments --linearize` as a whole process
 * (this program, its output discarded); < 0 if it cannot be run. */
static double time_moments_process(size_t reps)
{
    double times[BENCH_MAX_REPS];
    char self[] = "/proc/self/exe", a1[] = "moments", a2[] = "--linearize";
    char *argv[] = {self, a1, a2, NULL};
    extern char **environ;
    for (size_t r = 0; r < reps; ++r) {
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
        pid_t pid;
        const double t0 = bench_now();
        const int rc = posix_spawn(&pid, self, &fa, NULL, argv, environ);
        posix_spawn_file_actions_destroy(&fa);
        int status = 0;
        if (rc != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
            WEXITSTATUS(status) != 0)
            return -1.0;
        times[r] = bench_now() - t0;
    }
    return bench_median(times, reps);
}

static void bench_help(FILE *to)
{
    fprintf(to,
            "usage: fracdamp bench [options]\n"
            "Time one sample of the paper's oscillator (a = 0.3, e0 = 2) under its spectral\n"
            "noise with the Maxwell bank on the paper grid (RK4) and with GL-Newmark, the\n"
            "noise alone, GL-Newmark at 1, 2 and 4 times t_end, n-storey structures\n"
            "(n = 1, 2, 10, 50), and ensembles of each method on 1 and 2 threads; print\n"
            "ns per step, samples per second per core and GFLOP/s against this core's FMA\n"
            "peak (a synthetic FMA loop). Medians of --reps runs.\n"
            "Options:\n"
            "  --reps N      repetitions per figure, 1 .. %d (default 5)\n"
            "  --t-end T     sample length (default 200)\n"
            "  --dt H        time step (default 0.002)\n"
            "  --M N         harmonics (default 500; --dw 0.05)\n"
            "  --dw W        frequency step (default 0.05)\n"
            "  --samples N   ensemble samples (default 512: the 8-sample pilot and the\n"
            "                set-up amortised, as in a long run; GL: a quarter)\n"
            "  --no-gl       skip GL-Newmark (seconds per sample)\n"
            "FRACDAMP_KERNEL=reference|generic|avx2 in the environment selects another\n"
            "kernel than this CPU's best (reference: the textbook algorithms).\n",
            BENCH_MAX_REPS);
}

int cli_bench(int argc, char **argv)
{
    bench_opts o = {5, 512, 200.0, 0.002, 0.05, 500, 0};
    const cli_option opts[] = {
        CLI_OPTION("reps", CLI_COUNT, &o.reps, ""),
        CLI_OPTION("t-end", CLI_DOUBLE, &o.t_end, ""),
        CLI_OPTION("dt", CLI_DOUBLE, &o.dt, ""),
        CLI_OPTION("M", CLI_COUNT, &o.M, ""),
        CLI_OPTION("dw", CLI_DOUBLE, &o.dw, ""),
        CLI_OPTION("samples", CLI_COUNT, &o.ens_samples, ""),
        CLI_OPTION("no-gl", CLI_FLAG, &o.skip_gl, ""),
    };
    if (cli_wants_help(argc, argv, 2, opts, sizeof opts / sizeof opts[0])) {
        bench_help(stdout);
        return CLI_EXIT_OK;
    }
    int rc = cli_parse(CMD, argc, argv, 2, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_EXIT_OK)
        return rc;
    if (o.reps < 1 || o.reps > BENCH_MAX_REPS)
        return cli_usage_error(CMD, "reps", "must be in 1 .. %d", BENCH_MAX_REPS);
    if (!(o.t_end > 0.0) || o.t_end > 1e4)
        return cli_usage_error(CMD, "t-end", "must be in (0, 1e4], got %g", o.t_end);
    if (!(o.dt >= 1e-4) || o.dt > 0.0025)
        return cli_usage_error(CMD, "dt", "must be in [1e-4, 0.0025] (RK4 on the paper grid), "
                                          "got %g", o.dt);
    if (o.t_end / o.dt > 1e7)
        return cli_usage_error(CMD, "t-end", "more than 1e7 steps");
    if (o.M < 1 || o.M > 100000)
        return cli_usage_error(CMD, "M", "must be in 1 .. 100000");
    if (!(o.dw > 0.0) || o.dw * (double)o.M * o.dt > 1.0)
        return cli_usage_error(CMD, "dw", "must be > 0 with M dw dt <= 1");
    if (o.ens_samples < 1 || o.ens_samples > 100000)
        return cli_usage_error(CMD, "samples", "must be in 1 .. 100000");

    const double steps = o.t_end / o.dt;
    size_t states = 0;
    {
        fd_frac *op = NULL;
        if (fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL) == FD_OK)
            fd_frac_states(op, &states);
        fd_frac_free(&op);
    }
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    printf("fracdamp bench: %s, %ld core(s) online, kernel '%s'\n", fd_version_string(), cores,
           fd_kernel_name());
    printf("settings: a = 0.3, e0 = 2, t_end = %g, dt = %g (%.0f steps), M = %zu, dw = %g, "
           "%zu reps (medians)\n",
           o.t_end, o.dt, steps, o.M, o.dw, o.reps);
    /* Nobody would see the figures: stop before spending a minute on them. */
    if (cli_stdout_check(CMD) != CLI_EXIT_OK)
        return CLI_EXIT_RUNTIME;

    const char *isa;
    const double peak = fma_peak(&isa);
    if (peak > 0.0)
        printf("FMA peak, one core (%s loop)   %8.1f GFLOP/s\n", isa, peak);
    else
        printf("FMA peak, one core               not measured: %s\n", isa);

    double t_mw = 0.0, t_noise = 0.0, t_gl = 0.0;
    double t_compact = 0.0, t_split = 0.0;
    size_t compact_states = 0;
    fd_status st = bench_time_sample(&o, BENCH_PAPER, o.t_end, o.reps, &t_mw);
    if (st == FD_OK)
        st = time_noise(&o, o.reps, &t_noise);
    if (st == FD_OK)
        st = bench_time_sample(&o, BENCH_COMPACT, o.t_end, o.reps, &t_compact);
    if (st == FD_OK)
        st = bench_time_sample(&o, BENCH_SPLIT, o.t_end, o.reps, &t_split);
    if (st == FD_OK) {
        fd_frac *op = NULL;
        st = fd_frac_create_maxwell_compact(&op, 0.3, o.dt, o.t_end, 1e-6, NULL);
        if (st == FD_OK)
            st = fd_frac_states(op, &compact_states);
        fd_frac_free(&op);
    }
    if (st != FD_OK) {
        fprintf(stderr, "fracdamp bench: %s\n", cli_status_text(st));
        return CLI_EXIT_RUNTIME;
    }
    /* Flops of the bank kernel (docs/performance.md): 8 FMAs per state and
     * step (4 stage dot products, the 4-term update), i.e. 16 flops. */
    const double bank_flops = 16.0 * (double)states * steps;
    const double gf_mw = bank_flops / (t_mw - t_noise) * 1e-9;
    printf("(a) Maxwell paper grid (%zu states), RK4   %8.1f ms/sample  %7.0f ns/step\n",
           states, 1e3 * t_mw, 1e9 * t_mw / steps);
    printf("    bank kernel (16 flop/state/step)  %8.1f GFLOP/s", gf_mw);
    if (peak > 0.0)
        printf(" = %.0f %% of peak", 100.0 * gf_mw / peak);
    printf(" (time less the noise)\n");
    printf("(c) noise alone (%zu half-step values)  %8.1f ms/sample  = %.0f %% of (a)\n",
           2 * (size_t)llround(steps) + 1, 1e3 * t_noise, 100.0 * t_noise / t_mw);
    char label[64];
    snprintf(label, sizeof label, "compact-tail (%zu states, 1e-6), ETD-RK4", compact_states);
    printf("%-40s%8.1f ms/sample  %7.0f ns/step\n", label, 1e3 * t_compact,
           1e9 * t_compact / steps);
    /* The same states, split: what --grid compact runs. */
    snprintf(label, sizeof label, "compact, split (%zu states, 1e-6)", compact_states);
    printf("%-40s%8.1f ms/sample  %7.0f ns/step  (%.2fx compact-tail)\n", label,
           1e3 * t_split, 1e9 * t_split / steps, t_split / t_compact);
    fflush(stdout);
    if (!o.skip_gl) {
        const size_t gl_reps = o.reps < 3 ? o.reps : 3;
        st = bench_time_sample(&o, BENCH_GL, o.t_end, gl_reps, &t_gl);
        if (st != FD_OK) {
            fprintf(stderr, "fracdamp bench: %s\n", cli_status_text(st));
            return CLI_EXIT_RUNTIME;
        }
        printf("(b) GL-Newmark                          %8.1f ms/sample  %7.0f ns/step\n",
               1e3 * t_gl, 1e9 * t_gl / steps);
        printf("(b)/(a)                                 %8.1f\n", t_gl / t_mw);
        /* The history by fast convolution: O(N log^2 N), where the direct
         * sum would grow 4x per doubling of t_end. */
        double t_long[2] = {0.0, 0.0};
        for (int k = 0; k < 2 && st == FD_OK; ++k)
            st = bench_time_sample(&o, BENCH_GL, ldexp(o.t_end, k + 1), gl_reps, &t_long[k]);
        if (st != FD_OK) {
            fprintf(stderr, "fracdamp bench: %s\n", cli_status_text(st));
            return CLI_EXIT_RUNTIME;
        }
        printf("GL-Newmark at t_end %g / %g / %g s: %.1f / %.1f / %.1f ms per sample "
               "(x%.2f for 4x t_end; the direct sum: x16)\n",
               o.t_end, 2.0 * o.t_end, 4.0 * o.t_end, 1e3 * t_gl, 1e3 * t_long[0],
               1e3 * t_long[1], t_long[1] / t_gl);
    }
    /* Structures: the cost per DOF against the one-DOF compact sample. */
    printf("structures (n storeys, a split compact bank each), ms/sample:");
    double t_ten = 0.0;
    static const size_t storeys[] = {1, 2, 10, 50};
    for (size_t k = 0; k < sizeof storeys / sizeof storeys[0]; ++k) {
        double t_n = 0.0;
        size_t dim = 0;
        st = time_structure(&o, storeys[k], o.reps < 3 ? o.reps : 3, &t_n, &dim);
        if (st != FD_OK) {
            fprintf(stderr, "fracdamp bench: %s\n", cli_status_text(st));
            return CLI_EXIT_RUNTIME;
        }
        if (storeys[k] == 10)
            t_ten = t_n;
        printf("  %zu: %.1f (%zu states)", storeys[k], 1e3 * t_n, dim);
        fflush(stdout);
    }
    printf("\n10 storeys / one-DOF compact sample          %8.1f (10x the states)\n",
           t_ten / t_split);
    if (report_ensembles(&o) != FD_OK)
        return CLI_EXIT_RUNTIME;
    double t_mom = 0.0;
    unsigned iterations = 0;
    st = time_moments(&o, o.reps, &t_mom, &iterations);
    if (st != FD_OK) {
        fprintf(stderr, "fracdamp bench: %s\n", cli_status_text(st));
        return CLI_EXIT_RUNTIME;
    }
    const double t_proc = time_moments_process(o.reps);
    printf("moments, set 1 linearised (%zu harmonics, %u iterations): %.2f ms in the library, "
           "%.1f ms as 'fracdamp moments --linearize'\n",
           o.M, iterations, 1e3 * t_mom, 1e3 * t_proc);
    return CLI_EXIT_OK;
}
