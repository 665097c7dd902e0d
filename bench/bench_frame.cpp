// One configuration of the issue-5 scene, rendered `frames` times after a
// warm-up: the driver for profilers. Under callgrind only the measured
// frames are counted:
//   valgrind --tool=callgrind --instr-atstart=no bench_frame --segments 224 --mode phong --threads 1
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "bench_scene.h"
#include "callgrind_toggle.h"
#include "pipeline/build_info.h"
#include "shadelab/render.h"
#include "shadelab/texture.h"

using namespace shadelab;

int main(int argc, char** argv) {
  int segments = 224, frames = 1, warmup = 1, threads = 1, w = 1920, h = 1080, tile = 128;
  Shading mode = Shading::phong;
  bool cull = false, textured = false;
  for (int i = 1; i < argc; ++i) {
    auto next = [&] { return i + 1 < argc ? argv[++i] : (std::fprintf(stderr, "missing value\n"), std::exit(2), nullptr); };
    if (!std::strcmp(argv[i], "--segments")) segments = std::atoi(next());
    else if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(next());
    else if (!std::strcmp(argv[i], "--warmup")) warmup = std::atoi(next());
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(next());
    else if (!std::strcmp(argv[i], "--tile")) tile = std::atoi(next());
    else if (!std::strcmp(argv[i], "--cull")) cull = true;
    else if (!std::strcmp(argv[i], "--textured")) textured = true;
    else if (!std::strcmp(argv[i], "--size")) {
      if (std::sscanf(next(), "%dx%d", &w, &h) != 2) return 2;
    } else if (!std::strcmp(argv[i], "--mode")) {
      if (!parse_shading(next(), mode)) return 2;
    } else {
      std::fprintf(stderr,
                   "usage: bench_frame [--segments N] [--mode M] [--threads N] [--frames N] [--warmup N] [--size WxH] "
                   "[--tile N] [--cull] [--textured]\n");
      return 2;
    }
  }
  if (frames < 1 || warmup < 0 || segments < 3 || segments > 4096) {
    std::fprintf(stderr, "bench_frame: need --frames >= 1, --warmup >= 0 and --segments in [3, 4096]\n");
    return 2;
  }
  Scene scene = bench::issue5_scene(segments, segments);
  if (textured) {  // longitude/latitude UVs and a 256x256 checker as map_Kd: the textured path's cost
    for (const glm::vec3& p : scene.mesh.positions)
      scene.mesh.uvs.push_back(glm::vec2(std::atan2(p.z, p.x) / 6.2831853f + 0.5f,
                                         std::asin(std::clamp(p.y, -1.0f, 1.0f)) / 3.14159265f + 0.5f));
    std::vector<glm::vec4> texels;
    for (int j = 0; j < 256; ++j)
      for (int i = 0; i < 256; ++i) texels.push_back(((i / 16 + j / 16) % 2) ? glm::vec4(1.0f) : glm::vec4(0.3f, 0.3f, 0.3f, 1.0f));
    scene.mesh.materials[0].map_kd = std::make_shared<const Texture>(make_texture(256, 256, std::move(texels), "checker"));
  }
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.shading = mode, rs.threads = threads, rs.tile_size = tile, rs.cull_back_faces = cull;
  Renderer r(rs);
  for (int i = 0; i < warmup; ++i) r.render(scene);
  std::vector<double> ms, stage[4];
  CALLGRIND_START_INSTRUMENTATION;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(scene);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const RenderStats& st = r.stats();
    stage[0].push_back(st.ms_vertex), stage[1].push_back(st.ms_setup);
    stage[2].push_back(st.ms_raster), stage[3].push_back(st.ms_shade);
  }
  CALLGRIND_STOP_INSTRUMENTATION;
  std::sort(ms.begin(), ms.end());
  // Stage times: the median of each stage over the timed frames.
  for (auto& v : stage) std::sort(v.begin(), v.end());
  const auto med = [](const std::vector<double>& v) { return v[v.size() / 2]; };
  const RenderStats& s = r.stats();
  std::printf("%s %d tris %dx%d threads %d  median %.3f ms  min %.3f  max %.3f  (vertex %.2f setup %.2f raster %.2f shade %.2f)"
              "  setup-tris %llu fragments %llu shaded %llu  [%s]\n",
              shading_name(mode), static_cast<int>(s.triangles_in), w, h, s.threads, ms[ms.size() / 2], ms.front(),
              ms.back(), med(stage[0]), med(stage[1]), med(stage[2]), med(stage[3]),
              static_cast<unsigned long long>(s.triangles_setup), static_cast<unsigned long long>(s.fragments),
              static_cast<unsigned long long>(s.pixels_shaded), build_info::isa_summary().c_str());
  return 0;
}
