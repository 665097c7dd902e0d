// `shadelab convergence`: the error table of every mode against the
// analytic truth, per tessellation level.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/scene_flags.h"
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
  int threads = 0;
};

int run(const Args& a) {
  check_threads_flag(a.threads);
  const AnalyticShape shape = parse_shape(a.shape);
  std::vector<int> levels;
  for (float v : parse_float_list(a.levels, "--levels")) {
    if (v < 3 || v > 4096 || v != static_cast<float>(static_cast<int>(v))) throw UsageError("--levels: each level is an integer in [3, 4096]");
    levels.push_back(static_cast<int>(v));
  }
  RenderSettings rs;
  const glm::ivec2 wh = parse_size(a.size);
  rs.width = wh.x, rs.height = wh.y, rs.lighting = a.lighting, rs.threads = a.threads;
  Scene scene = reference_scene();
  for (const std::string& p : a.params) set_material_param(scene.mesh.materials[0].params, parse_param_flag(p));
  if (const IlluminationModel* model = find_illumination_model(rs.lighting)) {
    try {
      model_param_values(*model, scene.mesh.materials[0].params);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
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
  CLI::App* cmd = app.add_subcommand("convergence", "Error of flat, Gouraud and Phong against the analytic shape, per tessellation level");
  cmd->footer(std::string("Scene: eye (0,0,3), fov 45, point light (3,4,5), directional fill, k_d (0.8,0.3,0.2), k_s 0.6, m 40.\n") +
              kExitCodesHelp);
  cmd->add_option("--shape", a->shape, "sphere:CX,CY,CZ,R | torus:CX,CY,CZ,R,r | plane:CX,CY,CZ,SIZE")->capture_default_str();
  cmd->add_option("--levels", a->levels, "tessellation levels (segments)")->capture_default_str();
  cmd->add_option("--size", a->size, "image WxH")->capture_default_str();
  cmd->add_option("--lighting", a->lighting, "illumination model")->capture_default_str();
  cmd->add_option("--param", a->params, kParamFlagHelp);
  cmd->add_option("--format", a->format, "markdown | csv | json")->capture_default_str();
  cmd->add_option("--threads", a->threads, "worker threads (default: all)");
  cmd->callback([a, &exit_code] { exit_code = guarded([&] { return run(*a); }); });
}

}  // namespace shadelab::cli
