/* SPDX-License-Identifier: MIT */
/* The one number syntax of the fracdamp program: every numeric value of an
 * option, of a spec (kanai-tajimi:WG,ZG, log:N:YMIN:YMAX, ...) and of a data
 * file goes through these functions, so that all follow the same rules:
 *
 *   real:  [+-] digits [. [digits]] [(e|E) [+-] digits]   or  [+-] . digits [...]
 *   count: digits
 *
 * No blanks, no hex floats, no inf or nan; a real that overflows or that is
 * nonzero but below the smallest normal double (2.2e-308) is refused rather
 * than rounded to infinity, zero or a subnormal; a count above 2^64 - 1 is
 * refused rather than clamped. */
#ifndef FRACDAMP_CLI_NUMBER_H
#define FRACDAMP_CLI_NUMBER_H

#include <stddef.h>
#include <stdint.h>

typedef enum cli_num {
    CLI_NUM_OK = 0,
    CLI_NUM_EMPTY,     /* no characters */
    CLI_NUM_SYNTAX,    /* not of the grammar above */
    CLI_NUM_TOO_LONG,  /* more than CLI_NUM_MAX_CHARS characters */
    CLI_NUM_OVERFLOW,  /* beyond the largest double, or beyond 2^64 - 1 */
    CLI_NUM_UNDERFLOW, /* nonzero, but below the smallest normal double */
} cli_num;

/* A number longer than this is not something a person or a program writes. */
#define CLI_NUM_MAX_CHARS 400

/* The `len` characters at `text` (no terminator needed) as a real. */
cli_num cli_real(const char *text, size_t len, double *out);

/* The `len` characters at `text` as a count. */
cli_num cli_count(const char *text, size_t len, uint64_t *out);

/* Why a value was refused, for messages: "is not a decimal number ...". */
const char *cli_num_reason(cli_num why);

#endif /* FRACDAMP_CLI_NUMBER_H */
