#include "core/isa_env.h"

#include <cstdio>
#include <cstring>
#include <initializer_list>

#include "shadelab/cpu_dispatch.h"

namespace shadelab {

KernelIsa kernel_isa_from_env(const char* requested, KernelIsa best) {
  if (!requested) return best;
  for (KernelIsa k : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    if (std::strcmp(requested, kernel_isa_name(k)) != 0) continue;
    if (static_cast<int>(k) <= static_cast<int>(best)) return k;
    std::fprintf(stderr, "shadelab: warning: SHADELAB_ISA=%s: this CPU does not support it; using %s (valid here: baseline..%s)\n",
                 requested, kernel_isa_name(best), kernel_isa_name(best));
    return best;
  }
  std::fprintf(stderr, "shadelab: warning: SHADELAB_ISA=%s is not a kernel variant (baseline, avx2, avx512); using %s\n", requested,
               kernel_isa_name(best));
  return best;
}

}  // namespace shadelab
