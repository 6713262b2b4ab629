/* SPDX-License-Identifier: MIT */
#include "fracdamp/status.h"

/* One list gives every message; a new status is one new line here and one
 * enumerator in status.h. */
#define FD_STATUS_LIST(X)                                                       \
    X(FD_OK, "success")                                                         \
    X(FD_ENULL, "a required pointer argument is NULL")                          \
    X(FD_ENOTFINITE, "a numeric argument is NaN or infinite")                   \
    X(FD_EDOMAIN, "a numeric argument is outside its valid range")              \
    X(FD_ESIZE, "a size or count is zero, too large, or overflows")             \
    X(FD_ENOMEM, "memory allocation failed")                                    \
    X(FD_EBACKEND, "operation not provided by this handle's backend")           \
    X(FD_ESTATE, "call not valid in the handle's current state")                \
    X(FD_EDIVERGED, "the integration diverged (state not finite or beyond its bound)") \
    X(FD_ECANCELLED, "a user callback asked to stop")                          \
    X(FD_ENOCONVERGE, "an iteration or quadrature did not reach its tolerance") \
    X(FD_EFORMAT, "data is not in the expected format (magic, version, size or checksum)") \
    X(FD_EMISMATCH, "inputs do not belong together (configuration, or parts missing or repeated)") \
    X(FD_EUNSTABLE, "the step is outside the stepper's stability region")

const char *fd_status_string(fd_status status)
{
    switch (status) {
#define FD_STATUS_CASE(name, text) \
    case name:                     \
        return text;
        FD_STATUS_LIST(FD_STATUS_CASE)
#undef FD_STATUS_CASE
    }
    return "unknown status";
}
