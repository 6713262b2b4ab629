/* SPDX-License-Identifier: MIT */
#include <stdlib.h>

#include "alloc_internal.h"
#include "../core/error.h"

static void *libc_malloc(size_t size, void *user)
{
    (void)user;
    return malloc(size);
}

static void *libc_realloc(void *ptr, size_t size, void *user)
{
    (void)user;
    return realloc(ptr, size);
}

static void libc_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}

void fd__alloc_init(fd_alloc_fns *fns, const fd_allocator *a)
{
    if (a) {
        *fns = a->fns;
    } else {
        fns->malloc_fn = libc_malloc;
        fns->realloc_fn = libc_realloc;
        fns->free_fn = libc_free;
        fns->user = NULL;
    }
}

void *fd__alloc_array(const fd_alloc_fns *fns, size_t count, size_t size)
{
    if (count == 0 || size == 0 || count > SIZE_MAX / size)
        return NULL;
    return fns->malloc_fn(count * size, fns->user);
}

void *fd__realloc_array(const fd_alloc_fns *fns, void *ptr, size_t count, size_t size)
{
    if (count == 0 || size == 0 || count > SIZE_MAX / size)
        return NULL;
    return fns->realloc_fn(ptr, count * size, fns->user);
}

void fd__free(const fd_alloc_fns *fns, void *ptr)
{
    if (ptr)
        fns->free_fn(ptr, fns->user);
}

fd_status fd_allocator_create(fd_allocator **out, fd_malloc_fn malloc_fn,
                              fd_realloc_fn realloc_fn, fd_free_fn free_fn, void *user)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    if (!malloc_fn || !realloc_fn || !free_fn)
        return FD_FAIL(FD_ENULL, "%s is NULL",
                       !malloc_fn ? "malloc_fn" : !realloc_fn ? "realloc_fn" : "free_fn");
    fd_allocator *a = malloc_fn(sizeof *a, user);
    if (!a)
        return FD_FAIL_NOMEM();
    a->fns.malloc_fn = malloc_fn;
    a->fns.realloc_fn = realloc_fn;
    a->fns.free_fn = free_fn;
    a->fns.user = user;
    *out = a;
    return FD_OK;
}

void fd_allocator_free(fd_allocator **alloc)
{
    if (!alloc || !*alloc)
        return;
    fd_alloc_fns fns = (*alloc)->fns;
    fns.free_fn(*alloc, fns.user);
    *alloc = NULL;
}
