/* SPDX-License-Identifier: MIT */
/* Private: which vector kernel a new handle uses. Chosen once per handle at
 * creation (no global state), from the CPU and FRACDAMP_KERNEL. */
#ifndef FD_SIMD_H
#define FD_SIMD_H

typedef enum fd_simd {
    FD_SIMD_REFERENCE = -1, /* the unfused textbook algorithms (tests, benchmarks) */
    FD_SIMD_GENERIC = 0,    /* portable C, fma() from the C library */
    FD_SIMD_AVX2 = 1,    /* x86-64 AVX2 + FMA */
    FD_SIMD_AVX512 = 2,  /* x86-64 AVX-512F + FMA */
} fd_simd;

fd_simd fd__simd_select(void);

/* Compile a kernel for the two x86-64 levels only where GCC-style target
 * attributes and the CPU probe exist. */
#if defined(__x86_64__) && defined(__GNUC__)
#define FD_SIMD_X86 1
#define FD_TARGET_AVX2 __attribute__((target("avx2,fma")))
#if defined(__clang__)
#define FD_TARGET_AVX512 __attribute__((target("avx512f,avx512vl,avx2,fma")))
#else /* GCC would otherwise keep to 256-bit vectors */
#define FD_TARGET_AVX512 \
    __attribute__((target("avx512f,avx512vl,avx2,fma,prefer-vector-width=512")))
#endif
#endif

/* A kernel is a macro KERNEL(SUFFIX, ATTR, MULADD) that defines
 * static name_SUFFIX(...); this defines the portable one and, on x86-64,
 * the AVX2 and AVX-512 ones. All three multiply-add with fma(), one
 * rounding, so that they give the same bits (and the ensembles the same
 * bytes whatever the machine): the portable one reaches the C library's
 * fma(), which is exact everywhere and fast where the CPU has an FMA unit
 * (aarch64, x86-64 since 2013). */
#ifdef FD_SIMD_X86
#define FD_SIMD_KERNELS(KERNEL)                 \
    KERNEL(generic, , fma)                      \
    KERNEL(avx2, FD_TARGET_AVX2, fma)           \
    KERNEL(avx512, FD_TARGET_AVX512, fma)
/* Call name_SUFFIX for the level `simd` (a void expression). */
#define FD_SIMD_CALL(simd, name, ...)                                              \
    ((simd) == FD_SIMD_AVX512 ? name##_avx512(__VA_ARGS__)                         \
     : (simd) == FD_SIMD_AVX2 ? name##_avx2(__VA_ARGS__) : name##_generic(__VA_ARGS__))
#else
#define FD_SIMD_KERNELS(KERNEL) KERNEL(generic, , fma)
#define FD_SIMD_CALL(simd, name, ...) ((void)(simd), name##_generic(__VA_ARGS__))
#endif

#endif /* FD_SIMD_H */
