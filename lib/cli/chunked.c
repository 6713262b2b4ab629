/* SPDX-License-Identifier: MIT */
/* fracdamp ensemble's work in chunks (chunked.h): a shard's partial, a
 * checkpointed run, fracdamp-mpi's ranks' shares. */
#define _POSIX_C_SOURCE 200809L

#include "chunked.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "progress.h"
#include "signals.h"

#define CMD "ensemble"

int cli_ensemble_chunk(fd_ensemble *ens, const char *tag, size_t index, size_t count,
                       void **part, size_t *size, fd_status *st)
{
    *part = NULL;
    *st = fd_ensemble_set_shard(ens, index, count);
    if (*st == FD_OK)
        *st = fd_ensemble_run(ens);
    if (*st == FD_OK)
        *st = fd_ensemble_partial_size(ens, strlen(tag), size);
    if (*st == FD_OK) {
        *part = malloc(*size);
        *st = *part ? fd_ensemble_partial_write(ens, tag, *part, *size) : FD_ENOMEM;
    }
    if (*st != FD_OK) { /* no half-made chunk is kept, nor saved */
        free(*part);
        *part = NULL;
    }
    return *st == FD_OK ? CLI_EXIT_OK : *st == FD_ENOMEM ? CLI_EXIT_RUNTIME : CLI_EXIT_OK;
}

int cli_write_partial(const fd_ensemble *ens, const char *tag, FILE *fp)
{
    size_t size = 0;
    if (fd_ensemble_partial_size(ens, strlen(tag), &size) != FD_OK)
        return -1;
    void *buf = malloc(size);
    int rc = buf && fd_ensemble_partial_write(ens, tag, buf, size) == FD_OK &&
                     fwrite(buf, 1, size, fp) == size
                 ? 0
                 : -1;
    free(buf);
    return rc;
}

/* --checkpoint: the blocks in chunks (shards of the run), the completed
 * ones saved as they come, resumed from the file with --resume; then the
 * chunks merged into ens, with *st the status of that (or of the failed
 * chunk). CLI_EXIT_OK to go on to the files; otherwise the exit code
 * after one line (a signal: 128 + it, with a final checkpoint). */
int cli_run_chunked(const cli_chunked *eo, fd_ensemble *ens, const char *tag, cli_chunks *ch,
                    fd_status *st)
{
    cli_signals_defer();
    const size_t blocks = (eo->samples + 63) / 64;
    int rc = cli_chunks_init(ch, blocks < 32 ? blocks : 32);
    if (rc == CLI_EXIT_OK && eo->resume)
        rc = cli_checkpoint_load(CMD, eo->checkpoint, tag, ch);
    if (rc != CLI_EXIT_OK) {
        if (rc == CLI_EXIT_RUNTIME && ch->count == 0)
            cli_error(CMD, "%s", fd_status_string(FD_ENOMEM));
        return rc;
    }
    rc = cli_checkpoint_check_chunks(CMD, eo->checkpoint, ens, tag, ch);
    if (rc != CLI_EXIT_OK)
        return rc;
    double last = cli_seconds_now();
    size_t unsaved = 0;
    *st = FD_OK;
    for (size_t j = 0; j < ch->count && *st == FD_OK && !cli_signals_pending(); ++j) {
        if (ch->part[j])
            continue;
        if (cli_ensemble_chunk(ens, tag, j, ch->count, &ch->part[j], &ch->size[j], st) !=
                CLI_EXIT_OK ||
            *st != FD_OK)
            break;
        ++unsaved;
        if (*st == FD_OK && (eo->every == 0.0 ||
                             cli_seconds_now() - last >= eo->every)) {
            rc = cli_checkpoint_save(CMD, eo->checkpoint, tag, ch);
            if (rc != CLI_EXIT_OK)
                return rc;
            last = cli_seconds_now();
            unsaved = 0;
        }
    }
    const int sig = cli_signals_pending();
    if (sig) {
        /* Always a final one, even with no chunk done: the file says so. */
        (void)unsaved;
        cli_checkpoint_save(CMD, eo->checkpoint, tag, ch);
        cli_error(CMD, "interrupted by %s; '%s' holds %zu of %zu chunks (--resume continues); "
                       "no output file written",
                  sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP",
                  eo->checkpoint, cli_chunks_done(ch), ch->count);
        return 128 + sig;
    }
    if (*st == FD_OK)
        *st = fd_ensemble_merge_partials(ens, tag, (const void *const *)ch->part, ch->size,
                                         ch->count, NULL);
    return CLI_EXIT_OK;
}


/* Register every input and output of the run (paths.h). */
