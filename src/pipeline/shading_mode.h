// The shading modes as a table: for each mode, the varyings the vertex stage
// writes (floats per vertex and where each attribute sits) and its three
// hooks, one per stage that differs between modes:
//   vertex   per block of vertices: write the varyings (Gouraud lights here)
//   face     per batch of triangles: a color per triangle (flat lights here)
//   resolve  per tile: the colors of its visible pixels
// A stage reads its mode's entry instead of switching on Shading. Hooks are
// called once per block, batch or tile, never per pixel; each one picks its
// instruction-set variant inside, as the kernels do.
//
//   mode               varyings (floats a vertex)                              vertex hook        face hook   resolve hook
//   mask               none                                                    -                  -           white
//   flat               world position (3)                                      positions          centroid    triangle color
//   gouraud            lit clamped color (3), 0                                light (n)          -           interpolated color
//   gouraud two-sided  color lit with n (3), 0, color lit with -n (3), 0       light (n and -n)   -           the piece's side's color
//   phong              world position (3), normal (3), 0, 0                    position, normal   -           model per pixel
//
// Textured variants (a mesh with UVs and a material with map_Kd or map_Ks):
// color = T_kd (k_a I_a + sum_j I_j k_d f_d) + T_ks sum_j I_j k_s f_s
// (OpenGL's separate specular color), clamped at the end; T is sampled per
// pixel at the perspective-correct UV, with the LOD from its analytic
// screen-space derivatives.
//   mode               varyings (floats a vertex)                              vertex hook        face hook   resolve hook
//   flat               world position (3), uv (2)                              positions, uv      two parts   T, the triangle's parts
//   gouraud            diffuse part (3), specular part (3), uv (2);            two parts, each    -           T, interpolated parts
//                      two-sided: then the same 8 lit with -n                  clamped
//   phong              world position (3), normal (3), uv (2)                  positions, normals -           T, the two parts per pixel
//                                                                              and uv
// A material without maps in a textured frame gets exactly its untextured
// color (combined part, specular part 0, T = 1, or Phong's untextured batch).
#pragma once
#include <cstddef>
#include <cstdint>

#include "shadelab/render.h"

namespace shadelab {

struct Texture;
struct VertexStageInput;
struct SetupInput;
struct ShadeBatch;
struct ResolveTile;

// Floats per vertex of the untextured modes (see the table above).
inline constexpr std::size_t kFlatVaryings = 3, kGouraudVaryings = 4, kPhongVaryings = 8;
inline constexpr std::size_t kGouraudTwoSidedVaryings = 2 * kGouraudVaryings;
// ... and of the textured ones.
inline constexpr std::size_t kFlatTexturedVaryings = 5, kGouraudTexturedVaryings = 8, kPhongTexturedVaryings = 8;

// A material's texture maps for one frame, resolved from Material's shared
// pointers once per frame (null = none: T = 1).
struct MaterialMaps {
  const Texture* kd = nullptr;  // scales k_a I_a + sum_j I_j k_d f_d
  const Texture* ks = nullptr;  // scales sum_j I_j k_s f_s
  bool any() const { return kd != nullptr || ks != nullptr; }
};

// Floats per vertex in VertexBuffers::varyings and the offset of each
// attribute in a vertex's floats (-1: not present).
struct VaryingLayout {
  int stride = 0;
  int position = -1;    // world position (3)
  int normal = -1;      // unit world normal (3)
  int color = -1;       // lit, clamped color (3)
  int back_color = -1;  // two-sided: the color lit with -n (3)
  int specular = -1;    // textured Gouraud: the specular part (3), color holding the diffuse part
  int uv = -1;          // texture coordinates (2)
};

// Writes the varyings of vertices [first, first + n): `world` holds their
// world positions and (if the mode asks for normals) unit normals; `var`
// points at vertex `first`'s floats.
using VertexHook = void (*)(const VertexStageInput& in, std::size_t first, int n, ShadeBatch& world, float* var);
// Lights a batch of n triangles of one material: `batch` holds their
// centroids and face normals; writes the colors of triangles tris[0..n).
using FaceHook = void (*)(const SetupInput& in, ShadeBatch& batch, const std::uint32_t* tris, std::uint32_t material,
                          int n);
// The colors of a tile's visible pixels.
using ResolveHook = void (*)(const ResolveTile& tile);

struct ShadingMode {
  Shading shading;
  bool two_sided;      // this entry lights back-facing pieces with -n
  bool textured;       // T per pixel (see above)
  VaryingLayout varyings;
  bool world;          // the vertex stage computes world positions
  bool normals;        // ... and unit world normals
  bool interpolates;   // resolve needs the pixels' barycentric weights
  VertexHook vertex;   // null: nothing per vertex beyond the window position
  FaceHook face;       // null: nothing per triangle
  ResolveHook resolve;
};

// The entry for a mode (two-sided lighting changes only Gouraud's entry;
// flat and Phong flip their normals per piece within the same entry).
// Mask has no textured variant.
const ShadingMode& shading_mode(Shading shading, bool two_sided = false, bool textured = false);

}  // namespace shadelab
