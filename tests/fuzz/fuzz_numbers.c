/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the one number parser (lib/cli/number.h), checked
 * against strtod and strtoull as oracles: whatever it accepts they read the
 * same way, whole; whatever decimal text they read whole into a finite,
 * normal (or zero) value, it accepts. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "number.h"

#define MAX_INPUT 512

static int only(const char *s, size_t n, const char *set)
{
    for (size_t i = 0; i < n; ++i)
        if (!s[i] || !strchr(set, s[i]))
            return 0;
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT)
        return 0;
    char text[MAX_INPUT + 1];
    memcpy(text, data, size);
    text[size] = '\0';

    double v = 0.0;
    const cli_num got = cli_real(text, size, &v);
    errno = 0;
    char *end = NULL;
    const double ref = strtod(text, &end);
    const int oracle_whole = size > 0 && end == text + size && only(text, size, "0123456789+-.eE");
    const int oracle_ok = oracle_whole && isfinite(ref) && (ref == 0.0 || fabs(ref) >= DBL_MIN) &&
                          errno != ERANGE && size <= CLI_NUM_MAX_CHARS;
    if (got == CLI_NUM_OK) {
        if (!oracle_whole || v != ref || !isfinite(v) || (v != 0.0 && fabs(v) < DBL_MIN))
            abort(); /* accepted something strtod reads otherwise */
    } else if (oracle_ok) {
        abort(); /* refused a plain decimal number */
    }

    uint64_t u = 0;
    if (cli_count(text, size, &u) == CLI_NUM_OK) {
        errno = 0;
        const unsigned long long r = strtoull(text, &end, 10);
        if (!only(text, size, "0123456789") || end != text + size || errno == ERANGE || r != u)
            abort();
    }
    (void)cli_num_reason(got);
    return 0;
}
