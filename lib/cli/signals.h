/* SPDX-License-Identifier: MIT */
/* Interruption of the fracdamp program. SIGINT, SIGTERM and SIGHUP remove
 * every temporary file of the run, print one line naming the signal and exit
 * with 128 + the signal's number; SIGPIPE (the reader of standard output went
 * away) does the same without a message, as a pipeline's commands do.
 *
 * This is the program's only mutable global state, and the only way to
 * reach it from a signal handler: a fixed table of the temporary files that
 * exist now, each a directory descriptor and a name within it (so removal
 * needs no path building and is async-signal-safe). */
#ifndef FRACDAMP_CLI_SIGNALS_H
#define FRACDAMP_CLI_SIGNALS_H

#include <signal.h>

/* At most this many temporary files exist at once (one per output). */
#define CLI_MAX_TRACKED 16
/* A tracked name is at most this long (the temporary names are short). */
#define CLI_TRACKED_NAME 32

/* Install the handlers; `cmd` names the subcommand in the message (it must
 * outlive the program's run: a string literal). */
void cli_signals_install(const char *cmd);

/* Record the temporary file `name` (< CLI_TRACKED_NAME chars) in the
 * directory `dirfd`; returns its slot, or -1 if the table is full. */
int cli_signals_track(int dirfd, const char *name);
/* Forget slot `slot` (the file was removed or renamed); -1 is a no-op. */
void cli_signals_untrack(int slot);

/* Hold the handled signals back, e.g. while several renames must all
 * happen or none; cli_signals_release delivers what arrived meanwhile. */
void cli_signals_hold(sigset_t *saved);
void cli_signals_release(const sigset_t *saved);

/* From now on SIGINT, SIGTERM and SIGHUP only record the first of them
 * (cli_signals_pending: its number, or 0) for the program to finish its
 * work - a checkpoint - and exit with 128 + it. SIGPIPE is unchanged. */
void cli_signals_defer(void);
int cli_signals_pending(void);

#endif /* FRACDAMP_CLI_SIGNALS_H */
