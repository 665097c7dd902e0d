#include "cli/scene_flags.h"

#include <CLI/CLI.hpp>

#include "cli/cli_common.h"
#include "cli/flag_groups.h"
#include "core/strict_parse.h"
#include "shadelab/error.h"

namespace shadelab::cli {
namespace {

// A word of a small fixed set, through `parse`; "did you mean" otherwise.
template <class T>
T named_value(const std::string& text, const std::string& flag, bool (*parse)(const std::string&, T&),
              const std::vector<std::string>& names) {
  T value{};
  if (parse(text, value)) return value;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string hint = closest(text, names);
  throw UsageError("unknown " + flag + " '" + text + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") + " (" + list +
                   ")");
}

}  // namespace

void add_scene_flags(CLI::App& cmd, SceneFlags& f, const SceneFlagHelp& help) {
  cmd.add_option("--scene", f.scene_file, "scene JSON file (flags override it)");
  cmd.add_option("--shape", f.shape, help.shape + ": sphere:CX,CY,CZ,R | plane:CX,CY,CZ,SIZE | torus:CX,CY,CZ,R,r");
  add_lighting_flag(cmd, f.lighting);
  add_param_flag(cmd, f.params);
  cmd.add_option("--size", f.size, help.size);
  cmd.add_option("--eye", f.eye, "camera position X,Y,Z (default: frames the model)");
  cmd.add_option("--target", f.target, "point looked at X,Y,Z");
  cmd.add_option("--up", f.up, "up vector X,Y,Z (default 0,1,0)");
  cmd.add_option("--fov", f.fov, "vertical field of view, degrees (default 45)");
  cmd.add_option("--near", f.near, "near plane distance");
  cmd.add_option("--far", f.far, "far plane distance");
  cmd.add_option("--ia", f.ia, "ambient intensity I_a R,G,B (default 1,1,1)");
  cmd.add_option("--ka", f.ka, "ambient reflectance k_a R,G,B (overrides MTL Ka)");
  cmd.add_option("--kd", f.kd, "diffuse reflectance k_d R,G,B (overrides MTL Kd)");
  cmd.add_option("--ks", f.ks, "specular reflectance k_s R,G,B (overrides MTL Ks)");
  cmd.add_option("--shininess", f.shininess, "specular exponent m (overrides MTL Ns)");
  cmd.add_option("--light", f.lights, "a light (repeatable; default: a key and a fill light)");
  cmd.add_option("--background", f.background, "background color R,G,B (default 0,0,0)");
  cmd.add_flag("--cull", f.cull, "cull back faces (default off, as OpenGL)");
  cmd.add_option("--terms", f.terms, "any of ambient,diffuse,specular (default all)");
  cmd.add_option("--two-sided", f.two_sided, "auto (default) | on (OpenGL's two-sided lighting: back faces lit with -n) | off");
  cmd.add_option("--mtl", f.mtl, "policy (default: MTL values shown as viewers show them) | raw (Ka, Kd, Ks, Ns literally; docs/scene-format.md)");
  cmd.add_option("--crease-angle", f.crease, "OBJ without normals: split smooth normals where faces meet above this angle (degrees)");
  cmd.add_flag("--no-textures", f.no_textures,
               "ignore MTL texture maps (map_Kd, map_Ks): the files are not read, materials use their colors");
  cmd.add_option("--interpolation", f.interpolation, "perspective (default) | affine (teaching: screen-space)");
  cmd.add_flag("--no-renormalize", f.no_renormalize, "teaching: Phong without renormalizing the interpolated normal");
}

void apply_scene_flags(const SceneFlags& f, SceneSpec& s) {
  if (!f.eye.empty()) s.eye = parse_vec3(f.eye, "--eye");
  if (!f.target.empty()) s.target = parse_vec3(f.target, "--target");
  if (!f.up.empty()) s.up = parse_vec3(f.up, "--up");
  if (!f.fov.empty()) s.fov_y_deg = parse_float_strict(f.fov, "--fov");
  if (!f.near.empty()) s.near = parse_float_strict(f.near, "--near");
  if (!f.far.empty()) s.far = parse_float_strict(f.far, "--far");
  if (!f.lights.empty()) {
    std::vector<Light> lights;
    for (const auto& l : f.lights) lights.push_back(parse_light(l));
    s.lights = lights;
  }
  if (!f.ia.empty()) s.ambient = parse_vec3(f.ia, "--ia");
  if (!f.background.empty()) s.background = parse_vec3(f.background, "--background");
  if (!f.ka.empty()) s.material.has_ka = true, s.material.ka = parse_vec3(f.ka, "--ka");
  if (!f.kd.empty()) s.material.has_kd = true, s.material.kd = parse_vec3(f.kd, "--kd");
  if (!f.ks.empty()) s.material.has_ks = true, s.material.ks = parse_vec3(f.ks, "--ks");
  for (const std::string& p : f.params) set_material_param(s.material.params, parse_param_flag(p));
  if (!f.shininess.empty()) s.material.has_shininess = true, s.material.shininess = parse_float_strict(f.shininess, "--shininess");
  if (!f.size.empty()) {
    const glm::ivec2 wh = parse_size(f.size);
    s.width = wh.x;
    s.height = wh.y;
  }
  if (!f.lighting.empty()) {
    check_lighting(f.lighting);
    s.lighting = f.lighting;
  }
  if (f.cull) s.cull_back_faces = true;
  if (f.no_textures) s.textures = false;
  if (!f.terms.empty()) s.terms = parse_terms(f.terms);
  if (!f.two_sided.empty()) s.two_sided = named_value<TwoSided>(f.two_sided, "--two-sided", parse_two_sided, {"on", "off", "auto"});
  if (!f.mtl.empty()) s.mtl = named_value<MtlMapping>(f.mtl, "--mtl", parse_mtl_mapping, {"policy", "raw"});
  if (!f.crease.empty()) {
    const float deg = parse_float_strict(f.crease, "--crease-angle");
    if (!(deg >= 0.0f && deg <= 180.0f)) throw UsageError("--crease-angle must be in [0, 180] degrees");
    s.crease_angle_deg = deg;
  }
}

void apply_setting_flags(const SceneFlags& f, RenderSettings& s) {
  if (f.no_renormalize) s.renormalize = false;
  if (f.interpolation == "affine") s.perspective_correct = false;
  else if (!f.interpolation.empty() && f.interpolation != "perspective")
    throw UsageError("--interpolation must be 'perspective' or 'affine'");
}

}  // namespace shadelab::cli
