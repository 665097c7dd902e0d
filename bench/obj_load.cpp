// Issue 5: "load + normals of a 1M-triangle OBJ <= 1.2 x tinyobjloader's bare
// parse time". Writes the 708x708 UV sphere (1,001,112 triangles) as an OBJ
// without normals (so shadelab computes the smooth area-weighted normals),
// then times, alternating, median of N runs each:
//   tinyobj    tinyobj::LoadObj(path) as a program would call it (defaults:
//              triangulation on), nothing else
//   tinyobj/nt the same with triangulation off (what shadelab asks of it)
//   shadelab   load_obj(path): pre-scan and validation of every line and
//              index, the parse, conversion to the Mesh, smooth normals
//
//   bench_obj_load [--runs N] [--keep FILE.obj]
#include <tiny_obj_loader.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "shadelab/generators.h"
#include "shadelab/obj_loader.h"
#include "shadelab/obj_writer.h"

using namespace shadelab;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::size_t tinyobj_parse(const std::string& path, bool triangulate) {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(), nullptr, triangulate)) {
    std::fprintf(stderr, "tinyobj failed: %s\n", err.c_str());
    std::exit(1);
  }
  return shapes.empty() ? 0 : shapes[0].mesh.indices.size();
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 7;
  std::string keep;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--keep") && i + 1 < argc) keep = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_obj_load [--runs N] [--keep FILE.obj]\n");
      return 2;
    }
  }
  const std::string path =
      keep.empty() ? (std::filesystem::temp_directory_path() / "shadelab-bench-sphere708.obj").string() : keep;
  const Mesh sphere = make_uv_sphere(glm::vec3(0.0f), 1.0f, 708, 708);
  write_obj(path, sphere, "bench_obj_load: UV sphere 708x708", /*write_normals=*/false);
  const auto bytes = std::filesystem::file_size(path);
  std::printf("bench_obj_load: %s, %zu triangles, %zu vertices, %.1f MB, no normals in the file; median of %d runs\n",
              path.c_str(), sphere.triangles.size(), sphere.positions.size(), static_cast<double>(bytes) / 1e6, runs);
  std::vector<double> tiny, tiny_nt, ours;
  std::size_t check = 0;
  // The three loaders take turns, in a rotating order: whichever runs right
  // after another big parse inherits its freed heap, which changes its time.
  for (int r = 0; r < runs + 1; ++r) {  // round 0 warms the page cache and the allocator
    double a = 0, b = 0, c = 0;
    for (int k = 0; k < 3; ++k) {
      const int which = (k + r) % 3;
      const auto t0 = std::chrono::steady_clock::now();
      if (which == 0) {
        check += tinyobj_parse(path, true);
        a = ms_since(t0);
      } else if (which == 1) {
        check += tinyobj_parse(path, false);
        b = ms_since(t0);
      } else {
        const ObjLoadResult res = load_obj(path);
        c = ms_since(t0);
        if (res.mesh.triangles.size() != sphere.triangles.size() || res.mesh.normals.size() != res.mesh.positions.size()) {
          std::fprintf(stderr, "load_obj returned %zu triangles, %zu normals\n", res.mesh.triangles.size(),
                       res.mesh.normals.size());
          return 1;
        }
      }
    }
    if (r == 0) continue;
    tiny.push_back(a), tiny_nt.push_back(b), ours.push_back(c);
  }
  const double t = median(tiny), tn = median(tiny_nt), o = median(ours);
  std::printf("tinyobj::LoadObj (triangulate)      %8.1f ms  (min %.1f)\n", t, *std::min_element(tiny.begin(), tiny.end()));
  std::printf("tinyobj::LoadObj (no triangulation) %8.1f ms  (min %.1f)\n", tn,
              *std::min_element(tiny_nt.begin(), tiny_nt.end()));
  std::printf("shadelab load_obj + normals         %8.1f ms  (min %.1f)\n", o, *std::min_element(ours.begin(), ours.end()));
  std::printf("ratio shadelab / tinyobj: %.2fx (target <= 1.2x); / tinyobj without triangulation: %.2fx\n", o / t, o / tn);
  if (keep.empty()) std::filesystem::remove(path);
  return check == 0 ? 1 : 0;
}
