/* SPDX-License-Identifier: MIT */
/* A quarter car on an ISO 8608 class C road at 20 m/s, with a fractional
 * (viscoelastic) suspension damper: the RMS suspension travel and tyre load
 * from one simulated sample, beside the exact values from the frequency
 * response.
 *
 * What it shows: a displacement input through a spring. The tyre pushes
 * the wheel with k_t (r - x_u) for the road height r(t): the spring k_t to
 * the ground, and a load p = k_t on the wheel with w = r, a spectral load
 * whose PSD is the road *height* under the wheel, fd_psd_iso8608(...,
 * derivative = 0). An observed quantity reports the suspension travel; the
 * tyre load needs r itself, read from the same load with fd_forcing_eval.
 * Over exactly one period T = 2 pi / dw of the spectral load the mean
 * square of a linear response equals its exact variance for any draw of
 * the phases, so one sample checks the method, not the luck. */
#include <math.h>
#include <stdio.h>

#include <fracdamp/fracdamp.h>

#define PI 3.14159265358979323846
#define CHECK(call)                                                                   \
    do {                                                                              \
        fd_status st_ = (call);                                                       \
        if (st_ != FD_OK) {                                                           \
            fprintf(stderr, "%s failed: %s\n", #call, fd_status_string(st_));         \
            return 1;                                                                 \
        }                                                                             \
    } while (0)

/* A quarter car: body 400 kg, wheel 40 kg, suspension spring 20 kN/m and
 * damper 3000 N s^0.6 / m (a = 0.6), tyre 200 kN/m. */
#define M_BODY 400.0
#define M_WHEEL 40.0
#define K_SUSP 20000.0
#define C_SUSP 3000.0
#define ALPHA 0.6
#define K_TYRE 200000.0

typedef struct road {
    double gd, speed;
} road;

/* One-sided PSD of the road height under the wheel, in m^2 / (rad/s). */
static double road_height(double w, void *user)
{
    const road *r = user;
    return fd_psd_iso8608(w, r->gd, r->speed, 0);
}

/* Mean squares over [t_from, t_end): travel, and the tyre deflection
 * x_wheel - r(t) (r from the load itself). */
typedef struct stats {
    fd_forcing *road_height;
    double t_from;
    double travel2, tyre2;
    size_t n;
} stats;

static int accumulate(double t, const double *x, const double *v, const double *obs, void *user)
{
    (void)v;
    stats *s = user;
    if (t < s->t_from)
        return 0;
    double r = 0.0;
    fd_forcing_eval(s->road_height, t, &r);
    s->travel2 += obs[0] * obs[0];
    s->tyre2 += (x[1] - r) * (x[1] - r);
    ++s->n;
    return 0;
}

int main(void)
{
    const road class_c = {fd_iso8608_class_gd('C'), 20.0};
    /* One period T = 64 s after 20 s of settling, sampled every 4 ms (16000
     * points, no endpoint twice: the grid sum cancels the cross terms too);
     * harmonics w_k = k dw, dw = 2 pi / T, up to 2000 dw = 196 rad/s (the
     * wheel hop is at ~70 rad/s); dt = 1 ms, 0.2 rad per step at the top. */
    const double T = 64.0, dw = 2.0 * PI / T, t_from = 20.0, dt = 0.001;
    const size_t M = 2000;
    fd_frac *damper = NULL;
    CHECK(fd_frac_create_maxwell_compact(&damper, ALPHA, dt, t_from + T, 1e-6, NULL));
    fd_system *car = NULL;
    CHECK(fd_system_create(&car, 2, NULL)); /* 0: body, 1: wheel */
    CHECK(fd_system_set_mass(car, 0, M_BODY));
    CHECK(fd_system_set_mass(car, 1, M_WHEEL));
    CHECK(fd_system_add_spring(car, 0, 1, K_SUSP, 0.0));
    CHECK(fd_system_add_springpot(car, 0, 1, C_SUSP, damper));
    CHECK(fd_system_add_spring(car, 1, FD_GROUND, K_TYRE, 0.0));
    CHECK(fd_system_add_load(car, 1, K_TYRE)); /* f_wheel = k_t r(t) */
    CHECK(fd_system_add_observed(car, 0, 1));  /* suspension travel */

    /* Exact: var = sum_k S(w_k) dw |Y(w_k)|^2, Y the response to r = e^(iwt). */
    double travel_exact = 0.0, tyre_exact = 0.0;
    for (size_t k = 1; k <= M; ++k) {
        const double w = (double)k * dw, weight = road_height(w, (void *)&class_c) * dw;
        double re[2], im[2];
        CHECK(fd_system_response(car, w, 1, 2, re, im));
        travel_exact += weight * ((re[0] - re[1]) * (re[0] - re[1]) +
                                  (im[0] - im[1]) * (im[0] - im[1]));
        tyre_exact += weight * ((re[1] - 1.0) * (re[1] - 1.0) + im[1] * im[1]);
    }

    fd_forcing *height = NULL;
    CHECK(fd_forcing_create_spectral_psd(&height, road_height, (void *)&class_c, dw, M, 1, 0,
                                         NULL));
    fd_driver *driver = NULL;
    CHECK(fd_driver_create_system(&driver, car, dt, NULL));
    stats s = {height, t_from, 0.0, 0.0, 0};
    CHECK(fd_driver_set_system_output(driver, 4, accumulate, &s));
    CHECK(fd_driver_run(driver, height, t_from + T - 4.0 * dt)); /* one period of samples */

    const double travel = sqrt(s.travel2 / (double)s.n);
    const double tyre = K_TYRE * sqrt(s.tyre2 / (double)s.n);
    printf("Quarter car, ISO 8608 class C road at 20 m/s, fractional damper a = %.1f:\n", ALPHA);
    printf("  RMS suspension travel: %.3f mm (exact %.3f mm)\n", 1e3 * travel,
           1e3 * sqrt(travel_exact));
    printf("  RMS tyre load:         %.1f N (exact %.1f N), %.1f %% of the static %.0f N\n", tyre,
           K_TYRE * sqrt(tyre_exact), 100.0 * tyre / ((M_BODY + M_WHEEL) * 9.81),
           (M_BODY + M_WHEEL) * 9.81);
    const double err = fmax(fabs(travel / sqrt(travel_exact) - 1.0),
                            fabs(tyre / (K_TYRE * sqrt(tyre_exact)) - 1.0));
    printf("  simulated within 1e-3 of exact: %s\n", err < 1e-3 ? "yes" : "no");
    fd_driver_free(&driver);
    fd_forcing_free(&height);
    fd_system_free(&car);
    fd_frac_free(&damper);
    return err < 1e-3 ? 0 : 1;
}
