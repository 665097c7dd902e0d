// The renders whose bits must not depend on how the work is split: every
// kernel variant this CPU has (the others are reported as skipped, not
// passed) x 1 and 2 threads x tiles of 16 and 128 pixels.
#pragma once
#include <cstdio>
#include <string>

#include "shadelab/cpu_dispatch.h"
#include "shadelab/render.h"

namespace shadelab::testing {

// Calls check(frame, where) for each such render of `scene` with `settings`
// (its threads and tile size replaced); `where` names the variant. The
// kernel variant in use before the call is restored after it.
template <typename Check>
void for_each_frame_variant(const Scene& scene, RenderSettings settings, const char* what, Check&& check) {
  const KernelIsa saved = kernel_isa();
  for (KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    if (static_cast<int>(isa) > static_cast<int>(best_kernel_isa())) {
      std::printf("[ SKIPPED  ] %s: this CPU has no %s\n", what, kernel_isa_name(isa));
      continue;
    }
    set_kernel_isa(isa);
    for (int threads : {1, 2})
      for (int tile : {16, 128}) {
        settings.threads = threads, settings.tile_size = tile;
        const Frame f = render(scene, settings);
        check(f, std::string(kernel_isa_name(isa)) + " threads " + std::to_string(threads) + " tile " + std::to_string(tile));
      }
  }
  set_kernel_isa(saved);
}

}  // namespace shadelab::testing
