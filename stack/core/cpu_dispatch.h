#pragma once
// COPILOT_AVX2_CLONE before a function compiles it twice on x86-64 with GCC, for the baseline and
// for x86-64-v3 (AVX2, FMA), and the dynamic loader picks the one the CPU runs (GCC's
// target_clones, an ifunc): a build for any x86-64 that uses AVX2 where there is one. Elsewhere
// (an ARM chair computer, another compiler) it is nothing: the one portable version.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define COPILOT_AVX2_CLONE __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define COPILOT_AVX2_CLONE
#endif
