/* SPDX-License-Identifier: MIT */
/* Reading a text file line by line with a bounded line length: a huge or
 * hostile file fails at its first bad line without being read whole. A NUL
 * byte anywhere is an error (binary data); a line end is "\n" or "\r\n". */
#ifndef FRACDAMP_CLI_LINES_H
#define FRACDAMP_CLI_LINES_H

#include <stddef.h>
#include <stdio.h>

#define CLI_LINE_MAX 4096

typedef enum cli_line {
    CLI_LINE_OK,
    CLI_LINE_END,      /* no more lines */
    CLI_LINE_TOO_LONG, /* over CLI_LINE_MAX characters */
    CLI_LINE_NUL,      /* a NUL byte */
    CLI_LINE_ERROR,    /* a read error (errno) */
} cli_line;

typedef struct cli_lines {
    FILE *fp;
    size_t number; /* of the last line read; the failing one is number + 1 */
    size_t len;
    char text[CLI_LINE_MAX + 1]; /* the line, NUL-terminated, without its end */
} cli_lines;

void cli_lines_init(cli_lines *r, FILE *fp);
cli_line cli_lines_next(cli_lines *r);

/* 1 if text[0 .. len) is well-formed UTF-8. */
int cli_utf8_valid(const char *text, size_t len);

#endif /* FRACDAMP_CLI_LINES_H */
