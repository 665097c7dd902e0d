// Renders a small sphere through the installed library and checks that the
// center pixel is covered and lit.
#include <shadelab/generators.h>
#include <shadelab/render.h>

#include <cstdio>

int main() {
  shadelab::Scene scene;
  scene.mesh = shadelab::make_uv_sphere({0, 0, 0}, 1.0f, 32, 16);
  scene.lights = {shadelab::PointLight{{3, 4, 5}, {1, 1, 1}}};
  shadelab::RenderSettings settings;
  settings.width = 64, settings.height = 48;
  settings.shading = shadelab::Shading::gouraud;
  const shadelab::Frame frame = shadelab::render(scene, settings);
  const auto i = frame.index(32, 24);
  std::printf("coverage %d color %g %g %g\n", frame.coverage[i], frame.color[i].r, frame.color[i].g, frame.color[i].b);
  return frame.coverage[i] == 1 && frame.color[i].r > 0.1f ? 0 : 1;
}
