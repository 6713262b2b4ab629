/* SPDX-License-Identifier: MIT */
/**
 * @file forcing.h
 * @brief The load f(t) on a model: one seam for every kind of excitation.
 *
 * An fd_forcing is an opaque handle evaluated at any time t. It is built
 * from a user callback or is one of the built-in loads: harmonic, tabulated
 * (a recorded accelerogram), and Gaussian random loads: the spectral
 * representation (seed paper, eq. 29) of white noise or of any PSD
 * (Kanai-Tajimi, Clough-Penzien, ISO 8608 road, user), band-limited white
 * noise, and any of them uniformly modulated by an envelope g(t). Steppers
 * and drivers take an fd_forcing and evaluate it at the times they need
 * (RK4: t, t + h/2, t + h; Newmark: the grid points).
 *
 * A random load is one sample of its process, fixed by (seed, sample): the
 * same pair gives the same load on any machine and thread, whatever the
 * order of evaluation. fd_forcing_reseed() moves a handle to another
 * sample without reallocating; ensembles use sample = 0, 1, 2, ...
 *
 * Evaluation may update internal caches of built-in loads, hence a non-const
 * handle: give each thread its own.
 */
#ifndef FRACDAMP_FORCING_H
#define FRACDAMP_FORCING_H

#include <stddef.h>
#include <stdint.h>

#include "alloc.h"
#include "export.h"
#include "status.h"

FD_BEGIN_DECLS

/** Opaque load f(t). */
typedef struct fd_forcing fd_forcing;

/**
 * A user load: returns f(t). `user` is the pointer given at creation. It
 * should return a finite value; a non-finite one makes the integration
 * report FD_EDIVERGED.
 */
typedef double (*fd_forcing_fn)(double t, void *user);

/**
 * Load from a callback. `fn` and `user` must stay valid while the handle lives.
 * @return FD_OK; FD_ENULL (out or fn); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_callback(fd_forcing **out, fd_forcing_fn fn, void *user,
                                            const fd_allocator *alloc);

/**
 * Harmonic load f(t) = amplitude cos(omega t).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (omega < 0); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_harmonic(fd_forcing **out, double amplitude, double omega,
                                            const fd_allocator *alloc);

/** Largest number of harmonics of a spectral load (larger requests give FD_ESIZE). */
#define FD_FORCING_MAX_HARMONICS ((size_t)1 << 24)

/**
 * Spectral representation of Gaussian white noise of (two-sided) power
 * spectral density S0, E[W(t1) W(t2)] = 2 pi S0 delta(t1 - t2), seed paper
 * eq. (29):
 *     w(t) = sum_{k=1..M} sqrt(4 S0 dw) cos(k dw t + phi_k),
 * phi_k uniform in [0, 2 pi) from the stream (seed, sample). Its variance is
 * 2 S0 dw M, its band [dw, M dw], and it is periodic with period 2 pi / dw.
 * Steppers on a uniform grid get its values in blocks made by Bluestein's
 * chirp-z transform over FFTs (for 64 <= M <= 65536 with a vector kernel;
 * otherwise, and with FRACDAMP_KERNEL=reference, by a rotation recurrence
 * re-anchored with direct cos/sin every 1024 grid points); their measured
 * agreement with the direct sum, within 1e-13 M times the RMS, is in
 * docs/performance.md ("Same results"). fd_forcing_eval sums the M cosines
 * directly.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (S0 <= 0, dw <= 0);
 *         FD_ESIZE (M == 0 or too large); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_spectral(fd_forcing **out, double S0, double dw, size_t M,
                                            uint64_t seed, uint64_t sample,
                                            const fd_allocator *alloc);

/**
 * One-sided power spectral density S(omega) of a load, omega > 0; must return
 * a finite value >= 0. The process variance is the integral of S over
 * (0, inf). (The paper's white noise of two-sided density S0 is S = 2 S0.)
 */
typedef double (*fd_psd_fn)(double omega, void *user);

/**
 * Spectral representation of a Gaussian process of one-sided PSD S:
 *     w(t) = sum_{k=1..M} sqrt(2 S(k dw) dw) cos(k dw t + phi_k),
 * phi_k from the stream (seed, sample) exactly as fd_forcing_create_spectral
 * (which is this with S = 2 S0). S is evaluated once per harmonic, here.
 * Variance: sum_k S(k dw) dw; period 2 pi / dw.
 * @return FD_OK; FD_ENULL (out or psd); FD_ENOTFINITE (dw); FD_EDOMAIN
 *         (dw <= 0, S(k dw) negative or not finite); FD_ESIZE (M); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_spectral_psd(fd_forcing **out, fd_psd_fn psd, void *user,
                                                double dw, size_t M, uint64_t seed,
                                                uint64_t sample, const fd_allocator *alloc);

/**
 * Kanai-Tajimi ground-acceleration PSD (one-sided), filtered white noise of
 * level S0 through a soil layer of frequency wg and damping ratio zg:
 *     S(w) = S0 (1 + 4 zg^2 r^2) / ((1 - r^2)^2 + 4 zg^2 r^2),  r = w / wg.
 * @return S(w); NaN for a negative or non-finite argument or parameter.
 */
FD_API double fd_psd_kanai_tajimi(double omega, double S0, double wg, double zg);

/**
 * Clough-Penzien PSD: Kanai-Tajimi times the high-pass filter
 *     r_f^4 / ((1 - r_f^2)^2 + 4 zf^2 r_f^2),  r_f = w / wf,
 * which removes the Kanai-Tajimi spectrum's unbounded low-frequency
 * displacement.
 * @return S(w); NaN for a negative or non-finite argument or parameter.
 */
FD_API double fd_psd_clough_penzien(double omega, double S0, double wg, double zg, double wf,
                                    double zf);

/**
 * ISO 8608 road roughness as a time-domain PSD. The standard gives the
 * one-sided displacement PSD of the profile in spatial frequency n
 * (cycles/m), G_d(n) = G_d(n0) (n / n0)^-2, n0 = 0.1 cycles/m, waviness 2.
 * A wheel at speed V (m/s) sees the temporal frequency omega = 2 pi n V
 * (rad/s); conserving the variance, G_d(n) dn = S(omega) domega, so the
 * profile height under the wheel has the one-sided PSD
 *     S(omega) = 2 pi V n0^2 G_d(n0) / omega^2      (m^2 per rad/s).
 * `derivative` = 0, 1, 2 returns the PSD of the height, its velocity or its
 * acceleration (times omega^(2 derivative)); the acceleration, with S in
 * (m/s^2)^2 per rad/s, is the load of a model written in the wheel's
 * relative coordinate (docs/excitations.md).
 * @param gd_n0 G_d(n0) in m^3 (fd_iso8608_class_gd() for classes A-H).
 * @return S(omega); NaN for omega <= 0, gd_n0 < 0, speed <= 0, a
 *         non-finite argument, or derivative outside 0..2.
 */
FD_API double fd_psd_iso8608(double omega, double gd_n0, double speed, int derivative);

/**
 * The geometric-mean G_d(n0) of ISO 8608 road class 'A' .. 'H' (upper case
 * or lower case): 16e-6 m^3 for A, four times more for each class after it
 * (H: 16e-6 * 4^7 m^3).
 * @return G_d(n0) in m^3; NaN for another character.
 */
FD_API double fd_iso8608_class_gd(char road_class);

/**
 * Band-limited Gaussian white noise of power spectral density S0 for a time
 * step dt: independent normal values w_i of variance 2 pi S0 / dt, one per
 * step, held over the step [i dt, (i + 1) dt). Convention for the steppers:
 * RK4 uses w_i at all of its stages in step i (t_i, t_i + h/2 and the end
 * point t_i + h), Newmark uses w_i at node t_i. Use the integration step as
 * dt. w_i is a pure function of (seed, sample, i).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (S0 <= 0, dt <= 0);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_white(fd_forcing **out, double S0, double dt, uint64_t seed,
                                         uint64_t sample, const fd_allocator *alloc);

/**
 * Make this handle sample `sample` of seed `seed` of its process (no
 * allocation). A deterministic load (callback, harmonic) is unchanged.
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_forcing_reseed(fd_forcing *forcing, uint64_t seed, uint64_t sample);

/**
 * Independent copy (same kind, parameters, sample and allocator hook), e.g.
 * one per thread. A callback copy calls the same function with the same
 * `user`, which must then be safe to call from several threads.
 * @return FD_OK; FD_ENULL; FD_ENOMEM.
 */
FD_API fd_status fd_forcing_clone(const fd_forcing *src, fd_forcing **out);

/** Interpolation of a tabulated load. Values only grow. */
typedef enum fd_interp {
    FD_INTERP_LINEAR = 1, /**< piecewise linear: exact on linear data, second order */
    FD_INTERP_CUBIC = 2   /**< natural cubic spline: C^2, fourth order inside the record */
} fd_interp;

/** Largest number of samples of a tabulated load (larger requests give FD_ESIZE). */
#define FD_FORCING_MAX_SAMPLES ((size_t)1 << 28)

/**
 * Load tabulated at n >= 2 samples (t[i], f[i]), t strictly increasing,
 * uniform or not (a recorded accelerogram, a measured force). Between
 * samples it is interpolated, so RK4's half steps are well defined; outside
 * [t[0], t[n-1]] the load is 0 (the record has not started or has ended).
 * The arrays are copied.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (a t or f value); FD_EDOMAIN (t not
 *         strictly increasing, unknown interp); FD_ESIZE (n < 2 or too large);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_table(fd_forcing **out, size_t n, const double *t,
                                         const double *f, fd_interp interp,
                                         const fd_allocator *alloc);

/**
 * An envelope g(t) of a uniformly modulated load g(t) w(t); should return a
 * finite value (a non-finite one makes the integration report FD_EDIVERGED).
 */
typedef double (*fd_envelope_fn)(double t, void *user);

/**
 * Shinozuka-Sato envelope, normalised to a peak of 1:
 *     g(t) = (e^(-b1 t) - e^(-b2 t)) / (e^(-b1 t*) - e^(-b2 t*)),  t >= 0,
 * g = 0 for t < 0, with the peak at t* = ln(b2 / b1) / (b2 - b1).
 * @return g(t); NaN unless 0 < b1 < b2, all finite, and t not NaN.
 */
FD_API double fd_envelope_shinozuka_sato(double t, double b1, double b2);

/**
 * Trapezoidal envelope with corners at the times t1 <= t2 < t3: a linear
 * rise from 0 at t = 0 to 1 at t1, 1 until t2, a linear decay to 0 at t3,
 * and 0 before 0 and after t3 (t1 = 0: no rise).
 * @return g(t); NaN unless 0 <= t1 <= t2 < t3, all finite, and t not NaN.
 */
FD_API double fd_envelope_trapezoid(double t, double t1, double t2, double t3);

/**
 * Uniformly modulated load g(t) w(t): the handle keeps its own copy of
 * `inner`, allocated through `alloc` (the caller keeps and frees the
 * original). Reseeding or
 * cloning the result reseeds or clones that copy, so modulated noise works
 * in ensembles like any random load. The steppers read w on its fast grid
 * path and multiply by g at the same times. `fn` and `user` must stay
 * valid while the handle lives.
 * @return FD_OK; FD_ENULL (out, inner or fn); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_modulated(fd_forcing **out, const fd_forcing *inner,
                                             fd_envelope_fn fn, void *user,
                                             const fd_allocator *alloc);

/**
 * fd_forcing_create_modulated() with fd_envelope_shinozuka_sato(t, b1, b2).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (not 0 < b1 < b2);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_shinozuka_sato(fd_forcing **out, const fd_forcing *inner,
                                                  double b1, double b2,
                                                  const fd_allocator *alloc);

/**
 * fd_forcing_create_modulated() with fd_envelope_trapezoid(t, t1, t2, t3).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (not
 *         0 <= t1 <= t2 < t3); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_trapezoid(fd_forcing **out, const fd_forcing *inner,
                                             double t1, double t2, double t3,
                                             const fd_allocator *alloc);

/** Free the load and set `*forcing` to NULL. NULL and `*forcing == NULL` are no-ops. */
FD_API void fd_forcing_free(fd_forcing **forcing);

/**
 * Evaluate f(t) into `*value`.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (t).
 */
FD_API fd_status fd_forcing_eval(fd_forcing *forcing, double t, double *value);

/**
 * Bulk values on a uniform grid: values[m] = f((first + m) delta),
 * m = 0..n-1, through the same path as the steppers (for spectral noise, the
 * chirp-z blocks or the rotation recurrence, as above). For white noise a grid point t = i dt gets w_i.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (delta <= 0); FD_ESIZE
 *         (n == 0 or the indices overflow).
 */
FD_API fd_status fd_forcing_values(fd_forcing *forcing, double delta, uint64_t first, size_t n,
                                   double *values);

FD_END_DECLS

#endif /* FRACDAMP_FORCING_H */
