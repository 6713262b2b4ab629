/* SPDX-License-Identifier: MIT */
/**
 * @file export.h
 * @brief Symbol export and C++ linkage macros shared by every public header.
 *
 * The shared library is built with hidden visibility; only declarations
 * marked FD_API are exported, and the linker version script pins each one to
 * a version node (FRACDAMP_1.0, ...).
 */
#ifndef FRACDAMP_EXPORT_H
#define FRACDAMP_EXPORT_H

#if defined(FD_BUILDING_LIBRARY) && defined(__GNUC__)
#define FD_API __attribute__((visibility("default")))
#else
#define FD_API
#endif

#ifdef __cplusplus
#define FD_BEGIN_DECLS extern "C" {
#define FD_END_DECLS }
#else
#define FD_BEGIN_DECLS
#define FD_END_DECLS
#endif

#endif /* FRACDAMP_EXPORT_H */
