/* SPDX-License-Identifier: MIT */
/* fracdamp ensemble --checkpoint: the run as chunks of its sample blocks
 * (each an ensemble partial, see fracdamp/ensemble.h), the completed ones
 * kept in a file that is replaced atomically (temporary file, fsync,
 * rename, fsync of the directory). Format: "FDCKPT01", the chunk count, the
 * completed count, per completed chunk its index, size and partial image,
 * and the FNV-1a hash of all before it (8-byte words, the writer's byte
 * order). The partials carry the run's tag, so a checkpoint of another run
 * is recognised. */
#ifndef FRACDAMP_CLI_CHECKPOINT_H
#define FRACDAMP_CLI_CHECKPOINT_H

#include <stddef.h>

typedef struct cli_chunks {
    size_t count; /* chunks of the run */
    void **part;  /* count: a completed chunk's partial, or NULL */
    size_t *size;
} cli_chunks;

/* count chunks, none completed. CLI_EXIT_OK or CLI_EXIT_RUNTIME. */
int cli_chunks_init(cli_chunks *c, size_t count);
void cli_chunks_free(cli_chunks *c);
size_t cli_chunks_done(const cli_chunks *c);

/* Replace *c by the chunks in `path`, checking that every partial there
 * carries `tag`. A missing file leaves *c as it is. CLI_EXIT_OK; or
 * CLI_EXIT_USAGE after one line naming --checkpoint (damaged, or another
 * run's); CLI_EXIT_RUNTIME (memory, read error). */
int cli_checkpoint_load(const char *cmd, const char *path, const char *tag, cli_chunks *c);

/* Write the completed chunks to `path` atomically. CLI_EXIT_OK, or
 * CLI_EXIT_RUNTIME after one line. */
int cli_checkpoint_save(const char *cmd, const char *path, const cli_chunks *c);

/* The run is done: remove the checkpoint and any temporary file a killed
 * save left beside it. */
void cli_checkpoint_remove(const char *path);

#endif /* FRACDAMP_CLI_CHECKPOINT_H */
