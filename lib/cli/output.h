/* SPDX-License-Identifier: MIT */
/* The one writer of every file the fracdamp program writes.
 *
 * What a name given to --out (or --pdf, --stats, ...) means:
 * - "-" (or no name): standard output;
 * - a name that does not exist yet, or an existing regular file: the rows go
 *   to a hidden temporary file in the same directory (a short name, so that
 *   any legal name can be the target), fsynced and renamed over the target
 *   only when the whole run succeeded. A new file gets mode 0666 less the
 *   umask; a replaced file keeps its permission bits (not set-id bits) and,
 *   where allowed, its owner;
 *   a file with no write permission at all (e.g. 0444) is not replaced;
 * - a symbolic link: the same rules for the file it leads to (the link stays);
 * - anything else that exists - a character device such as /dev/null, a FIFO,
 *   a terminal, /dev/stdout - is opened and written directly, never replaced;
 *   a directory or a block device is refused.
 *
 * A command opens all its outputs first (each is validated at once: exit 2
 * naming the option), writes them, then commits them together: every file
 * is complete before the first is renamed, and if anything fails no file of
 * the run is left and every earlier file is as it was. What went to a
 * stream (standard output, a device) cannot be taken back. */
#ifndef FRACDAMP_CLI_OUTPUT_H
#define FRACDAMP_CLI_OUTPUT_H

#include <stdio.h>
#include <sys/types.h>

#include "signals.h"

#define CLI_MAX_OUTPUTS 8
#define CLI_TEMP_PREFIX ".fracdamp-"

typedef struct cli_output {
    const char *option; /* "out", "pdf", ...: for messages */
    const char *shown;  /* the name as given, for messages */
    int kind;           /* private: standard output, stream or file */
    FILE *fp;
    /* Identity, to refuse one file named by two options: an existing
     * object's (dev, ino), or a new name's directory (dev, ino) and name. */
    dev_t dev;
    ino_t ino;
    int is_new;
    /* Files: the directory, the final name in it, the temporary name. */
    int dirfd;
    char *name;
    char temp[CLI_TRACKED_NAME];
    int slot;          /* signals.h table */
    int replaces;      /* an existing file (dev, ino) is replaced */
    int state;         /* private: commit progress */
} cli_output;

typedef struct cli_outputs {
    const char *cmd;
    /* NULL, or the one temporary name to use (< CLI_TRACKED_NAME chars): a
     * caller holding a lock on its output (the checkpoint) names it, so
     * that what a killed save left there is replaced, never left behind.
     * Whatever is at that name is unlinked first (a link, not its target);
     * the file is then created with O_EXCL | O_NOFOLLOW as any other. */
    const char *fixed_temp;
    size_t n;
    cli_output item[CLI_MAX_OUTPUTS];
} cli_outputs;

void cli_outputs_init(cli_outputs *set, const char *cmd);

/* Validate and open the output `path` (NULL or "-": standard output) of
 * --`option`; *fp receives the stream to write. CLI_EXIT_OK, or
 * CLI_EXIT_USAGE after one line naming the option (nothing is left open
 * for this output; the others stay as they were). */
int cli_outputs_add(cli_outputs *set, const char *option, const char *path, FILE **fp);

/* Complete and put in place every output. CLI_EXIT_OK, or CLI_EXIT_RUNTIME
 * after one line: then no file of the run is left. The set is empty after. */
int cli_outputs_commit(cli_outputs *set);

/* Drop every output (the run failed): temporary files are removed. */
void cli_outputs_discard(cli_outputs *set);

/* Flush standard output and report a write error on it (disk full, closed
 * pipe): CLI_EXIT_OK or CLI_EXIT_RUNTIME after one line. */
int cli_stdout_check(const char *cmd);

#endif /* FRACDAMP_CLI_OUTPUT_H */
