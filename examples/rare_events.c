/* SPDX-License-Identifier: MIT */
/*
 * Tutorial 11: failure probabilities far below what plain Monte Carlo
 * reaches, by subset simulation (rare.h, docs/rare-events.md).
 *
 * 1. Your own response: y = (theta_1 + ... + theta_d) / sqrt(d) of d = 100
 *    standard normals is N(0, 1), so P(y >= 4.75) = Phi(-4.75) = 1.02e-6
 *    exactly: fd_subset_create() with a response callback.
 * 2. A model's first passage: the oscillator of Au & Beck (2001),
 *    x'' + 2 zeta w x' + w^2 x = W(t), w = 7.85 rad/s, zeta = 2 %, white
 *    noise of density S0 = 1 held over steps of 0.02 s, P(max |x| >= b
 *    within 30 s): fd_subset_create_system(), level by level, beside plain
 *    Monte Carlo at a barrier it can reach. The reference values (tests/
 *    rare/isee_reference.py, importance sampling on the exact discrete
 *    map) are 8.35e-3 at b = 1.6 and 3.52e-5 at b = 2.1.
 */
#include <fracdamp/fracdamp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define DIM 100

static void check(fd_status st, const char *what)
{
    if (st != FD_OK) {
        fprintf(stderr, "rare_events: %s: %s (%s)\n", what, fd_status_string(st),
                fd_last_error_message());
        exit(1);
    }
}

/* The response of `count` vectors at once: a model would run them in
 * parallel; this one is a sum. */
static fd_status linear(size_t count, size_t dim, const double *theta, double *y, void *user)
{
    (void)user;
    for (size_t i = 0; i < count; ++i) {
        double s = 0.0;
        for (size_t c = 0; c < dim; ++c)
            s += theta[i * dim + c];
        y[i] = s / sqrt((double)dim);
    }
    return FD_OK;
}

static void print_estimate(const char *what, const fd_subset *s)
{
    double pf, cov, lo, hi;
    size_t levels, evaluations;
    check(fd_subset_result(s, &pf, &cov, &lo, &hi, &levels, &evaluations), "result");
    printf("%-28s Pf %.2e  c.o.v. %.2f  95 %% [%.2e, %.2e]  %zu levels, %zu runs\n", what, pf,
           cov, lo, hi, levels, evaluations);
}

int main(void)
{
    /* 1. A response of our own. */
    fd_subset *s = NULL;
    check(fd_subset_create(&s, DIM, linear, NULL, 4.75, NULL), "create");
    check(fd_subset_run(s), "run");
    print_estimate("sum of 100 normals >= 4.75", s);
    printf("%-28s Pf %.2e  (exact)\n", "", 0.5 * erfc(4.75 / sqrt(2.0)));
    fd_subset_free(&s);

    /* 2. The oscillator as a structure, its load as white noise. */
    const double w = 7.85, zeta = 0.02, dt = 0.02, t_end = 30.0;
    fd_system *sys = NULL;
    fd_forcing *noise = NULL;
    check(fd_system_create(&sys, 1, NULL), "system");
    check(fd_system_add_spring(sys, 0, FD_GROUND, w * w, 0.0), "spring");
    check(fd_system_add_dashpot(sys, 0, FD_GROUND, 2.0 * zeta * w), "dashpot");
    check(fd_system_add_load(sys, 0, 1.0), "load");
    check(fd_forcing_create_white(&noise, 1.0, dt, 1, 0, NULL), "noise");
    size_t dim = 0;
    check(fd_forcing_dimension(noise, t_end, &dim), "dimension");
    printf("\nthe load is a function of %zu standard normals (one per step)\n", dim);

    check(fd_subset_create_system(&s, sys, noise, dt, t_end, NULL), "create");
    check(fd_subset_add_barrier(s, 0, 2.1), "barrier"); /* quantity 0: the DOF's x */
    check(fd_subset_set_seed(s, 3), "seed");
    check(fd_subset_run(s), "run");
    print_estimate("max |x| >= 2.1, subset", s);
    size_t levels = 0;
    check(fd_subset_result(s, NULL, NULL, NULL, NULL, &levels, NULL), "result");
    for (size_t j = 0; j < levels; ++j) {
        double threshold, p, cov, acceptance;
        check(fd_subset_level(s, j, &threshold, &p, &cov, NULL, &acceptance), "level");
        printf("  level %zu: threshold %.3f  p %.3f  c.o.v. %.2f  acceptance %.2f\n", j,
               2.1 * threshold, p, cov, acceptance);
    }
    fd_subset_free(&s);

    /* Plain Monte Carlo where it can still count: the same samples as
     * fd_ensemble's for seed 3. */
    check(fd_subset_create_system(&s, sys, noise, dt, t_end, NULL), "create");
    check(fd_subset_add_barrier(s, 0, 1.6), "barrier");
    check(fd_subset_set_estimator(s, FD_SUBSET_MONTE_CARLO), "estimator");
    check(fd_subset_set_samples(s, 4000), "samples");
    check(fd_subset_set_seed(s, 3), "seed");
    check(fd_subset_run(s), "run");
    print_estimate("max |x| >= 1.6, Monte Carlo", s);
    fd_subset_free(&s);

    fd_forcing_free(&noise);
    fd_system_free(&sys);
    return 0;
}
