#include "cli/scene_flags.h"

#include <algorithm>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>

#include "cli/cli_common.h"
#include "core/strict_parse.h"
#include "shadelab/error.h"
#include "shadelab/illumination.h"

namespace shadelab::cli {

void add_scene_flags(CLI::App& cmd, SceneFlags& f, const std::string& size_help) {
  std::string models;
  for (const auto& m : illumination_models()) models += (models.empty() ? "" : " | ") + m.name;
  cmd.add_option("--lighting", f.lighting, "illumination model: " + models + " (default blinn-phong)");
  cmd.add_option("--size", f.size, size_help);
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
  cmd.add_option("--param", f.params, kParamFlagHelp);
  cmd.add_option("--light", f.lights, "a light (repeatable; default: a key and a fill light)");
  cmd.add_option("--background", f.background, "background color R,G,B (default 0,0,0)");
  cmd.add_flag("--cull", f.cull, "cull back faces (default off, as OpenGL)");
  cmd.add_flag("--no-textures", f.no_textures,
               "ignore MTL texture maps (map_Kd, map_Ks, map_d): the files are not read, materials use their colors");
}

const char* const kParamFlagHelp =
    "an illumination-model parameter NAME=VALUE on every material (repeatable; see `shadelab models`)";

MaterialParam parse_param_flag(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--param '" + text + "' must be NAME=VALUE, e.g. --param roughness=0.3");
  return {text.substr(0, eq), parse_float_strict(text.substr(eq + 1), "--param " + text.substr(0, eq)), true};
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
    if (!has_illumination_model(f.lighting)) {
      std::vector<std::string> names;
      for (const auto& m : illumination_models()) names.push_back(m.name);
      const std::string hint = closest(f.lighting, names);
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw UsageError("unknown --lighting '" + f.lighting + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                       " (" + list + ")");
    }
    s.lighting = f.lighting;
  }
  if (f.cull) s.cull_back_faces = true;
  if (f.no_textures) s.textures = false;
}

std::vector<Shading> parse_modes(const std::string& text, const std::string& flag) {
  std::vector<Shading> modes;
  std::string cur;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != ',') {
      cur += text[i];
      continue;
    }
    Shading s;
    if (!parse_shading(cur, s) || s == Shading::mask) throw UsageError(flag + ": unknown mode '" + cur + "' (flat, gouraud, phong)");
    modes.push_back(s);
    cur.clear();
  }
  return modes;
}

}  // namespace shadelab::cli
