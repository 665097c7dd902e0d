#include "shadelab/cpu_dispatch.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "core/isa_env.h"

namespace shadelab {
namespace {

// The variant in use: the best one, or SHADELAB_ISA=baseline|avx2|avx512 from
// the environment if the CPU supports it (for benchmarks; isa_env.h warns
// about other values).
std::atomic<int>& kernel_isa_slot() {
  static std::atomic<int> slot{static_cast<int>(kernel_isa_from_env(std::getenv("SHADELAB_ISA"), best_kernel_isa()))};
  return slot;
}

}  // namespace

KernelIsa kernel_isa() { return static_cast<KernelIsa>(kernel_isa_slot().load(std::memory_order_relaxed)); }

KernelIsa set_kernel_isa(KernelIsa isa) {
  const KernelIsa best = best_kernel_isa();
  const KernelIsa use = static_cast<int>(isa) < static_cast<int>(best) ? isa : best;
  kernel_isa_slot().store(static_cast<int>(use), std::memory_order_relaxed);
  return use;
}

}  // namespace shadelab
