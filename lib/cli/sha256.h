/* SPDX-License-Identifier: MIT */
/* SHA-256 (FIPS 180-4): how a run's tag names the files it read (a model,
 * a record, a PSD table) by their content, so that a partial carries no
 * path and a merge can check that the file it is given is the one the
 * shards read. A collision-resistant hash, not FNV: whoever sends a partial
 * must not be able to make another file match it. */
#ifndef FRACDAMP_CLI_SHA256_H
#define FRACDAMP_CLI_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct cli_sha256 {
    uint32_t h[8];
    uint64_t bytes;          /* hashed so far */
    unsigned char block[64]; /* the partial block */
} cli_sha256;

void cli_sha256_init(cli_sha256 *s);
void cli_sha256_add(cli_sha256 *s, const void *data, size_t n);
/* The digest as 64 lowercase hex digits and a NUL. */
void cli_sha256_hex(cli_sha256 *s, char hex[65]);

/* The digest of the file at `path` (any size, read in pieces). 0, or -1
 * with errno set (it cannot be opened or read, or is a directory). */
int cli_sha256_file(const char *path, char hex[65]);

#endif /* FRACDAMP_CLI_SHA256_H */
