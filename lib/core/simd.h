/* SPDX-License-Identifier: MIT */
/* Private: which vector kernel a new handle uses. Chosen once per handle at
 * creation (no global state), from the CPU and FRACDAMP_KERNEL. */
#ifndef FD_SIMD_H
#define FD_SIMD_H

typedef enum fd_simd {
    FD_SIMD_REFERENCE = -1, /* the unfused textbook algorithms (tests, benchmarks) */
    FD_SIMD_GENERIC = 0,    /* portable C, no FMA */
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

#endif /* FD_SIMD_H */
