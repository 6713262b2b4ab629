/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the --psd, --envelope and --grid spec parsers
 * (lib/cli/spec.h). Whatever they accept satisfies the ranges they promise. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spec.h"

#define MAX_INPUT 1024

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT)
        return 0;
    char spec[MAX_INPUT + 1];
    memcpy(spec, data, size);
    spec[size] = '\0';

    cli_psd psd;
    memset(&psd, 0, sizeof psd);
    psd.S0 = 1.0;
    if (cli_spec_psd("fuzz", spec, &psd) == 0) {
        switch (psd.kind) {
        case CLI_PSD_CLOUGH_PENZIEN:
            if (!(psd.wf > 0.0 && psd.zf >= 0.0 && isfinite(psd.wf) && isfinite(psd.zf)))
                abort();
            /* fall through: the ground filter too */
        case CLI_PSD_KANAI_TAJIMI:
            if (!(psd.wg > 0.0 && psd.zg >= 0.0 && isfinite(psd.wg) && isfinite(psd.zg)))
                abort();
            (void)cli_psd_value(1.0, &psd);
            break;
        case CLI_PSD_ISO8608:
            if (!(psd.gd > 0.0 && psd.speed > 0.0 && isfinite(psd.gd) && isfinite(psd.speed)))
                abort();
            (void)cli_psd_value(1.0, &psd);
            break;
        case CLI_PSD_FILE:
            if (!psd.path || !*psd.path)
                abort();
            break;
        case CLI_PSD_WHITE:
            break;
        }
    }
    cli_envelope env;
    if (cli_spec_envelope("fuzz", spec, &env) == 0) {
        if (env.kind == CLI_ENVELOPE_SHINOZUKA_SATO &&
            !(env.prm[0] > 0.0 && env.prm[1] > env.prm[0]))
            abort();
        if (env.kind == CLI_ENVELOPE_TRAPEZOID &&
            !(env.prm[0] >= 0.0 && env.prm[1] >= env.prm[0] && env.prm[2] > env.prm[1] &&
              isfinite(env.prm[2])))
            abort();
    }
    cli_grid grid;
    if (cli_spec_grid("fuzz", spec, &grid) == 0) {
        if (grid.kind == CLI_GRID_LOG && (grid.n < 2 || !(grid.ymin > 0.0) ||
                                          (grid.ymax > 0.0 && !(grid.ymax > grid.ymin))))
            abort();
        if (grid.kind == CLI_GRID_COMPACT && !(grid.tol > 0.0 && grid.tol < 1.0))
            abort();
    }
    return 0;
}
