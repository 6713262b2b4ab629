/* SPDX-License-Identifier: MIT */
/* Private: checks shared by the steppers and the driver that configures them. */
#ifndef FD_STEP_INTERNAL_H
#define FD_STEP_INTERNAL_H

#include "fracdamp/status.h"

/* Validity of a Newton setting: FD_OK, FD_ENOTFINITE, or FD_EDOMAIN. */
fd_status fd__newton_status(unsigned max_iter, double tol);

#endif /* FD_STEP_INTERNAL_H */
