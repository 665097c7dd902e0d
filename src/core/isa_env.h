// SHADELAB_ISA: the kernel variant asked for in the environment (for
// benchmarks), checked against the ones this CPU supports.
#pragma once

namespace shadelab {

enum class KernelIsa : int;

// The variant to use given `best`, the widest this CPU supports, and the
// value of SHADELAB_ISA (`requested`, null when unset): that variant if the
// CPU has it, else `best`. An unknown value, or a variant the CPU lacks,
// writes one "shadelab: warning:" line to stderr naming the valid values and
// the variant used.
KernelIsa kernel_isa_from_env(const char* requested, KernelIsa best);

}  // namespace shadelab
