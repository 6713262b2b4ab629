/* SPDX-License-Identifier: MIT */
/* The viscous oscillator's straight-line step (lib/step/oscillator_kernel.c:
 * one DOF, springs and dashpots only) gives the bytes of the general
 * compiled-system step it replaces, for RK4 and ETD-RK4 under white,
 * spectral and harmonic loads.
 *
 * The general step is reached honestly, through the public API: the same
 * system with one more element, a user element whose force is 0, leaves
 * the shape and so runs the general fused code (rk4_fused / etd4_fused).
 * That element changes no bit: it is evaluated last, before the division
 * by the mass, and acc - 0.0 == acc for every double acc (IEEE 754, round
 * to nearest: +0 - 0 = +0, -0 - 0 = -0). Its calls are counted, so the
 * comparison run is known to have gone the general way (4 per step). */
#define _POSIX_C_SOURCE 200809L /* setenv */
#include <stdlib.h>
#include <string.h>

#include "fd_test.h"

#define DT 0.02
#define STEPS 1500
#define T_END (DT * STEPS)

enum { AU_BECK, TWO_AND_TWO, BASE, DASHPOT_ONLY, UNDAMPED_CUBIC, MODELS };
static const char *const model_names[] = {"spring + dashpot (Au & Beck)",
                                          "two springs (one cubic), two dashpots, two loads",
                                          "base-excited", "dashpot only", "undamped cubic"};
enum { WHITE, SPECTRAL, HARMONIC, LOADS };
static const char *const load_names[] = {"white", "spectral", "harmonic"};

static int zero_force(double d, double ddot, double t, double *force, double *dforce_dd,
                      double *dforce_dddot, void *user)
{
    (void)d, (void)ddot, (void)t;
    *force = 0.0;
    if (dforce_dd)
        *dforce_dd = 0.0;
    if (dforce_dddot)
        *dforce_dddot = 0.0;
    ++*(size_t *)user;
    return 0;
}

/* The model, with the zero user element if `calls` is not NULL. */
static fd_system *make_system(int model, size_t *calls)
{
    fd_system *s = NULL;
    assert_ok(fd_system_create(&s, 1, NULL));
    switch (model) {
    case AU_BECK:
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 61.6225, 0.0));
        assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.314));
        assert_ok(fd_system_add_load(s, 0, 1.0));
        break;
    case TWO_AND_TWO: /* declared out of evaluation order on purpose */
        assert_ok(fd_system_set_mass(s, 0, 2.5));
        assert_ok(fd_system_set_initial(s, 0, 0.1, -0.2));
        assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.2));
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 40.0, 0.0));
        assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.05));
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 5.0, 3.0));
        assert_ok(fd_system_add_load(s, 0, 0.7));
        assert_ok(fd_system_add_load(s, 0, 0.3));
        break;
    case BASE:
        assert_ok(fd_system_set_mass(s, 0, 3.0));
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 20.0, 0.5));
        assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.4));
        assert_ok(fd_system_add_base(s));
        break;
    case DASHPOT_ONLY:
        assert_ok(fd_system_set_mass(s, 0, 1.5));
        assert_ok(fd_system_set_initial(s, 0, 0.0, 1.0));
        assert_ok(fd_system_add_dashpot(s, 0, FD_GROUND, 0.3));
        assert_ok(fd_system_add_load(s, 0, 0.5));
        break;
    default:
        assert_ok(fd_system_set_initial(s, 0, 0.5, 0.0));
        assert_ok(fd_system_add_spring(s, 0, FD_GROUND, 10.0, 2.0));
        assert_ok(fd_system_add_load(s, 0, 0.25));
        break;
    }
    if (calls)
        assert_ok(fd_system_add_element(s, 0, FD_GROUND, zero_force, calls));
    return s;
}

static fd_forcing *make_load(int load)
{
    fd_forcing *f = NULL;
    switch (load) {
    case WHITE:
        assert_ok(fd_forcing_create_white(&f, 1.0, DT, 7, 3, NULL));
        break;
    case SPECTRAL: /* M >= 64: the block (chirp-z) path of the per-step loads */
        assert_ok(fd_forcing_create_spectral(&f, 0.5, 0.05, 200, 5, 1, NULL));
        break;
    default:
        assert_ok(fd_forcing_create_harmonic(&f, 2.0, 6.0, NULL));
        break;
    }
    return f;
}

typedef struct trace {
    size_t n;
    double x[STEPS + 1], v[STEPS + 1];
} trace;

static int record(double t, const double *x, const double *v, const double *observed,
                  void *user)
{
    (void)t, (void)observed;
    trace *tr = user;
    tr->x[tr->n] = x[0];
    tr->v[tr->n] = v[0];
    ++tr->n;
    return 0;
}

static void run(int model, int load, fd_method method, size_t *calls, trace *out)
{
    fd_system *s = make_system(model, calls);
    fd_forcing *f = make_load(load);
    fd_driver *d = NULL;
    assert_ok(fd_driver_create_system(&d, s, DT, NULL));
    assert_ok(fd_driver_set_method(d, method));
    assert_ok(fd_driver_set_system_output(d, 1, record, out));
    out->n = 0;
    assert_ok(fd_driver_run(d, f, T_END));
    assert_int_equal(out->n, STEPS + 1);
    fd_driver_free(&d);
    fd_forcing_free(&f);
    fd_system_free(&s);
}

/* Every model, load and scheme: the fast run's x and v at every step are
 * the general run's bytes. */
static void compare_all(void)
{
    static const fd_method methods[] = {FD_METHOD_RK4, FD_METHOD_ETDRK4};
    static trace fast, general;
    for (int m = 0; m < MODELS; ++m)
        for (int l = 0; l < LOADS; ++l)
            for (int s = 0; s < 2; ++s) {
                size_t calls = 0;
                run(m, l, methods[s], NULL, &fast);
                run(m, l, methods[s], &calls, &general);
                assert_int_equal(calls, 4 * STEPS);
                /* Not a trivial run: the state moved and stayed finite. */
                assert_true(isfinite(fast.x[STEPS]) && fast.x[STEPS] != fast.x[0]);
                if (memcmp(fast.x, general.x, sizeof fast.x) != 0 ||
                    memcmp(fast.v, general.v, sizeof fast.v) != 0)
                    fail_msg("%s, %s load, %s: the fast step differs from the general one",
                             model_names[m], load_names[l], s ? "ETD-RK4" : "RK4");
            }
}

static void same_bytes_as_the_general_step(void **state)
{
    (void)state;
    unsetenv("FRACDAMP_KERNEL"); /* the fast path needs a fused kernel */
    compare_all();
}

/* The general step is the same on every instruction set (it has no bank
 * passes), and so is the fast one: check on the portable kernel too. */
static void same_bytes_on_the_portable_kernel(void **state)
{
    (void)state;
    setenv("FRACDAMP_KERNEL", "generic", 1);
    assert_string_equal(fd_kernel_name(), "generic");
    compare_all();
    unsetenv("FRACDAMP_KERNEL");
}


/* ---- Lanes: an ensemble steps W oscillators at once ---- */

#define SAMPLES 37 /* batches of 16, 16 and 5 */

/* The ensemble's per-row moments of `system` under `load`, FRACDAMP_LANES
 * set to `lanes` (NULL: the kernel's own width). */
static double *ensemble_rows(const fd_system *system, const fd_forcing *load, const char *lanes,
                             size_t *count)
{
    if (lanes)
        setenv("FRACDAMP_LANES", lanes, 1);
    else
        unsetenv("FRACDAMP_LANES");
    fd_ensemble *e = NULL;
    assert_ok(fd_ensemble_create_system(&e, system, load, DT, T_END, NULL));
    assert_ok(fd_ensemble_set_samples(e, SAMPLES));
    assert_ok(fd_ensemble_set_threads(e, 2));
    size_t rows = 0;
    assert_ok(fd_ensemble_rows(e, &rows));
    double *m = malloc(5 * rows * sizeof *m);
    assert_non_null(m);
    assert_ok(fd_ensemble_run(e));
    assert_ok(fd_ensemble_moments(e, rows, m, m + rows, m + 2 * rows, m + 3 * rows,
                                  m + 4 * rows));
    fd_ensemble_free(&e);
    unsetenv("FRACDAMP_LANES");
    *count = 5 * rows;
    return m;
}

/* Batched and unbatched, and the general path (the zero user element keeps
 * a model off both the fast step and the lanes), give an ensemble the same
 * bytes. */
static void lanes_give_the_same_bytes(void **state)
{
    (void)state;
    unsetenv("FRACDAMP_KERNEL");
    for (int m = 0; m < MODELS; ++m)
        for (int l = 0; l < LOADS; ++l) {
            size_t calls = 0, n1, n4, n16, ng;
            fd_system *fast = make_system(m, NULL), *general = make_system(m, &calls);
            fd_forcing *load = make_load(l);
            double *one = ensemble_rows(fast, load, "1", &n1);
            double *four = ensemble_rows(fast, load, "4", &n4);
            double *sixteen = ensemble_rows(fast, load, "16", &n16);
            double *ref = ensemble_rows(general, load, "16", &ng);
            assert_true(calls > 0); /* the general path ran */
            assert_memory_equal(one, ref, ng * sizeof *ref);
            assert_memory_equal(four, ref, ng * sizeof *ref);
            assert_memory_equal(sixteen, ref, ng * sizeof *ref);
            free(one);
            free(four);
            free(sixteen);
            free(ref);
            fd_forcing_free(&load);
            fd_system_free(&fast);
            fd_system_free(&general);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(same_bytes_as_the_general_step),
        cmocka_unit_test(same_bytes_on_the_portable_kernel),
        cmocka_unit_test(lanes_give_the_same_bytes),
    };
    return cmocka_run_group_tests_name("oscillator_kernel", tests, NULL, NULL);
}
