// Stage 5: each visible pixel of a tile, once. Compute the perspective-
// correct barycentrics of the pixel center in its visible piece, interpolate
// the varyings, and produce the color with the shading mode's resolve hook
// (see shading_mode.h):
//   mask    white
//   flat    the triangle's color (lit once at setup)
//   gouraud the interpolated vertex colors
//   phong   the illumination model on the interpolated, renormalized normal
//
// Three passes per tile: (1) the list of visible pixels and, for rows with
// any, the barycentric weights
// (whole rows in lanes, in place of the rasterizer's numerators); (2) only
// the visible pixels: gouraud pixel by pixel (one vector per color), phong
// in batches of kShadeBatch (interpolation and normalization in lanes, then
// the illumination model), into the tile buffer; (3) depth, coverage and
// colors to the frame, row by row, with streaming stores (the background
// where no piece is visible). Per-pixel outputs,
// when asked for, have passes of their own: the normal after (2), the
// primitive in (3); the color passes are the same code either way.
#pragma once
#include <vector>

#include "pipeline/rasterizer.h"
#include "shadelab/frame.h"

namespace shadelab {

struct ResolveInput {
  const Mesh* mesh;
  const VertexBuffers* vb;
  const std::vector<SetupChunk>* chunks;
  const glm::vec3* flat_colors;
  const ShadingMode* mode;
  glm::vec3 background;
  bool perspective_correct;
  bool renormalize;
  const ShadeEnv* env;
  const std::vector<ShadeMaterial>* materials;
  ShadeFn shade;
  const PieceRef* const* chunk_refs;  // chunk_refs[c] = (*chunks)[c].refs.data()
  bool two_sided = false;             // pieces marked in SetupChunk::back are lit with -n
  // textured modes (see shading_mode.h)
  const glm::vec3* flat_specular = nullptr;  // flat: the specular part per input triangle
  const MaterialMaps* maps = nullptr;        // per material (as `materials`)
  ShadeSplitFn shade_split = nullptr;        // phong
  // per-pixel outputs (RenderSettings::outputs): written to the frame only if set
  bool primitive = false;                     // Frame::primitive
  bool normal = false;                        // Frame::normal
  const glm::vec3* world_normals = nullptr;   // Gouraud's normal: each vertex's unit world normal
};

// Per-thread scratch of the resolve stage, reused across tiles and frames;
// one cache line each, so two threads never write the same line.
struct alignas(64) ResolveScratch {
  std::vector<std::uint32_t> tile_index;  // visible pixels: index in the tile
  std::vector<glm::vec3> color;           // the tile's colors, copied to the frame row by row
  std::vector<glm::vec3> normal;          // the tile's normals (ResolveInput::normal only)
};

// A tile no piece was binned to: background, depth 1, coverage 0, written
// straight to the frame (no tile buffers to clear, nothing to rasterize).
// Most tiles of a typical frame are empty; this is the frame-write floor.
void resolve_empty_tile(const ResolveInput& in, int x0, int y0, int w, int h, Frame& frame);

// The resolve hooks of the shading modes (see shading_mode.h).
void resolve_mask(const ResolveTile& tile);
void resolve_flat(const ResolveTile& tile);
void resolve_gouraud(const ResolveTile& tile);
void resolve_gouraud_two_sided(const ResolveTile& tile);
void resolve_phong(const ResolveTile& tile);
void resolve_flat_textured(const ResolveTile& tile);
void resolve_gouraud_textured(const ResolveTile& tile);
void resolve_phong_textured(const ResolveTile& tile);

// Returns the number of visible pixels.
// Turns the tile's barycentric numerators into weights in place.
std::uint64_t resolve_tile(const ResolveInput& in, TileBuffers& tile, Frame& frame, ResolveScratch& scratch);

}  // namespace shadelab
