#pragma once
// The two instruction-set builds of the pair passes, and the attribute of every pair kernel.
//
// The pair passes (gradient_pass.hpp, force_pass.hpp) are compiled twice: for baseline x86-64
// (passes_baseline.cpp) and for AVX2 + FMA (passes_avx2_fma.cpp, `#pragma GCC target`), and the
// second is chosen at run time where the CPU has both (pair_passes.hpp). The Isa tag is a template
// argument of each pass, so the two builds are distinct functions. The per-pair kernels
// (solver/pair/*.hpp) are always inlined: each build compiles them with its own instruction set,
// and no out-of-line copy (which would be a baseline one for both builds) is ever called.
// Fused multiply-adds round differently: the two builds agree to round-off, not bit for bit.

// Whether this compiler and target get the second (AVX2 + FMA) build: GCC on x86-64 without
// AVX2 already enabled (a -march=native build is AVX2 or more and has one build only).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
#define SPHIELD_PAIR_AVX2_FMA 1
#else
#define SPHIELD_PAIR_AVX2_FMA 0
#endif

// SPHIELD_PAIR_LAMBDA: the same for the passes' lambdas (a pair term, a finish step) and the
// pair loop's, so that a pass's whole pair loop is one function, as the compiler unrolls and
// vectorises it; the order of its fused multiply-adds depends on that.
#if defined(__GNUC__)
#define SPHIELD_PAIR_KERNEL [[gnu::always_inline]] inline
#define SPHIELD_PAIR_LAMBDA __attribute__((always_inline))
#else
#define SPHIELD_PAIR_KERNEL inline
#define SPHIELD_PAIR_LAMBDA
#endif

namespace sphield::solver::pair {

/// The builds of the pair passes (template tags).
struct Baseline {};
struct Avx2Fma {};

}  // namespace sphield::solver::pair
