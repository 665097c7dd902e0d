// A small program that renders a sphere with the Minnaert model compiled
// into it (minnaert.cpp registers itself): `minnaert_demo OUT.png [k]`.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include <shadelab/generators.h>
#include <shadelab/illumination.h>
#include <shadelab/image_io.h>
#include <shadelab/render.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.png [k]\n", argv[0]);
    return 2;
  }
  try {
    shadelab::Scene scene;
    scene.mesh = shadelab::make_uv_sphere(glm::vec3(0.0f), 1.0f, 64, 32);
    shadelab::Material m;
    m.params.push_back({"k", argc > 2 ? std::strtof(argv[2], nullptr) : 1.8f});
    scene.mesh.materials = {m};
    scene.camera.eye = glm::vec3(0.0f, 0.5f, 3.0f);
    scene.lights = {shadelab::PointLight{glm::vec3(3.0f, 4.0f, 5.0f), glm::vec3(1.0f), glm::vec3(1.0f, 0.0f, 0.0f)}};
    shadelab::RenderSettings settings;
    settings.width = 160, settings.height = 120;
    settings.lighting = "minnaert";
    settings.shading = shadelab::Shading::phong;
    const shadelab::Frame frame = shadelab::render(scene, settings);
    shadelab::write_color(argv[1], frame.width, frame.height, frame.color);
    for (const shadelab::IlluminationInfo& info : shadelab::illumination_models())
      if (info.name == "minnaert") std::printf("rendered %s with %s (%s)\n", argv[1], info.name.c_str(), info.origin.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "minnaert_demo: %s\n", e.what());
    return 1;
  }
  return 0;
}
