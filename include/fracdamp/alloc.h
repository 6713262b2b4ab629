/* SPDX-License-Identifier: MIT */
/**
 * @file alloc.h
 * @brief Optional allocator hook.
 *
 * Every constructor takes a `const fd_allocator *`; NULL means the C
 * library's malloc/realloc/free. A handle copies the hook when it is created,
 * so the fd_allocator may be freed while handles made with it live on, but
 * the functions and their `user` data must outlive those handles.
 *
 * The library has no global allocator: two handles made with different hooks
 * never share memory.
 */
#ifndef FRACDAMP_ALLOC_H
#define FRACDAMP_ALLOC_H

#include <stddef.h>

#include "export.h"
#include "status.h"

FD_BEGIN_DECLS

/** Like malloc(size); `user` is the pointer given to fd_allocator_create. */
typedef void *(*fd_malloc_fn)(size_t size, void *user);
/** Like realloc(ptr, size); on failure returns NULL and leaves ptr valid. */
typedef void *(*fd_realloc_fn)(void *ptr, size_t size, void *user);
/** Like free(ptr); must accept NULL. */
typedef void (*fd_free_fn)(void *ptr, void *user);

/** Opaque allocator hook. */
typedef struct fd_allocator fd_allocator;

/**
 * Create an allocator hook. The hook object itself is allocated with
 * `malloc_fn` and released with `free_fn`.
 * @return FD_OK; FD_ENULL if `out` or any function is NULL (`user` may be
 *         NULL); FD_ENOMEM if `malloc_fn` fails. `*out` is set only on FD_OK.
 */
FD_API fd_status fd_allocator_create(fd_allocator **out, fd_malloc_fn malloc_fn,
                                     fd_realloc_fn realloc_fn, fd_free_fn free_fn,
                                     void *user);

/** Free an allocator hook and set `*alloc` to NULL. NULL and `*alloc == NULL` are no-ops. */
FD_API void fd_allocator_free(fd_allocator **alloc);

FD_END_DECLS

#endif /* FRACDAMP_ALLOC_H */
