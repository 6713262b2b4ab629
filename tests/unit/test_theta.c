/* SPDX-License-Identifier: MIT */
/* Random loads as functions of standard-normal variables theta
 * (fd_forcing_dimension, fd_forcing_theta, fd_forcing_set_theta,
 * fd_forcing_create_spectral_gaussian): the seed's theta reproduces the
 * seeded sample bit for bit on every path the steppers read, the Gaussian
 * variant is its closed form and Gaussian, and every bad argument has its
 * status. The grid CDF and its inverse (lib/forcing/normal.c) are compiled
 * into this test, so their round trip is checked on the library's code.
 *
 * The lane-batched engine (fd__forcing_lanes_loads) is private and an
 * fd_ensemble reseeds its loads, so it cannot take a theta here: it reads
 * the same phases, amplitudes and white steps as fd_driver_run (checked
 * below), and lib/rare's tests run theta-set loads through it. */
#include "fd_test.h"

#include "../../lib/forcing/normal.h"

#define PI 3.14159265358979323846
#define DBL_EPS 2.220446049250313e-16

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static double kt(double w, void *user)
{
    (void)user;
    return fd_psd_kanai_tajimi(w, 0.5, 15.0, 0.6);
}

static double flat(double w, void *user)
{
    (void)w;
    return *(const double *)user;
}

/* ---- The grid CDF U and its inverse ---- */

static void assert_cell_inverse(uint64_t j)
{
    const double t = fd__normal_cell_inverse(j);
    if (!isfinite(t) || fd__normal_cell(t) != j)
        fail_msg("U(theta) != u for j = %llu (theta = %.17g gives %llu)", (unsigned long long)j,
                 t, (unsigned long long)fd__normal_cell(t));
}

static void grid_cdf_inverse_is_exact(void **state)
{
    (void)state;
    /* The edges: u = 0, 2^-53, 0.5 - 2^-53, 0.5, 1 - 2^-53. */
    const uint64_t edges[] = {0, 1, 2, FD_NORMAL_CELLS / 2 - 1, FD_NORMAL_CELLS / 2,
                              FD_NORMAL_CELLS / 2 + 1, FD_NORMAL_CELLS - 2, FD_NORMAL_CELLS - 1};
    for (size_t e = 0; e < sizeof edges / sizeof *edges; ++e)
        assert_cell_inverse(edges[e]);
    assert_true(fd__normal_cell(0.0) == FD_NORMAL_CELLS / 2);
    assert_true(fd__normal_cell(-40.0) == 0 && fd__normal_cell(40.0) == FD_NORMAL_CELLS - 1);
    /* 10^6 uniforms as the RNG makes them (53 random bits). */
    uint64_t s = 20260101;
    for (long i = 0; i < 1000000; ++i)
        assert_cell_inverse(splitmix(&s) >> 11);
    /* The narrowest cells lie just above theta = 1 (2.07 doubles each):
     * 10^5 consecutive ones there and below -1, and around 0.5. */
    const double starts[] = {1.0, -1.0, 0.5 - 1e-12};
    for (size_t i = 0; i < 3; ++i) {
        const uint64_t j0 = fd__normal_cell(starts[i]);
        for (uint64_t j = j0; j < j0 + 100000; ++j)
            assert_cell_inverse(j);
    }
    /* U is monotone and skips no cell over 10^6 consecutive doubles there. */
    double t = 1.0;
    uint64_t prev = fd__normal_cell(t);
    for (long i = 0; i < 1000000; ++i) {
        t = nextafter(t, 2.0);
        const uint64_t c = fd__normal_cell(t);
        assert_true(c == prev || c == prev + 1);
        prev = c;
    }
    /* A reference value: Phi(1) = 0.841344746068542948585... */
    assert_close((double)fd__normal_cell(1.0) * 0x1.0p-53, 0.8413447460685429, 2e-16, 0.0);
}

/* ---- Runs through the drivers ---- */

#define TRACE_CAP 4096

typedef struct trace {
    double x[TRACE_CAP], v[TRACE_CAP];
    fd_test_trace tr;
} trace;

/* RK4 on a Duffing oscillator with a Maxwell bank, or Newmark on GL. */
static void run(fd_forcing *load, int newmark, double dt, double t_end, trace *out)
{
    fd_frac *op;
    fd_duffing *m;
    if (newmark)
        assert_ok(fd_frac_create_gl(&op, 0.5, NULL));
    else
        assert_ok(fd_frac_create_maxwell_grid(&op, 0.5, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 1.0, op, NULL));
    fd_driver *d;
    assert_ok(fd_driver_create(&d, m, dt, NULL));
    if (newmark)
        assert_ok(fd_driver_set_method(d, FD_METHOD_NEWMARK));
    out->tr = (fd_test_trace){out->x, out->v, 0, TRACE_CAP};
    assert_ok(fd_driver_set_output(d, 1, fd_test_keep, &out->tr));
    assert_ok(fd_driver_run(d, load, t_end));
    fd_driver_free(&d);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void assert_same_runs(fd_forcing *a, fd_forcing *b, int newmark, double dt, double t_end)
{
    static trace ta, tb;
    run(a, newmark, dt, t_end, &ta);
    run(b, newmark, dt, t_end, &tb);
    assert_int_equal(ta.tr.n, tb.tr.n);
    assert_true(ta.tr.n > 10);
    for (size_t i = 0; i < ta.tr.n; ++i)
        if (ta.x[i] != tb.x[i] || ta.v[i] != tb.v[i])
            fail_msg("%s row %zu: %.17g, %.17g vs %.17g, %.17g", newmark ? "Newmark" : "RK4", i,
                     ta.x[i], ta.v[i], tb.x[i], tb.v[i]);
}

/* Values through fd_forcing_eval and the grid path (fd_forcing_values). */
static void assert_same_values(fd_forcing *a, fd_forcing *b, double delta, size_t n)
{
    static double va[8192], vb[8192];
    assert_true(n <= 8192);
    assert_ok(fd_forcing_values(a, delta, 0, n, va));
    assert_ok(fd_forcing_values(b, delta, 0, n, vb));
    for (size_t i = 0; i < n; ++i)
        if (va[i] != vb[i])
            fail_msg("grid point %zu: %.17g vs %.17g", i, va[i], vb[i]);
    for (double t = 0.0; t < (double)n * delta; t += 0.37 * delta) {
        double fa, fb;
        assert_ok(fd_forcing_eval(a, t, &fa));
        assert_ok(fd_forcing_eval(b, t, &fb));
        if (fa != fb)
            fail_msg("t = %.17g: %.17g vs %.17g", t, fa, fb);
    }
}

/* b takes a's theta; then both give the same values, runs and theta. */
static void assert_theta_moves(fd_forcing *a, fd_forcing *b, double t_end, double dt)
{
    size_t d = 0, db = 0;
    assert_ok(fd_forcing_dimension(a, t_end, &d));
    assert_ok(fd_forcing_dimension(b, t_end, &db));
    assert_int_equal(d, db);
    double *theta = malloc(d * sizeof *theta), *back = malloc(d * sizeof *back);
    assert_non_null(theta);
    assert_non_null(back);
    assert_ok(fd_forcing_theta(a, t_end, theta, d));
    /* Fill b's caches first: setting theta must empty them. */
    double v;
    assert_ok(fd_forcing_values(b, 0.5 * dt, 0, 1, &v));
    assert_ok(fd_forcing_set_theta(b, theta, d));
    assert_ok(fd_forcing_theta(b, t_end, back, d));
    assert_memory_equal(theta, back, d * sizeof *theta);
    assert_same_values(a, b, 0.5 * dt, (size_t)(2.0 * t_end / dt) + 1);
    assert_same_runs(a, b, 0, dt, t_end);
    free(theta);
    free(back);
}

/* ---- White noise ---- */

static void white_theta_is_its_stream(void **state)
{
    (void)state;
    /* dt = 0.005 keeps RK4 on the paper grid's bank stable (r_max^2 dt = 2). */
    const double S0 = 0.7, dt = 0.005, t_end = 2.0, sigma = sqrt(2.0 * PI * S0 / dt);
    const uint64_t seeds[] = {1, 42, 2024};
    for (size_t s = 0; s < 3; ++s) {
        fd_forcing *a, *b;
        assert_ok(fd_forcing_create_white(&a, S0, dt, seeds[s], 3, NULL));
        assert_ok(fd_forcing_create_white(&b, S0, dt, seeds[s] + 100, 0, NULL));
        size_t d = 0;
        assert_ok(fd_forcing_dimension(a, t_end, &d));
        assert_int_equal(d, 401); /* steps 0 .. 400 */
        double theta[401];
        assert_ok(fd_forcing_theta(a, t_end, theta, d));
        /* w_i = sigma theta_i, bit for bit. */
        for (size_t i = 0; i < d; ++i) {
            double w;
            assert_ok(fd_forcing_eval(a, ((double)i + 0.5) * dt, &w));
            assert_true(w == sigma * theta[i]);
        }
        assert_theta_moves(a, b, t_end, dt);
        assert_same_runs(a, b, 1, dt, t_end); /* Newmark's nodes 0 .. N */
        /* Past d the set load is 0; the seeded one goes on. */
        double wa, wb;
        assert_ok(fd_forcing_eval(a, 401.5 * dt, &wa));
        assert_ok(fd_forcing_eval(b, 401.5 * dt, &wb));
        assert_true(wa != 0.0 && wb == 0.0);
        /* A clone keeps the theta; a reseed drops it. */
        fd_forcing *c;
        assert_ok(fd_forcing_clone(b, &c));
        assert_same_values(a, c, dt, 401);
        double back[402];
        assert_ok(fd_forcing_theta(c, t_end + dt, back, 402));
        assert_memory_equal(back, theta, sizeof theta);
        assert_true(back[401] == 0.0);
        assert_ok(fd_forcing_reseed(c, seeds[s], 3));
        assert_ok(fd_forcing_eval(c, 401.5 * dt, &wb));
        assert_true(wb == wa);
        /* Fewer values: steps >= 50 are 0, and so is their theta. */
        assert_ok(fd_forcing_set_theta(c, theta, 50));
        assert_ok(fd_forcing_eval(c, 49.5 * dt, &wb));
        assert_true(wb == sigma * theta[49]);
        assert_ok(fd_forcing_eval(c, 50.5 * dt, &wb));
        assert_true(wb == 0.0);
        assert_ok(fd_forcing_theta(c, t_end, back, d));
        assert_true(back[49] == theta[49] && back[50] == 0.0 && back[400] == 0.0);
        fd_forcing_free(&a);
        fd_forcing_free(&b);
        fd_forcing_free(&c);
    }
}

/* ---- Spectral, random phase ---- */

static void spectral_theta_gives_the_seeds_phases(void **state)
{
    (void)state;
    const double dt = 0.005, t_end = 10.0;
    const size_t Ms[] = {32, 500}; /* the rotation recurrence, the chirp-z transform */
    for (size_t i = 0; i < 2; ++i) {
        const size_t M = Ms[i];
        const double dw = 50.0 / (double)M;
        fd_forcing *a, *b;
        assert_ok(fd_forcing_create_spectral(&a, 0.3, dw, M, 7, 11, NULL));
        assert_ok(fd_forcing_create_spectral(&b, 0.3, dw, M, 8, 0, NULL));
        size_t d = 0;
        assert_ok(fd_forcing_dimension(a, t_end, &d));
        assert_int_equal(d, M);
        assert_theta_moves(a, b, t_end, dt);
        fd_forcing_free(&a);
        fd_forcing_free(&b);
        /* Any PSD, and modulated: the envelope over the inner load's theta. */
        assert_ok(fd_forcing_create_spectral_psd(&a, kt, NULL, dw, M, 3, 5, NULL));
        assert_ok(fd_forcing_create_spectral_psd(&b, kt, NULL, dw, M, 4, 5, NULL));
        fd_forcing *ma, *mb;
        assert_ok(fd_forcing_create_shinozuka_sato(&ma, a, 0.2, 0.6, NULL));
        assert_ok(fd_forcing_create_trapezoid(&mb, b, 1.0, 8.0, 15.0, NULL));
        assert_theta_moves(a, b, t_end, dt);
        fd_forcing_free(&mb);
        assert_ok(fd_forcing_create_shinozuka_sato(&mb, b, 0.2, 0.6, NULL)); /* b's theta copied */
        assert_same_values(ma, mb, 0.5 * dt, 4001);
        assert_ok(fd_forcing_reseed(mb, 99, 0));
        assert_theta_moves(ma, mb, t_end, dt);
        fd_forcing_free(&a);
        fd_forcing_free(&b);
        fd_forcing_free(&ma);
        fd_forcing_free(&mb);
    }
}

/* ---- Spectral, Gaussian amplitudes ---- */

/* sum_k sqrt(S_k dw) (a_k cos(w_k t) + b_k sin(w_k t)) and sum of |terms|. */
static double closed_form(const double *theta, size_t M, double dw, double S, double t,
                          double *scale)
{
    double acc = 0.0;
    *scale = 0.0;
    for (size_t k = 0; k < M; ++k) {
        const double wt = (double)(k + 1) * dw * t, sd = sqrt(S * dw);
        acc += sd * (theta[2 * k] * cos(wt) + theta[2 * k + 1] * sin(wt));
        *scale += sd * hypot(theta[2 * k], theta[2 * k + 1]);
    }
    return acc;
}

static void gaussian_is_its_closed_form(void **state)
{
    (void)state;
    double S = 0.25;
    const size_t Ms[] = {16, 200};
    for (size_t i = 0; i < 2; ++i) {
        const size_t M = Ms[i];
        const double dw = 0.05; /* period 125.7: every t below is under it */
        fd_forcing *g, *w;
        assert_ok(fd_forcing_create_spectral_gaussian(&g, flat, &S, dw, M, 5, 6, NULL));
        size_t d = 0;
        assert_ok(fd_forcing_dimension(g, 1e3, &d));
        assert_int_equal(d, 2 * M);
        /* Seeded: (a_k, b_k) is pair k of (seed, sample)'s normals, the
         * white noise's stream over 2 M steps. */
        assert_ok(fd_forcing_create_white(&w, 1.0, 1.0, 5, 6, NULL));
        double theta[400], white[400];
        assert_ok(fd_forcing_theta(g, 0.0, theta, d));
        assert_ok(fd_forcing_theta(w, (double)(d - 1), white, d));
        assert_memory_equal(theta, white, d * sizeof *theta);
        /* Another theta; the value is linear in it, to rounding: each term
         * goes through hypot, atan2 and one cos of an argument below
         * M dw t = 1000, a few ulps of the argument each, so 1e-13 of the
         * terms' sum bounds it with room (measured: 3.9e-16 for M = 16,
         * 3.5e-15 for 200; the grid path 1.3e-14 and 9.3e-15). */
        for (size_t k = 0; k < d; ++k)
            theta[k] = white[(k + 7) % d] * (k % 3 == 0 ? 2.0 : -0.5);
        assert_ok(fd_forcing_set_theta(g, theta, d));
        for (double t = 0.0; t < 100.0; t += 3.7) {
            double scale, v;
            const double ref = closed_form(theta, M, dw, S, t, &scale);
            assert_ok(fd_forcing_eval(g, t, &v));
            assert_close(v, ref, 1e-13 * scale, 0.0);
            /* The grid path: within 1e-13 M of the RMS (docs/performance.md). */
            const double delta = 0.01;
            assert_ok(fd_forcing_values(g, delta, (uint64_t)llround(t / delta), 1, &v));
            assert_close(v, closed_form(theta, M, dw, S, round(t / delta) * delta, &scale),
                         1e-13 * (double)M * scale, 0.0);
        }
        /* Seeded vs set from the seed's theta, bit for bit (chirp-z for 200). */
        fd_forcing *h;
        assert_ok(fd_forcing_create_spectral_gaussian(&h, flat, &S, dw, M, 1, 2, NULL));
        assert_ok(fd_forcing_reseed(g, 9, 9));
        assert_theta_moves(g, h, 10.0, 0.005);
        fd_forcing_free(&g);
        fd_forcing_free(&h);
        fd_forcing_free(&w);
    }
}

/* w(t) at a fixed t over n samples: mean, variance, kurtosis, and how
 * many exceed c sigma; the largest |w|. */
typedef struct moments4 {
    double mean, var, kurt, max_abs;
    long over;
} moments4;

static moments4 sample_moments(fd_forcing *f, long n, double t, double sigma, double c)
{
    double s1 = 0.0, s2 = 0.0, s4 = 0.0;
    moments4 m = {0.0, 0.0, 0.0, 0.0, 0};
    for (long i = 0; i < n; ++i) {
        double w;
        assert_ok(fd_forcing_reseed(f, 77, (uint64_t)i));
        assert_ok(fd_forcing_eval(f, t, &w));
        s1 += w;
        s2 += w * w;
        s4 += w * w * w * w;
        m.over += fabs(w) > c * sigma;
        m.max_abs = fmax(m.max_abs, fabs(w));
    }
    m.mean = s1 / (double)n;
    m.var = s2 / (double)n; /* about the known mean 0 */
    m.kurt = s4 / (double)n / (m.var * m.var);
    return m;
}

static void gaussian_amplitudes_are_gaussian(void **state)
{
    (void)state;
    /* M = 4 equal harmonics: the random-phase sum is bounded by
     * 4 sqrt(2 S dw) = sqrt(8) sigma and has kurtosis 3 - 1.5 / M = 2.625
     * (each cosine 1.5); the Gaussian one has 3. sigma^2 = 4 S dw. */
    double S = 1.0;
    const size_t M = 4;
    const double dw = 1.0, sigma = 2.0, t = 0.3;
    const long n = 20000;
    fd_forcing *g, *r;
    assert_ok(fd_forcing_create_spectral_gaussian(&g, flat, &S, dw, M, 77, 0, NULL));
    assert_ok(fd_forcing_create_spectral_psd(&r, flat, &S, dw, M, 77, 0, NULL));
    const moments4 mg = sample_moments(g, n, t, sigma, 3.0);
    const moments4 mr = sample_moments(r, n, t, sigma, 3.0);
    /* Standard errors for n = 20000 Gaussian values: mean sigma / sqrt(n)
     * = 0.014, variance sigma^2 sqrt(2 / n) = 0.040, kurtosis sqrt(24 / n)
     * = 0.035 (the random-phase sum's are smaller: lighter tails). Four of
     * them bound a fixed seed's deviation with room. */
    assert_close(mg.mean, 0.0, 4.0 * 0.0142, 0.0);
    assert_close(mr.mean, 0.0, 4.0 * 0.0142, 0.0);
    assert_close(mg.var, sigma * sigma, 4.0 * 0.040, 0.0);
    assert_close(mr.var, sigma * sigma, 4.0 * 0.040, 0.0);
    assert_close(mg.kurt, 3.0, 4.0 * 0.035, 0.0);
    assert_close(mr.kurt, 2.625, 4.0 * 0.035, 0.0);
    /* Beyond 3 sigma: never for the random phase (bound sqrt 8 sigma = 2.83
     * sigma); 2 Phi(-3) n = 54 expected for the Gaussian, Poisson SD 7.3. */
    assert_true(mr.max_abs <= 4.0 * sqrt(2.0 * S * dw) * (1.0 + 1e-15));
    assert_int_equal(mr.over, 0);
    assert_in_range(mg.over, 54 - 4 * 8, 54 + 4 * 8);
    assert_true(mg.max_abs > 3.5 * sigma);
    fd_forcing_free(&g);
    fd_forcing_free(&r);
}

static void gaussian_has_the_same_moments(void **state)
{
    (void)state;
    /* The exact stationary variance needs the process's spectrum: the
     * same under both amplitudes, bit for bit (fracdamp moments'
     * --amplitudes changes nothing). */
    fd_frac *op;
    fd_duffing *m;
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.5, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    fd_forcing *g, *r;
    assert_ok(fd_forcing_create_spectral_gaussian(&g, kt, NULL, 0.05, 300, 1, 1, NULL));
    assert_ok(fd_forcing_create_spectral_psd(&r, kt, NULL, 0.05, 300, 1, 1, NULL));
    double var[2][2];
    fd_forcing *loads[2] = {g, r};
    for (int i = 0; i < 2; ++i) {
        fd_moments *mo;
        assert_ok(fd_moments_create_duffing(&mo, m, NULL));
        assert_ok(fd_moments_stationary_spectral(mo, loads[i]));
        assert_ok(fd_moments_variances(mo, 1, &var[i][0], &var[i][1]));
        fd_moments_free(&mo);
    }
    assert_true(var[0][0] == var[1][0] && var[0][1] == var[1][1]);
    fd_forcing_free(&g);
    fd_forcing_free(&r);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

/* ---- Bad input, allocation ---- */

static double one(double t, void *user)
{
    (void)t;
    (void)user;
    return 1.0;
}

static void every_status(void **state)
{
    (void)state;
    double S = 1.0, theta[8] = {0.1, -0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}, out[8];
    size_t d = 0;
    fd_forcing *w, *sp, *g, *h, *cb, *mh;
    assert_ok(fd_forcing_create_white(&w, 1.0, 0.01, 1, 0, NULL));
    assert_ok(fd_forcing_create_spectral(&sp, 1.0, 0.5, 4, 1, 0, NULL));
    assert_ok(fd_forcing_create_spectral_gaussian(&g, flat, &S, 0.5, 4, 1, 0, NULL));
    assert_ok(fd_forcing_create_harmonic(&h, 1.0, 2.0, NULL));
    assert_ok(fd_forcing_create_callback(&cb, one, NULL, NULL));
    assert_ok(fd_forcing_create_trapezoid(&mh, h, 1.0, 2.0, 3.0, NULL));
    /* fd_forcing_dimension */
    assert_status(fd_forcing_dimension(NULL, 1.0, &d), FD_ENULL);
    assert_status(fd_forcing_dimension(w, 1.0, NULL), FD_ENULL);
    assert_status(fd_forcing_dimension(w, NAN, &d), FD_ENOTFINITE);
    assert_status(fd_forcing_dimension(sp, INFINITY, &d), FD_ENOTFINITE);
    assert_status(fd_forcing_dimension(w, -1e-9, &d), FD_EDOMAIN);
    assert_status(fd_forcing_dimension(h, 1.0, &d), FD_EBACKEND);
    assert_status(fd_forcing_dimension(cb, 1.0, &d), FD_EBACKEND);
    assert_status(fd_forcing_dimension(mh, 1.0, &d), FD_EBACKEND);
    assert_status(fd_forcing_dimension(w, 1e8, &d), FD_ESIZE); /* 1e10 steps */
    assert_ok(fd_forcing_dimension(w, 0.0, &d));
    assert_int_equal(d, 1);
    assert_ok(fd_forcing_dimension(w, 0.074, &d)); /* 7.4 steps: round to 7 */
    assert_int_equal(d, 8);
    assert_ok(fd_forcing_dimension(g, 0.0, &d));
    assert_int_equal(d, 8);
    /* fd_forcing_set_theta */
    assert_status(fd_forcing_set_theta(NULL, theta, 4), FD_ENULL);
    assert_status(fd_forcing_set_theta(sp, NULL, 4), FD_ENULL);
    assert_status(fd_forcing_set_theta(h, theta, 4), FD_EBACKEND);
    assert_status(fd_forcing_set_theta(mh, theta, 4), FD_EBACKEND);
    assert_status(fd_forcing_set_theta(sp, theta, 5), FD_ESIZE);
    assert_status(fd_forcing_set_theta(g, theta, 4), FD_ESIZE);
    assert_status(fd_forcing_set_theta(w, theta, 0), FD_ESIZE);
    theta[7] = NAN; /* the last value counts too */
    assert_status(fd_forcing_set_theta(g, theta, 8), FD_ENOTFINITE);
    theta[7] = INFINITY;
    assert_status(fd_forcing_set_theta(w, theta, 8), FD_ENOTFINITE);
    theta[7] = 0.8;
    double big = 1e300;
    fd_forcing *gb;
    assert_ok(fd_forcing_create_spectral_gaussian(&gb, flat, &big, 1.0, 4, 1, 0, NULL));
    theta[5] = 1e160; /* sqrt(1e300) 1e160 overflows harmonic 3 */
    assert_status(fd_forcing_set_theta(gb, theta, 8), FD_EDOMAIN);
    theta[5] = 0.6;
    /* A failed set leaves the seeded sample. */
    assert_ok(fd_forcing_theta(g, 0.0, out, 8));
    fd_forcing *g2;
    assert_ok(fd_forcing_create_spectral_gaussian(&g2, flat, &S, 0.5, 4, 1, 0, NULL));
    assert_same_values(g, g2, 0.1, 100);
    /* fd_forcing_theta */
    assert_status(fd_forcing_theta(NULL, 0.0, out, 8), FD_ENULL);
    assert_status(fd_forcing_theta(g, 0.0, NULL, 8), FD_ENULL);
    assert_status(fd_forcing_theta(g, NAN, out, 8), FD_ENOTFINITE);
    assert_status(fd_forcing_theta(g, -1.0, out, 8), FD_EDOMAIN);
    assert_status(fd_forcing_theta(cb, 0.0, out, 8), FD_EBACKEND);
    assert_status(fd_forcing_theta(g, 0.0, out, 7), FD_ESIZE);
    assert_status(fd_forcing_theta(w, 0.05, out, 5), FD_ESIZE); /* d = 6 */
    assert_status(fd_forcing_theta(w, 1e8, out, 8), FD_ESIZE);
    assert_ok(fd_forcing_theta(w, 0.05, out, 6));
    fd_forcing *list[] = {w, sp, g, h, cb, mh, gb, g2};
    for (size_t i = 0; i < sizeof list / sizeof *list; ++i)
        fd_forcing_free(&list[i]);
}

static void setting_theta_does_not_allocate(void **state)
{
    (void)state;
    fd_test_heap heap = {0, 0, -1, 0};
    fd_allocator *a;
    assert_ok(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free, &heap));
    static double theta[4000];
    for (size_t i = 0; i < 4000; ++i)
        theta[i] = sin((double)i);
    fd_forcing *w, *sp, *g;
    double S = 1.0;
    assert_ok(fd_forcing_create_white(&w, 1.0, 0.01, 1, 0, a));
    assert_ok(fd_forcing_create_spectral(&sp, 1.0, 0.1, 500, 1, 0, a));
    assert_ok(fd_forcing_create_spectral_gaussian(&g, flat, &S, 0.1, 500, 1, 0, a));
    /* The first set allocates; later ones of the same size (or smaller
     * white ones), reseeds included, do not. */
    assert_ok(fd_forcing_set_theta(w, theta, 3001));
    assert_ok(fd_forcing_set_theta(sp, theta, 500));
    assert_ok(fd_forcing_set_theta(g, theta, 1000));
    heap.fail_at = heap.calls; /* the next allocation fails */
    for (int rep = 0; rep < 3; ++rep) {
        assert_ok(fd_forcing_reseed(sp, 2, (uint64_t)rep));
        assert_ok(fd_forcing_set_theta(w, theta + rep, 3000 - (size_t)rep));
        assert_ok(fd_forcing_set_theta(sp, theta + rep, 500));
        assert_ok(fd_forcing_set_theta(g, theta + rep, 1000));
    }
    /* A larger white theta needs memory: FD_ENOMEM, the handle unchanged;
     * a clone of a theta-set load likewise. */
    double before, after;
    assert_ok(fd_forcing_eval(w, 5.0, &before));
    assert_status(fd_forcing_set_theta(w, theta, 4000), FD_ENOMEM);
    assert_ok(fd_forcing_eval(w, 5.0, &after));
    assert_true(before == after);
    fd_forcing *c = NULL;
    heap.fail_at = heap.calls + 1; /* the handle, then its theta */
    assert_status(fd_forcing_clone(w, &c), FD_ENOMEM);
    assert_null(c);
    fd_forcing_free(&w);
    fd_forcing_free(&sp);
    fd_forcing_free(&g);
    fd_allocator_free(&a);
    assert_int_equal(heap.live, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(grid_cdf_inverse_is_exact),
        cmocka_unit_test(white_theta_is_its_stream),
        cmocka_unit_test(spectral_theta_gives_the_seeds_phases),
        cmocka_unit_test(gaussian_is_its_closed_form),
        cmocka_unit_test(gaussian_amplitudes_are_gaussian),
        cmocka_unit_test(gaussian_has_the_same_moments),
        cmocka_unit_test(every_status),
        cmocka_unit_test(setting_theta_does_not_allocate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
