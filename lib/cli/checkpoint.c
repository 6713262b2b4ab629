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
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fracdamp/fracdamp.h>

#include "cli.h"
#include "output.h"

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
    const int rc = cli_checkpoint_parse(cmd, path, buf, len, tag, c);
    free(buf);
    return rc;
}

int cli_checkpoint_parse(const char *cmd, const char *path, const unsigned char *buf,
                         size_t len, const char *tag, cli_chunks *c)
{
    int rc = CLI_EXIT_OK, foreign = 0, layout = 0;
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
        else if (count != c->count)
            layout = 1; /* checksum fine: another layout of chunks, not this run's */
        else if (tag_hash != fnv1a((const unsigned char *)tag, strlen(tag), FNV_START)) {
            foreign = 1;
            rc = CLI_EXIT_USAGE;
        }
    }
    if (layout)
        return cli_usage_error(cmd, "checkpoint", "'%s' holds %llu chunks, this run has %zu: "
                                                  "another run's, or damaged",
                               path, (unsigned long long)count, c->count);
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

/* The chunks a checkpoint holds, checked as the data they carry before any
 * work: merged on their own they must only lack the blocks still to run
 * (a bad statistic, another configuration or a repeated block is refused
 * now, not after the last chunk). */
int cli_checkpoint_check_chunks(const char *cmd, const char *path, fd_ensemble *ens,
                                const char *tag, const cli_chunks *ch)
{
    const size_t done = cli_chunks_done(ch);
    if (done == 0)
        return CLI_EXIT_OK;
    /* Chunk j must be shard j of the chunks (the run computes the others
     * by their slots): its samples are those blocks'. */
    for (size_t j = 0; j < ch->count; ++j) {
        uint64_t samples = 0, s0 = 0, s1 = 0;
        size_t need = 0, tag_len = 0;
        const char *t = NULL;
        if (!ch->part[j])
            continue;
        const fd_status span =
            fd_ensemble_partial_span(ch->part[j], ch->size[j], &need, &samples, &s0, &s1, &t,
                                     &tag_len);
        const uint64_t blocks = (samples + 63) / 64, lo = j * blocks / ch->count * 64,
                       hi = (j + 1) * blocks / ch->count * 64;
        if (span != FD_OK || s0 != lo || s1 != (hi < samples ? hi : samples))
            return cli_usage_error(cmd, "checkpoint", "'%s': its chunk %zu does not hold that "
                                                      "chunk's samples: damaged",
                                   path, j);
    }
    const void **parts = malloc(done * sizeof *parts);
    size_t *sizes = malloc(done * sizeof *sizes);
    fd_status st = FD_ENOMEM;
    size_t n = 0, bad = 0;
    if (parts && sizes) {
        for (size_t j = 0; j < ch->count; ++j)
            if (ch->part[j]) {
                parts[n] = ch->part[j];
                sizes[n++] = ch->size[j];
            }
        st = fd_ensemble_merge_partials(ens, tag, parts, sizes, n, &bad);
    }
    free(parts);
    free(sizes);
    if (st == FD_OK || (st == FD_EMISMATCH && bad == n))
        return CLI_EXIT_OK; /* complete, or only the chunks to run missing */
    if (st == FD_ENOMEM) {
        cli_error(cmd, "%s", fd_status_string(FD_ENOMEM));
        return CLI_EXIT_RUNTIME;
    }
    return cli_usage_error(cmd, "checkpoint", "'%s' does not hold this run's chunks: %s", path,
                           cli_status_text(st));
}

static int put(FILE *fp, const void *p, size_t n, uint64_t *h)
{
    *h = fnv1a(p, n, *h);
    return fwrite(p, 1, n, fp) == n ? 0 : -1;
}

/* The lock file's name beside the checkpoint: hidden, of fixed length
 * whatever the checkpoint's name, and not a name the writer's temporary
 * files can take (output.h). */
static void lock_name(const char *base, char name[48])
{
    snprintf(name, 48, CLI_TEMP_PREFIX "lock-%016llx",
             (unsigned long long)fnv1a((const unsigned char *)base, strlen(base), FNV_START));
}

/* The directory of `path` (open) and its last component. */
static int open_parent(const char *path, const char **base)
{
    const char *slash = strrchr(path, '/');
    *base = slash ? slash + 1 : path;
    char *dir = slash ? strndup(path, slash == path ? 1 : (size_t)(slash - path)) : strdup(".");
    if (!dir) {
        errno = ENOMEM;
        return -1;
    }
    const int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    free(dir);
    return fd;
}

int cli_checkpoint_lock(const char *cmd, const char *path, cli_ckpt_lock *lock)
{
    lock->dirfd = lock->fd = -1;
    const char *base = NULL;
    const int dirfd = open_parent(path, &base);
    if (dirfd < 0)
        return cli_usage_error(cmd, "checkpoint", "'%s': its directory cannot be used: %s", path,
                               strerror(errno));
    lock_name(base, lock->name);
    /* Another run may unlink the file it held between our open and our
     * flock: then the name leads elsewhere, and we try again. */
    for (int attempt = 0; attempt < 100; ++attempt) {
        const int fd =
            openat(dirfd, lock->name, O_RDONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0600);
        if (fd < 0) {
            const int err = errno;
            close(dirfd);
            return cli_usage_error(cmd, "checkpoint", "'%s': cannot make its lock file %s: %s",
                                   path, lock->name, strerror(err));
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int err = errno;
            close(fd);
            close(dirfd);
            if (err == EWOULDBLOCK)
                return cli_usage_error(cmd, "checkpoint", "'%s' is in use by another fracdamp "
                                                          "run",
                                       path);
            return cli_usage_error(cmd, "checkpoint", "'%s': cannot lock it: %s", path,
                                   strerror(err));
        }
        struct stat held, named;
        if (fstat(fd, &held) == 0 && fstatat(dirfd, lock->name, &named, AT_SYMLINK_NOFOLLOW) == 0 &&
            held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
            lock->dirfd = dirfd;
            lock->fd = fd;
            return CLI_EXIT_OK;
        }
        close(fd);
    }
    close(dirfd);
    return cli_usage_error(cmd, "checkpoint", "'%s': its lock file keeps changing", path);
}

void cli_checkpoint_unlock(cli_ckpt_lock *lock)
{
    if (lock->fd < 0)
        return;
    /* Ours while we hold it: remove it unless someone replaced it. */
    struct stat held, named;
    if (fstat(lock->fd, &held) == 0 &&
        fstatat(lock->dirfd, lock->name, &named, AT_SYMLINK_NOFOLLOW) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino)
        unlinkat(lock->dirfd, lock->name, 0);
    close(lock->fd);
    close(lock->dirfd);
    lock->fd = lock->dirfd = -1;
}

void cli_checkpoint_remove(const char *path)
{
    struct stat st;
    if (lstat(path, &st) == 0 && S_ISREG(st.st_mode))
        unlink(path);
}

/* Only ever a regular file or a free name: a link planted at the name
 * while the run went on is not followed. */
static int plain_file(const char *cmd, const char *path)
{
    struct stat st;
    if (lstat(path, &st) == 0 ? S_ISREG(st.st_mode) : errno == ENOENT)
        return CLI_EXIT_OK;
    return cli_usage_error(cmd, "checkpoint", "'%s' is not a regular file", path);
}

int cli_checkpoint_check(const char *cmd, const char *path)
{
    int rc = plain_file(cmd, path);
    cli_outputs set;
    FILE *fp = NULL;
    cli_outputs_init(&set, cmd);
    if (rc == CLI_EXIT_OK)
        rc = cli_outputs_add(&set, "checkpoint", path, &fp);
    cli_outputs_discard(&set);
    return rc;
}

int cli_checkpoint_save(const char *cmd, const char *path, const char *tag, const cli_chunks *c)
{
    /* The writer of every output: a fresh hidden temporary file (O_EXCL,
     * O_NOFOLLOW), fsync, rename over the name, fsync of the directory. */
    cli_outputs set;
    FILE *fp = NULL;
    cli_outputs_init(&set, cmd);
    /* One temporary name per checkpoint (the run holds its lock): a save
     * that SIGKILL stopped half-way is replaced by the next one. */
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    char temp[CLI_TRACKED_NAME];
    snprintf(temp, sizeof temp, CLI_TEMP_PREFIX "ckpt-%016llx",
             (unsigned long long)fnv1a((const unsigned char *)base, strlen(base), FNV_START));
    set.fixed_temp = temp;
    int rc = plain_file(cmd, path);
    if (rc == CLI_EXIT_OK)
        rc = cli_outputs_add(&set, "checkpoint", path, &fp);
    if (rc != CLI_EXIT_OK) {
        cli_outputs_discard(&set);
        return CLI_EXIT_RUNTIME;
    }
    uint64_t h = FNV_START;
    const uint64_t count = c->count, done = cli_chunks_done(c);
    const uint64_t tag_hash = fnv1a((const unsigned char *)tag, strlen(tag), FNV_START);
    int ok = put(fp, magic, 8, &h) == 0 && put(fp, &count, 8, &h) == 0 &&
             put(fp, &done, 8, &h) == 0 && put(fp, &tag_hash, 8, &h) == 0;
    for (size_t k = 0; ok && k < c->count; ++k) {
        if (!c->part[k])
            continue;
        const uint64_t index = k, size = c->size[k];
        ok = put(fp, &index, 8, &h) == 0 && put(fp, &size, 8, &h) == 0 &&
             put(fp, c->part[k], c->size[k], &h) == 0;
    }
    const uint64_t sum = h;
    ok = ok && put(fp, &sum, 8, &h) == 0;
    if (!ok) {
        cli_error(cmd, "--checkpoint: cannot write '%s': %s", path, strerror(errno));
        cli_outputs_discard(&set);
        return CLI_EXIT_RUNTIME;
    }
    return cli_outputs_commit(&set);
}
