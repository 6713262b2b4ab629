/* SPDX-License-Identifier: MIT */
/* Allocation-failure injection: each scenario is run with the k-th
 * allocation failing, for k = 0, 1, ... until it completes without
 * reaching a failure. Every run must return FD_OK or FD_ENOMEM, never crash,
 * and leave no live block once its handles are freed. This reaches every
 * allocation site a scenario passes through, without listing them. */
#include "fd_test.h"

/* A direct fd_ call whose FD_ENOMEM must leave the message "<its name>:
 * out of memory", written afresh. */
#define NOMEM_NAMED(call) nomem_named((fd_test_prime_error(#call), (call)), #call)

static fd_status nomem_named(fd_status st, const char *call)
{
    if (st == FD_ENOMEM) {
        char want[80];
        snprintf(want, sizeof want, "%.*s: out of memory", (int)fd_test_called_name(call), call);
        assert_string_equal(fd_last_error_message(), want);
    }
    return st;
}

typedef fd_status (*scenario_fn)(const fd_allocator *alloc);

static fd_status run_gl_stream(const fd_allocator *alloc)
{
    fd_frac *op = NULL;
    fd_status st = fd_frac_create_gl(&op, 0.5, alloc);
    if (st != FD_OK)
        return st;
    st = fd_frac_stream_begin(op, 0.01, 0.0);
    /* 5000 samples force two history reallocations (1024 -> 2048 -> 4096 -> 8192)
     * and the fast convolution's transforms, rows and work. */
    double d;
    for (int i = 1; i < 5000 && st == FD_OK; ++i)
        st = fd_frac_stream_push(op, 0.01 * i, &d);
    fd_frac_free(&op);
    return st;
}

static fd_status run_maxwell_segments(const fd_allocator *alloc)
{
    fd_frac *op = NULL;
    fd_status st = fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, alloc);
    if (st != FD_OK)
        return st;
    fd_frac *copy = NULL;
    st = fd_frac_clone(op, &copy);
    fd_frac_free(&op);
    fd_frac_free(&copy);
    return st;
}

static fd_status run_maxwell_nodes_and_apply(const fd_allocator *alloc)
{
    const double y[] = {0.5, 1.0, 2.0}, dy[] = {0.5, 0.5, 1.0};
    double x[16], d[16];
    for (int i = 0; i < 16; ++i)
        x[i] = i * 0.1;
    fd_frac *op = NULL;
    fd_status st = fd_frac_create_maxwell_nodes(&op, 0.5, 3, y, dy, alloc);
    if (st != FD_OK)
        return st;
    st = fd_frac_apply(op, 0.1, 16, x, d);
    fd_frac_free(&op);
    return st;
}

static fd_status run_gl_apply_and_clone(const fd_allocator *alloc)
{
    /* 3000 samples: the fast convolution's work, transforms and rows. */
    static double x[3000], d[3000];
    for (int i = 0; i < 3000; ++i)
        x[i] = i * 0.1;
    fd_frac *op = NULL, *copy = NULL;
    fd_status st = fd_frac_create_gl(&op, 0.5, alloc);
    if (st == FD_OK)
        st = fd_frac_apply(op, 0.1, 3000, x, d);
    if (st == FD_OK)
        st = fd_frac_clone(op, &copy);
    fd_frac_free(&op);
    fd_frac_free(&copy);
    return st;
}

static fd_status run_log_bank(const fd_allocator *alloc)
{
    fd_frac *op = NULL;
    fd_status st = fd_frac_create_maxwell_log(&op, 0.4, 16, 1e-3, 30.0, alloc);
    fd_frac_free(&op);
    return st;
}

/* Model, load, and a short driver run with each method. */
static fd_status run_models_and_drivers(const fd_allocator *alloc)
{
    fd_frac *ops[2] = {NULL, NULL};
    fd_duffing *m = NULL;
    fd_forcing *f = NULL;
    fd_driver *d = NULL;
    fd_status st = fd_frac_create_maxwell_log(&ops[0], 0.4, 8, 1e-3, 20.0, alloc);
    if (st == FD_OK)
        st = fd_frac_create_gl(&ops[1], 0.4, alloc);
    if (st == FD_OK)
        st = fd_forcing_create_harmonic(&f, 1.0, 1.0, alloc);
    for (int k = 0; k < 2 && st == FD_OK; ++k) {
        st = NOMEM_NAMED(fd_duffing_create(&m, 1.0, 1.0, 1.0, ops[k], alloc));
        if (st == FD_OK)
            st = NOMEM_NAMED(fd_driver_create(&d, m, 0.005, alloc));
        if (st == FD_OK) /* GL: 1200 samples, one history growth */
            st = NOMEM_NAMED(fd_driver_run(d, f, 6.0));
        fd_driver_free(&d);
        fd_duffing_free(&m);
    }
    fd_forcing_free(&f);
    fd_frac_free(&ops[0]);
    fd_frac_free(&ops[1]);
    return st;
}

static double step_load(double t, void *user)
{
    (void)user;
    return t > 1.0 ? 1.0 : 0.0;
}

static fd_status run_steppers(const fd_allocator *alloc)
{
    fd_rk4 *rk = NULL;
    fd_newmark *nm = NULL;
    fd_frac *gl = NULL;
    fd_duffing *m = NULL;
    fd_forcing *f = NULL;
    double z[2] = {1.0, 0.0};
    fd_status st = NOMEM_NAMED(fd_rk4_create(&rk, 2, fd_test_unit_oscillator, NULL, alloc));
    if (st == FD_OK)
        st = fd_rk4_step(rk, 0.0, 0.1, z);
    if (st == FD_OK)
        st = fd_forcing_create_callback(&f, step_load, NULL, alloc);
    if (st == FD_OK)
        st = fd_frac_create_gl(&gl, 0.5, alloc);
    if (st == FD_OK)
        st = fd_duffing_create_physical(&m, 2.0, 1.0, 2.0, 0.5, gl, alloc);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_newmark_create(&nm, m, f, 0.01, alloc));
    for (int i = 0; i < 1100 && st == FD_OK; ++i)
        st = NOMEM_NAMED(fd_newmark_step(nm));
    fd_frac *bank = NULL;
    fd_duffing *mb = NULL;
    fd_etd4 *etd = NULL;
    double zb[6] = {0.1, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (st == FD_OK)
        st = fd_frac_create_maxwell_log(&bank, 0.5, 4, 1e-2, 1e3, alloc);
    if (st == FD_OK)
        st = fd_duffing_create(&mb, 1.0, 1.0, 1.0, bank, alloc);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_etd4_create(&etd, mb, f, alloc));
    if (st == FD_OK)
        st = fd_etd4_step(etd, 0.0, 0.01, zb);
    fd_etd4_free(&etd);
    fd_duffing_free(&mb);
    fd_frac_free(&bank);
    fd_newmark_free(&nm);
    fd_duffing_free(&m);
    fd_frac_free(&gl);
    fd_forcing_free(&f);
    fd_rk4_free(&rk);
    return st;
}

/* Noise handles and a one-thread ensemble (pilot and main pass, workers,
 * per-run stepper state): every allocation the engine makes. */
static fd_status run_noise_and_ensemble(const fd_allocator *alloc)
{
    fd_frac *op = NULL;
    fd_duffing *m = NULL;
    fd_forcing *spec = NULL, *white = NULL, *copy = NULL;
    fd_ensemble *e = NULL;
    fd_forcing *table = NULL, *table_copy = NULL;
    const double tt[] = {0.0, 1.0, 2.0, 3.0}, ff[] = {0.0, 1.0, 0.0, -1.0};
    fd_status st = NOMEM_NAMED(fd_forcing_create_table(&table, 4, tt, ff, FD_INTERP_CUBIC, alloc));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_forcing_clone(table, &table_copy));
    fd_forcing_free(&table_copy);
    fd_forcing_free(&table);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_forcing_create_spectral(&spec, 0.2, 0.5, 10, 1, 0, alloc));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_forcing_create_white(&white, 0.2, 0.01, 1, 0, alloc));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_forcing_clone(spec, &copy));
    if (st == FD_OK)
        st = fd_frac_create_maxwell_log(&op, 0.5, 6, 1e-2, 10.0, alloc);
    if (st == FD_OK)
        st = fd_duffing_create(&m, 1.0, 1.0, 1.0, op, alloc);
    if (st == FD_OK) {
        st = NOMEM_NAMED(fd_ensemble_create(&e, m, spec, 0.01, 0.5, alloc));
    }
    if (st == FD_OK)
        st = fd_ensemble_set_samples(e, 2);
    if (st == FD_OK)
        st = fd_ensemble_set_threads(e, 1);
    if (st == FD_OK) {
        st = NOMEM_NAMED(fd_ensemble_run(e));
    }
    if (st == FD_OK) {
        double v;
        st = fd_ensemble_stationary(e, NULL, &v, NULL, NULL);
    }
    fd_ensemble_free(&e);
    fd_duffing_free(&m);
    fd_frac_free(&op);
    fd_forcing_free(&copy);
    fd_forcing_free(&white);
    fd_forcing_free(&spec);
    return st;
}

static fd_status run_modulated(const fd_allocator *alloc)
{
    /* The inner load is made with the C library; the modulated handle, its
     * copy of the inner load and its clone all come from the hook. */
    fd_forcing *spec = NULL, *mod = NULL, *copy = NULL;
    fd_status st = fd_forcing_create_spectral(&spec, 0.2, 0.5, 10, 1, 0, NULL);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_forcing_create_shinozuka_sato(&mod, spec, 0.1, 0.3, alloc));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_forcing_clone(mod, &copy));
    double v[4];
    if (st == FD_OK)
        st = fd_forcing_values(copy, 0.1, 0, 4, v);
    fd_forcing_free(&copy);
    fd_forcing_free(&mod);
    fd_forcing_free(&spec);
    return st;
}

static double flat_psd(double w, void *user)
{
    (void)w;
    (void)user;
    return 0.1;
}

/* Split banks (their stream and a stepper) and the moments calculator: its
 * blocks, the harmonics' copy, the quadrature's intervals. */
static fd_status run_split_and_moments(const fd_allocator *alloc)
{
    fd_frac *op = NULL, *copy = NULL;
    fd_duffing *m = NULL;
    fd_forcing *spec = NULL;
    fd_moments *mo = NULL;
    fd_system *s = NULL;
    fd_etd4 *etd = NULL;
    double dax[4] = {0.0, 0.1, 0.2, 0.3}, z[64] = {0};
    fd_status st = fd_frac_create_maxwell_split(&op, 0.5, 0.01, 2.0, 1e-4, alloc);
    if (st == FD_OK)
        st = fd_frac_clone(op, &copy);
    if (st == FD_OK)
        st = fd_frac_apply(copy, 0.01, 4, dax, dax);
    if (st == FD_OK)
        st = fd_duffing_create(&m, 1.0, 1.0, 1.0, op, alloc);
    if (st == FD_OK)
        st = fd_etd4_create(&etd, m, NULL, alloc);
    if (st == FD_OK)
        st = fd_etd4_step(etd, 0.0, 0.01, z);
    if (st == FD_OK)
        st = fd_forcing_create_spectral(&spec, 0.2, 0.5, 10, 1, 0, alloc);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_moments_create_duffing(&mo, m, alloc));
    if (st == FD_OK)
        st = fd_moments_set_linearization(mo, 1e-6, 50);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_moments_stationary_spectral(mo, spec));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_moments_stationary_psd(mo, flat_psd, NULL, 1e-6));
    fd_moments_free(&mo);
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_system_create(&s, 1, alloc));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_system_add_spring(s, 0, FD_GROUND, 1.0, 0.0));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_system_add_springpot(s, 0, FD_GROUND, 0.5, op));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_moments_create(&mo, s, alloc));
    if (st == FD_OK)
        st = NOMEM_NAMED(fd_moments_stationary_spectral(mo, spec));
    fd_moments_free(&mo);
    fd_system_free(&s);
    fd_forcing_free(&spec);
    fd_etd4_free(&etd);
    fd_duffing_free(&m);
    fd_frac_free(&copy);
    fd_frac_free(&op);
    return st;
}

/* An ensemble with barriers: their list (grown past its first capacity),
 * the passage counts, peaks and moments, the workers' tracking arrays. */
static fd_status run_barriers(const fd_allocator *alloc)
{
    fd_frac *op = NULL;
    fd_duffing *m = NULL;
    fd_forcing *spec = NULL;
    fd_ensemble *e = NULL;
    fd_status st = fd_forcing_create_spectral(&spec, 0.2, 0.5, 10, 1, 0, NULL);
    if (st == FD_OK)
        st = fd_frac_create_maxwell_log(&op, 0.5, 6, 1e-2, 10.0, NULL);
    if (st == FD_OK)
        st = fd_duffing_create(&m, 1.0, 1.0, 1.0, op, NULL);
    if (st == FD_OK)
        st = fd_ensemble_create(&e, m, spec, 0.01, 0.5, alloc);
    for (int k = 0; k < 10 && st == FD_OK; ++k) {
        st = NOMEM_NAMED(fd_ensemble_add_barrier(e, (size_t)(k % 2), 0.01 * (k + 1)));
    }
    if (st == FD_OK)
        st = fd_ensemble_set_samples(e, 2);
    if (st == FD_OK)
        st = fd_ensemble_set_threads(e, 1);
    if (st == FD_OK) {
        st = NOMEM_NAMED(fd_ensemble_run(e));
    }
    if (st == FD_OK) {
        double rate;
        st = fd_ensemble_crossings(e, 3, &rate, NULL, NULL);
    }
    fd_ensemble_free(&e);
    fd_duffing_free(&m);
    fd_frac_free(&op);
    fd_forcing_free(&spec);
    return st;
}

static fd_status run_allocator_itself(const fd_allocator *alloc)
{
    (void)alloc;
    return FD_OK;
}

static void inject(scenario_fn scenario, long min_sites)
{
    long k;
    for (k = 0;; ++k) {
        fd_test_heap heap = {0, 0, k, 0};
        fd_allocator *a = NULL;
        fd_status st = fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free,
                                           &heap);
        if (st == FD_OK) {
            st = scenario(a);
            fd_allocator_free(&a);
        }
        if (heap.live != 0)
            fail_msg("failure at allocation %ld leaked %ld block(s)", k, heap.live);
        if (st == FD_OK && heap.calls <= k)
            break; /* completed without reaching the failure: all sites covered */
        if (st != FD_ENOMEM)
            fail_msg("failure at allocation %ld gave %s, expected FD_ENOMEM", k,
                     fd_status_string(st));
    }
    /* Guard against a scenario that stopped allocating through the hook. */
    if (k < min_sites)
        fail_msg("only %ld allocation sites reached, expected >= %ld", k, min_sites);
}

static void gl_stream_survives_every_failure(void **state)
{
    (void)state;
    /* hook, handle + 2 arrays, 3 growths x 2, and the convolution's */
    inject(run_gl_stream, 1 + 3 + 6 + 3);
}

static void maxwell_grid_and_clone_survive_every_failure(void **state)
{
    (void)state;
    inject(run_maxwell_segments, 1 + 3 + 2);
}

static void maxwell_apply_survives_every_failure(void **state)
{
    (void)state;
    inject(run_maxwell_nodes_and_apply, 1 + 2 + 1);
}

static void gl_apply_and_clone_survive_every_failure(void **state)
{
    (void)state;
    inject(run_gl_apply_and_clone, 1 + 3 + 1 + 3 + 3);
}

static void log_bank_survives_every_failure(void **state)
{
    (void)state;
    inject(run_log_bank, 1 + 3);
}

static void models_and_drivers_survive_every_failure(void **state)
{
    (void)state;
    /* hook; 2 operators (2 + 3 blocks); load; per method: model (handle and
     * operator copy), driver, run (state + stepper or history) */
    inject(run_models_and_drivers, 12);
}

static void steppers_survive_every_failure(void **state)
{
    (void)state;
    inject(run_steppers, 1 + 2 + 3 + 3 + 4 + 3 + 2 + 2);
}

static void noise_and_ensemble_survive_every_failure(void **state)
{
    (void)state;
    /* hook; spectral (block, handle), white, clone (2); bank (3); model (2);
     * ensemble; per pass: results or workers arrays, forcing copy, driver,
     * per-run state and stepper */
    inject(run_noise_and_ensemble, 24);
}

static void modulated_loads_survive_every_failure(void **state)
{
    (void)state;
    /* hook; inner copy (block, handle), wrapper; clone: the same three */
    inject(run_modulated, 7);
}

static void split_banks_and_moments_survive_every_failure(void **state)
{
    (void)state;
    /* hook; split bank (fit scratch, handle, block) and its clone; apply's
     * scratch; model; stepper; load; moments (handle, 3 blocks, per pass
     * the harmonics or the quadrature); system and its calculator */
    inject(run_split_and_moments, 20);
}

static void barriers_survive_every_failure(void **state)
{
    (void)state;
    /* hook; ensemble (handle, ranges); the barrier list twice (8, 16);
     * per pass the engine's arrays and workers; the results' blocks */
    inject(run_barriers, 20);
}

static void allocator_creation_survives_failure(void **state)
{
    (void)state;
    inject(run_allocator_itself, 1);
}

static void failed_growth_keeps_the_stream(void **state)
{
    (void)state;
    /* A push that fails to grow the history changes nothing; once memory is
     * back, the same push succeeds and the stream equals an unhurt one. */
    fd_test_heap heap = {0, 0, -1, 0};
    fd_allocator *a = NULL;
    assert_ok(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free, &heap));
    fd_frac *op = NULL, *ref = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.4, a));
    assert_ok(fd_frac_create_gl(&ref, 0.4, NULL));
    assert_ok(fd_frac_stream_begin(op, 0.01, 1.0));
    assert_ok(fd_frac_stream_begin(ref, 0.01, 1.0));
    double v, w;
    for (int i = 1; i < 1024; ++i) {
        assert_ok(fd_frac_stream_push(op, 1.0 + sin(0.01 * i), &v));
        assert_ok(fd_frac_stream_push(ref, 1.0 + sin(0.01 * i), &w));
    }
    heap.max_bytes = 1; /* every further allocation fails */
    v = 42.0;
    assert_status(fd_frac_stream_push(op, 2.0, &v), FD_ENOMEM);
    assert_string_equal(fd_last_error_message(), "fd_frac_stream_push: out of memory");
    assert_true(v == 42.0);
    size_t len;
    assert_ok(fd_frac_stream_length(op, &len));
    assert_int_equal(len, 1024);
    heap.max_bytes = 0;
    assert_ok(fd_frac_stream_push(op, 2.0, &v));
    assert_ok(fd_frac_stream_push(ref, 2.0, &w));
    assert_true(v == w);
    fd_frac_free(&op);
    fd_frac_free(&ref);
    fd_allocator_free(&a);
    assert_int_equal(heap.live, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(modulated_loads_survive_every_failure),
        cmocka_unit_test(allocator_creation_survives_failure),
        cmocka_unit_test(split_banks_and_moments_survive_every_failure),
        cmocka_unit_test(barriers_survive_every_failure),
        cmocka_unit_test(gl_stream_survives_every_failure),
        cmocka_unit_test(maxwell_grid_and_clone_survive_every_failure),
        cmocka_unit_test(maxwell_apply_survives_every_failure),
        cmocka_unit_test(gl_apply_and_clone_survive_every_failure),
        cmocka_unit_test(failed_growth_keeps_the_stream),
        cmocka_unit_test(log_bank_survives_every_failure),
        cmocka_unit_test(models_and_drivers_survive_every_failure),
        cmocka_unit_test(steppers_survive_every_failure),
        cmocka_unit_test(noise_and_ensemble_survive_every_failure),
    };
    return cmocka_run_group_tests_name("alloc_fail", tests, NULL, NULL);
}
