/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 4: a Monte Carlo ensemble and the exact linear variance.
 *
 * The linear oscillator (eps = 0) x'' + c D^a x + x = w(t) under white noise
 * of spectral density S0, sampled by the spectral representation of the
 * seed paper (eq. 29), has the stationary variance
 *     sigma_x^2 = sum_k 2 S0 dw |H(w_k)|^2,   H(w) = 1 / (1 - w^2 + c (iw)^a).
 * We run 16 samples with both methods and compare.
 *
 * A useful property of eq. (29): the load repeats with period T = 2 pi / dw,
 * and over exactly one period the random-phase cross terms of x^2 average to
 * zero for every sample. With the stationary window [t_stat, t_stat + T] the
 * pooled variance is therefore exact up to the method's own error: what is
 * printed below measures the methods, not the luck of the draw.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define PI 3.14159265358979323846
#define ALPHA 0.3
#define S0 (1.0 / (2.0 * PI))
#define DW 0.2
#define M 50
#define DT 0.005
#define T_STAT 30.0

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "ensemble_variance: %s: %s\n", what, fd_status_string(st));
        exit(1);
    }
}

static double exact_variance(void)
{
    double var = 0.0;
    for (int k = 1; k <= M; ++k) {
        const double w = k * DW, m = pow(w, ALPHA);
        const double re = 1.0 - w * w + m * cos(ALPHA * PI / 2), im = m * sin(ALPHA * PI / 2);
        var += 2.0 * S0 * DW / (re * re + im * im);
    }
    return var;
}

/* Stationary variance of x from an ensemble of `model` under `load`. */
static double ensemble_variance(const fd_duffing *model, const fd_forcing *load)
{
    fd_ensemble *ens = NULL;
    check(fd_ensemble_create(&ens, model, load, DT, T_STAT + 2.0 * PI / DW, NULL), "ensemble");
    check(fd_ensemble_set_samples(ens, 16), "samples");
    check(fd_ensemble_set_window(ens, T_STAT), "window");
    /* Threads default to all cores; the result is the same bits on any count. */
    check(fd_ensemble_run(ens), "run");
    double var_x = 0.0;
    check(fd_ensemble_stationary(ens, NULL, &var_x, NULL, NULL), "statistics");
    fd_ensemble_free(&ens);
    return var_x;
}

int main(void)
{
    /* Sample i of the ensemble is this load reseeded to (seed, i). */
    fd_forcing *load = NULL;
    check(fd_forcing_create_spectral(&load, S0, DW, M, 0, 0, NULL), "load");

    fd_frac *gl = NULL, *bank = NULL;
    check(fd_frac_create_gl(&gl, ALPHA, NULL), "GL operator");
    /* y_max = 22: y_max^2 dt = 2.4 keeps RK4 stable. */
    check(fd_frac_create_maxwell_log(&bank, ALPHA, 48, 1e-4, 22.0, NULL), "Maxwell bank");
    fd_duffing *gl_model = NULL, *bank_model = NULL;
    check(fd_duffing_create(&gl_model, 1.0, 1.0, 0.0, gl, NULL), "GL model");
    check(fd_duffing_create(&bank_model, 1.0, 1.0, 0.0, bank, NULL), "Maxwell model");

    const double exact = exact_variance();
    const double v_gl = ensemble_variance(gl_model, load);
    const double v_bank = ensemble_variance(bank_model, load);
    printf("# stationary variance of x, a = %.1f, 16 samples, window of one period\n", ALPHA);
    printf("%-22s %.6f\n", "exact", exact);
    printf("%-22s %.6f  (%+.2e)\n", "GL-Newmark", v_gl, v_gl / exact - 1.0);
    printf("%-22s %.6f  (%+.2e)\n", "Maxwell, 48 states", v_bank, v_bank / exact - 1.0);

    fd_duffing_free(&gl_model);
    fd_duffing_free(&bank_model);
    fd_frac_free(&gl);
    fd_frac_free(&bank);
    fd_forcing_free(&load);
    return 0;
}
