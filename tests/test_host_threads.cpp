// An embedding program's OpenMP setting is its own: the renderer and the ray
// caster name their thread counts on their parallel regions instead of
// calling omp_set_num_threads, and still use the count they are given.
#include <gtest/gtest.h>
#include <omp.h>

#include "shadelab/analytic.h"
#include "shadelab/generators.h"
#include "shadelab/render.h"

using namespace shadelab;

namespace {

Scene sphere_scene() {
  Scene s;
  s.mesh = make_uv_sphere(glm::vec3(0.0f), 1.0f, 32, 16);
  s.camera.eye = glm::vec3(0, 0, 3);
  s.camera.near = 0.1f;
  s.camera.far = 10.0f;
  s.lights = {PointLight{glm::vec3(3, 4, 5), glm::vec3(1), glm::vec3(1, 0, 0)}};
  return s;
}

}  // namespace

TEST(HostThreads, RenderingLeavesTheHostOpenMpSettingAlone) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  RenderSettings rs;
  rs.width = 64, rs.height = 48, rs.threads = 2;
  Renderer r(rs);
  r.render(sphere_scene());
  EXPECT_EQ(r.stats().threads, 2);
  EXPECT_EQ(omp_get_max_threads(), 1) << "render() changed the calling thread's OpenMP setting";
  Frame f;
  AnalyticShape shape;
  render_analytic(shape, sphere_scene(), rs, f);
  EXPECT_EQ(omp_get_max_threads(), 1) << "render_analytic() changed the calling thread's OpenMP setting";
  omp_set_num_threads(before);
}

// The host asks for 1 thread, the renders for 1 and 2: the same images, and
// a bad count is refused by the ray caster as by the rasterizer.
TEST(HostThreads, TheRenderersCountWinsOverTheHostsAndImagesDoNotDepend) {
  omp_set_num_threads(1);
  RenderSettings one, two;
  one.width = two.width = 96, one.height = two.height = 72;
  one.threads = 1, two.threads = 2;
  const Scene scene = sphere_scene();
  const Frame a = render(scene, one), b = render(scene, two);
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.depth, b.depth);
  Frame ea, eb;
  render_analytic(AnalyticShape{}, scene, one, ea);
  render_analytic(AnalyticShape{}, scene, two, eb);
  EXPECT_EQ(ea.color, eb.color);
  RenderSettings bad = one;
  bad.threads = -1;
  EXPECT_THROW(render_analytic(AnalyticShape{}, scene, bad, ea), std::invalid_argument);
  omp_set_num_threads(omp_get_num_procs());
}
