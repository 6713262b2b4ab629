/* SPDX-License-Identifier: MIT */
/* fracdamp ensemble --checkpoint: the run as chunks of its sample blocks
 * (each an ensemble partial, see fracdamp/ensemble.h), the completed ones
 * kept in a file written by the writer of every output (output.h: a fresh
 * hidden temporary file, fsync, rename, fsync of the directory), never
 * through a link, and locked against a second run. Format: "FDCKPT02", the chunk count, the
 * completed count, the FNV-1a hash of the run's tag, per completed chunk its
 * index, size and partial image, and the FNV-1a hash of all before it
 * (8-byte words, the writer's byte order). The tag's hash recognises another
 * run's checkpoint even before its first chunk is saved (format 01 had only
 * the partials' tags, so one with no chunk done was taken for any run's),
 * and each partial's own tag is checked too. */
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

/* Replace *c by the chunks in `path`, checking that there are c->count of
 * them (the run's layout) and that every partial there carries `tag`. A
 * missing file leaves *c as it is. CLI_EXIT_OK; or
 * CLI_EXIT_USAGE after one line naming --checkpoint (damaged, or another
 * run's); CLI_EXIT_RUNTIME (memory, read error). */
int cli_checkpoint_load(const char *cmd, const char *path, const char *tag, cli_chunks *c);

/* cli_checkpoint_load's check of the file's bytes `buf` (len of them),
 * named `path` in messages: what a fuzz target drives. */
int cli_checkpoint_parse(const char *cmd, const char *path, const unsigned char *buf,
                         size_t len, const char *tag, cli_chunks *c);

/* The chunks a checkpoint held (loaded into *ch), checked against the run
 * of `ens` (configured, nothing run) before any work: chunk j must hold
 * the samples of shard j of ch->count, and the chunks, merged on their
 * own, may lack only the blocks still to run (ens's results are replaced).
 * CLI_EXIT_OK, or CLI_EXIT_USAGE after one line naming --checkpoint, or
 * CLI_EXIT_RUNTIME (memory). */
struct fd_ensemble;
int cli_checkpoint_check_chunks(const char *cmd, const char *path, struct fd_ensemble *ens,
                                const char *tag, const cli_chunks *ch);

/* Before any work: `path` is a regular file or a free name in a directory
 * where the checkpoint can be written. CLI_EXIT_OK, or CLI_EXIT_USAGE after
 * one line naming --checkpoint. */
int cli_checkpoint_check(const char *cmd, const char *path);

/* An exclusive lock on `path` (flock of a hidden file beside it, held until
 * cli_checkpoint_unlock or the process ends), so that two runs never share
 * a checkpoint. */
typedef struct cli_ckpt_lock {
    int dirfd, fd;
    char name[48];
} cli_ckpt_lock;
/* CLI_EXIT_OK, or CLI_EXIT_USAGE after one line naming --checkpoint (in use
 * by another run, or the lock cannot be made). */
int cli_checkpoint_lock(const char *cmd, const char *path, cli_ckpt_lock *lock);
/* Release the lock and remove its file; nothing for a lock not taken
 * (fd < 0). */
void cli_checkpoint_unlock(cli_ckpt_lock *lock);

/* Write the completed chunks to `path` atomically. CLI_EXIT_OK, or
 * CLI_EXIT_RUNTIME after one line. */
int cli_checkpoint_save(const char *cmd, const char *path, const char *tag, const cli_chunks *c);

/* The run is done: remove the checkpoint (a regular file only). */
void cli_checkpoint_remove(const char *path);

#endif /* FRACDAMP_CLI_CHECKPOINT_H */
