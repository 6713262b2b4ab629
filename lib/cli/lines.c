/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L /* getc_unlocked */

#include "lines.h"

void cli_lines_init(cli_lines *r, FILE *fp)
{
    r->fp = fp;
    r->number = 0;
    r->len = 0;
    r->text[0] = '\0';
}

cli_line cli_lines_next(cli_lines *r)
{
    int c;
    r->len = 0;
    while ((c = getc_unlocked(r->fp)) != EOF && c != '\n') {
        if (c == '\0')
            return CLI_LINE_NUL;
        if (r->len == CLI_LINE_MAX)
            return CLI_LINE_TOO_LONG;
        r->text[r->len++] = (char)c;
    }
    if (c == EOF && ferror(r->fp))
        return CLI_LINE_ERROR;
    if (c == EOF && r->len == 0)
        return CLI_LINE_END;
    ++r->number;
    if (r->len > 0 && r->text[r->len - 1] == '\r')
        --r->len;
    r->text[r->len] = '\0';
    return CLI_LINE_OK;
}

int cli_utf8_valid(const char *text, size_t len)
{
    const unsigned char *s = (const unsigned char *)text;
    size_t i = 0;
    while (i < len) {
        const unsigned char c = s[i];
        size_t extra;
        unsigned min;
        if (c < 0x80) {
            ++i;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            extra = 1, min = 0x80;
        } else if ((c & 0xF0) == 0xE0) {
            extra = 2, min = 0x800;
        } else if ((c & 0xF8) == 0xF0) {
            extra = 3, min = 0x10000;
        } else {
            return 0;
        }
        if (len - i <= extra)
            return 0;
        unsigned cp = c & (0x3Fu >> extra);
        for (size_t k = 1; k <= extra; ++k) {
            if ((s[i + k] & 0xC0) != 0x80)
                return 0;
            cp = (cp << 6) | (s[i + k] & 0x3Fu);
        }
        /* Overlong forms, surrogates and code points beyond U+10FFFF. */
        if (cp < min || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
            return 0;
        i += extra + 1;
    }
    return 1;
}
