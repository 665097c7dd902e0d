// Issue 17's depth-complexity cases: a stack of screen-filling quads drawn
// back to front (nothing can be rejected: every fragment wins) and front to
// back (everything behind the first quad can be), and many coincident copies
// of one triangle (LESS rejects every copy after the first). Prints, per
// case, the median / min / max frame time and how much work the rasterizer
// did (fragments depth-tested and passed). With the llvmpipe harness built
// (gl_reference.h), each case is then drawn by Mesa llvmpipe too (as many
// frames, LP_NUM_THREADS = --threads) and a second line prints its median /
// min / max, the ratio shadelab / llvmpipe and how closely the images agree.
//
// Under callgrind (valgrind --tool=callgrind --instr-atstart=no) only
// shadelab's measured frames are counted.
//
//   bench_depth [--frames N] [--warmup N] [--threads N] [--size WxH] [--quads N] [--copies N] [--no-gl]
//               [--case b2f|f2b|coincident] [--mode gouraud|phong]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "callgrind_toggle.h"
#include "gl_reference.h"
#include "pipeline/build_info.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

bool g_gl = true;

#ifdef SHADELAB_HAVE_OSMESA
// llvmpipe's frames of the same case, against shadelab's median and image.
void run_gl(const Scene& scene, const RenderSettings& rs, int warmup, int frames, double shadelab_median,
            const Frame& frame) {
  static std::map<std::pair<int, int>, std::unique_ptr<bench::GlReference>> contexts;  // one per size
  auto& gl = contexts[{rs.width, rs.height}];
  if (!gl) {
    gl = std::make_unique<bench::GlReference>(rs.width, rs.height, rs.threads);
    std::printf("  (llvmpipe context %dx%d: %s)\n", rs.width, rs.height, gl->renderer().c_str());
  }
  gl->load(scene);
  for (int i = 0; i < warmup; ++i) gl->render(rs.shading);
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) ms.push_back(gl->render(rs.shading));
  std::sort(ms.begin(), ms.end());
  const bench::GlAgreement a = bench::compare_with_gl(bench::frame_image(frame), gl->image());
  std::printf("%-28s %-7s %14s  median %9.2f ms  min %9.2f  max %9.2f  ratio %.3f  images: %.3f %% within 2/255 "
              "(max %.0f/255), %llu covered in one only\n",
              "  llvmpipe", shading_name(rs.shading), "", ms[ms.size() / 2], ms.front(), ms.back(),
              shadelab_median / ms[ms.size() / 2], 100.0 * a.within_2, a.max_abs * 255.0,
              static_cast<unsigned long long>(a.coverage_mismatch));
}
#endif

void run(const char* name, const Scene& scene, RenderSettings rs, int warmup, int frames) {
  Renderer r(rs);
  for (int i = 0; i < warmup; ++i) r.render(scene);
  std::vector<double> ms;
  CALLGRIND_START_INSTRUMENTATION;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(scene);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  CALLGRIND_STOP_INSTRUMENTATION;
  std::sort(ms.begin(), ms.end());
  const RenderStats& s = r.stats();
  std::printf("%-28s %-7s %8llu tris  median %9.2f ms  min %9.2f  max %9.2f  tested %12llu  passed %12llu\n", name,
              shading_name(rs.shading), static_cast<unsigned long long>(s.triangles_in), ms[ms.size() / 2], ms.front(),
              ms.back(), static_cast<unsigned long long>(s.fragments_tested),
              static_cast<unsigned long long>(s.fragments));
#ifdef SHADELAB_HAVE_OSMESA
  if (g_gl) run_gl(scene, rs, warmup, frames, ms[ms.size() / 2], r.render(scene));
#endif
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 5, warmup = 1, threads = 2, w = 1920, h = 1080, quads = 64, copies = 100000;
  std::string only_case, only_mode;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] { return i + 1 < argc ? argv[++i] : (std::fprintf(stderr, "missing value\n"), std::exit(2), nullptr); };
    if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(next());
    else if (!std::strcmp(argv[i], "--warmup")) warmup = std::atoi(next());
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--quads")) quads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--copies")) copies = std::atoi(next());
    else if (!std::strcmp(argv[i], "--no-gl")) g_gl = false;
    else if (!std::strcmp(argv[i], "--case")) only_case = next();
    else if (!std::strcmp(argv[i], "--mode")) only_mode = next();
    else if (!std::strcmp(argv[i], "--size")) {
      if (std::sscanf(next(), "%dx%d", &w, &h) != 2) return 2;
    } else {
      std::fprintf(stderr, "usage: bench_depth [--frames N] [--warmup N] [--threads N] [--size WxH] [--quads N] [--copies N] [--no-gl]\n"
                   "                   [--case b2f|f2b|coincident] [--mode gouraud|phong]\n");
      return 2;
    }
  }
  const auto known = [](const std::string& v, std::initializer_list<const char*> names) {
    return v.empty() || std::any_of(names.begin(), names.end(), [&](const char* n) { return v == n; });
  };
  if (!known(only_case, {"b2f", "f2b", "coincident"}) || !known(only_mode, {"gouraud", "phong"})) {
    std::fprintf(stderr, "bench_depth: --case is b2f, f2b or coincident; --mode is gouraud or phong\n");
    return 2;
  }
  if (frames < 1 || warmup < 0 || quads < 1 || copies < 1 || w < 1 || h < 1) {
    std::fprintf(stderr, "bench_depth: need --frames >= 1, --warmup >= 0, --quads >= 1, --copies >= 1\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line per case, even when killed
  std::printf("bench_depth: %dx%d, %d threads, %d frames after %d  [%s]\n", w, h, threads, frames, warmup,
              build_info::isa_summary().c_str());
#ifndef SHADELAB_HAVE_OSMESA
  if (g_gl) std::printf("%s\n", bench::kGlReferenceMissing);
#endif
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.threads = threads;
  const auto wanted = [&](const char* c, Shading m) {
    return (only_case.empty() || only_case == c) && (only_mode.empty() || only_mode == shading_name(m));
  };
  for (Shading mode : {Shading::gouraud, Shading::phong}) {
    rs.shading = mode;
    if (wanted("b2f", mode)) run("quads back to front", bench::quad_stack_scene(quads, false, aspect), rs, warmup, frames);
    if (wanted("f2b", mode)) run("quads front to back", bench::quad_stack_scene(quads, true, aspect), rs, warmup, frames);
  }
  // The coincident case at 800x600, as issue 17 states it.
  RenderSettings small = rs;
  small.width = 800, small.height = 600, small.shading = Shading::gouraud;
  if (wanted("coincident", small.shading))
    run("coincident triangles", bench::coincident_scene(copies, 800.0f / 600.0f), small, warmup, frames);
  return 0;
}
