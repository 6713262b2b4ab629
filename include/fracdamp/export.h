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
/** Marks an exported declaration (default visibility while building the library). */
#define FD_API __attribute__((visibility("default")))
#else
/** Marks an exported declaration (empty for users of the library). */
#define FD_API
#endif

#ifdef __cplusplus
/** Opens a block of declarations with C linkage (`extern "C" {` in C++). */
#define FD_BEGIN_DECLS extern "C" {
/** Closes a block opened by FD_BEGIN_DECLS. */
#define FD_END_DECLS }
#else
/** Opens a block of declarations with C linkage (empty in C). */
#define FD_BEGIN_DECLS
/** Closes a block opened by FD_BEGIN_DECLS (empty in C). */
#define FD_END_DECLS
#endif

#endif /* FRACDAMP_EXPORT_H */
