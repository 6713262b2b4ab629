/* SPDX-License-Identifier: MIT */
/* Private: checks shared by the steppers and the driver that configures them. */
#ifndef FD_STEP_INTERNAL_H
#define FD_STEP_INTERNAL_H

#include "fracdamp/status.h"

/* Step counts beyond 2^53 cannot be told apart in double time. */
#define FD_MAX_STEPS 9007199254740992.0

/* Validity of a Newton setting: FD_OK, FD_ENOTFINITE, or FD_EDOMAIN. */
fd_status fd__newton_status(unsigned max_iter, double tol);

/* Validity of a divergence bound (finite, > 0): FD_OK, FD_ENOTFINITE, FD_EDOMAIN. */
fd_status fd__bound_status(double bound);

#endif /* FD_STEP_INTERNAL_H */
