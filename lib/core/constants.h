/* SPDX-License-Identifier: MIT */
/* Private: mathematical constants (M_PI is not in ISO C). */
#ifndef FD_CONSTANTS_H
#define FD_CONSTANTS_H

#define FD_PI 3.14159265358979323846264338327950288

#endif /* FD_CONSTANTS_H */
