/* SPDX-License-Identifier: MIT */
/* Private: the allocator hook as every handle stores it. */
#ifndef FD_ALLOC_INTERNAL_H
#define FD_ALLOC_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "fracdamp/alloc.h"

/* Each handle keeps its own copy, so handles never share allocator state. */
typedef struct fd_alloc_fns {
    fd_malloc_fn malloc_fn;
    fd_realloc_fn realloc_fn;
    fd_free_fn free_fn;
    void *user;
} fd_alloc_fns;

/* The public hook is exactly the copied functions; library code that holds
 * an fd_alloc_fns wraps it in one of these to create sub-handles. */
struct fd_allocator {
    fd_alloc_fns fns;
};

/* Copy the hook `a`, or the C library's functions when `a` is NULL. */
void fd__alloc_init(fd_alloc_fns *fns, const fd_allocator *a);

/* Array helpers: NULL on overflow of count * size as well as on failure, so
 * callers have one failure path. */
void *fd__alloc_array(const fd_alloc_fns *fns, size_t count, size_t size);
void *fd__realloc_array(const fd_alloc_fns *fns, void *ptr, size_t count, size_t size);
void fd__free(const fd_alloc_fns *fns, void *ptr);

#endif /* FD_ALLOC_INTERNAL_H */
