/* SPDX-License-Identifier: MIT */
/* Strict decimal numbers: the grammar is checked by hand first, and strtod
 * only converts text already known to be decimal, so its extensions (hex
 * floats, inf, nan, leading blanks, locale quirks) never get a say. */
#include "number.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* Length of the leading run of digits of text[0 .. len). */
static size_t digits(const char *text, size_t len)
{
    size_t n = 0;
    while (n < len && is_digit(text[n]))
        ++n;
    return n;
}

/* 1 if text[0 .. len) is a decimal real of the grammar in number.h. */
static int decimal_syntax(const char *text, size_t len)
{
    size_t i = 0;
    if (i < len && (text[i] == '+' || text[i] == '-'))
        ++i;
    const size_t whole = digits(text + i, len - i);
    i += whole;
    size_t fraction = 0;
    if (i < len && text[i] == '.') {
        ++i;
        fraction = digits(text + i, len - i);
        i += fraction;
    }
    if (whole + fraction == 0)
        return 0;
    if (i < len && (text[i] == 'e' || text[i] == 'E')) {
        ++i;
        if (i < len && (text[i] == '+' || text[i] == '-'))
            ++i;
        const size_t exponent = digits(text + i, len - i);
        if (exponent == 0)
            return 0;
        i += exponent;
    }
    return i == len;
}

cli_num cli_real(const char *text, size_t len, double *out)
{
    if (len == 0)
        return CLI_NUM_EMPTY;
    if (len > CLI_NUM_MAX_CHARS)
        return CLI_NUM_TOO_LONG;
    if (!decimal_syntax(text, len))
        return CLI_NUM_SYNTAX;
    char buf[CLI_NUM_MAX_CHARS + 1];
    memcpy(buf, text, len);
    buf[len] = '\0';
    const double v = strtod(buf, NULL);
    if (!isfinite(v))
        return CLI_NUM_OVERFLOW;
    /* strtod rounds a tiny value to a subnormal or to zero: either way not
     * the number written. A written zero ("0", "0.0e-999") has no nonzero
     * digit before its exponent. */
    const int nonzero_written = strcspn(buf, "123456789") < strcspn(buf, "eE");
    if (nonzero_written && fabs(v) < DBL_MIN)
        return CLI_NUM_UNDERFLOW;
    *out = v;
    return CLI_NUM_OK;
}

cli_num cli_count(const char *text, size_t len, uint64_t *out)
{
    if (len == 0)
        return CLI_NUM_EMPTY;
    if (len > CLI_NUM_MAX_CHARS)
        return CLI_NUM_TOO_LONG;
    if (digits(text, len) != len)
        return CLI_NUM_SYNTAX;
    uint64_t v = 0;
    for (size_t i = 0; i < len; ++i) {
        const unsigned d = (unsigned)(text[i] - '0');
        if (v > (UINT64_MAX - d) / 10)
            return CLI_NUM_OVERFLOW;
        v = 10 * v + d;
    }
    *out = v;
    return CLI_NUM_OK;
}

const char *cli_num_reason(cli_num why)
{
    switch (why) {
    case CLI_NUM_OK:
        return "is a number";
    case CLI_NUM_EMPTY:
        return "is empty";
    case CLI_NUM_SYNTAX:
        return "is not a decimal number (digits, '.', an exponent; no blanks, hex or inf)";
    case CLI_NUM_TOO_LONG:
        return "is too long for a number";
    case CLI_NUM_OVERFLOW:
        return "is too large";
    case CLI_NUM_UNDERFLOW:
        return "is nonzero but below the smallest normal double (2.2e-308)";
    }
    return "is not a number";
}
