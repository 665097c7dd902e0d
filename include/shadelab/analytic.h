// Analytic ground truth: shapes with a closed-form ray intersection and an
// exact normal, ray cast through every pixel center and shaded with the same
// illumination model, lights, camera and material as the mesh path. A mesh
// from `shadelab gen` with the same parameters approximates the same surface,
// so every mesh render has an exact reference to be compared with.
#pragma once
#include <string>

#include <glm/vec3.hpp>

#include "shadelab/frame.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"

namespace shadelab {

struct AnalyticShape {
  enum class Kind { sphere, plane, torus };
  Kind kind = Kind::sphere;
  glm::vec3 center{0.0f};
  float radius = 1.0f;        // sphere radius; torus major radius R
  float minor_radius = 0.25f; // torus tube radius r
  float size = 2.0f;          // plane: side of the square (XZ plane, facing +Y), as make_plane
};

// "sphere:CX,CY,CZ,R", "plane:CX,CY,CZ,SIZE", "torus:CX,CY,CZ,R,r" (the
// torus lies around the +Y axis, as make_torus). Throws UsageError.
AnalyticShape parse_shape(const std::string& text);
std::string shape_to_string(const AnalyticShape& shape);

// Renders the exact surface into `frame`. The scene's mesh is ignored except
// for its first material (the default material if it has none); model
// transforms do not apply (shapes are given in world space). Mask mode gives
// the exact coverage; every other mode gives the exact per-pixel shading
// (there is nothing to interpolate). Depth is the true window depth of the
// hit point.
void render_analytic(const AnalyticShape& shape, const Scene& scene, const RenderSettings& settings, Frame& frame);

}  // namespace shadelab
