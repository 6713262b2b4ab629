/* SPDX-License-Identifier: MIT */
/**
 * @file status.h
 * @brief Status codes returned by every fallible libfracdamp function.
 *
 * ABI rule: values only grow. A retired value keeps its number as a
 * placeholder and its message says so; numbers are never reused.
 *
 * Each function's `@return` lists the statuses it can return and when.
 * After any error, fd_last_error_message() says in words which function
 * failed, which argument and which rule it broke; the function
 * descriptions do not repeat this.
 */
#ifndef FRACDAMP_STATUS_H
#define FRACDAMP_STATUS_H

#include "export.h"

FD_BEGIN_DECLS

/** Result of a libfracdamp call. FD_OK is zero; every error is positive. */
typedef enum fd_status {
    FD_OK = 0,          /**< success */
    FD_ENULL = 1,       /**< a required pointer argument is NULL */
    FD_ENOTFINITE = 2,  /**< a numeric argument is NaN or infinite */
    FD_EDOMAIN = 3,     /**< a numeric argument is outside its valid range */
    FD_ESIZE = 4,       /**< a size or count is zero, too large, or overflows */
    FD_ENOMEM = 5,      /**< memory allocation failed */
    FD_EBACKEND = 6,    /**< operation not provided by this handle's backend */
    FD_ESTATE = 7,      /**< call not valid in the handle's current state */
    FD_EDIVERGED = 8,   /**< the integrated state stopped being finite or exceeded its bound */
    FD_ECANCELLED = 9,  /**< a user callback asked to stop */
    FD_ENOCONVERGE = 10, /**< an iteration or quadrature did not reach its tolerance (since 1.1) */
    FD_EFORMAT = 11,    /**< data is not in the expected format: bad magic, version, byte
                             order, size or checksum (since 1.1) */
    FD_EMISMATCH = 12,  /**< inputs that must belong together do not: another
                             configuration, or parts missing or repeated (since 1.1) */
    FD_EUNSTABLE = 13   /**< the step is outside the stepper's stability region for
                             this model: take a smaller step or another stepper (since 1.1) */
} fd_status;

/**
 * @brief Human-readable description of a status code.
 *
 * The text is fixed per code; for the details of a failed call see
 * fd_last_error_message().
 * @param status any value, including one that is not an fd_status
 *        enumerator.
 * @return a static, NUL-terminated English string; never NULL. Unknown codes
 *         give "unknown status".
 */
FD_API const char *fd_status_string(fd_status status);

/**
 * @brief What went wrong in the most recent failed libfracdamp call on the
 *        calling thread (since 1.1).
 *
 * The message names the function, the argument and the rule, e.g.
 * "fd_frac_create_maxwell_compact: alpha = 0.99 outside [0.02, 0.98]".
 * Every function that returns an error status sets it; successful calls
 * leave it as it was, like errno. It is thread-local, so threads never see
 * each other's messages; this is the library's only per-thread state.
 * A message longer than 255 bytes is cut, never overflowed.
 * @return a NUL-terminated string owned by the library (not to be freed or
 *         modified), valid on this thread until its next failing call; ""
 *         before any call on this thread has failed. Never NULL.
 */
FD_API const char *fd_last_error_message(void);

FD_END_DECLS

#endif /* FRACDAMP_STATUS_H */
