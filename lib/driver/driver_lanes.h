/* SPDX-License-Identifier: MIT */
/* Private: a driver's runs of W samples at once, one per vector lane
 * (lib/step/lanes_kernel.h), for the ensemble engine. Each lane gives the
 * outputs, the divergence and the bits that fd_driver_run gives for its
 * load alone. */
#ifndef FD_DRIVER_LANES_H
#define FD_DRIVER_LANES_H

#include <stddef.h>

#include "fracdamp/driver.h"

/* Samples the driver steps at once: > 1 where its model is the Duffing
 * shape on a Maxwell bank (RK4, ETD-RK4, split), its kernel is not the
 * reference, and its output is the system output (not fd_driver_set_output);
 * else 1 (run the samples one by one). 0 with *st set if the check could
 * not be made (FD_ENOMEM). */
size_t fd__driver_lanes(fd_driver *driver, fd_status *st);

/* Run W <= the driver's lanes samples from rest to t_end, lane l under
 * loads[l] (NULL: none), its outputs to the system output callback with
 * user pointer users[l]. Each lane's status goes to lane_status[l]
 * (FD_EDIVERGED, FD_ECANCELLED by its callback, or FD_OK); the return
 * value is FD_OK or an error of the whole run (arguments, memory, a step
 * too short for a split bank). */
fd_status fd__driver_run_lanes(fd_driver *driver, fd_forcing *const *loads, size_t W,
                               double t_end, void *const *users, fd_status *lane_status);

#endif /* FD_DRIVER_LANES_H */
