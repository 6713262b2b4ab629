/* SPDX-License-Identifier: MIT */
/* The safe writer of output.h. The point of it all: rename() may only ever
 * replace a regular file the user named (or a name that is free); every
 * other kind of object is written in place, so that `--out /dev/null` as
 * root writes to the device instead of replacing it. */
#define _GNU_SOURCE /* renameat2 and RENAME_EXCHANGE / RENAME_NOREPLACE (Linux) */

#include "output.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "paths.h"

/* Rows are small and many: a large buffer keeps writes cheap. */
#define OUTPUT_BUFFER (1 << 20)

enum { KIND_STDOUT, KIND_STREAM, KIND_FILE };
enum { STATE_OPEN, STATE_CLOSED, STATE_RENAMED, STATE_EXCHANGED, STATE_REPLACED };

void cli_outputs_init(cli_outputs *set, const char *cmd)
{
    memset(set, 0, sizeof *set);
    set->cmd = cmd;
}

static int refuse(const cli_outputs *set, const cli_output *o, const char *what, int err)
{
    if (err)
        return cli_usage_error(set->cmd, o->option, "'%s': %s: %s", o->shown, what,
                               strerror(err));
    return cli_usage_error(set->cmd, o->option, "'%s': %s", o->shown, what);
}

/* Open the directory of `path` and keep its last component in o->name. */
static int open_directory(cli_outputs *set, cli_output *o, const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (*base == '\0' || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return refuse(set, o, "names a directory, not a file", 0);
    o->name = strdup(base);
    char *dir = slash ? strndup(path, slash == path ? 1 : (size_t)(slash - path)) : strdup(".");
    if (!o->name || !dir) {
        free(dir);
        return refuse(set, o, "out of memory", 0);
    }
    o->dirfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    const int err = errno;
    free(dir);
    if (o->dirfd < 0)
        return refuse(set, o, "its directory cannot be used", err);
    return CLI_EXIT_OK;
}

/* A short random hidden name: any legal target name stays legal. */
static void temp_name(char *out, unsigned attempt)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t x = (uint64_t)ts.tv_nsec ^ ((uint64_t)ts.tv_sec << 30) ^
                 ((uint64_t)getpid() << 12) ^ (0x9E3779B97F4A7C15u * (attempt + 1));
    x ^= x >> 30; /* splitmix64's finaliser: every input bit moves every output bit */
    x *= 0xBF58476D1CE4E5B9u;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBu;
    x ^= x >> 31;
    static const char alphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    char *p = out + sizeof CLI_TEMP_PREFIX - 1;
    memcpy(out, CLI_TEMP_PREFIX, sizeof CLI_TEMP_PREFIX - 1);
    for (int k = 0; k < 10; ++k, x /= 36)
        *p++ = alphabet[x % 36];
    *p = '\0';
}

/* The temporary file beside the target; `old` is the file it replaces, or NULL. */
static int open_temp(cli_outputs *set, cli_output *o, const struct stat *old)
{
    int fd = -1;
    if (set->fixed_temp) {
        snprintf(o->temp, sizeof o->temp, "%s", set->fixed_temp);
        unlinkat(o->dirfd, o->temp, 0); /* a killed save's leftover */
    }
    for (unsigned attempt = 0; fd < 0 && attempt < (set->fixed_temp ? 1u : 100u); ++attempt) {
        if (!set->fixed_temp)
            temp_name(o->temp, attempt);
        /* 0666: the kernel takes the umask off, as for any new file. */
        fd = openat(o->dirfd, o->temp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                    0666);
        if (fd < 0 && errno != EEXIST) {
            o->temp[0] = '\0'; /* not ours: nothing to remove */
            return refuse(set, o, "cannot create a file in its directory", errno);
        }
    }
    if (fd < 0) {
        o->temp[0] = '\0';
        return refuse(set, o, "no free temporary name in its directory", 0);
    }
    o->slot = cli_signals_track(o->dirfd, o->temp);
    if (old) {
        if (fchown(fd, old->st_uid, old->st_gid) != 0) {
            /* Not permitted for a plain user: the new file is theirs. */
        }
        /* The permission bits, not set-id or sticky: this is data. */
        if (fchmod(fd, old->st_mode & 0777) != 0) {
            /* Keeps 0666 less the umask. */
        }
    }
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        const int err = errno;
        close(fd);
        return refuse(set, o, "cannot write", err);
    }
    setvbuf(o->fp, NULL, _IOFBF, OUTPUT_BUFFER);
    return CLI_EXIT_OK;
}

/* True if `st` is the object behind descriptor `fd`. */
static int same_as_fd(const struct stat *st, int fd)
{
    struct stat fst;
    return fstat(fd, &fst) == 0 && fst.st_dev == st->st_dev && fst.st_ino == st->st_ino;
}

/* A name that exists and is not a regular file, or that is one of our own
 * standard streams (e.g. /dev/stdout while stdout goes to a file): written
 * in place. */
static int open_in_place(cli_outputs *set, cli_output *o, const char *path,
                         const struct stat *st)
{
    o->dev = st->st_dev;
    o->ino = st->st_ino;
    if (same_as_fd(st, STDOUT_FILENO)) {
        o->kind = KIND_STDOUT;
        o->fp = stdout;
        setvbuf(stdout, NULL, _IOFBF, OUTPUT_BUFFER);
        return CLI_EXIT_OK;
    }
    o->kind = KIND_STREAM;
    /* Neither O_CREAT nor O_TRUNC: nothing is made or emptied by opening. */
    const int fd = same_as_fd(st, STDERR_FILENO) ? dup(STDERR_FILENO)
                                                 : open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return refuse(set, o, "cannot open", errno);
    o->fp = fdopen(fd, "w");
    if (!o->fp) {
        const int err = errno;
        close(fd);
        return refuse(set, o, "cannot write", err);
    }
    setvbuf(o->fp, NULL, _IOFBF, OUTPUT_BUFFER);
    return CLI_EXIT_OK;
}

/* A regular file reached through `path` (maybe through links), or a name
 * that is free: the temporary-file-and-rename path. */
static int open_file(cli_outputs *set, cli_output *o, const char *path, const struct stat *st)
{
    int err = 0;
    char *real = cli_follow_links(path, &err);
    if (!real)
        return refuse(set, o, "cannot follow the link", err);
    int rc = open_directory(set, o, real);
    free(real);
    if (rc != CLI_EXIT_OK)
        return rc;
    o->kind = KIND_FILE;
    struct stat now;
    const int exists = fstatat(o->dirfd, o->name, &now, AT_SYMLINK_NOFOLLOW) == 0;
    if (st) {
        /* The name led to a regular file: the file found by following the
         * links must be that one (not so for /proc's magic links). */
        if (!exists || !S_ISREG(now.st_mode) || now.st_dev != st->st_dev ||
            now.st_ino != st->st_ino)
            return refuse(set, o, "cannot tell which file the link leads to", 0);
        if ((st->st_mode & 0222) == 0)
            return cli_usage_error(set->cmd, o->option,
                                   "'%s' is read-only (mode %04o): not replaced", o->shown,
                                   (unsigned)(st->st_mode & 07777));
        if (faccessat(o->dirfd, o->name, W_OK, AT_EACCESS) != 0)
            return refuse(set, o, "not writable", errno);
        o->dev = st->st_dev;
        o->ino = st->st_ino;
        o->replaces = 1;
    } else {
        if (exists) /* appeared since we looked, or a dangling link's loop */
            return refuse(set, o, "changed while being opened", 0);
        struct stat dir;
        if (fstat(o->dirfd, &dir) != 0)
            return refuse(set, o, "its directory cannot be used", errno);
        o->dev = dir.st_dev;
        o->ino = dir.st_ino;
        o->is_new = 1;
    }
    return open_temp(set, o, st);
}

static int same_output(const cli_output *a, const cli_output *b)
{
    return a->is_new == b->is_new && a->dev == b->dev && a->ino == b->ino &&
           (!a->is_new || strcmp(a->name, b->name) == 0);
}

static void release(cli_output *o)
{
    if (o->fp && o->fp != stdout)
        fclose(o->fp);
    else if (o->fp)
        fflush(stdout); /* what is written is written */
    o->fp = NULL;
    if (o->kind == KIND_FILE && o->temp[0] && o->state != STATE_RENAMED &&
        o->state != STATE_REPLACED)
        unlinkat(o->dirfd, o->temp, 0);
    cli_signals_untrack(o->slot);
    if (o->dirfd >= 0)
        close(o->dirfd);
    free(o->name);
    memset(o, 0, sizeof *o);
    o->dirfd = o->slot = -1;
}

int cli_outputs_add(cli_outputs *set, const char *option, const char *path, FILE **fp)
{
    if (set->n == CLI_MAX_OUTPUTS)
        return cli_usage_error(set->cmd, option, "too many outputs");
    cli_output *o = &set->item[set->n];
    memset(o, 0, sizeof *o);
    o->option = option;
    o->shown = path ? path : "-";
    o->dirfd = o->slot = -1;
    int rc;
    struct stat st;
    if (!path || strcmp(path, "-") == 0) {
        o->kind = KIND_STDOUT;
        o->fp = stdout;
        setvbuf(stdout, NULL, _IOFBF, OUTPUT_BUFFER);
        if (fstat(STDOUT_FILENO, &st) == 0) {
            o->dev = st.st_dev;
            o->ino = st.st_ino;
            rc = CLI_EXIT_OK;
        } else {
            rc = cli_usage_error(set->cmd, option, "standard output is closed");
        }
    } else if (*path == '\0') {
        rc = cli_usage_error(set->cmd, option, "needs a file name (or - for standard output)");
    } else if (stat(path, &st) != 0) {
        rc = errno == ENOENT ? open_file(set, o, path, NULL)
                             : refuse(set, o, "cannot be used", errno);
    } else if (S_ISDIR(st.st_mode)) {
        rc = refuse(set, o, "is a directory", 0);
    } else if (S_ISBLK(st.st_mode)) {
        rc = refuse(set, o, "is a block device: not written", 0);
    } else if (S_ISREG(st.st_mode) && !same_as_fd(&st, STDOUT_FILENO) &&
               !same_as_fd(&st, STDERR_FILENO)) {
        rc = open_file(set, o, path, &st);
    } else {
        rc = open_in_place(set, o, path, &st);
    }
    for (size_t k = 0; k < set->n && rc == CLI_EXIT_OK; ++k)
        if (same_output(&set->item[k], o))
            rc = cli_usage_error(set->cmd, option, "'%s' is also the output of --%s", o->shown,
                                 set->item[k].option);
    if (rc != CLI_EXIT_OK) {
        release(o);
        return rc;
    }
    ++set->n;
    *fp = o->fp;
    return CLI_EXIT_OK;
}

/* ---- Commit ---- */

static int write_failed(const cli_outputs *set, const cli_output *o, int err)
{
    if (o->kind == KIND_STDOUT)
        cli_error(set->cmd, "--%s: writing standard output: %s", o->option,
                  strerror(err ? err : EIO));
    else
        cli_error(set->cmd, "--%s: writing '%s': %s", o->option, o->shown,
                  strerror(err ? err : EIO));
    return CLI_EXIT_RUNTIME;
}

/* Flush, sync and close a file; the data is on disk under its temporary name. */
static int complete_file(const cli_outputs *set, cli_output *o)
{
    int err = 0;
    if (fflush(o->fp) != 0 || ferror(o->fp))
        err = errno;
    else if (fsync(fileno(o->fp)) != 0 && errno != EINVAL) /* EINVAL: cannot sync, fine */
        err = errno;
    const int closed = fclose(o->fp);
    if (!err && closed != 0)
        err = errno;
    o->fp = NULL;
    o->state = STATE_CLOSED;
    return err ? write_failed(set, o, err) : CLI_EXIT_OK;
}

static int complete_stream(const cli_outputs *set, cli_output *o)
{
    int err = 0;
    if (fflush(o->fp) != 0 || ferror(o->fp))
        err = errno;
    if (o->kind == KIND_STREAM) {
        if (fclose(o->fp) != 0 && !err)
            err = errno;
        o->fp = NULL;
    }
    return err ? write_failed(set, o, err) : CLI_EXIT_OK;
}

static int still_there(const cli_output *o, const char *name)
{
    struct stat st;
    return fstatat(o->dirfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) &&
           st.st_dev == o->dev && st.st_ino == o->ino;
}

/* Put one completed file in place. An existing file is swapped with the
 * temporary one (so that it can be swapped back if a later output fails);
 * a new name is taken only if still free. */
static int put_in_place(const cli_outputs *set, cli_output *o)
{
#ifdef RENAME_EXCHANGE
    if (o->replaces) {
        if (!still_there(o, o->name))
            return write_failed(set, o, ESTALE);
        if (renameat2(o->dirfd, o->temp, o->dirfd, o->name, RENAME_EXCHANGE) == 0) {
            o->state = STATE_EXCHANGED;
            if (still_there(o, o->temp))
                return CLI_EXIT_OK;
            /* Someone swapped the file between our check and the exchange. */
            renameat2(o->dirfd, o->temp, o->dirfd, o->name, RENAME_EXCHANGE);
            o->state = STATE_CLOSED;
            return write_failed(set, o, ESTALE);
        }
        if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
            return write_failed(set, o, errno);
    } else {
        if (renameat2(o->dirfd, o->temp, o->dirfd, o->name, RENAME_NOREPLACE) == 0) {
            o->state = STATE_RENAMED;
            return CLI_EXIT_OK;
        }
        if (errno == EEXIST)
            return write_failed(set, o, EEXIST);
        if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
            return write_failed(set, o, errno);
    }
#endif
    /* A file system without exchange: a plain rename, which cannot be undone. */
    if (o->replaces && !still_there(o, o->name))
        return write_failed(set, o, ESTALE);
    if (renameat(o->dirfd, o->temp, o->dirfd, o->name) != 0)
        return write_failed(set, o, errno);
    o->state = o->replaces ? STATE_REPLACED : STATE_RENAMED;
    return CLI_EXIT_OK;
}

/* Undo put_in_place (a later output failed). */
static void take_back(cli_output *o)
{
#ifdef RENAME_EXCHANGE
    if (o->state == STATE_EXCHANGED &&
        renameat2(o->dirfd, o->temp, o->dirfd, o->name, RENAME_EXCHANGE) == 0)
        o->state = STATE_CLOSED; /* the new data is back under the temporary name */
#endif
    if (o->state == STATE_RENAMED && unlinkat(o->dirfd, o->name, 0) == 0)
        o->state = STATE_CLOSED;
}

int cli_outputs_commit(cli_outputs *set)
{
    int rc = CLI_EXIT_OK;
    /* 1. Every file complete and synced; 2. the streams flushed. */
    for (size_t k = 0; k < set->n && rc == CLI_EXIT_OK; ++k)
        if (set->item[k].kind == KIND_FILE)
            rc = complete_file(set, &set->item[k]);
    for (size_t k = 0; k < set->n && rc == CLI_EXIT_OK; ++k)
        if (set->item[k].kind != KIND_FILE)
            rc = complete_stream(set, &set->item[k]);
    /* 3. All renames or none: no signal may stop us half-way. */
    sigset_t saved;
    cli_signals_hold(&saved);
    size_t placed = 0;
    for (; placed < set->n && rc == CLI_EXIT_OK; ++placed)
        if (set->item[placed].kind == KIND_FILE)
            rc = put_in_place(set, &set->item[placed]);
    if (rc != CLI_EXIT_OK)
        while (placed-- > 0)
            take_back(&set->item[placed]);
    for (size_t k = 0; k < set->n; ++k) {
        cli_output *o = &set->item[k];
        if (o->state == STATE_EXCHANGED) { /* the old file, now under the temporary name */
            unlinkat(o->dirfd, o->temp, 0);
            o->state = STATE_REPLACED;
        }
        if (rc == CLI_EXIT_OK && o->kind == KIND_FILE)
            fsync(o->dirfd); /* the rename itself durable */
        release(o);
    }
    set->n = 0;
    cli_signals_release(&saved);
    return rc;
}

void cli_outputs_discard(cli_outputs *set)
{
    for (size_t k = 0; k < set->n; ++k)
        release(&set->item[k]);
    set->n = 0;
}

int cli_stdout_check(const char *cmd)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error(cmd, "writing standard output: %s", strerror(errno ? errno : EIO));
        return CLI_EXIT_RUNTIME;
    }
    return CLI_EXIT_OK;
}
