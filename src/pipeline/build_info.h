// What the library was built for, for benchmark output.
#pragma once
#include <string>

namespace shadelab::build_info {

// e.g. "baseline x86-64 (SSE2), runtime dispatch: shading kernel = avx2"
std::string isa_summary();

}  // namespace shadelab::build_info
