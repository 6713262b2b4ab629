/* SPDX-License-Identifier: MIT */
/* Checkpoints of fracdamp ensemble (checkpoint.h). */
#define _POSIX_C_SOURCE 200809L

#include "checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fracdamp/fracdamp.h>

#include "cli.h"
#include "signals.h"

static const char magic[8] = "FDCKPT02";
/* The same header of the format before the run's tag hash (refused). */
static const char magic_01[8] = "FDCKPT01";
enum { HEADER = 32 }; /* magic, count, done, tag hash */

int cli_chunks_init(cli_chunks *c, size_t count)
{
    c->count = count;
    c->part = calloc(count, sizeof *c->part);
    c->size = calloc(count, sizeof *c->size);
    if (!c->part || !c->size) {
        cli_chunks_free(c);
        return CLI_EXIT_RUNTIME;
    }
    return CLI_EXIT_OK;
}

void cli_chunks_free(cli_chunks *c)
{
    for (size_t k = 0; c->part && k < c->count; ++k)
        free(c->part[k]);
    free(c->part);
    free(c->size);
    c->part = NULL;
    c->size = NULL;
    c->count = 0;
}

size_t cli_chunks_done(const cli_chunks *c)
{
    size_t n = 0;
    for (size_t k = 0; k < c->count; ++k)
        n += c->part[k] != NULL;
    return n;
}

static uint64_t fnv1a(const unsigned char *p, size_t n, uint64_t h)
{
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}
#define FNV_START 0xcbf29ce484222325ull

static int read_all(const char *path, unsigned char **out, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return errno == ENOENT ? 1 : -1;
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        errno = EINVAL;
        return -1;
    }
    *len = (size_t)st.st_size;
    *out = malloc(*len ? *len : 1);
    const int ok = *out && fread(*out, 1, *len, fp) == *len;
    fclose(fp);
    if (!ok) {
        free(*out);
        *out = NULL;
        return -1;
    }
    return 0;
}

int cli_checkpoint_load(const char *cmd, const char *path, const char *tag, cli_chunks *c)
{
    unsigned char *buf = NULL;
    size_t len = 0;
    const int r = read_all(path, &buf, &len);
    if (r == 1)
        return CLI_EXIT_OK; /* nothing to resume: a fresh start */
    if (r < 0) {
        cli_error(cmd, "--checkpoint: cannot read '%s': %s", path, strerror(errno));
        return CLI_EXIT_USAGE;
    }
    int rc = CLI_EXIT_OK, foreign = 0;
    uint64_t count = 0, done = 0, tag_hash = 0, sum = 0;
    if (len >= 8 && memcmp(buf, magic_01, 8) == 0)
        foreign = 2; /* an older fracdamp's: its run cannot be told */
    if (len < HEADER + 8 || len % 8 != 0 || memcmp(buf, magic, 8) != 0)
        rc = CLI_EXIT_USAGE;
    if (rc == CLI_EXIT_OK) {
        memcpy(&sum, buf + len - 8, 8);
        memcpy(&count, buf + 8, 8);
        memcpy(&done, buf + 16, 8);
        memcpy(&tag_hash, buf + 24, 8);
        if (fnv1a(buf, len - 8, FNV_START) != sum || count == 0 || count > (1u << 20) ||
            done > count)
            rc = CLI_EXIT_USAGE;
        else if (tag_hash != fnv1a((const unsigned char *)tag, strlen(tag), FNV_START)) {
            foreign = 1;
            rc = CLI_EXIT_USAGE;
        }
    }
    cli_chunks loaded = {0, NULL, NULL};
    if (rc == CLI_EXIT_OK && cli_chunks_init(&loaded, (size_t)count) != CLI_EXIT_OK)
        rc = CLI_EXIT_RUNTIME;
    size_t at = HEADER;
    for (uint64_t k = 0; k < done && rc == CLI_EXIT_OK; ++k) {
        uint64_t index = 0, size = 0;
        if (len - 8 - at < 16) {
            rc = CLI_EXIT_USAGE;
            break;
        }
        memcpy(&index, buf + at, 8);
        memcpy(&size, buf + at + 8, 8);
        at += 16;
        const char *t = NULL;
        size_t tl = 0;
        if (index >= count || loaded.part[index] || size > len - 8 - at || size % 8 != 0 ||
            fd_ensemble_partial_tag(buf + at, (size_t)size, &t, &tl) != FD_OK) {
            rc = CLI_EXIT_USAGE;
            break;
        }
        if (tl != strlen(tag) || memcmp(t, tag, tl) != 0) {
            foreign = 1;
            rc = CLI_EXIT_USAGE;
            break;
        }
        loaded.part[index] = malloc((size_t)size);
        if (!loaded.part[index]) {
            rc = CLI_EXIT_RUNTIME;
            break;
        }
        memcpy(loaded.part[index], buf + at, (size_t)size);
        loaded.size[index] = (size_t)size;
        at += (size_t)size;
    }
    if (rc == CLI_EXIT_OK && at != len - 8)
        rc = CLI_EXIT_USAGE;
    free(buf);
    if (rc == CLI_EXIT_USAGE)
        cli_error(cmd, foreign == 2  ? "--checkpoint: '%s' is an older fracdamp's (format 01); "
                                       "remove it to start afresh"
                       : foreign     ? "--checkpoint: '%s' is another run's (other options)"
                                     : "--checkpoint: '%s' is not a checkpoint, or damaged",
                  path);
    else if (rc == CLI_EXIT_RUNTIME)
        cli_error(cmd, "%s", fd_status_string(FD_ENOMEM));
    if (rc != CLI_EXIT_OK) {
        cli_chunks_free(&loaded);
        return rc;
    }
    cli_chunks_free(c);
    *c = loaded;
    return CLI_EXIT_OK;
}

static int put(int fd, const void *p, size_t n, uint64_t *h)
{
    *h = fnv1a(p, n, *h);
    const unsigned char *b = p;
    while (n > 0) {
        const ssize_t w = write(fd, b, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        b += w;
        n -= (size_t)w;
    }
    return 0;
}

/* The temporary file's name for `path`: always the same one, so that a save
 * after a SIGKILL in the middle of a save reuses (and renames away) what
 * that one left. */
static void temp_name(const char *path, char name[32])
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(name, 32, ".fracdamp-ckpt-%016llx",
             (unsigned long long)fnv1a((const unsigned char *)base, strlen(base), FNV_START));
}

void cli_checkpoint_remove(const char *path)
{
    unlink(path);
    char name[32];
    temp_name(path, name);
    const char *slash = strrchr(path, '/');
    if (!slash) {
        unlink(name);
        return;
    }
    char *temp = malloc((size_t)(slash - path) + 1 + sizeof name);
    if (!temp)
        return;
    memcpy(temp, path, (size_t)(slash - path) + 1);
    strcpy(temp + (slash - path) + 1, name);
    unlink(temp);
    free(temp);
}

int cli_checkpoint_save(const char *cmd, const char *path, const char *tag, const cli_chunks *c)
{
    /* The temporary file beside the checkpoint, so that rename() is atomic. */
    const char *slash = strrchr(path, '/');
    const size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    char *dir = malloc(dir_len + 2), *temp = malloc(dir_len + 32);
    if (!dir || !temp) {
        free(dir);
        free(temp);
        cli_error(cmd, "%s", fd_status_string(FD_ENOMEM));
        return CLI_EXIT_RUNTIME;
    }
    memcpy(dir, path, dir_len);
    strcpy(dir + dir_len, dir_len ? "" : ".");
    const int dirfd = open(dir, O_RDONLY | O_DIRECTORY);
    char name[32];
    temp_name(path, name);
    memcpy(temp, path, dir_len);
    strcpy(temp + dir_len, name);
    int rc = CLI_EXIT_RUNTIME;
    const int fd = dirfd >= 0 ? openat(dirfd, name, O_WRONLY | O_CREAT | O_TRUNC, 0666) : -1;
    const int slot = fd >= 0 ? cli_signals_track(dirfd, name) : -1;
    if (fd >= 0) {
        uint64_t h = FNV_START;
        const uint64_t count = c->count, done = cli_chunks_done(c);
        const uint64_t tag_hash = fnv1a((const unsigned char *)tag, strlen(tag), FNV_START);
        int ok = put(fd, magic, 8, &h) == 0 && put(fd, &count, 8, &h) == 0 &&
                 put(fd, &done, 8, &h) == 0 && put(fd, &tag_hash, 8, &h) == 0;
        for (size_t k = 0; ok && k < c->count; ++k) {
            if (!c->part[k])
                continue;
            const uint64_t index = k, size = c->size[k];
            ok = put(fd, &index, 8, &h) == 0 && put(fd, &size, 8, &h) == 0 &&
                 put(fd, c->part[k], c->size[k], &h) == 0;
        }
        const uint64_t sum = h;
        ok = ok && put(fd, &sum, 8, &h) == 0 && fsync(fd) == 0;
        ok = close(fd) == 0 && ok;
        /* The name in place, then the directory entry on disk. */
        if (ok && rename(temp, path) == 0) {
            cli_signals_untrack(slot);
            fsync(dirfd);
            rc = CLI_EXIT_OK;
        }
    }
    if (rc != CLI_EXIT_OK) {
        cli_error(cmd, "--checkpoint: cannot write '%s': %s", path, strerror(errno));
        if (fd >= 0) {
            unlinkat(dirfd, name, 0);
            cli_signals_untrack(slot);
        }
    }
    if (dirfd >= 0)
        close(dirfd);
    free(dir);
    free(temp);
    return rc;
}
