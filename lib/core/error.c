/* SPDX-License-Identifier: MIT */
#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fracdamp/status.h"

/* Long enough for a function name, an argument and its rule with numbers
 * printed to 17 digits; a longer message is cut, never overflowed. */
enum { ERROR_MESSAGE_SIZE = 256 };

static _Thread_local char last_message[ERROR_MESSAGE_SIZE];

fd_status fd__fail(fd_status status, const char *fn, const char *fmt, ...)
{
    int n = snprintf(last_message, sizeof last_message, "%s: ", fn);
    if (n < 0 || (size_t)n >= sizeof last_message)
        return status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_message + n, sizeof last_message - (size_t)n, fmt, ap);
    va_end(ap);
    return status;
}

fd_status fd__fail_nulls(const char *fn, const char *names, const unsigned char *is_null,
                         size_t n)
{
    /* names is the macro's argument list as written: "a, b, c". */
    size_t i = 0;
    while (i < n && !is_null[i])
        ++i;
    if (i == n)
        i = 0; /* no argument is NULL: the caller's test was wider; name the first */
    for (size_t k = 0; k < i; ++k) {
        const char *comma = strchr(names, ',');
        if (!comma)
            break;
        names = comma + 1;
    }
    while (*names == ' ')
        ++names;
    size_t len = 0;
    while (names[len] && names[len] != ',')
        ++len;
    return fd__fail(FD_ENULL, fn, "%.*s is NULL", (int)len, names);
}

fd_status fd__fail_as(fd_status status, const char *fn)
{
    if (status == FD_OK)
        return status;
    /* Replace the inner function's name (up to ": ") with `fn`. */
    const char *colon = strstr(last_message, ": ");
    const char *detail = colon ? colon + 2 : fd_status_string(status);
    char renamed[ERROR_MESSAGE_SIZE];
    const int n = snprintf(renamed, sizeof renamed, "%s: ", fn);
    if (n > 0 && (size_t)n < sizeof renamed) {
        const size_t room = sizeof renamed - (size_t)n;
        size_t len = 0;
        while (len + 1 < room && detail[len])
            ++len;
        memcpy(renamed + n, detail, len);
        renamed[(size_t)n + len] = '\0';
        memcpy(last_message, renamed, sizeof renamed);
    }
    return status;
}

const char *fd_last_error_message(void)
{
    return last_message;
}
