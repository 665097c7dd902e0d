#include "illumination/lights.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace shadelab {
namespace {

bool is_dark(glm::vec3 c) { return !(c.r > 0.0f || c.g > 0.0f || c.b > 0.0f); }

PreparedLight make_point(glm::vec3 position, glm::vec3 color, glm::vec3 attenuation) {
  PreparedLight p;
  p.kind = PreparedLight::point;
  p.position = position;
  p.color = color;
  p.attenuation = attenuation;
  p.attenuated = attenuation != glm::vec3(1.0f, 0.0f, 0.0f);
  return p;
}

struct Preparer {
  std::vector<PreparedLight>& out;

  void operator()(const DirectionalLight& l) const {
    if (is_dark(l.color) || glm::dot(l.direction, l.direction) == 0.0f) return;
    PreparedLight p;
    p.kind = PreparedLight::directional;
    p.direction = glm::normalize(l.direction);
    p.color = l.color;
    out.push_back(p);
  }
  void operator()(const PointLight& l) const {
    if (is_dark(l.color)) return;
    out.push_back(make_point(l.position, l.color, l.attenuation));
  }
  void operator()(const SpotLight& l) const {
    if (is_dark(l.color) || glm::dot(l.axis, l.axis) == 0.0f) return;
    PreparedLight p = make_point(l.position, l.color, l.attenuation);
    if (l.cutoff_deg < 180.0f) {  // 180 = OpenGL's "not a spot": a plain point light
      p.kind = PreparedLight::spot;
      p.axis = glm::normalize(l.axis);
      p.cos_cutoff = std::cos(glm::radians(l.cutoff_deg));
      p.exponent = l.exponent;
    }
    out.push_back(p);
  }
  void operator()(const AreaLight& l) const {
    if (is_dark(l.color) || l.samples_u < 1 || l.samples_v < 1) return;
    // Sample at the centers of a samples_u x samples_v grid; the light's
    // total intensity is shared equally, so changing the sample count changes
    // the penumbra-free shading only by the sampling error.
    const glm::vec3 share = l.color / static_cast<float>(l.samples_u * l.samples_v);
    for (int j = 0; j < l.samples_v; ++j) {
      for (int i = 0; i < l.samples_u; ++i) {
        const float su = (static_cast<float>(i) + 0.5f) / static_cast<float>(l.samples_u) - 0.5f;
        const float sv = (static_cast<float>(j) + 0.5f) / static_cast<float>(l.samples_v) - 0.5f;
        out.push_back(make_point(l.center + su * l.u + sv * l.v, share, glm::vec3(1.0f, 0.0f, 0.0f)));
      }
    }
  }
};

}  // namespace

void prepare_lights(const std::vector<Light>& lights, std::vector<PreparedLight>& out) {
  out.clear();
  for (const Light& light : lights) std::visit(Preparer{out}, light);
}

}  // namespace shadelab
