/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the CSV readers of --forcing file:PATH (a record "t,f")
 * and --psd file:PATH (a spectrum "w,S"), lib/cli/csv.h, read from memory.
 * The first byte picks the kind. What is accepted has no NUL byte (one on
 * the last line was once accepted), at least two rows, strictly increasing
 * x, finite values (S >= 0), and makes a table the library takes. */
#define _POSIX_C_SOURCE 200809L /* fmemopen */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2)
        return 0;
    const cli_csv_kind *kind = data[0] & 1 ? &CLI_CSV_SPECTRUM : &CLI_CSV_RECORD;
    const double scale = data[0] & 2 ? -9.81 : 1.0;
    FILE *fp = fmemopen((void *)(data + 1), size - 1, "r");
    if (!fp)
        return 0;
    cli_columns c;
    if (cli_csv_read("fuzz", kind, fp, "fuzz.csv", scale, &c) == 0) {
        if (c.n < 2 || memchr(data + 1, '\0', size - 1))
            abort();
        for (size_t i = 0; i < c.n; ++i) {
            if (!isfinite(c.x[i]) || !isfinite(c.y[i]) || (i > 0 && !(c.x[i] > c.x[i - 1])) ||
                (kind->nonnegative && c.y[i] < 0.0) || c.line[i] == 0 ||
                (i > 0 && c.line[i] <= c.line[i - 1]))
                abort();
        }
        fd_forcing *table = NULL;
        if (fd_forcing_create_table(&table, c.n, c.x, c.y, FD_INTERP_LINEAR, NULL) != FD_OK)
            abort();
        double f = 0.0;
        fd_forcing_eval(table, 0.5 * (c.x[0] + c.x[c.n - 1]), &f);
        fd_forcing_free(&table);
        cli_columns_free(&c);
    }
    fclose(fp);
    return 0;
}
