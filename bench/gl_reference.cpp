// The OSMesa/llvmpipe reference renderer of the benchmarks (gl_reference.h).
#define GL_GLEXT_PROTOTYPES 1
#include "gl_reference.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "shadelab/diff.h"

namespace shadelab::bench {

namespace {

constexpr int kMaxLights = 4;

// The lecture's equation per fragment, in world space, as shadelab's Phong
// mode evaluates it (blinn-phong, a local viewer):
//   I = k_a I_a + sum_j I_j (k_d max(n.l_j,0) + k_s max(n.h_j,0)^m [n.l_j > 0]), h_j = normalize(l_j + e)
const char* kVertexShader = R"(#version 120
varying vec3 p_world;
varying vec3 n_world;
void main() {
  p_world = gl_Vertex.xyz;  // the model matrix is the identity
  n_world = gl_Normal;
  gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";

const char* kFragmentShader = R"(#version 120
uniform vec3 eye;          // world-space eye position
uniform vec3 ambient;      // k_a I_a
uniform vec3 kd, ks;       // k_d, k_s
uniform float m;           // shininess
uniform int light_count;
uniform vec4 light_pos[4]; // w = 1: point light position; w = 0: direction toward the light
uniform vec3 light_color[4];
varying vec3 p_world;
varying vec3 n_world;
void main() {
  vec3 n = normalize(n_world);
  vec3 e = normalize(eye - p_world);
  vec3 c = ambient;
  for (int j = 0; j < 4; ++j) {
    if (j >= light_count) break;
    vec3 l = light_pos[j].w == 0.0 ? normalize(light_pos[j].xyz) : normalize(light_pos[j].xyz - p_world);
    float n_dot_l = dot(n, l);
    vec3 h = normalize(l + e);
    float s = n_dot_l > 0.0 ? pow(max(dot(h, n), 0.0), m) : 0.0;
    c += light_color[j] * (kd * max(n_dot_l, 0.0) + ks * s);
  }
  gl_FragColor = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = "";
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("llvmpipe harness: shader compile failed: ") + log);
  }
  return s;
}

}  // namespace

struct GlReference::Impl {
  int width = 0, height = 0;
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> pixels;  // RGBA, bottom row first (OSMesa's default)
  GLuint program = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  Scene scene;  // camera, lights, material (the mesh lives in the buffers)
};

GlReference::GlReference(int width, int height, int threads) : impl_(std::make_unique<Impl>()) {
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  Impl& g = *impl_;
  g.width = width, g.height = height;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
  g.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!g.ctx) throw std::runtime_error("llvmpipe harness: OSMesaCreateContextAttribs failed");
  g.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (!OSMesaMakeCurrent(g.ctx, g.pixels.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("llvmpipe harness: OSMesaMakeCurrent failed");
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  g.program = glCreateProgram();
  glAttachShader(g.program, vs);
  glAttachShader(g.program, fs);
  glLinkProgram(g.program);
  GLint ok = 0;
  glGetProgramiv(g.program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("llvmpipe harness: shader link failed");
  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearDepth(1.0);
  glClearColor(0, 0, 0, 0);  // alpha 0 = not covered
  glShadeModel(GL_SMOOTH);
  glDisable(GL_CULL_FACE);  // shadelab's default: no culling
  glDisable(GL_DITHER);
}

GlReference::~GlReference() {
  if (!impl_ || !impl_->ctx) return;
  if (impl_->vbo) glDeleteBuffers(1, &impl_->vbo);
  if (impl_->ibo) glDeleteBuffers(1, &impl_->ibo);
  if (impl_->program) glDeleteProgram(impl_->program);
  OSMesaDestroyContext(impl_->ctx);
}

std::string GlReference::renderer() const {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", GL " + (v ? v : "?");
}

void GlReference::load(const Scene& scene) {
  Impl& g = *impl_;
  const Mesh& mesh = scene.mesh;
  if (mesh.normals.size() != mesh.positions.size())
    throw std::runtime_error("llvmpipe harness: the mesh needs one normal per position");
  g.scene.camera = scene.camera;
  g.scene.lights = scene.lights;
  g.scene.ambient = scene.ambient;
  g.scene.mesh.materials = mesh.materials.empty() ? std::vector<Material>{Material{}} : mesh.materials;
  if (static_cast<int>(scene.lights.size()) > kMaxLights) throw std::runtime_error("llvmpipe harness: too many lights");
  for (const Light& l : scene.lights) {
    if (!std::holds_alternative<PointLight>(l) && !std::holds_alternative<DirectionalLight>(l))
      throw std::runtime_error("llvmpipe harness: only point and directional lights are supported");
    if (const auto* p = std::get_if<PointLight>(&l); p && p->attenuation != glm::vec3(1, 0, 0))
      throw std::runtime_error("llvmpipe harness: attenuated point lights not supported");
  }
  // Interleaved position + normal, 24 bytes a vertex.
  std::vector<float> vertices;
  vertices.reserve(mesh.positions.size() * 6);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 p = mesh.positions[i], n = mesh.normals[i];
    vertices.insert(vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
  }
  if (!g.vbo) glGenBuffers(1, &g.vbo);
  if (!g.ibo) glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(glm::uvec3)),
               mesh.triangles.data(), GL_STATIC_DRAW);
  g.index_count = static_cast<GLsizei>(mesh.triangles.size() * 3);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 24, nullptr);
  glNormalPointer(GL_FLOAT, 24, reinterpret_cast<const void*>(12));

  const float aspect = static_cast<float>(g.width) / static_cast<float>(g.height);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(glm::value_ptr(scene.camera.projection(aspect)));
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(glm::value_ptr(scene.camera.view()));  // lights below are given in world space

  // Fixed-function lighting (Gouraud): the same equation per vertex.
  const Material& mat = g.scene.mesh.materials[0];
  const glm::vec4 ka(mat.ka, 1), kd(mat.kd, 1), ks(mat.ks, 1), ia(scene.ambient, 1), zero(0, 0, 0, 1);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(ia));  // I_a
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, glm::value_ptr(ka));
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, glm::value_ptr(kd));
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, glm::value_ptr(ks));
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, glm::value_ptr(zero));
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, mat.shininess);
  std::vector<glm::vec4> pos;
  std::vector<glm::vec3> color;
  for (std::size_t j = 0; j < scene.lights.size(); ++j) {
    glm::vec4 p;
    glm::vec3 c;
    if (const auto* pl = std::get_if<PointLight>(&scene.lights[j])) p = glm::vec4(pl->position, 1), c = pl->color;
    else {
      const auto& dl = std::get<DirectionalLight>(scene.lights[j]);
      p = glm::vec4(dl.direction, 0), c = dl.color;
    }
    pos.push_back(p), color.push_back(c);
    const GLenum id = GL_LIGHT0 + static_cast<GLenum>(j);
    const glm::vec4 c4(c, 1);
    glEnable(id);
    glLightfv(id, GL_POSITION, glm::value_ptr(p));  // transformed by the view matrix, as GL does
    glLightfv(id, GL_AMBIENT, glm::value_ptr(zero));
    glLightfv(id, GL_DIFFUSE, glm::value_ptr(c4));
    glLightfv(id, GL_SPECULAR, glm::value_ptr(c4));
    glLightf(id, GL_CONSTANT_ATTENUATION, 1.0f);
    glLightf(id, GL_LINEAR_ATTENUATION, 0.0f);
    glLightf(id, GL_QUADRATIC_ATTENUATION, 0.0f);
  }
  for (std::size_t j = scene.lights.size(); j < 8; ++j) glDisable(GL_LIGHT0 + static_cast<GLenum>(j));

  glUseProgram(g.program);
  const auto loc = [&](const char* name) { return glGetUniformLocation(g.program, name); };
  glUniform3fv(loc("eye"), 1, glm::value_ptr(scene.camera.eye));
  const glm::vec3 ambient = mat.ka * scene.ambient;  // k_a I_a
  glUniform3fv(loc("ambient"), 1, glm::value_ptr(ambient));
  glUniform3fv(loc("kd"), 1, glm::value_ptr(mat.kd));
  glUniform3fv(loc("ks"), 1, glm::value_ptr(mat.ks));
  glUniform1f(loc("m"), mat.shininess);
  glUniform1i(loc("light_count"), static_cast<GLint>(pos.size()));
  if (!pos.empty()) {
    glUniform4fv(loc("light_pos"), static_cast<GLsizei>(pos.size()), glm::value_ptr(pos[0]));
    glUniform3fv(loc("light_color"), static_cast<GLsizei>(color.size()), glm::value_ptr(color[0]));
  }
  glUseProgram(0);
}

double GlReference::render(Shading mode) {
  Impl& g = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  if (mode == Shading::phong) {
    glDisable(GL_LIGHTING);
    glUseProgram(g.program);
  } else {
    glUseProgram(0);
    glEnable(GL_LIGHTING);
  }
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
  glFinish();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Image GlReference::image() const {
  const Impl& g = *impl_;
  Image im;
  im.width = g.width, im.height = g.height;
  im.rgb.resize(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  im.has_alpha = true;
  im.alpha_mask.resize(im.rgb.size());
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const unsigned char* p = &g.pixels[(static_cast<std::size_t>(g.height - 1 - y) * g.width + x) * 4];
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      im.rgb[i] = glm::vec3(p[0], p[1], p[2]) / 255.0f;
      im.alpha_mask[i] = p[3] > 0 ? 1 : 0;
    }
  return im;
}

Image frame_image(const Frame& frame) {
  Image im;
  im.width = frame.width, im.height = frame.height;
  im.rgb.resize(frame.color.size());
  im.has_alpha = true;
  im.alpha_mask = frame.coverage;
  for (std::size_t i = 0; i < frame.color.size(); ++i)
    im.rgb[i] = glm::vec3(to_byte(frame.color[i].r), to_byte(frame.color[i].g), to_byte(frame.color[i].b)) / 255.0f;
  return im;
}

GlAgreement compare_with_gl(const Image& shadelab_image, const Image& gl_image) {
  const DiffResult d = diff_images(shadelab_image, gl_image, coverage_of(shadelab_image), coverage_of(gl_image),
                                   2.0 / 255.0 + 1e-6);
  GlAgreement a;
  a.compared = d.compared_pixels;
  a.coverage_mismatch = d.coverage_mismatch;
  a.within_2 = d.compared_pixels ? 1.0 - d.over_threshold_fraction : 0.0;
  a.max_abs = d.max_abs;
  return a;
}

}  // namespace shadelab::bench
