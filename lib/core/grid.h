/* SPDX-License-Identifier: MIT */
/* Private: the checks of a run's time grid, shared by the handles that
 * take a step and an end time (ensembles, rare-event estimators). */
#ifndef FD_GRID_H
#define FD_GRID_H

#include "fracdamp/status.h"

/* dt finite and > 0, t_end finite and >= 0 (> 0 where `positive_end`), at
 * most 2^53 steps: FD_OK, or FD_ENOTFINITE / FD_EDOMAIN / FD_ESIZE said as
 * the public function `fn`. */
fd_status fd__check_grid(double dt, double t_end, int positive_end, const char *fn);

#endif /* FD_GRID_H */
