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
 *
 * @par Threads
 * A hook is called on the thread that calls the library function, with one
 * exception: fd_ensemble_run() runs its samples on worker threads
 * (fd_ensemble_set_threads(); the calling thread is one of them), and during
 * the run these call two hooks, concurrently with each other and with the
 * calling thread:
 * - the ensemble's own hook (given to fd_ensemble_create() or
 *   fd_ensemble_create_system()), for each sample's working memory (the
 *   model as a structure, the step kernel, state vectors, Newmark and GL
 *   histories) and for the statistics merged in sample order;
 * - in an ensemble of a Duffing model, the hook of the model's fractional
 *   operator: the hook of the fd_frac given to fd_duffing_create(), since
 *   fd_frac_clone() keeps an operator's hook and each sample copies the
 *   model's operator on its worker.
 *
 * The hooks of the load, of a structure (fd_ensemble_create_system()) and
 * its operators, and of the fd_duffing itself are called on the calling
 * thread only. A hook that may be called from several threads must be
 * thread-safe: the C library's functions are; one that keeps state (a count,
 * a pool) needs atomics or a lock, as in examples/ensemble_api.c. The same
 * holds for a hook shared by handles that the application itself uses on
 * several threads.
 */
#ifndef FRACDAMP_ALLOC_H
#define FRACDAMP_ALLOC_H

#include <stddef.h>

#include "export.h"
#include "status.h"

FD_BEGIN_DECLS

/**
 * @brief Allocation function of a hook, like malloc(size).
 * @param size bytes wanted; the library never asks for 0.
 * @param user the pointer given to fd_allocator_create().
 * @return memory suitably aligned for any object type, or NULL on failure.
 */
typedef void *(*fd_malloc_fn)(size_t size, void *user);
/**
 * @brief Reallocation function of a hook, like realloc(ptr, size).
 * @param ptr a block from this hook's fd_malloc_fn or fd_realloc_fn, or NULL.
 * @param size new size in bytes; the library never asks for 0.
 * @param user the pointer given to fd_allocator_create().
 * @return the moved or resized block, or NULL on failure, leaving `ptr`
 *         valid and unchanged.
 */
typedef void *(*fd_realloc_fn)(void *ptr, size_t size, void *user);
/**
 * @brief Release function of a hook, like free(ptr).
 * @param ptr a block from this hook's fd_malloc_fn or fd_realloc_fn. It
 *        should accept NULL, like free(); the library itself never passes
 *        NULL.
 * @param user the pointer given to fd_allocator_create().
 */
typedef void (*fd_free_fn)(void *ptr, void *user);

/** Opaque allocator hook. */
typedef struct fd_allocator fd_allocator;

/**
 * @brief Create an allocator hook.
 *
 * The hook object itself is allocated with `malloc_fn` and released with
 * `free_fn`.
 * @param[out] out receives the new hook, owned by the caller (release it
 *        with fd_allocator_free()); not NULL. Set only on FD_OK.
 * @param malloc_fn allocation function; not NULL. It must stay callable
 *        while any handle made with the hook lives, and be thread-safe if
 *        several threads may call it (see Threads above).
 * @param realloc_fn reallocation function; not NULL; the same lifetime.
 * @param free_fn release function; not NULL; the same lifetime.
 * @param user passed unchanged to the three functions; may be NULL.
 *        Borrowed: what it points to must outlive the handles.
 * @return FD_OK; FD_ENULL if `out` or any function is NULL; FD_ENOMEM if
 *         `malloc_fn` fails.
 */
FD_API fd_status fd_allocator_create(fd_allocator **out, fd_malloc_fn malloc_fn,
                                     fd_realloc_fn realloc_fn, fd_free_fn free_fn,
                                     void *user);

/**
 * @brief Free an allocator hook and set `*alloc` to NULL.
 *
 * Handles made with the hook keep working: each holds its own copy.
 * @param[in,out] alloc the hook to free; NULL and `*alloc == NULL` are
 *        no-ops.
 */
FD_API void fd_allocator_free(fd_allocator **alloc);

FD_END_DECLS

#endif /* FRACDAMP_ALLOC_H */
