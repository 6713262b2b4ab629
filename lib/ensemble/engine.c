/* SPDX-License-Identifier: MIT */
/* The ordered parallel loop of engine.h. */
#define _POSIX_C_SOURCE 200809L

#include "engine.h"

#include <pthread.h>
#include <stdint.h>

typedef struct loop {
    const fd_engine_job *job;
    size_t end;
    pthread_mutex_t lock;
    pthread_cond_t changed;
    size_t next_claim, next_merge;
    size_t fail_at; /* smallest failed sample, or end */
    size_t fail_index; /* what to report for it */
    fd_status fail_status;
    int cancelled;
    /* Reorder buffer: a finished sample i waits in slot[i % slots] until
     * every smaller sample is merged. */
    size_t *slot_sample; /* sample in each slot, or SIZE_MAX: empty */
    void **slot;
    void **spare; /* free buffers, a stack */
    size_t nspare;
} loop;

typedef struct worker_arg {
    loop *l;
    size_t index;
} worker_arg;

/* Under the lock: merge every waiting sample that is next in order. */
static void merge_ready(loop *l)
{
    const fd_engine_job *job = l->job;
    for (;;) {
        const size_t k = l->next_merge % job->slots;
        if (l->slot_sample[k] != l->next_merge || l->next_merge >= l->fail_at || l->cancelled)
            return;
        void *r = l->slot[k];
        if (job->merge(job->ctx, l->next_merge, r) != 0)
            l->cancelled = 1;
        l->slot_sample[k] = SIZE_MAX;
        l->spare[l->nspare++] = r;
        ++l->next_merge;
    }
}

static void *worker_main(void *arg)
{
    const worker_arg *w = arg;
    loop *l = w->l;
    const fd_engine_job *job = l->job;
    pthread_mutex_lock(&l->lock);
    for (;;) {
        while (!l->cancelled && l->next_claim < l->fail_at &&
               (l->nspare == 0 || l->next_claim >= l->next_merge + job->slots))
            pthread_cond_wait(&l->changed, &l->lock);
        if (l->cancelled || l->next_claim >= l->fail_at)
            break;
        const size_t i = l->next_claim++;
        void *r = l->spare[--l->nspare];
        pthread_mutex_unlock(&l->lock);

        const fd_status st = job->compute(job->ctx, job->worker_state[w->index], i, r);

        pthread_mutex_lock(&l->lock);
        if (st == FD_OK && i < l->fail_at) {
            l->slot[i % job->slots] = r;
            l->slot_sample[i % job->slots] = i;
            merge_ready(l);
        } else {
            if (st != FD_OK && i < l->fail_at) {
                l->fail_at = i;
                l->fail_index = job->failed_index ? job->failed_index(job->ctx, i, r) : i;
                l->fail_status = st;
            }
            l->spare[l->nspare++] = r;
        }
        pthread_cond_broadcast(&l->changed);
    }
    pthread_mutex_unlock(&l->lock);
    return NULL;
}

fd_status fd__engine_run(const fd_engine_job *job, size_t end, size_t *failed)
{
    loop l = {.job = job, .end = end, .fail_at = end, .fail_status = FD_OK};
    const fd_alloc_fns *fns = job->alloc;
    l.slot_sample = fd__alloc_array(fns, job->slots, sizeof *l.slot_sample);
    l.slot = fd__alloc_array(fns, job->slots, sizeof *l.slot);
    l.spare = fd__alloc_array(fns, job->slots, sizeof *l.spare);
    pthread_t *tids = fd__alloc_array(fns, job->workers, sizeof *tids);
    worker_arg *args = fd__alloc_array(fns, job->workers, sizeof *args);
    fd_status st = l.slot_sample && l.slot && l.spare && tids && args ? FD_OK : FD_ENOMEM;
    if (st == FD_OK) {
        for (size_t k = 0; k < job->slots; ++k) {
            l.slot_sample[k] = SIZE_MAX;
            l.spare[k] = job->results[k];
        }
        l.nspare = job->slots;
        pthread_mutex_init(&l.lock, NULL);
        pthread_cond_init(&l.changed, NULL);
        /* A thread that cannot be started only means fewer workers: the
         * results do not depend on their number. */
        size_t started = 1;
        for (size_t k = 0; k < job->workers; ++k)
            args[k] = (worker_arg){&l, k};
        for (size_t k = 1; k < job->workers; ++k, ++started)
            if (pthread_create(&tids[k], NULL, worker_main, &args[k]) != 0)
                break;
        worker_main(&args[0]);
        for (size_t k = 1; k < started; ++k)
            pthread_join(tids[k], NULL);
        pthread_mutex_destroy(&l.lock);
        pthread_cond_destroy(&l.changed);
        *failed = SIZE_MAX;
        if (l.fail_at < end) {
            *failed = l.fail_index;
            st = l.fail_status;
        } else if (l.cancelled) {
            st = FD_ECANCELLED;
        }
    }
    fd__free(fns, l.slot_sample);
    fd__free(fns, l.slot);
    fd__free(fns, l.spare);
    fd__free(fns, tids);
    fd__free(fns, args);
    return st;
}
