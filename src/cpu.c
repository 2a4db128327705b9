/*
 * cpu.c - run-time choice of the hot loops' instruction set (cpu.h).
 */
#include "cpu.h"

#if SW_HAVE_V3
#include <cpuid.h>

/* The x86-64-v3 level from CPUID itself, so that GCC and clang agree
   (clang's __builtin_cpu_supports knows neither "x86-64-v3" nor "movbe"
   nor "lzcnt"): AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT and MOVBE, and an
   operating system that saves the YMM registers (OSXSAVE, then XCR0). */
static int cpu_has_v3(void)
{
    unsigned a, b, c, d, xcr0_lo, xcr0_hi;
    const unsigned leaf1_ecx = 1u << 12 | 1u << 22 | 1u << 27 | 1u << 28 | 1u << 29;
    const unsigned leaf7_ebx = 1u << 3 | 1u << 5 | 1u << 8;

    if (!__get_cpuid(1, &a, &b, &c, &d) || (c & leaf1_ecx) != leaf1_ecx)
        return 0;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d) || (b & leaf7_ebx) != leaf7_ebx)
        return 0;
    if (!__get_cpuid(0x80000001u, &a, &b, &c, &d) || (c & 1u << 5) == 0)
        return 0;
    __asm__ volatile("xgetbv" : "=a"(xcr0_lo), "=d"(xcr0_hi) : "c"(0));
    (void)xcr0_hi;
    return (xcr0_lo & 6u) == 6u; /* XMM and YMM state */
}
#endif

int cpu_has_avx2(void)
{
#if SW_HAVE_V3
    /* CPUID traps to the hypervisor in a virtual machine, slow enough to
       show in a preparation's profile: asked once. 0 not yet known, else
       1 + the answer; threads asking at once both ask CPUID and store the
       same answer. */
    static int known;
    int k = __atomic_load_n(&known, __ATOMIC_RELAXED);
    if (k == 0) {
        k = 1 + cpu_has_v3();
        __atomic_store_n(&known, k, __ATOMIC_RELAXED);
    }
    return k - 1;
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
