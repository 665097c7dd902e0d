// Issue 17's depth-complexity cases: a stack of screen-filling quads drawn
// back to front (nothing can be rejected: every fragment wins) and front to
// back (everything behind the first quad can be), and many coincident copies
// of one triangle (LESS rejects every copy after the first). Prints, per
// case, the median / min / max frame time and how much work the rasterizer
// did (fragments depth-tested and passed).
//
//   bench_depth [--frames N] [--warmup N] [--threads N] [--size WxH] [--quads N] [--copies N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "pipeline/build_info.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

void run(const char* name, const Scene& scene, RenderSettings rs, int warmup, int frames) {
  Renderer r(rs);
  for (int i = 0; i < warmup; ++i) r.render(scene);
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(scene);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const RenderStats& s = r.stats();
  std::printf("%-28s %-7s %8llu tris  median %9.2f ms  min %9.2f  max %9.2f  tested %12llu  passed %12llu\n", name,
              shading_name(rs.shading), static_cast<unsigned long long>(s.triangles_in), ms[ms.size() / 2], ms.front(),
              ms.back(), static_cast<unsigned long long>(s.fragments_tested),
              static_cast<unsigned long long>(s.fragments));
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 5, warmup = 1, threads = 2, w = 1920, h = 1080, quads = 64, copies = 100000;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] { return i + 1 < argc ? argv[++i] : (std::fprintf(stderr, "missing value\n"), std::exit(2), nullptr); };
    if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(next());
    else if (!std::strcmp(argv[i], "--warmup")) warmup = std::atoi(next());
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--quads")) quads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--copies")) copies = std::atoi(next());
    else if (!std::strcmp(argv[i], "--size")) {
      if (std::sscanf(next(), "%dx%d", &w, &h) != 2) return 2;
    } else {
      std::fprintf(stderr, "usage: bench_depth [--frames N] [--warmup N] [--threads N] [--size WxH] [--quads N] [--copies N]\n");
      return 2;
    }
  }
  if (frames < 1 || warmup < 0 || quads < 1 || copies < 1 || w < 1 || h < 1) {
    std::fprintf(stderr, "bench_depth: need --frames >= 1, --warmup >= 0, --quads >= 1, --copies >= 1\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line per case, even when killed
  std::printf("bench_depth: %dx%d, %d threads, %d frames after %d  [%s]\n", w, h, threads, frames, warmup,
              build_info::isa_summary().c_str());
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.threads = threads;
  for (Shading mode : {Shading::gouraud, Shading::phong}) {
    rs.shading = mode;
    run("quads back to front", bench::quad_stack_scene(quads, false, aspect), rs, warmup, frames);
    run("quads front to back", bench::quad_stack_scene(quads, true, aspect), rs, warmup, frames);
  }
  // The coincident case at 800x600, as issue 17 states it.
  RenderSettings small = rs;
  small.width = 800, small.height = 600, small.shading = Shading::gouraud;
  run("coincident triangles", bench::coincident_scene(copies, 800.0f / 600.0f), small, warmup, frames);
  return 0;
}
