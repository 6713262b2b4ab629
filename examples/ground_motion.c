/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 6: real excitations - a synthetic earthquake and a rough road.
 *
 * Part 1, the earthquake. A one-storey frame with a viscoelastic damper,
 *     x'' + c D^a x + w0^2 x + e0 x^3 = -a_g(t),
 * x the storey drift (m), a_g the ground acceleration (m/s^2). The ground
 * motion is a uniformly modulated Kanai-Tajimi process: stationary filtered
 * white noise (soil frequency wg, damping zg) times the Shinozuka-Sato
 * envelope, which builds up, peaks at t* = 3.6 s and dies away - the
 * classic synthetic accelerogram. We
 *   1. build the load in memory and integrate the frame under it;
 *   2. sample it at 100 Hz, as a recorder would, and integrate again from
 *      that record (fd_forcing_create_table): the difference is what
 *      sampling a record costs;
 *   3. with `ground_motion --record FILE`, also write the record in g, as
 *      a CSV "t,f" that `fracdamp sample --forcing file:FILE --base
 *      --scale 9.81` reads back (examples/excitations.sh does exactly that).
 *
 * Part 2, the road. A motorcycle's suspension in the wheel's relative
 * coordinate z (m): z'' + c D^a z + w0^2 z = -y''(t), y the road height
 * under the wheel. ISO 8608 class C at 20 m/s gives y's PSD, and
 * fd_psd_iso8608(..., 2) its acceleration's. An ensemble of 8 samples over
 * one load period gives the RMS suspension travel, to compare with the
 * exact sum_k S(w_k) dw |H(w_k)|^2.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define G 9.81

/* Part 1: firm soil (Kanai-Tajimi's classic wg, zg) and a 1 Hz frame. */
#define KT_S0 0.02 /* one-sided level, (m/s^2)^2 per rad/s: RMS ~1 m/s^2 */
#define KT_WG 15.6
#define KT_ZG 0.6
#define SS_B1 0.13
#define SS_B2 0.5
#define QUAKE_DW 0.1 /* period 2 pi / dw = 63 s > the 30 s record */
#define QUAKE_M 500  /* band up to 50 rad/s = 8 Hz */
#define QUAKE_T 30.0
#define RECORD_DT 0.01 /* 100 Hz */
#define FRAME_A 0.5
#define FRAME_W0 (2.0 * PI) /* 1 Hz */
#define FRAME_C 0.6         /* equivalent damping ratio at w0: 8.5 % */
#define FRAME_E0 400.0      /* hardening: +2.5 % stiffness at 5 cm drift */
#define DT 0.002

/* Part 2: road class C, 20 m/s, a 1.5 Hz suspension with ~30 % damping. */
#define ROAD_V 20.0
#define ROAD_DW 0.1
#define ROAD_M 600 /* up to 60 rad/s = 9.5 Hz */
#define SUSP_A 0.5
#define SUSP_W0 (2.0 * PI * 1.5)
#define SUSP_C 2.6

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "ground_motion: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

static double kanai_tajimi(double w, void *user)
{
    (void)user;
    return fd_psd_kanai_tajimi(w, KT_S0, KT_WG, KT_ZG);
}

static double road_acceleration(double w, void *user)
{
    (void)user;
    return fd_psd_iso8608(w, fd_iso8608_class_gd('C'), ROAD_V, 2);
}

/* The base-excitation load -a_g: an envelope of -g(t) does it in one step. */
static double minus_shinozuka_sato(double t, void *user)
{
    (void)user;
    return -fd_envelope_shinozuka_sato(t, SS_B1, SS_B2);
}

static int track_peak(double t, double x, double v, void *user)
{
    (void)t;
    (void)v;
    double *peak = user;
    if (fabs(x) > *peak)
        *peak = fabs(x);
    return 0;
}

static double peak_drift(const fd_duffing *frame, fd_forcing *load)
{
    fd_driver *drv = NULL;
    double peak = 0.0;
    check(fd_driver_create(&drv, frame, DT, NULL), "driver");
    check(fd_driver_set_output(drv, 1, track_peak, &peak), "output");
    check(fd_driver_run(drv, load, QUAKE_T), "run");
    fd_driver_free(&drv);
    return peak;
}

static void earthquake(const char *record_path)
{
    fd_forcing *kt = NULL, *ground = NULL;
    check(fd_forcing_create_spectral_psd(&kt, kanai_tajimi, NULL, QUAKE_DW, QUAKE_M, 2026, 0,
                                         NULL),
          "Kanai-Tajimi load");
    check(fd_forcing_create_modulated(&ground, kt, minus_shinozuka_sato, NULL, NULL),
          "modulated load");

    /* The record: -load = a_g at 100 Hz. */
    const size_t n = (size_t)(QUAKE_T / RECORD_DT) + 1;
    double *t = malloc(n * sizeof *t), *ag = malloc(n * sizeof *ag);
    if (!t || !ag)
        exit(1);
    check(fd_forcing_values(ground, RECORD_DT, 0, n, ag), "record");
    double pga = 0.0, t_pga = 0.0;
    for (size_t i = 0; i < n; ++i) {
        t[i] = (double)i * RECORD_DT;
        ag[i] = -ag[i];
        if (fabs(ag[i]) > pga) {
            pga = fabs(ag[i]);
            t_pga = t[i];
        }
    }
    printf("# synthetic ground motion: Kanai-Tajimi (wg %.1f, zg %.1f), Shinozuka-Sato "
           "(%.2f, %.2f)\n",
           KT_WG, KT_ZG, SS_B1, SS_B2);
    printf("peak ground acceleration   %.3f g at t = %.2f s\n", pga / G, t_pga);

    fd_frac *bank = NULL;
    check(fd_frac_create_maxwell_compact(&bank, FRAME_A, DT, QUAKE_T, 1e-6, NULL), "bank");
    fd_duffing *frame = NULL;
    check(fd_duffing_create(&frame, FRAME_C, FRAME_W0, FRAME_E0, bank, NULL), "frame");

    /* The load the frame feels from the record is -a_g, as --base does. */
    double *minus_ag = malloc(n * sizeof *minus_ag);
    if (!minus_ag)
        exit(1);
    for (size_t i = 0; i < n; ++i)
        minus_ag[i] = -ag[i];
    const double direct = peak_drift(frame, ground);
    printf("peak drift, load in memory %.4f m\n", direct);
    const fd_interp interps[2] = {FD_INTERP_LINEAR, FD_INTERP_CUBIC};
    const char *names[2] = {"linear", "cubic"};
    for (int k = 0; k < 2; ++k) {
        fd_forcing *record = NULL;
        check(fd_forcing_create_table(&record, n, t, minus_ag, interps[k], NULL), "table");
        const double peak = peak_drift(frame, record);
        printf("peak drift, 100 Hz record  %.4f m (%-6s interpolation: %+.1e)\n", peak,
               names[k], peak / direct - 1.0);
        fd_forcing_free(&record);
    }

    if (record_path) {
        FILE *out = fopen(record_path, "w");
        if (!out) {
            perror(record_path);
            exit(1);
        }
        fprintf(out, "# synthetic accelerogram (g): examples/ground_motion.c\nt,f\n");
        for (size_t i = 0; i < n; ++i)
            fprintf(out, "%.17g,%.17g\n", t[i], ag[i] / G + 0.0); /* + 0: no "-0" */
        if (fclose(out) != 0) {
            perror(record_path);
            exit(1);
        }
    }
    free(minus_ag);
    free(t);
    free(ag);
    fd_duffing_free(&frame);
    fd_frac_free(&bank);
    fd_forcing_free(&ground);
    fd_forcing_free(&kt);
}

static void road(void)
{
    /* Exact stationary travel of the linear suspension:
     * H(w) = 1 / (w0^2 - w^2 + c (i w)^a). */
    double exact = 0.0;
    for (int k = 1; k <= ROAD_M; ++k) {
        const double w = k * ROAD_DW, m = SUSP_C * pow(w, SUSP_A);
        const double re = SUSP_W0 * SUSP_W0 - w * w + m * cos(SUSP_A * PI / 2);
        const double im = m * sin(SUSP_A * PI / 2);
        exact += road_acceleration(w, NULL) * ROAD_DW / (re * re + im * im);
    }
    const double period = 2.0 * PI / ROAD_DW, t_stat = 20.0;
    fd_frac *bank = NULL;
    check(fd_frac_create_maxwell_compact(&bank, SUSP_A, DT, t_stat + period, 1e-6, NULL), "bank");
    fd_duffing *susp = NULL;
    check(fd_duffing_create(&susp, SUSP_C, SUSP_W0, 0.0, bank, NULL), "suspension");
    fd_forcing *rough = NULL;
    check(fd_forcing_create_spectral_psd(&rough, road_acceleration, NULL, ROAD_DW, ROAD_M, 8608,
                                         0, NULL),
          "road load");
    fd_ensemble *ens = NULL;
    check(fd_ensemble_create(&ens, susp, rough, DT, t_stat + period, NULL), "ensemble");
    check(fd_ensemble_set_samples(ens, 8), "samples");
    check(fd_ensemble_set_every(ens, 5), "every");
    check(fd_ensemble_set_window(ens, t_stat), "window");
    check(fd_ensemble_run(ens), "run");
    double var = 0.0;
    check(fd_ensemble_stationary(ens, NULL, &var, NULL, NULL), "statistics");
    printf("# ISO 8608 class C road at %.0f m/s, 1.5 Hz suspension (a = %.1f)\n", ROAD_V, SUSP_A);
    printf("RMS suspension travel      %.3f mm (exact %.3f mm, %+.1e)\n", 1e3 * sqrt(var),
           1e3 * sqrt(exact), sqrt(var / exact) - 1.0);
    fd_ensemble_free(&ens);
    fd_forcing_free(&rough);
    fd_duffing_free(&susp);
    fd_frac_free(&bank);
}

int main(int argc, char **argv)
{
    const char *record_path = NULL;
    if (argc == 3 && strcmp(argv[1], "--record") == 0) {
        record_path = argv[2];
    } else if (argc != 1) {
        fprintf(stderr, "usage: ground_motion [--record FILE.csv]\n");
        return 2;
    }
    earthquake(record_path);
    road();
    return 0;
}
