// Scene descriptions: what a scene JSON file (or the CLI flags) says. Every
// field is optional; `resolve_scene` fills the gaps with defaults (built-in
// model, camera framing the model's bounds, a default light rig).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "shadelab/analytic.h"
#include "shadelab/light.h"
#include "shadelab/limits.h"
#include "shadelab/material.h"
#include "shadelab/obj_loader.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"

namespace shadelab {

struct SceneSpec {
  std::optional<std::string> model;  // OBJ path (relative paths: relative to the scene file)
  std::optional<float> crease_angle_deg;  // split computed normals above this angle (OBJ without normals)
  std::optional<MtlMapping> mtl;          // how MTL values map to k_a, k_d, k_s, m (default: policy)
  std::optional<bool> textures;           // MTL texture maps loaded and applied (default: true)
  // camera
  std::optional<glm::vec3> eye, target, up;
  std::optional<float> fov_y_deg, near, far;
  // lighting
  std::optional<std::vector<Light>> lights;
  std::optional<glm::vec3> ambient;     // I_a
  std::optional<glm::vec3> background;
  MaterialOverride material;            // k_a, k_d, k_s, m over the MTL
  std::optional<glm::mat4> model_transform;
  // image and shading
  std::optional<int> width, height;
  std::optional<Shading> shading;
  std::optional<std::string> lighting;
  std::optional<Terms> terms;
  std::optional<bool> cull_back_faces;
  std::optional<TwoSided> two_sided;    // default: automatic
};

// Parses a scene file. Unknown keys are errors with a suggestion; numbers are
// checked for range. Throws InputError.
SceneSpec parse_scene_json(const std::string& path);
SceneSpec parse_scene_json_text(const std::string& text, const std::string& path_for_messages);

// `over` wins wherever it says something.
void merge_spec(SceneSpec& base, const SceneSpec& over);

// "policy" | "raw"; false for anything else.
bool parse_mtl_mapping(const std::string& name, MtlMapping& out);

// Parsers for the CLI's compact forms; they throw UsageError with the reason.
glm::vec3 parse_vec3(const std::string& text, const std::string& what);  // "X,Y,Z"
Light parse_light(const std::string& text);  // point:..., dir:..., spot:..., area:...
Terms parse_terms(const std::string& text);  // "ambient,diffuse,specular" (any subset)
glm::ivec2 parse_size(const std::string& text);  // "WxH"

// The built-in default scene's model (a UV sphere) and light rig.
Mesh default_model();
std::vector<Light> default_lights(const Camera& camera, const Bounds& bounds);
// A camera that frames `bounds` with the given field of view and aspect ratio.
Camera frame_bounds(const Bounds& bounds, float fov_y_deg, float aspect);
// The default view of a model: looking along -kFramingView (from the front
// right, above), with the target and distance chosen so the projected
// vertices fill kFramingFill of the frame's width or height, centered.
inline constexpr float kFramingFill = 0.9f;
inline const glm::vec3 kFramingView{0.6f, 0.45f, 1.0f};
Camera frame_mesh(const Mesh& mesh, const glm::mat4& model, float fov_y_deg, float aspect);

// An analytic shape has no mesh to frame: give the camera, its clipping
// planes and the default lights the shape's bounds instead, wherever `spec`
// (flags, scene file) says nothing.
void frame_spec_for_shape(const AnalyticShape& shape, SceneSpec& spec);

struct ResolvedScene {
  Scene scene;
  RenderSettings settings;
  std::vector<std::string> warnings;
};
// Loads the model (or builds the default one) and fills every default.
ResolvedScene resolve_scene(const SceneSpec& spec, const RenderSettings& base_settings, const Limits& limits);
// The same with `mesh` as the model, in place of spec.model (which is not
// loaded; spec.crease_angle_deg does not apply): framed, lit and checked
// exactly as a loaded model. For callers that hold a mesh in memory (the
// Python module's render(mesh=...)).
ResolvedScene resolve_scene(const SceneSpec& spec, const RenderSettings& base_settings, const Limits& limits,
                            Mesh mesh);

}  // namespace shadelab
