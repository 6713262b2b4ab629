/* SPDX-License-Identifier: MIT */
#include "grid.h"

#include <math.h>

#include "../step/step_internal.h"
#include "error.h"

fd_status fd__check_grid(double dt, double t_end, int positive_end, const char *fn)
{
    if (!isfinite(dt))
        return fd__fail(FD_ENOTFINITE, fn, "dt is NaN or infinite (%g)", dt);
    if (!isfinite(t_end))
        return fd__fail(FD_ENOTFINITE, fn, "t_end is NaN or infinite (%g)", t_end);
    if (!(dt > 0.0))
        return fd__fail(FD_EDOMAIN, fn, "dt = %g must be > 0", dt);
    if (positive_end ? !(t_end > 0.0) : t_end < 0.0)
        return fd__fail(FD_EDOMAIN, fn, "t_end = %g must be %s 0", t_end,
                        positive_end ? ">" : ">=");
    if (!(round(t_end / dt) <= FD_MAX_STEPS))
        return fd__fail(FD_ESIZE, fn, "t_end / dt = %g steps exceeds 2^53", t_end / dt);
    return FD_OK;
}
