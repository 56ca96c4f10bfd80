// Instruction-set clones of the hot pair loops. The default build targets
// the x86-64 baseline (SSE2: 2 doubles a vector) so that one binary runs on
// any x86-64 machine; SLURRY_ISA_CLONES on a function has GCC compile it
// also for AVX2 and AVX-512F and pick the one the CPU runs at load time.
// Neither enables FMA, the build has -ffp-contract=off, and without
// -ffast-math the compiler does not reorder floating-point sums: every clone
// does the same IEEE operations in the same order, so a run gives the same
// numbers to the bit on any CPU. A SLURRY_NATIVE build (-march=native)
// needs no clones.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__)
#define SLURRY_ISA_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SLURRY_ISA_CLONES
#endif
