// Run-time instruction-set selection for the render core's kernels.
//
// The library is built for baseline x86-64 (SSE2, 4 floats per instruction).
// A kernel that matters carries copies compiled for AVX2 (8 floats) and
// AVX-512 (16 floats) with the target attributes below, and
// SHADELAB_PICK_KERNEL picks the widest one the CPU supports. Every variant
// uses only IEEE-exact operations (+ - * / sqrt, compares, conversions, bit
// casts; no FMA contraction, no approximate reciprocals), so every variant
// gives bit-identical results. The header is public because an illumination
// model compiles its own variants in its own translation unit (see
// illumination_model.h).
#pragma once

namespace shadelab {

enum class KernelIsa : int { baseline = 0, avx2 = 1, avx512 = 2 };

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define SHADELAB_ISA_DISPATCH 1
// The target strings of the variants: x86-64-v3's vector part (AVX2) and
// x86-64-v4's (AVX-512 F/CD/BW/DQ/VL, 512-bit vectors preferred). `flatten`
// inlines everything the variant calls, so all of it is compiled for the target.
#define SHADELAB_TARGET_AVX2 gnu::target("avx,avx2,bmi,bmi2,popcnt,sse4.1,sse4.2,ssse3"), gnu::flatten
#if defined(__clang__)
#define SHADELAB_TARGET_AVX512                                                                                  \
  gnu::target("avx,avx2,bmi,bmi2,popcnt,sse4.1,sse4.2,ssse3,avx512f,avx512cd,avx512bw,avx512dq,avx512vl"), \
      gnu::flatten, clang::min_vector_width(512)
#else
#define SHADELAB_TARGET_AVX512                                                                        \
  gnu::target("avx,avx2,bmi,bmi2,popcnt,sse4.1,sse4.2,ssse3,avx512f,avx512cd,avx512bw,avx512dq," \
              "avx512vl,prefer-vector-width=512"),                                                    \
      gnu::flatten
#endif
#else
#define SHADELAB_ISA_DISPATCH 0
#endif

// The widest variant this CPU (and OS) supports.
inline KernelIsa best_kernel_isa() {
#if SHADELAB_ISA_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx2"))
    return KernelIsa::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2"))
    return KernelIsa::avx2;
#endif
  return KernelIsa::baseline;
}

inline const char* kernel_isa_name(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::avx512: return "avx512";
    case KernelIsa::avx2: return "avx2";
    case KernelIsa::baseline: break;
  }
  return "baseline";
}

// The variant in use: the best one, or SHADELAB_ISA=baseline|avx2|avx512 from
// the environment if the CPU supports it (for benchmarks). One process-wide
// setting, defined in the library, so that kernels compiled in a plugin
// follow it too.
KernelIsa kernel_isa();

// Forces a variant (for tests: every variant must give the same bits). A
// variant the CPU lacks is clamped to the best one it has; returns the one set.
KernelIsa set_kernel_isa(KernelIsa isa);

// The variant of a kernel for the current instruction set, one function
// pointer per variant: SHADELAB_PICK_KERNEL(f_baseline, f_avx2, f_avx512).
// (In builds without dispatch only the baseline variant exists.)
template <class Fn>
Fn pick_kernel(Fn baseline, [[maybe_unused]] Fn avx2, [[maybe_unused]] Fn avx512) {
  switch (kernel_isa()) {
    case KernelIsa::avx512: return avx512;
    case KernelIsa::avx2: return avx2;
    case KernelIsa::baseline: break;
  }
  return baseline;
}
#if SHADELAB_ISA_DISPATCH
#define SHADELAB_PICK_KERNEL(baseline, avx2, avx512) ::shadelab::pick_kernel(&baseline, &avx2, &avx512)
#else
#define SHADELAB_PICK_KERNEL(baseline, avx2, avx512) (&baseline)
#endif

}  // namespace shadelab
