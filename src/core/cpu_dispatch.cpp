#include "shadelab/cpu_dispatch.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace shadelab {
namespace {

std::atomic<int>& kernel_isa_slot() {
  static std::atomic<int> slot{[] {
    const KernelIsa best = best_kernel_isa();
    KernelIsa want = best;
    if (const char* env = std::getenv("SHADELAB_ISA")) {
      for (KernelIsa k : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512})
        if (std::strcmp(env, kernel_isa_name(k)) == 0) want = k;
    }
    return static_cast<int>(static_cast<int>(want) < static_cast<int>(best) ? want : best);
  }()};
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
