/* SPDX-License-Identifier: MIT */
/* The PSD presets: closed-form one-sided spectra of standard random loads.
 * Pure functions of their arguments; they feed
 * fd_forcing_create_spectral_psd(). */
#include <math.h>

#include "../core/constants.h"
#include "fracdamp/forcing.h"

/* ISO 8608: reference spatial frequency (cycles/m) and class A's G_d(n0). */
#define ISO8608_N0 0.1
#define ISO8608_CLASS_A 16e-6

static int psd_args_ok(double omega, double S0, double w, double z)
{
    return isfinite(omega) && isfinite(S0) && isfinite(w) && isfinite(z) && omega >= 0.0 &&
           S0 >= 0.0 && w > 0.0 && z >= 0.0;
}

double fd_psd_kanai_tajimi(double omega, double S0, double wg, double zg)
{
    if (!psd_args_ok(omega, S0, wg, zg))
        return NAN;
    const double r2 = (omega / wg) * (omega / wg), q = 4.0 * zg * zg * r2;
    return S0 * (1.0 + q) / ((1.0 - r2) * (1.0 - r2) + q);
}

double fd_psd_clough_penzien(double omega, double S0, double wg, double zg, double wf, double zf)
{
    if (!psd_args_ok(omega, S0, wg, zg) || !psd_args_ok(omega, S0, wf, zf))
        return NAN;
    const double rf2 = (omega / wf) * (omega / wf);
    return fd_psd_kanai_tajimi(omega, S0, wg, zg) * rf2 * rf2 /
           ((1.0 - rf2) * (1.0 - rf2) + 4.0 * zf * zf * rf2);
}

double fd_psd_iso8608(double omega, double gd_n0, double speed, int derivative)
{
    if (!isfinite(omega) || !isfinite(gd_n0) || !isfinite(speed) || !(omega > 0.0) ||
        !(gd_n0 >= 0.0) || !(speed > 0.0) || derivative < 0 || derivative > 2)
        return NAN;
    /* G_d(n) dn = S(omega) domega with n = omega / (2 pi V), waviness 2. */
    double S = 2.0 * FD_PI * speed * ISO8608_N0 * ISO8608_N0 * gd_n0 / (omega * omega);
    for (int d = 0; d < derivative; ++d)
        S *= omega * omega;
    return S;
}

double fd_iso8608_class_gd(char road_class)
{
    const char upper = (road_class >= 'a' && road_class <= 'h') ? (char)(road_class - 'a' + 'A')
                                                                 : road_class;
    if (upper < 'A' || upper > 'H')
        return NAN;
    return ISO8608_CLASS_A * ldexp(1.0, 2 * (upper - 'A')); /* x 4 per class */
}
