// An OpenGL reference renderer for the benchmarks: Mesa's llvmpipe through
// OSMesa (an off-screen compatibility context), drawing the same mesh with
// the same camera, lights and material as shadelab. Gouraud is the fixed
// function (GL 1.x lighting, local viewer, separate specular off); Phong is a
// GLSL per-fragment version of the lecture's equation, evaluated in world
// space as shadelab's kernel does. Depth LESS, cleared to 1; vertex buffer
// objects; glFinish ends each timed frame.
//
// Built only when pkg-config finds `osmesa` (Debian libosmesa6-dev, a
// bench-only dependency): SHADELAB_HAVE_OSMESA is then defined.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "shadelab/image_io.h"
#include "shadelab/render.h"
#include "shadelab/scene.h"

namespace shadelab::bench {

// What the benchmarks print instead of llvmpipe's columns when the harness is
// not built.
inline constexpr const char* kGlReferenceMissing = "llvmpipe: not built (install libosmesa6-dev)";

class GlReference {
 public:
  // An off-screen width x height context. llvmpipe reads its thread count
  // (LP_NUM_THREADS) once, when the first context of the process is made:
  // `threads` sets it then, unless the environment already does. Throws
  // std::runtime_error if no context can be made or the shaders fail.
  GlReference(int width, int height, int threads);
  ~GlReference();
  GlReference(const GlReference&) = delete;
  GlReference& operator=(const GlReference&) = delete;

  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;

  // Uploads the mesh (positions, normals, triangles) and the scene's camera,
  // lights and first material. Only unattenuated point lights and
  // directional lights are supported (else std::runtime_error): the
  // benchmark scenes use nothing else.
  void load(const Scene& scene);

  // Draws one frame in `mode` (gouraud or phong) and waits for it; returns
  // the wall time in ms.
  double render(Shading mode);

  // The last frame, row 0 at the top, alpha = coverage (cleared to 0, drawn
  // fragments write 1), 8-bit values as floats.
  Image image() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Frame (colors quantized as a PNG would be, coverage as alpha) for diffing
// against GlReference::image().
Image frame_image(const Frame& frame);

// The fraction of pixels covered in both images whose largest channel error is
// at most 2/255, and the pixels covered in only one; for the "like with like"
// line of the benchmarks.
struct GlAgreement {
  double within_2 = 0;  // fraction of pixels compared
  std::uint64_t compared = 0, coverage_mismatch = 0;
  double max_abs = 0;
};
GlAgreement compare_with_gl(const Image& shadelab_image, const Image& gl_image);

}  // namespace shadelab::bench
