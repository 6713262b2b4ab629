/* SPDX-License-Identifier: MIT */
/* fracdamp ensemble's work in chunks: the partial of a shard, a run in
 * chunks kept in a checkpoint (checkpoint.h), and the chunk of a rank. */
#ifndef FRACDAMP_CLI_CHUNKED_H
#define FRACDAMP_CLI_CHUNKED_H

#include <stdio.h>

#include <fracdamp/fracdamp.h>

#include "checkpoint.h"

/* The last shard run's partial, with `tag`, written to fp: 0 or -1. */
int cli_write_partial(const fd_ensemble *ens, const char *tag, FILE *fp);

/* --checkpoint FILE [--checkpoint-every S] [--resume] of a run of
 * `samples` samples. */
typedef struct cli_chunked {
    const char *checkpoint;
    double every; /* seconds between saves; 0: after every chunk */
    int resume;
    size_t samples;
} cli_chunked;

/* The blocks in chunks (shards of the run), the completed ones saved as
 * they come, resumed from the file with `resume`; then the chunks merged
 * into ens, with *st the status of that (or of the failed chunk).
 * CLI_EXIT_OK to go on to the files; otherwise the exit code after one
 * line (a signal: 128 + it, with a final checkpoint). */
int cli_run_chunked(const cli_chunked *eo, fd_ensemble *ens, const char *tag, cli_chunks *ch,
                    fd_status *st);

#endif /* FRACDAMP_CLI_CHUNKED_H */
