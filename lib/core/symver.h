/* SPDX-License-Identifier: MIT */
/* Two versions of one exported function. A 1.0 function keeps its 1.0
 * behaviour for the programs linked against 1.0 (docs/abi.md): where 1.1
 * must behave otherwise, the library exports the old code as name@FRACDAMP_1.0
 * and the new as the default name@@FRACDAMP_1.1, which new links get. The
 * version script lists the name in both nodes; the implementations have
 * internal names (fd__..._v1_0, fd__..._v1_1) that it keeps local. A static
 * link gets the default. */
#ifndef FD_CORE_SYMVER_H
#define FD_CORE_SYMVER_H

#if defined(__ELF__) && defined(__GNUC__)
/* FD_SYMVER_OLD(fd__f_v1_0, fd_f, FRACDAMP_1.0); FD_SYMVER_DEFAULT(fd__f_v1_1, fd_f, FRACDAMP_1.1) */
#define FD_SYMVER_OLD(impl, name, node) __asm__(".symver " #impl ", " #name "@" #node)
#define FD_SYMVER_DEFAULT(impl, name, node) __asm__(".symver " #impl ", " #name "@@" #node)
#define FD_HAVE_SYMVER 1
#else
#define FD_HAVE_SYMVER 0
#endif

#endif /* FD_CORE_SYMVER_H */
