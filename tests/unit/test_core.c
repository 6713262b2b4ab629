/* SPDX-License-Identifier: MIT */
/* Status strings, version, and the allocator hook. */
#include <string.h>

#include "fd_test.h"

static const fd_status all_status[] = {FD_OK,      FD_ENULL,    FD_ENOTFINITE, FD_EDOMAIN,
                                       FD_ESIZE,   FD_ENOMEM,   FD_EBACKEND,   FD_ESTATE,
                                       FD_EDIVERGED, FD_ECANCELLED, FD_ENOCONVERGE,
                                       FD_EFORMAT,  FD_EMISMATCH, FD_EUNSTABLE};
#define N_STATUS (sizeof all_status / sizeof all_status[0])

static void status_strings_are_distinct(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_STATUS; ++i) {
        const char *s = fd_status_string(all_status[i]);
        assert_non_null(s);
        assert_true(strlen(s) > 0);
        assert_string_not_equal(s, "unknown status");
        for (size_t j = 0; j < i; ++j)
            assert_string_not_equal(s, fd_status_string(all_status[j]));
    }
    assert_int_equal(FD_OK, 0);
}

static void status_values_are_frozen(void **state)
{
    (void)state;
    /* Numbers are ABI: scripts and other languages store them. */
    assert_int_equal(FD_ENULL, 1);
    assert_int_equal(FD_ENOTFINITE, 2);
    assert_int_equal(FD_EDOMAIN, 3);
    assert_int_equal(FD_ESIZE, 4);
    assert_int_equal(FD_ENOMEM, 5);
    assert_int_equal(FD_EBACKEND, 6);
    assert_int_equal(FD_ESTATE, 7);
    assert_int_equal(FD_EDIVERGED, 8);
    assert_int_equal(FD_ECANCELLED, 9);
    assert_int_equal(FD_ENOCONVERGE, 10);
    assert_int_equal(FD_EFORMAT, 11);
    assert_int_equal(FD_EMISMATCH, 12);
    assert_int_equal(FD_EUNSTABLE, 13);
}

static void unknown_status_has_a_string(void **state)
{
    (void)state;
    assert_string_equal(fd_status_string((fd_status)9999), "unknown status");
    assert_string_equal(fd_status_string((fd_status)-1), "unknown status");
}

static void version_matches_headers(void **state)
{
    (void)state;
    assert_string_equal(fd_version_string(), FD_VERSION_STRING);
    assert_int_equal(fd_version_number(), FD_VERSION_NUMBER);
    char expect[64];
    snprintf(expect, sizeof expect, "%d.%d.%d", FD_VERSION_MAJOR, FD_VERSION_MINOR,
             FD_VERSION_PATCH);
    assert_string_equal(fd_version_string(), expect);
}

static void allocator_rejects_null(void **state)
{
    (void)state;
    fd_test_heap heap = {0, 0, -1, 0};
    fd_allocator *a = (fd_allocator *)&heap; /* sentinel: must stay as is */
    assert_status(fd_allocator_create(NULL, fd_test_malloc, fd_test_realloc, fd_test_free, &heap),
                  FD_ENULL);
    assert_status(fd_allocator_create(&a, NULL, fd_test_realloc, fd_test_free, &heap), FD_ENULL);
    assert_status(fd_allocator_create(&a, fd_test_malloc, NULL, fd_test_free, &heap), FD_ENULL);
    assert_status(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, NULL, &heap), FD_ENULL);
    assert_ptr_equal(a, (fd_allocator *)&heap);
    fd_allocator_free(NULL);
    fd_allocator *none = NULL;
    fd_allocator_free(&none);
    assert_int_equal(heap.live, 0);
}

static void allocator_failure_is_reported(void **state)
{
    (void)state;
    fd_test_heap heap = {0, 0, 0, 0};
    fd_allocator *a = NULL;
    assert_status(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free, &heap),
                  FD_ENOMEM);
    assert_null(a);
    assert_int_equal(heap.live, 0);
}

static void handles_use_the_hook_and_outlive_it(void **state)
{
    (void)state;
    fd_test_heap heap = {0, 0, -1, 0};
    fd_allocator *a = NULL;
    assert_ok(fd_allocator_create(&a, fd_test_malloc, fd_test_realloc, fd_test_free, &heap));
    assert_int_equal(heap.live, 1);
    fd_frac *gl = NULL, *mw = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, a));
    assert_ok(fd_frac_create_maxwell_grid(&mw, 0.5, FD_FRAC_GRID_PAPER, a));
    assert_true(heap.live > 1);
    fd_allocator_free(&a); /* handles copied the hook */
    assert_null(a);
    /* Push past GL's initial capacity so that realloc goes through the hook too. */
    double d;
    assert_ok(fd_frac_stream_begin(gl, 0.01, 0.0));
    for (int i = 1; i < 5000; ++i)
        assert_ok(fd_frac_stream_push(gl, 0.01 * i, &d));
    fd_frac_free(&gl);
    fd_frac_free(&mw);
    assert_null(gl);
    assert_int_equal(heap.live, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(status_strings_are_distinct),
        cmocka_unit_test(status_values_are_frozen),
        cmocka_unit_test(unknown_status_has_a_string),
        cmocka_unit_test(version_matches_headers),
        cmocka_unit_test(allocator_rejects_null),
        cmocka_unit_test(allocator_failure_is_reported),
        cmocka_unit_test(handles_use_the_hook_and_outlive_it),
    };
    return cmocka_run_group_tests_name("core", tests, NULL, NULL);
}
