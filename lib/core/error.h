/* SPDX-License-Identifier: MIT */
/* The detail behind a failed call: which function, which argument, which
 * rule. Every public function that returns an error sets it through
 * FD_FAIL, so fd_last_error_message() always describes the latest failure
 * on the calling thread (thread-local: the library's only per-thread
 * state, and no shared state at all). */
#ifndef FD_CORE_ERROR_H
#define FD_CORE_ERROR_H

#include <stddef.h>

#include "fracdamp/status.h"

#if defined(__GNUC__)
#define FD_PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define FD_PRINTF_LIKE(f, a)
#endif

/* Record "fn: <printf of fmt>" as this thread's last error; returns
 * `status` so a check reads `return fd__fail(FD_EDOMAIN, fn, ...)`. */
fd_status fd__fail(fd_status status, const char *fn, const char *fmt, ...) FD_PRINTF_LIKE(3, 4);

/* The same, named after the enclosing function (use it in public
 * functions; static helpers take the public caller's name as `fn`). */
#define FD_FAIL(status, ...) fd__fail((status), __func__, __VA_ARGS__)

/* FD_ENULL naming the first of the listed pointer arguments (up to 8) that
 * is NULL: `if (!op || !out) return FD_FAIL_NULLS(op, out);`. */
#define FD_FAIL_NULLS(...)                                                              \
    fd__fail_nulls(__func__, #__VA_ARGS__, (const unsigned char[]){FD__NULL_FLAGS(__VA_ARGS__)}, \
                   FD__NARGS(__VA_ARGS__))
fd_status fd__fail_nulls(const char *fn, const char *names, const unsigned char *is_null,
                         size_t n);

/* The flags {p1 == NULL, p2 == NULL, ...}: a comparison, so function
 * pointers work as well as data pointers. */
#define FD__NARGS(...) FD__NARGS_(__VA_ARGS__, 8, 7, 6, 5, 4, 3, 2, 1, 0)
#define FD__NARGS_(a1, a2, a3, a4, a5, a6, a7, a8, n, ...) n
#define FD__CAT(a, b) FD__CAT_(a, b)
#define FD__CAT_(a, b) a##b
#define FD__NULL_FLAGS(...) FD__CAT(FD__NF, FD__NARGS(__VA_ARGS__))(__VA_ARGS__)
#define FD__NF1(a) (a) == NULL
#define FD__NF2(a, ...) (a) == NULL, FD__NF1(__VA_ARGS__)
#define FD__NF3(a, ...) (a) == NULL, FD__NF2(__VA_ARGS__)
#define FD__NF4(a, ...) (a) == NULL, FD__NF3(__VA_ARGS__)
#define FD__NF5(a, ...) (a) == NULL, FD__NF4(__VA_ARGS__)
#define FD__NF6(a, ...) (a) == NULL, FD__NF5(__VA_ARGS__)
#define FD__NF7(a, ...) (a) == NULL, FD__NF6(__VA_ARGS__)
#define FD__NF8(a, ...) (a) == NULL, FD__NF7(__VA_ARGS__)

#define FD_FAIL_NOMEM() FD_FAIL(FD_ENOMEM, "out of memory")

/* Give a failure from a nested public call the outer function's name: the
 * user called `fn`, so the message should say so. Returns `status`. */
fd_status fd__fail_as(fd_status status, const char *fn);

#endif /* FD_CORE_ERROR_H */
