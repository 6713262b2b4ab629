/* SPDX-License-Identifier: MIT */
/* A progress bar on stderr with the time left, redrawn only when the shown
 * percentage changes: fracdamp ensemble's fd_progress_fn, and the rows of
 * fracdamp moments --transient. */
#ifndef FRACDAMP_CLI_PROGRESS_H
#define FRACDAMP_CLI_PROGRESS_H

#include <stddef.h>

typedef struct cli_progress_bar {
    int last_percent;
    int draw;         /* stderr is a terminal, or --progress */
    double start;     /* of the current run (a chunk restarts the count) */
    size_t last_done;
} cli_progress_bar;

/* The fd_progress_fn of a cli_progress_bar (`user`). Also the checkpointed
 * run's way to stop at a signal (cli_signals_defer): it returns 1 then. */
int cli_show_progress(size_t done, size_t total, void *user);

/* The same bar counting `unit` ("rows": fracdamp moments --transient)
 * instead of samples. */
int cli_show_progress_of(size_t done, size_t total, const char *unit, cli_progress_bar *bar);

/* Monotonic seconds. */
double cli_seconds_now(void);

#endif /* FRACDAMP_CLI_PROGRESS_H */
