/* SPDX-License-Identifier: MIT */
#include "simd.h"

#include <stdlib.h>
#include <string.h>

#include "fracdamp/version.h"

static fd_simd cpu_level(void)
{
#ifdef FD_SIMD_X86
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("fma") || !__builtin_cpu_supports("avx2"))
        return FD_SIMD_GENERIC;
    return __builtin_cpu_supports("avx512f") ? FD_SIMD_AVX512 : FD_SIMD_AVX2;
#else
    return FD_SIMD_GENERIC;
#endif
}

fd_simd fd__simd_select(void)
{
    const fd_simd cpu = cpu_level();
    /* The override can only lower the level: never an instruction the CPU lacks. */
    const char *want = getenv("FRACDAMP_KERNEL");
    if (want && strcmp(want, "reference") == 0)
        return FD_SIMD_REFERENCE;
    if (want && strcmp(want, "generic") == 0)
        return FD_SIMD_GENERIC;
    if (want && strcmp(want, "avx2") == 0 && cpu >= FD_SIMD_AVX2)
        return FD_SIMD_AVX2;
    return cpu;
}

const char *fd_kernel_name(void)
{
    static const char *const names[] = {"reference", "generic", "avx2", "avx512"};
    return names[fd__simd_select() + 1];
}
