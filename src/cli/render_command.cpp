// `shadelab render`: flags -> SceneSpec (over an optional scene file) ->
// resolve_scene -> Renderer -> image files. Everything else is the library's.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/limit_flags.h"
#include "pipeline/build_info.h"
#include "cli/scene_flags.h"
#include "core/strict_parse.h"
#include "shadelab/analytic.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/image_io.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

// Numeric flags arrive as text and are parsed in parse_numbers(), strictly
// (std::from_chars: no locale, no hex, no nan/inf, nothing after the number).
// CLI11 2.1 would accept "nan" for a float and wrap "-1" into an unsigned
// limit, i.e. silently switch the limit off.
struct NumberFlags {
  std::string crease;
  std::string threads, frames, tile;
  LimitFlags limits;  // --max-size ... --max-corners (cli/limit_flags.h)
  std::string max_fragments;  // the renderer's work budget (RenderSettings::max_fragments)
};

struct RenderArgs {
  std::string model, output, scene_file, depth_out, coverage_out, shape;
  std::string primitive_out, normal_out;  // per-pixel outputs (Frame::primitive, Frame::normal)
  std::string mode, terms, interpolation, mtl, two_sided;
  SceneFlags scene;  // camera, lights, material, size, lighting (shared with compare)
  NumberFlags text;
  std::optional<float> crease;
  int threads = 0, frames = 0, tile = 128;
  std::uint64_t max_fragments = kDefaultMaxFragments;
  bool no_renormalize = false;
  Limits limits;
};

// The most threads --threads accepts: libgomp keeps per-thread start data on
// the stack, and ~100,000 threads overflow it (a segfault, not an error).
// The image writers take at most this many pixels (16384 x 16384).
constexpr std::uint64_t kMaxWritablePixels = 1ull << 28;

std::optional<float> float_flag(const std::string& text, const char* flag) {
  if (text.empty()) return std::nullopt;
  return parse_float_strict(text, flag);
}

void parse_numbers(RenderArgs& a) {
  const NumberFlags& t = a.text;
  a.crease = float_flag(t.crease, "--crease-angle");
  if (!t.threads.empty()) a.threads = static_cast<int>(count_flag(t.threads, "--threads", 0, static_cast<std::uint64_t>(kMaxThreads)));
  if (!t.frames.empty()) a.frames = static_cast<int>(count_flag(t.frames, "--frames", 0, 1000000));
  if (!t.tile.empty()) a.tile = static_cast<int>(count_flag(t.tile, "--tile-size", 4, 1024));
  apply_limit_flags(t.limits, a.limits);
  if (!t.max_fragments.empty()) a.max_fragments = count_flag(t.max_fragments, "--max-fragments", 1, ~0ull);
}

std::string lower_extension(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const auto dot = name.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : name.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Every output is checked before anything is loaded or rendered, so a typo
// in -o fails in milliseconds instead of after a long render.
void check_output(const std::string& path, const char* flag, const std::vector<std::string>& allowed) {
  if (path.empty()) return;
  const std::string ext = lower_extension(path);
  if (std::find(allowed.begin(), allowed.end(), ext) == allowed.end()) {
    std::string list;
    for (const auto& e : allowed) list += (list.empty() ? "" : ", ") + e;
    throw OutputError(path + ": unsupported image type '" + ext + "' for " + flag + " (supported: " + list + ")");
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw OutputError(path + ": is a directory");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec))
    throw OutputError(path + ": the folder '" + dir.string() + "' does not exist (" + flag + ")");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError(path + ": the folder '" + dir.string() + "' is not writable (" + flag + ")");
}

void same_file_guard(const std::string& out, const std::string& in) {
  if (out.empty() || in.empty()) return;
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, in, ec))
    throw UsageError("output " + out + " is the input file " + in + "; refusing to overwrite an input");
}

SceneSpec spec_from_flags(const RenderArgs& a) {
  SceneSpec s;
  if (!a.model.empty()) s.model = a.model;
  apply_scene_flags(a.scene, s);
  if (!a.mode.empty()) {
    Shading sh;
    if (!parse_shading(a.mode, sh)) {
      const std::string hint = closest(a.mode, {"mask", "flat", "gouraud", "phong"});
      throw UsageError("unknown --mode '" + a.mode + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                       " (mask, flat, gouraud, phong)");
    }
    s.shading = sh;
  }
  if (!a.terms.empty()) s.terms = parse_terms(a.terms);
  if (!a.two_sided.empty()) {
    TwoSided t;
    if (!parse_two_sided(a.two_sided, t)) {
      const std::string hint = closest(a.two_sided, {"on", "off", "auto"});
      throw UsageError("unknown --two-sided '" + a.two_sided + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                       " (on, off, auto)");
    }
    s.two_sided = t;
  }
  if (!a.mtl.empty()) {
    MtlMapping mapping;
    if (!parse_mtl_mapping(a.mtl, mapping)) {
      const std::string hint = closest(a.mtl, {"policy", "raw"});
      throw UsageError("unknown --mtl '" + a.mtl + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                       " (policy, raw)");
    }
    s.mtl = mapping;
  }
  if (a.crease) {
    if (!(*a.crease >= 0.0f && *a.crease <= 180.0f)) throw UsageError("--crease-angle must be in [0, 180] degrees");
    s.crease_angle_deg = *a.crease;
  }
  return s;
}

int run(RenderArgs& a) {
  parse_numbers(a);
  check_output(a.output, "-o", {".png", ".pfm", ".hdr"});
  check_output(a.depth_out, "--depth", {".pfm"});
  check_output(a.coverage_out, "--coverage", {".png"});
  check_output(a.primitive_out, "--write-primitive", {".npy"});
  check_output(a.normal_out, "--write-normal", {".pfm"});
  {
    const std::string outs[5] = {a.output, a.depth_out, a.coverage_out, a.primitive_out, a.normal_out};
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j)
        if (!outs[i].empty() && outs[i] == outs[j]) throw UsageError("two outputs are both " + outs[i]);
  }
  SceneSpec spec;
  if (!a.scene_file.empty()) spec = parse_scene_json(a.scene_file);
  merge_spec(spec, spec_from_flags(a));
  for (const std::string& out : {a.output, a.depth_out, a.coverage_out, a.primitive_out, a.normal_out}) {
    same_file_guard(out, a.model);
    same_file_guard(out, a.scene_file);
    if (spec.model) same_file_guard(out, *spec.model);
  }

  std::optional<AnalyticShape> shape;
  if (!a.shape.empty()) {
    if (spec.model) throw UsageError("--shape renders an analytic surface; give either a model or --shape, not both");
    shape = parse_shape(a.shape);
    frame_spec_for_shape(*shape, spec);
  }

  RenderSettings base;
  base.threads = a.threads;
  base.tile_size = a.tile;
  base.max_fragments = a.max_fragments;
  base.renormalize = !a.no_renormalize;
  if (a.interpolation == "affine") base.perspective_correct = false;
  else if (!a.interpolation.empty() && a.interpolation != "perspective")
    throw UsageError("--interpolation must be 'perspective' or 'affine'");

  ResolvedScene rs = resolve_scene(spec, base, a.limits);
  for (const auto& w : rs.warnings) warn(w);
  if (rs.settings.width > a.limits.max_image_side || rs.settings.height > a.limits.max_image_side)
    throw UsageError("image " + std::to_string(rs.settings.width) + "x" + std::to_string(rs.settings.height) +
                     " is over the limit of " + std::to_string(a.limits.max_image_side) + " per side (raise with --max-size)");
  if (static_cast<std::uint64_t>(rs.settings.width) * static_cast<std::uint64_t>(rs.settings.height) > kMaxWritablePixels)
    throw UsageError("image " + std::to_string(rs.settings.width) + "x" + std::to_string(rs.settings.height) + " has " +
                     std::to_string(static_cast<std::uint64_t>(rs.settings.width) * rs.settings.height) +
                     " pixels; the image writers take at most " + std::to_string(kMaxWritablePixels) +
                     " (16384x16384)");

  rs.settings.outputs.primitive = !a.primitive_out.empty();
  rs.settings.outputs.normal = !a.normal_out.empty();
  if (shape && (rs.settings.outputs.primitive || rs.settings.outputs.normal))
    throw UsageError("--write-primitive and --write-normal need a mesh; --shape has no triangles to report");
  Renderer renderer(rs.settings);
  Frame analytic_frame;
  const Frame* frame = nullptr;
  try {
    if (shape) {
      if (a.frames > 0) throw UsageError("--frames times the rasterizer; it does not apply to --shape");
      render_analytic(*shape, rs.scene, rs.settings, analytic_frame);
      frame = &analytic_frame;
    } else {
    frame = &renderer.render(rs.scene);  // the first frame doubles as warm-up for --frames
    if (a.frames > 0) {
      std::vector<double> ms;
      for (int i = 0; i < a.frames; ++i) {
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
                          {"frames", a.frames},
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
  CLI::App* cmd = app.add_subcommand("render", "Render an OBJ model (or the built-in default scene) to an image");
  cmd->footer(std::string("Lights: point:X,Y,Z:R,G,B[:KC,KL,KQ]  dir:X,Y,Z:R,G,B (toward the light)\n"
                          "        spot:X,Y,Z:AX,AY,AZ:R,G,B:CUTOFF_DEG[:EXPONENT]\n"
                          "        area:CX,CY,CZ:UX,UY,UZ:VX,VY,VZ:R,G,B[:NU,NV]\n") + kExitCodesHelp);
  cmd->add_option("model", args->model, "OBJ file (default: built-in UV sphere scene)");
  cmd->add_option("-o,--output", args->output, "output image: .png, .pfm or .hdr")->required();
  cmd->add_option("--shape", args->shape, "render an exact analytic surface instead of a mesh: sphere:CX,CY,CZ,R | plane:CX,CY,CZ,SIZE | torus:CX,CY,CZ,R,r");
  cmd->add_option("--scene", args->scene_file, "scene JSON file (flags override it)");
  cmd->add_option("--mode", args->mode, "mask | flat | gouraud | phong (default phong)");
  cmd->add_option("--terms", args->terms, "any of ambient,diffuse,specular (default all)");
  add_scene_flags(*cmd, args->scene, "WxH (default 800x600)");
  cmd->add_option("--threads", args->text.threads, "worker threads, at most 1024 (default 0: all cores)");
  cmd->add_option("--frames", args->text.frames, "benchmark: render N more frames after a warm-up, print a JSON line");
  cmd->add_option("--depth", args->depth_out, "also write window depth as a one-channel PFM");
  cmd->add_option("--coverage", args->coverage_out, "also write coverage as a PNG (255 = covered)");
  cmd->add_option("--write-primitive", args->primitive_out, "also write the front-most input triangle's index per pixel: .npy, uint32 HxW, 0xffffffff = background");
  cmd->add_option("--write-normal", args->normal_out, "also write the world-space shading normal per pixel as an RGB PFM (xyz)");
  cmd->add_option("--tile-size", args->text.tile, "tile side in pixels, 4..1024 (default 128; speed only, the image does not change)");
  cmd->add_option("--interpolation", args->interpolation, "perspective (default) | affine (teaching: screen-space)");
  cmd->add_flag("--no-renormalize", args->no_renormalize, "teaching: Phong without renormalizing the interpolated normal");
  cmd->add_option("--two-sided", args->two_sided, "auto (default) | on (OpenGL's two-sided lighting: back faces lit with -n) | off");
  cmd->add_option("--mtl", args->mtl, "policy (default: MTL values shown as viewers show them) | raw (Ka, Kd, Ks, Ns literally; docs/scene-format.md)");
  cmd->add_option("--crease-angle", args->text.crease, "OBJ without normals: split smooth normals where faces meet above this angle (degrees)");
  add_limit_flags(*cmd, args->text.limits, LimitSet::models);
  cmd->add_option("--max-fragments", args->text.max_fragments, "limit: covered pixels depth-tested in one frame (default 50000000000)");
  cmd->callback([args, &exit_code]() { exit_code = guarded([&] { return run(*args); }); });
}

}  // namespace shadelab::cli
