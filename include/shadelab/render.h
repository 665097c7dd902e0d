// The renderer: Scene + RenderSettings -> Frame.
//
// Pipeline (one file per stage under src/pipeline/):
//   vertex_stage   transform every vertex (and light it, in Gouraud mode)
//   clipper        clip triangles against the near/far planes and a guard band, in homogeneous space
//   triangle_setup snap to 24.8 fixed point, edge functions, depth plane, bin into screen tiles
//   rasterizer     per tile: top-left fill rule, z-buffer (LESS), keep the front-most triangle per pixel
//   resolve        per tile: interpolate (perspective-correct) and shade each visible pixel once
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "shadelab/frame.h"
#include "shadelab/scene.h"

namespace shadelab {

// Where the illumination model is evaluated.
enum class Shading {
  mask,     // no lighting: covered pixels white, background black (the lecture's first image)
  flat,     // once per triangle, at its centroid, with the true face normal
  gouraud,  // once per vertex, clamped, then colors interpolated (OpenGL 1.x fixed function)
  phong,    // once per pixel, with the interpolated and renormalized normal
};

// Which terms of the equation are summed (the lecture's build-up figures).
struct Terms {
  bool ambient = true;   // k_a I_a
  bool diffuse = true;   // sum_j I_j k_d max(n.l_j, 0)
  bool specular = true;  // sum_j I_j k_s max(n.h_j, 0)^m
};

// Two-sided lighting. `on` is OpenGL's GL_LIGHT_MODEL_TWO_SIDE: a triangle
// seen from its back (clockwise on screen) is lit with -n, in Gouraud from a
// second color per vertex computed with -n. `automatic` is `on` after
// orienting each triangle's normals to its winding: a triangle whose vertex
// normals point against it (normals written inward, as in some exports) is
// lit on the side its winding says is outside. For a closed mesh whose
// normals agree with its winding, all three give the same image.
enum class TwoSided { off, on, automatic };

// RenderSettings::threads above this is refused (OpenMP runtimes keep per-
// thread data on the stack; ~1e5 threads overflow it).
inline constexpr int kMaxThreads = 1024;

// RenderSettings::max_fragments by default (--max-fragments).
inline constexpr std::uint64_t kDefaultMaxFragments = 50'000'000'000ull;

struct RenderSettings {
  int width = 800;
  int height = 600;
  Shading shading = Shading::phong;
  std::string lighting = "blinn-phong";  // an illumination model name, see illumination.h
  Terms terms;
  bool cull_back_faces = false;  // off by default, as in OpenGL
  TwoSided two_sided = TwoSided::off;  // off by default, as in OpenGL (scene files and the CLI default to automatic)
  int threads = 0;               // 0 = all hardware threads, at most kMaxThreads
  int tile_size = 128;           // pixels per tile side; changes speed, never the image (docs/performance.md: why 128)
  // Work budget: covered pixel centers depth-tested in one frame (after the
  // hierarchical depth test rejected what it could). Over it, render() throws
  // LimitError. The default passes 100,000 coincident screen-sized triangles
  // and stops inputs a few orders of magnitude beyond (docs/robustness.md).
  std::uint64_t max_fragments = kDefaultMaxFragments;
  // Skip blocks of pixels a large triangle provably cannot win (a per-tile
  // hierarchical depth test). Changes speed, never the image; off only to
  // check exactly that.
  bool hierarchical_depth = true;
  // Materials' texture maps are applied where the mesh has texture
  // coordinates; false (--no-textures) renders every material untextured.
  bool textures = true;
  // Per-pixel outputs besides color, depth and coverage (Frame::primitive,
  // Frame::normal). Off: the vectors stay empty and cost nothing; on or off,
  // the colors are the same bits.
  struct Outputs {
    bool primitive = false;
    bool normal = false;
  } outputs;

  // Teaching switches: both default to the correct behaviour.
  bool perspective_correct = true;  // false = affine (screen-space) interpolation
  bool renormalize = true;          // false = Phong without renormalizing the interpolated normal
};

// Where the time of the last frame went, and how much work it did.
struct RenderStats {
  double ms_total = 0, ms_vertex = 0, ms_setup = 0, ms_raster = 0, ms_shade = 0;
  std::uint64_t triangles_in = 0;      // triangles in the mesh
  std::uint64_t triangles_setup = 0;   // after culling and clipping (clipped pieces counted)
  std::uint64_t triangles_clipped = 0; // input triangles that needed the clipper
  std::uint64_t fragments = 0;         // pixels that passed the depth test (overdraw included)
  std::uint64_t fragments_tested = 0;  // covered pixel centers depth-tested (what max_fragments limits)
  std::uint64_t pixels_shaded = 0;     // visible pixels resolved (each once)
  int threads = 1;
};

class Renderer {
 public:
  explicit Renderer(RenderSettings settings = {});
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // Renders into an internal frame that is reused by the next call, so
  // repeated frames allocate nothing. Throws std::invalid_argument for bad
  // settings (unknown lighting model, size out of range).
  const Frame& render(const Scene& scene);
  const RenderStats& stats() const;
  const RenderSettings& settings() const;
  void set_settings(const RenderSettings& settings);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot convenience.
Frame render(const Scene& scene, const RenderSettings& settings);

const char* shading_name(Shading s);   // "mask", "flat", "gouraud", "phong" (as the flags spell them)
const char* shading_title(Shading s);  // "mask", "flat", "Gouraud", "Phong" (for captions and charts)
bool parse_shading(const std::string& name, Shading& out);
const char* two_sided_name(TwoSided t);  // "off", "on", "auto"
bool parse_two_sided(const std::string& name, TwoSided& out);

}  // namespace shadelab
