#include "pipeline/build_info.h"

#include "shadelab/cpu_dispatch.h"

namespace shadelab::build_info {

std::string isa_summary() {
#if defined(__AVX512F__)
  std::string s = "compiled with -march including AVX-512 (SHADELAB_NATIVE)";
#elif defined(__AVX2__)
  std::string s = "compiled with -march including AVX2 (SHADELAB_NATIVE)";
#else
  std::string s = "portable baseline x86-64 build (SSE2)";
#endif
#if SHADELAB_ISA_DISPATCH
  s += ", run-time dispatch: kernels use ";
  s += kernel_isa_name(kernel_isa());
  s += " (best on this CPU: ";
  s += kernel_isa_name(best_kernel_isa());
  s += ")";
#endif
  return s;
}

}  // namespace shadelab::build_info
