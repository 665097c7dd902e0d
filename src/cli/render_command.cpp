// `shadelab render`: flags -> SceneSpec (over an optional scene file) ->
// resolve_scene -> Renderer -> image files. Everything else is the library's.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "shadelab/analytic.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"
#include "shadelab/image_io.h"
#include "shadelab/render.h"
#include "shadelab/scene_file.h"

namespace shadelab::cli {
namespace {

struct RenderArgs {
  std::string model, output, scene_file, depth_out, coverage_out, shape;
  std::string mode, lighting, terms, size, eye, target, up, ia, ka, kd, ks, background, interpolation;
  std::optional<float> fov, near, far, shininess, crease;
  std::vector<std::string> lights;
  int threads = 0, frames = 0, tile = 64;
  bool cull = false, no_renormalize = false;
  Limits limits;
  double max_file_mb = 1024, max_memory_mb = 8192;
};

void same_file_guard(const std::string& out, const std::string& in) {
  if (out.empty() || in.empty()) return;
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, in, ec))
    throw UsageError("output " + out + " is the input file " + in + "; refusing to overwrite an input");
}

SceneSpec spec_from_flags(const RenderArgs& a) {
  SceneSpec s;
  if (!a.model.empty()) s.model = a.model;
  if (!a.eye.empty()) s.eye = parse_vec3(a.eye, "--eye");
  if (!a.target.empty()) s.target = parse_vec3(a.target, "--target");
  if (!a.up.empty()) s.up = parse_vec3(a.up, "--up");
  s.fov_y_deg = a.fov;
  s.near = a.near;
  s.far = a.far;
  if (!a.lights.empty()) {
    std::vector<Light> lights;
    for (const auto& l : a.lights) lights.push_back(parse_light(l));
    s.lights = lights;
  }
  if (!a.ia.empty()) s.ambient = parse_vec3(a.ia, "--ia");
  if (!a.background.empty()) s.background = parse_vec3(a.background, "--background");
  if (!a.ka.empty()) s.material.has_ka = true, s.material.ka = parse_vec3(a.ka, "--ka");
  if (!a.kd.empty()) s.material.has_kd = true, s.material.kd = parse_vec3(a.kd, "--kd");
  if (!a.ks.empty()) s.material.has_ks = true, s.material.ks = parse_vec3(a.ks, "--ks");
  if (a.shininess) s.material.has_shininess = true, s.material.shininess = *a.shininess;
  if (!a.size.empty()) {
    const glm::ivec2 wh = parse_size(a.size);
    s.width = wh.x;
    s.height = wh.y;
  }
  if (!a.mode.empty()) {
    Shading sh;
    if (!parse_shading(a.mode, sh)) throw UsageError("unknown --mode '" + a.mode + "' (mask, flat, gouraud, phong)");
    s.shading = sh;
  }
  if (!a.lighting.empty()) {
    if (!has_illumination_model(a.lighting)) {
      std::vector<std::string> names;
      for (const auto& m : illumination_models()) names.push_back(m.name);
      const std::string hint = closest(a.lighting, names);
      throw UsageError("unknown --lighting '" + a.lighting + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
    s.lighting = a.lighting;
  }
  if (!a.terms.empty()) s.terms = parse_terms(a.terms);
  if (a.cull) s.cull_back_faces = true;
  if (a.crease) {
    if (!(*a.crease >= 0.0f && *a.crease <= 180.0f)) throw UsageError("--crease-angle must be in [0, 180] degrees");
    s.crease_angle_deg = *a.crease;
  }
  return s;
}

// An analytic shape has no mesh to frame: give the camera and the default
// lights the shape's bounds instead, wherever the user said nothing.
void frame_for_shape(const AnalyticShape& s, SceneSpec& spec) {
  const float extent = s.kind == AnalyticShape::Kind::plane ? 0.5f * s.size
                       : s.kind == AnalyticShape::Kind::torus ? s.radius + s.minor_radius
                                                              : s.radius;
  Bounds b;
  b.empty = false;
  const float height = s.kind == AnalyticShape::Kind::sphere ? extent : s.kind == AnalyticShape::Kind::torus ? s.minor_radius : 0.0f;
  b.min = s.center - glm::vec3(extent, height, extent);
  b.max = s.center + glm::vec3(extent, height, extent);
  const float aspect = spec.width && spec.height ? float(*spec.width) / float(*spec.height) : 800.0f / 600.0f;
  const Camera framed = frame_bounds(b, spec.fov_y_deg.value_or(45.0f), aspect);
  if (!spec.eye) spec.eye = framed.eye;
  if (!spec.target) spec.target = framed.target;
  if (!spec.near) spec.near = framed.near;
  if (!spec.far) spec.far = framed.far;
  if (!spec.lights) {
    Camera c = framed;
    c.eye = *spec.eye, c.target = *spec.target;
    spec.lights = default_lights(c, b);
  }
}

int run(RenderArgs& a) {
  a.limits.max_file_bytes = static_cast<std::uint64_t>(a.max_file_mb * 1024.0 * 1024.0);
  a.limits.max_memory_bytes = static_cast<std::uint64_t>(a.max_memory_mb * 1024.0 * 1024.0);
  SceneSpec spec;
  if (!a.scene_file.empty()) spec = parse_scene_json(a.scene_file);
  merge_spec(spec, spec_from_flags(a));
  for (const std::string& out : {a.output, a.depth_out, a.coverage_out}) {
    same_file_guard(out, a.model);
    same_file_guard(out, a.scene_file);
    if (spec.model) same_file_guard(out, *spec.model);
  }

  std::optional<AnalyticShape> shape;
  if (!a.shape.empty()) {
    if (spec.model) throw UsageError("--shape renders an analytic surface; give either a model or --shape, not both");
    shape = parse_shape(a.shape);
    frame_for_shape(*shape, spec);
  }

  RenderSettings base;
  base.threads = a.threads;
  base.tile_size = a.tile;
  base.renormalize = !a.no_renormalize;
  if (a.interpolation == "affine") base.perspective_correct = false;
  else if (!a.interpolation.empty() && a.interpolation != "perspective")
    throw UsageError("--interpolation must be 'perspective' or 'affine'");

  ResolvedScene rs = resolve_scene(spec, base, a.limits);
  for (const auto& w : rs.warnings) warn(w);
  if (rs.settings.width > a.limits.max_image_side || rs.settings.height > a.limits.max_image_side)
    throw UsageError("image " + std::to_string(rs.settings.width) + "x" + std::to_string(rs.settings.height) +
                     " is over the limit of " + std::to_string(a.limits.max_image_side) + " per side (raise with --max-size)");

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
                          {"fragments", st.fragments}};
      std::cout << j.dump() << std::endl;
    }
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  write_color(a.output, frame->width, frame->height, frame->color);
  if (!a.depth_out.empty()) write_depth_pfm(a.depth_out, *frame);
  if (!a.coverage_out.empty()) write_coverage_png(a.coverage_out, *frame);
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
  std::string models;
  for (const auto& m : illumination_models()) models += (models.empty() ? "" : " | ") + m.name;
  cmd->add_option("--lighting", args->lighting, "illumination model: " + models + " (default blinn-phong)");
  cmd->add_option("--terms", args->terms, "any of ambient,diffuse,specular (default all)");
  cmd->add_option("--size", args->size, "WxH (default 800x600)");
  cmd->add_option("--eye", args->eye, "camera position X,Y,Z (default: frames the model)");
  cmd->add_option("--target", args->target, "point looked at X,Y,Z");
  cmd->add_option("--up", args->up, "up vector X,Y,Z (default 0,1,0)");
  cmd->add_option("--fov", args->fov, "vertical field of view, degrees (default 45)");
  cmd->add_option("--near", args->near, "near plane distance");
  cmd->add_option("--far", args->far, "far plane distance");
  cmd->add_option("--ia", args->ia, "ambient intensity I_a R,G,B (default 1,1,1)");
  cmd->add_option("--ka", args->ka, "ambient reflectance k_a R,G,B (overrides MTL Ka)");
  cmd->add_option("--kd", args->kd, "diffuse reflectance k_d R,G,B (overrides MTL Kd)");
  cmd->add_option("--ks", args->ks, "specular reflectance k_s R,G,B (overrides MTL Ks)");
  cmd->add_option("--shininess", args->shininess, "specular exponent m (overrides MTL Ns)");
  cmd->add_option("--light", args->lights, "a light (repeatable; default: a key and a fill light)");
  cmd->add_option("--background", args->background, "background color R,G,B (default 0,0,0)");
  cmd->add_option("--threads", args->threads, "worker threads (default: all cores)");
  cmd->add_option("--frames", args->frames, "benchmark: render N more frames after a warm-up, print a JSON line");
  cmd->add_option("--depth", args->depth_out, "also write window depth as a one-channel PFM");
  cmd->add_option("--coverage", args->coverage_out, "also write coverage as a PNG (255 = covered)");
  cmd->add_flag("--cull", args->cull, "cull back faces (default off, as OpenGL)");
  cmd->add_option("--tile-size", args->tile, "tile side in pixels (speed only; the image does not change)");
  cmd->add_option("--interpolation", args->interpolation, "perspective (default) | affine (teaching: screen-space)");
  cmd->add_flag("--no-renormalize", args->no_renormalize, "teaching: Phong without renormalizing the interpolated normal");
  cmd->add_option("--crease-angle", args->crease, "OBJ without normals: split smooth normals where faces meet above this angle (degrees)");
  cmd->add_option("--max-size", args->limits.max_image_side, "limit: image side in pixels (default 16384)");
  cmd->add_option("--max-triangles", args->limits.max_triangles, "limit: triangles after triangulation (default 5e7)");
  cmd->add_option("--max-file-mb", args->max_file_mb, "limit: input file size in MiB (default 1024)");
  cmd->add_option("--max-memory-mb", args->max_memory_mb, "limit: estimated memory in MiB (default 8192)");
  cmd->add_option("--max-line", args->limits.max_line_bytes, "limit: OBJ/MTL line length in bytes (default 1 MiB)");
  cmd->add_option("--max-corners", args->limits.max_polygon_corners, "limit: corners of one face (default 1024)");
  cmd->callback([args, &exit_code]() { exit_code = guarded([&] { return run(*args); }); });
}

}  // namespace shadelab::cli
