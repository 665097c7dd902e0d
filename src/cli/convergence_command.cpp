// `shadelab convergence`: the error table of every mode against the
// analytic truth, per tessellation level.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "core/strict_parse.h"
#include "shadelab/lab/convergence.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

struct Args {
  std::string shape = "sphere:0,0,0,1", levels = "8,16,32,64,128,256", size = "400x300", lighting = "blinn-phong", format = "markdown";
  std::vector<std::string> params;  // --param NAME=VALUE
  ThreadsFlag threads;
};

int run(const Args& a) {
  RenderSettings rs;
  rs.threads = a.threads.parse();
  const std::vector<int> levels = parse_levels(a.levels);
  check_lighting(a.lighting);
  rs.lighting = a.lighting;
  Scene scene = reference_scene();
  apply_param_flags(a.params, a.lighting, scene.mesh.materials[0].params);
  const AnalyticShape shape = parse_shape(a.shape);
  const glm::ivec2 wh = parse_size(a.size);
  rs.width = wh.x, rs.height = wh.y;
  const auto rows = measure_convergence(shape, levels, scene, rs);
  if (a.format == "json") {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : rows)
      j.push_back({{"level", r.level}, {"triangles", r.triangles}, {"mode", shading_name(r.shading)}, {"rmse", r.rmse},
                   {"max_abs", r.max_abs}, {"psnr_db", r.psnr_db}, {"compared_pixels", r.compared_pixels},
                   {"coverage_mismatch", r.coverage_mismatch}});
    std::cout << j.dump(1) << "\n";
  } else if (a.format == "csv") {
    std::cout << "level,triangles,mode,rmse,max_abs,psnr_db,compared_pixels,coverage_mismatch\n";
    for (const auto& r : rows)
      std::printf("%d,%zu,%s,%.6g,%.6g,%.4g,%zu,%zu\n", r.level, r.triangles, shading_name(r.shading), r.rmse, r.max_abs,
                  r.psnr_db, r.compared_pixels, r.coverage_mismatch);
  } else if (a.format == "markdown") {
    std::printf("Error against the analytic %s, %dx%d, %s (RMSE / max abs, in [0,1] units)\n\n", shape_to_string(shape).c_str(),
                rs.width, rs.height, rs.lighting.c_str());
    std::printf("| level | triangles | flat RMSE | flat max | Gouraud RMSE | Gouraud max | Phong RMSE | Phong max |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (std::size_t i = 0; i + 2 < rows.size(); i += 3)
      std::printf("| %d | %zu | %.5f | %.4f | %.5f | %.4f | %.5f | %.4f |\n", rows[i].level, rows[i].triangles, rows[i].rmse,
                  rows[i].max_abs, rows[i + 1].rmse, rows[i + 1].max_abs, rows[i + 2].rmse, rows[i + 2].max_abs);
  } else {
    throw UsageError("--format must be markdown, csv or json");
  }
  return kExitOk;
}

}  // namespace

void add_convergence_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      add_command(app, "convergence", "Error of flat, Gouraud and Phong against the analytic shape, per tessellation level",
                  "Scene: eye (0,0,3), fov 45, point light (3,4,5), directional fill, k_d (0.8,0.3,0.2), k_s 0.6, m 40.\n");
  cmd->add_option("--shape", a->shape, "sphere:CX,CY,CZ,R | torus:CX,CY,CZ,R,r | plane:CX,CY,CZ,SIZE")->capture_default_str();
  add_levels_flag(*cmd, a->levels, "tessellation levels (segments)");
  cmd->add_option("--size", a->size, "image WxH")->capture_default_str();
  add_lighting_flag(*cmd, a->lighting);
  add_param_flag(*cmd, a->params);
  cmd->add_option("--format", a->format, "markdown | csv | json")->capture_default_str();
  add_threads_flag(*cmd, a->threads);
  on_run(*cmd, exit_code, [a] { return run(*a); });
}

}  // namespace shadelab::cli
