// Two-sided lighting (RenderSettings::two_sided): OpenGL's
// GL_LIGHT_MODEL_TWO_SIDE lights a back-facing triangle with -n, so a sheet
// seen from behind with `on` is the same image as the sheet turned around
// (winding reversed, normals negated) with `off`, in every mode, bit for
// bit; `automatic` also turns around triangles whose normals point against
// their winding; and a closed mesh looks the same in all three.
#include <gtest/gtest.h>

#include <algorithm>

#include "shadelab/generators.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

// A bumpy sheet in the z = 0 plane (normals tilted so Gouraud and Phong
// differ from flat), wound counter-clockwise seen from +Z.
Mesh sheet() {
  Mesh m = make_plane(glm::vec3(0.0f), 2.0f, 6);  // XZ plane facing +Y: turn it to face +Z
  for (auto& p : m.positions) p = glm::vec3(p.x, -p.z, p.y);
  for (std::size_t i = 0; i < m.normals.size(); ++i)
    m.normals[i] = glm::normalize(glm::vec3(0.3f * m.positions[i].x, 0.2f * m.positions[i].y, 1.0f));
  m.materials = {Material{}};
  return m;
}

Mesh turned_around(Mesh m) {
  for (auto& t : m.triangles) std::swap(t.y, t.z);
  for (auto& n : m.normals) n = -n;
  return m;
}

Scene scene_with(Mesh mesh, float eye_z) {
  Scene s;
  s.mesh = std::move(mesh);
  s.camera.eye = glm::vec3(0.4f, 0.3f, eye_z);
  s.camera.target = glm::vec3(0.0f);
  s.camera.near = 0.5f, s.camera.far = 10.0f;
  s.lights = {PointLight{glm::vec3(1.0f, 2.0f, eye_z), glm::vec3(1.0f)},
              DirectionalLight{glm::vec3(-1.0f, 0.5f, eye_z), glm::vec3(0.3f)}};
  return s;
}

void expect_same(const Frame& a, const Frame& b, const char* what) {
  ASSERT_EQ(a.color.size(), b.color.size());
  std::size_t differ = 0, covered = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) {
    differ += a.color[i] != b.color[i] || a.coverage[i] != b.coverage[i];
    covered += a.coverage[i];
  }
  EXPECT_GT(covered, a.color.size() / 10) << what;
  EXPECT_EQ(differ, 0u) << what;
}

RenderSettings settings(Shading mode, TwoSided t) {
  RenderSettings s;
  s.width = 96, s.height = 72, s.shading = mode, s.two_sided = t, s.threads = 1;
  return s;
}

constexpr Shading kModes[] = {Shading::flat, Shading::gouraud, Shading::phong};

}  // namespace

TEST(TwoSided, OnLightsABackFaceLikeTheTurnedAroundFrontFace) {
  for (Shading mode : kModes) {
    const Frame back = render(scene_with(sheet(), -3.0f), settings(mode, TwoSided::on));
    const Frame front = render(scene_with(turned_around(sheet()), -3.0f), settings(mode, TwoSided::off));
    expect_same(back, front, shading_name(mode));
    // ... and off really lights the back face with n: not the same image.
    const Frame one_sided = render(scene_with(sheet(), -3.0f), settings(mode, TwoSided::off));
    EXPECT_NE(one_sided.color, front.color) << shading_name(mode);
  }
}

TEST(TwoSided, AutoTurnsNormalsThatOpposeTheWinding) {
  Mesh inward = sheet();  // front-facing from +Z, but its normals point to -Z
  for (auto& n : inward.normals) n = -n;
  for (Shading mode : kModes) {
    const Frame fixed = render(scene_with(inward, 3.0f), settings(mode, TwoSided::automatic));
    const Frame good = render(scene_with(sheet(), 3.0f), settings(mode, TwoSided::off));
    if (mode != Shading::flat) expect_same(fixed, good, shading_name(mode));  // flat uses the face normal, not n
    // From behind, auto is two-sided lighting of the consistent sheet.
    const Frame behind = render(scene_with(sheet(), -3.0f), settings(mode, TwoSided::automatic));
    const Frame behind_on = render(scene_with(sheet(), -3.0f), settings(mode, TwoSided::on));
    expect_same(behind, behind_on, shading_name(mode));
  }
}

TEST(TwoSided, ClosedMeshesLookTheSameInEveryMode) {
  Mesh sphere = make_uv_sphere(glm::vec3(0.0f), 1.0f, 24, 12);
  sphere.materials = {Material{}};
  for (Shading mode : kModes) {
    const Frame off = render(scene_with(sphere, 3.0f), settings(mode, TwoSided::off));
    for (TwoSided t : {TwoSided::on, TwoSided::automatic})
      expect_same(render(scene_with(sphere, 3.0f), settings(mode, t)), off, two_sided_name(t));
  }
}
