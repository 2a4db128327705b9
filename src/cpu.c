/*
 * cpu.c - run-time choice of the hot loops' instruction set (cpu.h).
 */
#include "cpu.h"

int cpu_has_avx2(void)
{
#if SW_HAVE_V3
    /* GCC's own CPU model: filled before main by a constructor of libgcc
       (__builtin_cpu_init makes that so here too, from any thread) */
    __builtin_cpu_init();
    return __builtin_cpu_supports("x86-64-v3") != 0;
#else
    return 0;
#endif
}

sw_isa cpu_resolve(sw_isa requested)
{
    if (requested == SW_ISA_AUTO)
        return cpu_has_avx2() ? SW_ISA_AVX2 : SW_ISA_BASELINE;
    return requested;
}
