// Prints a hash of color, depth and coverage for a fixed set of renders, so a
// change to the pipeline can be checked for bit-identical output:
//   golden > before.txt; (change, rebuild); golden | diff before.txt -
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

std::uint64_t fnv(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

void run(const char* name, const Scene& s, RenderSettings rs) {
  Renderer r(rs);
  const Frame& f = r.render(s);
  const std::uint64_t hc = fnv(f.color.data(), f.color.size() * sizeof(f.color[0]));
  const std::uint64_t hd = fnv(f.depth.data(), f.depth.size() * sizeof(float));
  const std::uint64_t hv = fnv(f.coverage.data(), f.coverage.size());
  std::printf("%-40s color %016llx depth %016llx coverage %016llx shaded %llu\n", name,
              static_cast<unsigned long long>(hc), static_cast<unsigned long long>(hd),
              static_cast<unsigned long long>(hv), static_cast<unsigned long long>(r.stats().pixels_shaded));
}

}  // namespace

int main(int argc, char** argv) {
  const bool big = argc > 1 && std::strcmp(argv[1], "--big") == 0;
  const std::vector<int> segs = big ? std::vector<int>{224, 708} : std::vector<int>{24, 224};
  for (int seg : segs) {
    Scene s = bench::issue5_scene(seg, seg);
    for (Shading mode : {Shading::mask, Shading::flat, Shading::gouraud, Shading::phong}) {
      for (int threads : {1, 2}) {
        RenderSettings rs;
        rs.width = 1920, rs.height = 1080, rs.shading = mode, rs.threads = threads;
        run((std::to_string(seg) + " " + shading_name(mode) + " t" + std::to_string(threads)).c_str(), s, rs);
      }
      RenderSettings rs;
      rs.width = 640, rs.height = 480, rs.shading = mode, rs.threads = 2;
      rs.tile_size = 13;
      run((std::to_string(seg) + " " + shading_name(mode) + " 640 tile13").c_str(), s, rs);
      rs.cull_back_faces = true;
      run((std::to_string(seg) + " " + shading_name(mode) + " 640 cull").c_str(), s, rs);
      rs.cull_back_faces = false;
      rs.perspective_correct = false;
      run((std::to_string(seg) + " " + shading_name(mode) + " 640 affine").c_str(), s, rs);
      rs.perspective_correct = true;
      rs.renormalize = false;
      run((std::to_string(seg) + " " + shading_name(mode) + " 640 norenorm").c_str(), s, rs);
      rs.renormalize = true;
      rs.lighting = "phong";
      run((std::to_string(seg) + " " + shading_name(mode) + " 640 phong-model").c_str(), s, rs);
      rs.lighting = "lambert";
      run((std::to_string(seg) + " " + shading_name(mode) + " 640 lambert").c_str(), s, rs);
    }
    // Near-plane clipping and the guard band: camera inside / very close to the sphere.
    Scene c = s;
    c.camera.eye = glm::vec3(0.3f, 0.2f, 1.05f);
    c.camera.target = glm::vec3(0, 0, 0);
    c.lights.push_back(SpotLight{glm::vec3(0, 2, 2), glm::vec3(0, -1, -1), glm::vec3(0.5f), 25.0f, 4.0f,
                                 glm::vec3(1, 0.1f, 0.01f)});
    for (Shading mode : {Shading::flat, Shading::gouraud, Shading::phong}) {
      RenderSettings rs;
      rs.width = 800, rs.height = 600, rs.shading = mode, rs.threads = 2;
      run((std::to_string(seg) + " close " + shading_name(mode)).c_str(), c, rs);
    }
    c.camera.eye = glm::vec3(0.0f, 0.0f, 0.5f);
    RenderSettings rs;
    rs.width = 800, rs.height = 600, rs.shading = Shading::phong, rs.threads = 2;
    run((std::to_string(seg) + " inside phong").c_str(), c, rs);
    Scene far = s;
    far.background = glm::vec3(0.1f, 0.2f, 0.3f);
    far.camera.eye = glm::vec3(0, 0, 40);
    run((std::to_string(seg) + " far phong bg").c_str(), far, rs);
  }
  return 0;
}
