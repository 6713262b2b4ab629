/* SPDX-License-Identifier: MIT */
/* Envelopes g(t) of uniformly modulated loads: the preset shapes used for
 * the build-up, strong phase and decay of earthquake ground motion. */
#include <math.h>

#include "fracdamp/forcing.h"

double fd_envelope_shinozuka_sato(double t, double b1, double b2)
{
    if (isnan(t) || !isfinite(b1) || !isfinite(b2) || !(b1 > 0.0) || !(b2 > b1))
        return NAN;
    if (!(t > 0.0))
        return 0.0;
    /* Normalised by the value at the peak t*, where b1 e^(-b1 t) = b2 e^(-b2 t).
     * b2 / b1 can overflow (1e300 / 1e-300): then the difference of logs. */
    const double ratio = b2 / b1;
    const double t_peak = (isfinite(ratio) ? log(ratio) : log(b2) - log(b1)) / (b2 - b1);
    const double peak = exp(-b1 * t_peak) - exp(-b2 * t_peak);
    return (exp(-b1 * t) - exp(-b2 * t)) / peak;
}

double fd_envelope_trapezoid(double t, double t1, double t2, double t3)
{
    if (isnan(t) || !isfinite(t1) || !isfinite(t2) || !isfinite(t3) || !(t1 >= 0.0) ||
        !(t2 >= t1) || !(t3 > t2))
        return NAN;
    if (t < 0.0 || t >= t3)
        return 0.0;
    if (t < t1)
        return t / t1;
    if (t <= t2)
        return 1.0;
    return (t3 - t) / (t3 - t2);
}
