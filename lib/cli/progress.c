/* SPDX-License-Identifier: MIT */
/* fracdamp ensemble's progress bar on stderr (progress.h). */
#define _POSIX_C_SOURCE 200809L

#include "progress.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "signals.h"

double cli_seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Also the checkpointed run's way to stop at a signal (cli_signals_defer). */
int cli_show_progress(size_t done, size_t total, void *user)
{
    return cli_show_progress_of(done, total, "samples", user);
}

int cli_show_progress_of(size_t done, size_t total, const char *unit, cli_progress_bar *bar)
{
    if (cli_signals_pending())
        return 1;
    if (!bar->draw)
        return 0;
    const double now = cli_seconds_now();
    if (done <= bar->last_done || bar->start == 0.0) { /* a new run */
        bar->start = now;
        bar->last_percent = -1;
    }
    bar->last_done = done;
    const int percent = (int)(100.0 * (double)done / (double)total);
    if (percent != bar->last_percent || done == total) {
        bar->last_percent = percent;
        char fill[41];
        const int n = percent * 40 / 100;
        memset(fill, '#', (size_t)n);
        memset(fill + n, ' ', (size_t)(40 - n));
        fill[40] = '\0';
        /* The time left at the mean rate so far. */
        const double left = (now - bar->start) / (double)done * (double)(total - done);
        const long secs = (long)(left + 0.5);
        char eta[32];
        if (secs >= 3600)
            snprintf(eta, sizeof eta, "%ldh%02ldm", secs / 3600, secs / 60 % 60);
        else if (secs >= 60)
            snprintf(eta, sizeof eta, "%ldm%02lds", secs / 60, secs % 60);
        else
            snprintf(eta, sizeof eta, "%lds", secs);
        fprintf(stderr, "\r[%s] %3d%% %zu/%zu %s, ETA %-7s", fill, percent, done, total, unit,
                eta);
        if (done == total)
            fputc('\n', stderr);
        cli_stderr_mid_line(done != total);
        fflush(stderr);
    }
    return 0;
}

