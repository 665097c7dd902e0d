// `shadelab render`: flags -> SceneSpec (over an optional scene file) ->
// resolve_scene -> Renderer -> image files. Everything else is the library's.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "cli/limit_flags.h"
#include "cli/scene_flags.h"
#include "cli/scene_request.h"
#include "pipeline/build_info.h"
#include "shadelab/analytic.h"
#include "shadelab/error.h"
#include "shadelab/image_io.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

struct RenderArgs {
  std::string model, output, depth_out, coverage_out, mode;
  std::string primitive_out, normal_out;  // per-pixel outputs (Frame::primitive, Frame::normal)
  SceneFlags scene;  // the scene flag group (shared with compare and budget)
  LimitFlags limits;  // --max-size ... --max-fragments
  ThreadsFlag threads;
  // Numbers arrive as text and are parsed strictly (count_flag): CLI11 would
  // wrap "-1" into an unsigned value.
  std::string frames, tile;
};

// The image writers take at most this many pixels (16384 x 16384).
constexpr std::uint64_t kMaxWritablePixels = 1ull << 28;

int run(RenderArgs& a) {
  const int frames = a.frames.empty() ? 0 : static_cast<int>(count_flag(a.frames, "--frames", 0, 1000000));
  const int tile = a.tile.empty() ? 128 : static_cast<int>(count_flag(a.tile, "--tile-size", 4, 1024));
  // Every output is checked before anything is loaded or rendered, so a typo
  // in -o fails in milliseconds instead of after a long render.
  check_output_file(a.output, "-o", {".png", ".pfm", ".hdr"});
  check_output_file(a.depth_out, "--depth", {".pfm"});
  check_output_file(a.coverage_out, "--coverage", {".png"});
  check_output_file(a.primitive_out, "--write-primitive", {".npy"});
  check_output_file(a.normal_out, "--write-normal", {".pfm"});
  {
    const std::string outs[5] = {a.output, a.depth_out, a.coverage_out, a.primitive_out, a.normal_out};
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j)
        if (!outs[i].empty() && outs[i] == outs[j]) throw UsageError("two outputs are both " + outs[i]);
  }
  SceneRequest req = build_scene_request(a.scene, a.limits, a.threads, a.model);
  if (!a.mode.empty()) req.spec.shading = parse_mode(a.mode, "--mode");
  req.base.tile_size = tile;
  for (const std::string& out : {a.output, a.depth_out, a.coverage_out, a.primitive_out, a.normal_out})
    refuse_overwriting_inputs(out, a.scene, req);
  if (req.shape && frames > 0) throw UsageError("--frames times the rasterizer; it does not apply to --shape");
  if (req.shape && (!a.primitive_out.empty() || !a.normal_out.empty()))
    throw UsageError("--write-primitive and --write-normal need a mesh; --shape has no triangles to report");

  ResolvedScene rs = resolve_request(req);
  if (static_cast<std::uint64_t>(rs.settings.width) * static_cast<std::uint64_t>(rs.settings.height) > kMaxWritablePixels)
    throw UsageError("image " + std::to_string(rs.settings.width) + "x" + std::to_string(rs.settings.height) + " has " +
                     std::to_string(static_cast<std::uint64_t>(rs.settings.width) * rs.settings.height) +
                     " pixels; the image writers take at most " + std::to_string(kMaxWritablePixels) +
                     " (16384x16384)");

  rs.settings.outputs.primitive = !a.primitive_out.empty();
  rs.settings.outputs.normal = !a.normal_out.empty();
  Renderer renderer(rs.settings);
  Frame analytic_frame;
  const Frame* frame = nullptr;
  try {
    if (req.shape) {
      render_analytic(*req.shape, rs.scene, rs.settings, analytic_frame);
      frame = &analytic_frame;
    } else {
    frame = &renderer.render(rs.scene);  // the first frame doubles as warm-up for --frames
    if (frames > 0) {
      std::vector<double> ms;
      for (int i = 0; i < frames; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        frame = &renderer.render(rs.scene);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      std::vector<double> sorted = ms;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t n = sorted.size();
      const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
      const RenderStats& st = renderer.stats();
      nlohmann::json j = {{"mode", shading_name(rs.settings.shading)},
                          {"lighting", rs.settings.lighting},
                          {"triangles", rs.scene.mesh.triangle_count()},
                          {"width", rs.settings.width},
                          {"height", rs.settings.height},
                          {"frames", frames},
                          {"ms_median", median},
                          {"ms_min", sorted.front()},
                          {"ms_max", sorted.back()},
                          {"threads", st.threads},
                          {"ms_vertex", st.ms_vertex},
                          {"ms_setup", st.ms_setup},
                          {"ms_raster", st.ms_raster},
                          {"ms_shade", st.ms_shade},
                          {"pixels_shaded", st.pixels_shaded},
                          {"fragments", st.fragments},
                          {"isa", build_info::isa_summary()}};  // the kernel variant that ran (SHADELAB_ISA)
      std::cout << j.dump() << std::endl;
    }
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  write_color(a.output, frame->width, frame->height, frame->color);
  if (!a.depth_out.empty()) write_depth_pfm(a.depth_out, *frame);
  if (!a.coverage_out.empty()) write_coverage_png(a.coverage_out, *frame);
  if (!a.primitive_out.empty()) write_primitive_npy(a.primitive_out, *frame);
  if (!a.normal_out.empty()) write_normal_pfm(a.normal_out, *frame);
  if (isatty(STDERR_FILENO))
    std::cerr << "wrote " << a.output << " (" << frame->width << "x" << frame->height << ", "
              << shading_name(rs.settings.shading) << ", " << rs.scene.mesh.triangle_count() << " triangles)\n";
  return kExitOk;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = add_command(app, "render", "Render an OBJ model (or the built-in default scene) to an image",
                              "Lights: point:X,Y,Z:R,G,B[:KC,KL,KQ]  dir:X,Y,Z:R,G,B (toward the light)\n"
                              "        spot:X,Y,Z:AX,AY,AZ:R,G,B:CUTOFF_DEG[:EXPONENT]\n"
                              "        area:CX,CY,CZ:UX,UY,UZ:VX,VY,VZ:R,G,B[:NU,NV]\n");
  cmd->add_option("model", args->model, "OBJ file (default: built-in UV sphere scene)");
  add_output_flag(*cmd, args->output, "output image: .png, .pfm or .hdr");
  add_mode_flag(*cmd, args->mode);
  add_scene_flags(*cmd, args->scene, {"WxH (default 800x600)", "render an exact analytic surface instead of a mesh"});
  add_threads_flag(*cmd, args->threads);
  cmd->add_option("--frames", args->frames, "benchmark: render N more frames after a warm-up, print a JSON line");
  cmd->add_option("--depth", args->depth_out, "also write window depth as a one-channel PFM");
  cmd->add_option("--coverage", args->coverage_out, "also write coverage as a PNG (255 = covered)");
  cmd->add_option("--write-primitive", args->primitive_out, "also write the front-most input triangle's index per pixel: .npy, uint32 HxW, 0xffffffff = background");
  cmd->add_option("--write-normal", args->normal_out, "also write the world-space shading normal per pixel as an RGB PFM (xyz)");
  cmd->add_option("--tile-size", args->tile, "tile side in pixels, 4..1024 (default 128; speed only, the image does not change)");
  add_limit_flags(*cmd, args->limits, LimitSet::renders);
  on_run(*cmd, exit_code, [args] { return run(*args); });
}

}  // namespace shadelab::cli
