/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L

#include "parallel.h"

#include <pthread.h>

typedef struct range {
    void (*fn)(void *ctx, size_t begin, size_t end, size_t part);
    void *ctx;
    size_t begin, end, part;
} range;

static void *run_range(void *arg)
{
    const range *r = arg;
    r->fn(r->ctx, r->begin, r->end, r->part);
    return NULL;
}

void fd__parallel_ranges(size_t count, size_t threads, size_t work,
                         void (*fn)(void *ctx, size_t begin, size_t end, size_t part),
                         void *ctx)
{
    range part[FD_PARALLEL_MAX_THREADS];
    pthread_t tid[FD_PARALLEL_MAX_THREADS];
    int started[FD_PARALLEL_MAX_THREADS] = {0};
    size_t n = threads < FD_PARALLEL_MAX_THREADS ? threads : FD_PARALLEL_MAX_THREADS;
    if (n > count)
        n = count;
    if (n == 0 || work < 65536)
        n = 1;
    for (size_t t = 0; t < n; ++t)
        part[t] = (range){fn, ctx, count * t / n, count * (t + 1) / n, t};
    for (size_t t = 1; t < n; ++t)
        started[t] = pthread_create(&tid[t], NULL, run_range, &part[t]) == 0;
    run_range(&part[0]);
    for (size_t t = 1; t < n; ++t) {
        if (started[t])
            pthread_join(tid[t], NULL);
        else
            run_range(&part[t]);
    }
}
