/* SPDX-License-Identifier: MIT */
/* fracdamp-mpi: `fracdamp ensemble` over the ranks of an MPI job (issue 18).
 * Every rank parses the same options and builds the same ensemble; the
 * run's blocks of 64 samples go in chunks (4 per rank, at most one per
 * block), handed out dynamically by an atomic counter on rank 0 (MPI
 * one-sided fetch-and-add: a rank that finishes early takes the next
 * chunk, as nonlinear and GL samples differ in cost); each rank runs its
 * chunks on --threads workers; rank 0 gathers the chunks' partials, merges
 * them and writes the files - the bytes `fracdamp ensemble` writes for the
 * same options, whatever the ranks and threads. A diverged sample stops
 * the hand-out and every rank exits 3; rank 0 writes nothing then, and
 * nothing if any rank dies (mpirun ends the job before the gather). */
#define _POSIX_C_SOURCE 200809L

#include <fcntl.h>
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "checkpoint.h"
#include "cli.h"
#include "signals.h"

#define CHUNKS_PER_RANK 4

typedef struct mpi_ctx {
    int rank, size;
    int saved_stderr; /* ranks > 0: stderr while the options are checked */
} mpi_ctx;

/* Every rank checks the same options and would print the same refusal:
 * only rank 0 speaks until the work starts (a rank's own failure after
 * that is its own to report). Standard output is rank 0's alone. */
static void quiet_until_run(mpi_ctx *m)
{
    m->saved_stderr = -1;
    if (m->rank == 0)
        return;
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null < 0)
        return;
    fflush(stdout);
    fflush(stderr);
    m->saved_stderr = dup(STDERR_FILENO);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    close(null);
}

static void speak_again(mpi_ctx *m)
{
    if (m->saved_stderr < 0)
        return;
    fflush(stderr);
    dup2(m->saved_stderr, STDERR_FILENO);
    close(m->saved_stderr);
    m->saved_stderr = -1;
}

/* The next chunk index from rank 0's counter. */
static long next_chunk(MPI_Win win)
{
    const long one = 1;
    long got = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
    MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, win);
    MPI_Win_unlock(0, win);
    return got;
}

static int mpi_run(void *user, fd_ensemble *ens, const char *tag, size_t blocks,
                   struct cli_chunks *ch, fd_status *st, int *writer)
{
    mpi_ctx *m = user;
    speak_again(m);
    const size_t per = (size_t)m->size * CHUNKS_PER_RANK;
    int rc = cli_chunks_init(ch, blocks < per ? blocks : per);
    long *counter = NULL;
    MPI_Win win;
    MPI_Win_allocate(m->rank == 0 ? (MPI_Aint)sizeof(long) : 0, sizeof(long), MPI_INFO_NULL,
                     MPI_COMM_WORLD, &counter, &win);
    if (m->rank == 0) {
        MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
        *counter = 0;
        MPI_Win_unlock(0, win);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    /* This rank's chunks; the smallest diverged sample, or UINT64_MAX. */
    *st = FD_OK;
    uint64_t failed = UINT64_MAX;
    int error = rc != CLI_EXIT_OK;
    for (long j; !error && (j = next_chunk(win)) < (long)ch->count;) {
        rc = cli_ensemble_chunk(ens, tag, (size_t)j, ch->count, &ch->part[j], &ch->size[j], st);
        if (*st == FD_EDIVERGED) {
            size_t f = 0;
            fd_ensemble_failed_sample(ens, &f);
            failed = f;
        }
        if (*st != FD_OK) {
            error = 1;
            /* No more chunks for anyone: the run has failed. */
            const long stop = (long)ch->count;
            long old = 0;
            MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
            MPI_Fetch_and_op(&stop, &old, MPI_LONG, 0, 0, MPI_REPLACE, win);
            MPI_Win_unlock(0, win);
        }
    }
    MPI_Win_free(&win);
    /* Agree on the outcome: a divergence anywhere, or another failure. */
    uint64_t first_failed = UINT64_MAX;
    int any_error = 0;
    MPI_Allreduce(&failed, &first_failed, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(&error, &any_error, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (first_failed != UINT64_MAX) {
        if (m->rank == 0)
            cli_error("ensemble", "sample %llu diverged (|x| or |v| above --bound, or not finite)",
                      (unsigned long long)first_failed);
        return CLI_EXIT_DIVERGED;
    }
    if (any_error) {
        if (*st != FD_OK)
            cli_error("ensemble", "rank %d: %s", m->rank, cli_status_text(*st));
        return CLI_EXIT_RUNTIME;
    }
    /* Rank 0 gathers every chunk: per chunk its index, size and bytes. */
    size_t bytes = 0;
    for (size_t j = 0; j < ch->count; ++j)
        if (ch->part[j])
            bytes += 16 + ch->size[j];
    if (bytes > INT32_MAX) {
        cli_error("ensemble", "rank %d: %zu bytes of partials are too many for one message",
                  m->rank, bytes);
        MPI_Abort(MPI_COMM_WORLD, CLI_EXIT_RUNTIME);
    }
    unsigned char *out = malloc(bytes ? bytes : 1);
    if (!out)
        MPI_Abort(MPI_COMM_WORLD, CLI_EXIT_RUNTIME);
    size_t at = 0;
    for (size_t j = 0; j < ch->count; ++j)
        if (ch->part[j]) {
            const uint64_t head[2] = {j, ch->size[j]};
            memcpy(out + at, head, 16);
            memcpy(out + at + 16, ch->part[j], ch->size[j]);
            at += 16 + ch->size[j];
            if (m->rank != 0) {
                free(ch->part[j]);
                ch->part[j] = NULL;
            }
        }
    const int mine = (int)bytes;
    int *sizes = m->rank == 0 ? malloc((size_t)m->size * sizeof *sizes) : NULL,
        *offsets = m->rank == 0 ? malloc((size_t)m->size * sizeof *offsets) : NULL;
    MPI_Gather(&mine, 1, MPI_INT, sizes, 1, MPI_INT, 0, MPI_COMM_WORLD);
    unsigned char *all = NULL;
    long long total = 0;
    if (m->rank == 0) {
        for (int r = 0; r < m->size; ++r) {
            offsets[r] = (int)total;
            total += sizes[r];
        }
        all = total <= INT32_MAX ? malloc(total ? (size_t)total : 1) : NULL;
        if (!all)
            MPI_Abort(MPI_COMM_WORLD, CLI_EXIT_RUNTIME);
    }
    MPI_Gatherv(out, mine, MPI_BYTE, all, sizes, offsets, MPI_BYTE, 0, MPI_COMM_WORLD);
    free(out);
    if (m->rank == 0) {
        for (size_t k = m->size > 0 ? (size_t)sizes[0] : 0; k < (size_t)total;) {
            uint64_t head[2];
            memcpy(head, all + k, 16);
            ch->part[head[0]] = malloc(head[1]);
            if (!ch->part[head[0]])
                MPI_Abort(MPI_COMM_WORLD, CLI_EXIT_RUNTIME);
            memcpy(ch->part[head[0]], all + k + 16, head[1]);
            ch->size[head[0]] = head[1];
            k += 16 + head[1];
        }
        *writer = 1;
    }
    free(all);
    free(sizes);
    free(offsets);
    return CLI_EXIT_OK;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    mpi_ctx m;
    MPI_Comm_rank(MPI_COMM_WORLD, &m.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m.size);
    int rc;
    if (argc >= 2 && strcmp(argv[1], "ensemble") == 0) {
        quiet_until_run(&m);
        cli_signals_install("ensemble");
        const cli_runner runner = {mpi_run, &m};
        rc = cli_ensemble_with(argc, argv, &runner);
    } else if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        if (m.rank == 0)
            printf("usage: mpirun -np R fracdamp-mpi ensemble [options] [--threads T]\n"
                   "fracdamp ensemble over the ranks of an MPI job: the same options and\n"
                   "the same files, byte for byte, whatever R and T (see fracdamp ensemble\n"
                   "--help and docs/distributed.md). Rank 0 writes the files.\n");
        rc = CLI_EXIT_OK;
    } else {
        if (m.rank == 0)
            fprintf(stderr, "fracdamp-mpi: usage: fracdamp-mpi ensemble [options] (see "
                            "fracdamp-mpi --help)\n");
        rc = CLI_EXIT_USAGE;
    }
    MPI_Finalize();
    return rc;
}
