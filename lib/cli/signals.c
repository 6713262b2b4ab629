/* SPDX-License-Identifier: MIT */
/* Signal handling of the fracdamp program: see signals.h. Everything the
 * handler does is async-signal-safe: unlinkat, write and _exit. */
#define _POSIX_C_SOURCE 200809L

#include "signals.h"

#include <fcntl.h>
#include <pthread.h>
#include <string.h>
#include <unistd.h>

typedef struct tracked {
    volatile sig_atomic_t used;
    int dirfd;
    char name[CLI_TRACKED_NAME];
} tracked;

static tracked g_tracked[CLI_MAX_TRACKED];
static const char *g_cmd = "";
/* cli_signals_defer: the first signal waits here for the program. */
static volatile sig_atomic_t g_defer, g_pending;

static const int HANDLED[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
#define NHANDLED (sizeof HANDLED / sizeof HANDLED[0])

static void say(const char *text) { (void)!write(STDERR_FILENO, text, strlen(text)); }

static const char *signal_name(int sig)
{
    switch (sig) {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    case SIGHUP:
        return "SIGHUP";
    default:
        return "SIGPIPE";
    }
}

static void on_signal(int sig)
{
    if (g_defer && sig != SIGPIPE) {
        if (!g_pending)
            g_pending = sig;
        return;
    }
    for (size_t k = 0; k < CLI_MAX_TRACKED; ++k)
        if (g_tracked[k].used)
            unlinkat(g_tracked[k].dirfd, g_tracked[k].name, 0);
    if (sig != SIGPIPE) {
        say("fracdamp ");
        say(g_cmd);
        say(": interrupted by ");
        say(signal_name(sig));
        say("; no output file written\n");
    }
    _exit(128 + sig);
}

void cli_signals_install(const char *cmd)
{
    g_cmd = cmd;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t k = 0; k < NHANDLED; ++k) /* one handler at a time */
        sigaddset(&sa.sa_mask, HANDLED[k]);
    for (size_t k = 0; k < NHANDLED; ++k) {
        /* A signal the caller chose to ignore (nohup, a shell's background
         * job) stays ignored. */
        struct sigaction old;
        if (sigaction(HANDLED[k], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(HANDLED[k], &sa, NULL);
    }
}

int cli_signals_track(int dirfd, const char *name)
{
    if (strlen(name) >= CLI_TRACKED_NAME)
        return -1;
    for (size_t k = 0; k < CLI_MAX_TRACKED; ++k)
        if (!g_tracked[k].used) {
            g_tracked[k].dirfd = dirfd;
            strcpy(g_tracked[k].name, name);
            g_tracked[k].used = 1; /* last: the handler sees whole entries only */
            return (int)k;
        }
    return -1;
}

void cli_signals_untrack(int slot)
{
    if (slot >= 0 && slot < CLI_MAX_TRACKED)
        g_tracked[slot].used = 0;
}

void cli_signals_hold(sigset_t *saved)
{
    sigset_t set;
    sigemptyset(&set);
    for (size_t k = 0; k < NHANDLED; ++k)
        sigaddset(&set, HANDLED[k]);
    pthread_sigmask(SIG_BLOCK, &set, saved);
}

void cli_signals_release(const sigset_t *saved) { pthread_sigmask(SIG_SETMASK, saved, NULL); }

void cli_signals_defer(void) { g_defer = 1; }

int cli_signals_pending(void) { return g_pending; }
