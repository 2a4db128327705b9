/*
 * cpu.h - which instruction set the hot loops run. Internal.
 *
 * The compositing, warp, classification and encoding loops are compiled
 * twice: for the baseline (x86-64: SSE2) and for x86-64-v3 (AVX2, FMA,
 * BMI1/2, LZCNT), the second chosen at run time where the CPU has it. The
 * same C is compiled both times and the Makefile forbids contracting
 * a * b + c into a fused multiply-add (-ffp-contract=off, GCC's default in
 * ISO C mode but not clang's), so both give the same picture to the bit;
 * tests/test_render_paths.c and test_rle.c check that.
 */
#ifndef SW_CPU_H
#define SW_CPU_H

#include "shearwarp.h"

#if defined(__GNUC__) && defined(__x86_64__)
#define SW_HAVE_V3 1
/* a function compiled for x86-64-v3; what it inlines is compiled so too */
#define SW_TARGET_V3 __attribute__((target("arch=x86-64-v3")))
#else
#define SW_HAVE_V3 0
#define SW_TARGET_V3
#endif

/* Whether this CPU runs x86-64-v3 code (and the library was built with
   it). */
int cpu_has_avx2(void);

/* The instruction set for a request: SW_ISA_AUTO becomes the best this
   CPU runs; SW_ISA_AVX2 stays itself only where cpu_has_avx2 (the caller
   refuses it otherwise). Never SW_ISA_AUTO. */
sw_isa cpu_resolve(sw_isa requested);

#endif /* SW_CPU_H */
