#include "io/mtl_policy.h"

#include <glm/common.hpp>

namespace shadelab {

Material map_mtl(const MtlValues& v, MtlMapping mapping) {
  Material m;
  if (mapping == MtlMapping::raw) {  // the literal mapping: the equation exactly as the file's numbers say
    m.ka = v.ka;
    m.kd = v.kd;
    m.ks = v.ks;
    m.shininess = v.ns;
    return m;
  }
  // Highlights: illum 0 and 1 switch them off (MTL spec); Ns < 1 means no
  // visible highlight (Blender: Ns 0 is roughness 1), where the raw equation
  // would add k_s (h.n)^0 = k_s at every lit point.
  const bool highlight = v.illum >= 2 && !(v.has_ns && v.ns < 1.0f);
  m.ks = highlight ? v.ks : glm::vec3(0.0f);
  m.shininess = v.ns < 1.0f ? 1.0f : v.ns;
  // Kd is the color a surface shows where the key light meets it head on
  // (n.l = 1 under I_j = 1, as in every viewer), so the terms share it
  // instead of adding up past it: the ambient term takes
  // kPolicyAmbientShare of it, and the direct diffuse term the rest of what
  // the highlight leaves (Blender's Principled BSDF: the specular layer
  // takes its share before the diffuse base). A white Kd is then white at
  // its brightest, not blown out. Ka is not read: three.js's MTLLoader
  // ignores it, Blender reads it only as metallic for illum >= 3.
  const glm::vec3 left = glm::vec3(1.0f) - glm::clamp(m.ks, glm::vec3(0.0f), glm::vec3(1.0f));
  m.kd = (1.0f - kPolicyAmbientShare) * v.kd * left;
  // Light from all around (the ambient term) reaches the eye through the
  // highlight's layer too: a uniform surround reflects about k_s of itself
  // off a glossy surface, which is why glossy black paint or glass shows as
  // grey, not black, in viewers that light with an environment (three.js
  // with an environment map, Blender's world light). Ke (emission) is a
  // constant term, and the equation's only constant term is k_a I_a: with
  // the default I_a = 1 the surface shows Ke on top.
  m.ka = kPolicyAmbientShare * (v.kd + m.ks) + v.ke;
  return m;
}

}  // namespace shadelab
