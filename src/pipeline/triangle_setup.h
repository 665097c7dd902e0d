// Stage 3: per triangle, everything the rasterizer and the resolve stage
// need, computed once: snapped vertices, bounding box, depth plane,
// perspective weights; flat mode's color per triangle (the mode's face
// hook). Binning into tiles is the next stage (binner.h).
//
// Edge functions (Pineda, "A parallel algorithm for polygon rasterization",
// SIGGRAPH 1988), in 24.8 fixed point so that every test is exact:
//   E_k(P) = (X[k2]-X[k1]) (P.y - Y[k1]) - (Y[k2]-Y[k1]) (P.x - X[k1]),
// k1 = k+1, k2 = k+2 (mod 3). E_k is the edge opposite vertex k, positive
// inside, and E_k / (E_0 + E_1 + E_2) is vertex k's screen-space barycentric.
// Vertices are reordered so that the area E_0(v0) is positive.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/vertex_stage.h"

namespace shadelab {

// What the rasterizer reads of a piece: one cache line. (The edge values at
// the box's first center are not stored: the rasterizer recomputes them from
// X, Y in wrapping 32-bit arithmetic, exact for every non-wide piece; this
// keeps the record at 64 bytes, which at 1M triangles saves a third of the
// ~65 MB of records a frame writes and reads.)
struct alignas(64) TriSetup {
  TriSetup() {}  // no zero-fill: setup writes every field (and vectors of records grow without a write pass)
  std::int32_t X[3], Y[3];      // snapped window positions, 24.8 fixed point
  std::uint16_t x0, y0, x1, y1; // pixels whose centers may be covered, clamped to the image (inclusive)
  float z0, dz1, dz2;           // window depth at P = z0 + E_1(P) dz1 + E_2(P) dz2
  float q[3];                   // 1/w at each vertex
  std::uint8_t top_left;        // bit k set: edge k is a top or left edge (owns pixels exactly on it)
  std::uint8_t wide;            // 1: edge values may exceed 32 bits, rasterize with 64-bit integers
  std::uint8_t micro;           // box of <= 2x2 centers: bit i + 2j set if center (x0+i, y0+j) is covered; 0 = general
};
static_assert(sizeof(TriSetup) == 64);

// What the resolve stage reads of a piece (same index as its TriSetup): the
// mesh vertices whose varyings are interpolated, in the piece's order.
struct PieceRef {
  PieceRef() {}  // no zero-fill, as TriSetup
  PieceRef(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t t, std::uint32_t r)
      : v{a, b, c}, tri(t), remap(r) {}
  std::uint32_t v[3];
  std::uint32_t tri;    // the input triangle it came from
  std::uint32_t remap;  // kNoRemap, or index of this piece's ClipRemap in its chunk
};

// Pixels the rasterizer may evaluate past the right end of a piece's box in
// one row (it tests whole groups of lanes); setup proves 32-bit edge values
// exact over the box widened by this much.
inline constexpr int kRasterLanes = 16;

// Input triangles per setup chunk (the unit of parallel setup). Fixed, so the
// chunking, and with it the image, does not depend on the thread count.
inline constexpr std::uint32_t kChunkTriangles = 4096;
inline constexpr std::uint32_t kNoRemap = 0xffffffffu;

// For a clipped piece: row k = barycentrics of piece vertex k with respect to
// the input triangle's vertices v[0..2].
struct ClipRemap {
  glm::vec3 bary[3];
};

// The output of setting up one contiguous range of input triangles (the
// binner then sorts its pieces into tiles). A piece is named across chunks
// by piece_id(chunk, index): at most kChunkTriangles * 7 pieces per chunk (a
// triangle clipped to a 9-gon gives 7).
struct alignas(64) SetupChunk {  // threads fill neighbouring chunks: keep them on separate cache lines
  std::vector<TriSetup> tris;
  std::vector<PieceRef> refs;  // refs[i] belongs to tris[i]
  std::vector<ClipRemap> remaps;
  std::vector<std::uint8_t> back;  // two-sided lighting only: back[i] = 1 if piece i is lit with -n
  std::uint64_t clipped = 0;
};

// Ids stored in the tile's visibility buffer: 0 = nothing, else chunk and
// index of the piece (pieces per chunk < 65536, chunks < 65535).
inline std::uint32_t piece_id(std::uint32_t chunk, std::uint32_t index) { return ((chunk << 16) | index) + 1u; }
inline std::uint32_t piece_chunk(std::uint32_t id) { return (id - 1u) >> 16; }
inline std::uint32_t piece_index(std::uint32_t id) { return (id - 1u) & 0xffffu; }

struct SetupInput {
  const Mesh* mesh;
  const VertexBuffers* vb;
  Viewport viewport;
  bool cull_back_faces;
  const ShadingMode* mode;
  // modes with a face hook (flat): one color per input triangle, written here
  glm::vec3* flat_colors;
  const ShadeEnv* env;
  const std::vector<ShadeMaterial>* materials;
  ShadeFn shade;
  // Write the pieces (records and refs) with streaming stores. The renderer
  // sets it whenever it asks for more than one thread: measured faster at
  // every mesh size with two threads and slower with one (docs/performance.md,
  // "Streaming the pieces on two threads"). The likely reason: a plain store
  // first reads the line it overwrites, often from the other core, which
  // drew the tiles that read it last frame; a streaming store reads nothing.
  // On one thread plain stores keep the pieces in its cache for the binner,
  // which reads them right after, and that wins.
  bool stream_records = false;
  TwoSided two_sided = TwoSided::off;
  bool mirrored = false;  // the model matrix flips handedness (negative determinant)
  // textured flat: the specular part per input triangle (flat_colors holding
  // the ambient and diffuse part), the materials' maps and the split kernel
  glm::vec3* flat_specular = nullptr;
  const MaterialMaps* maps = nullptr;
  ShadeSplitFn shade_split = nullptr;
};

void setup_chunk(const SetupInput& in, std::uint32_t tri_begin, std::uint32_t tri_end, SetupChunk& out);

// The face hook of flat mode (see shading_mode.h): the model once per
// triangle at its centroid with the face normal.
void face_light(const SetupInput& in, ShadeBatch& batch, const std::uint32_t* tris, std::uint32_t material, int n);
// Textured flat: the two parts apart, unclamped (k_a I_a + sum_j I_j k_d f_d
// to flat_colors, sum_j I_j k_s f_s to flat_specular); a material without
// maps gets its usual clamped color and a specular part of 0.
void face_light_textured(const SetupInput& in, ShadeBatch& batch, const std::uint32_t* tris, std::uint32_t material,
                         int n);

// E_k at the center of pixel (x0, y0), fill-rule bias included (E - 1 where
// edge k is not top-left), in wrapping 32-bit arithmetic: exact whenever the
// value fits in int32, i.e. for every piece that is not `wide`.
inline std::uint32_t edge_at_box(const TriSetup& s, int k) {
  const int k1 = k == 2 ? 0 : k + 1;
  const int k2 = k == 0 ? 2 : k - 1;
  const std::uint32_t px = static_cast<std::uint32_t>(s.x0) * kSubpixel + kHalfPixel;
  const std::uint32_t py = static_cast<std::uint32_t>(s.y0) * kSubpixel + kHalfPixel;
  const std::uint32_t dx = static_cast<std::uint32_t>(s.X[k2]) - static_cast<std::uint32_t>(s.X[k1]);
  const std::uint32_t dy = static_cast<std::uint32_t>(s.Y[k2]) - static_cast<std::uint32_t>(s.Y[k1]);
  return dx * (py - static_cast<std::uint32_t>(s.Y[k1])) - dy * (px - static_cast<std::uint32_t>(s.X[k1])) -
         (((s.top_left >> k) & 1u) ? 0u : 1u);
}

// The exact edge function at a fixed-point point (64-bit, never overflows
// for coordinates within the guard band).
inline std::int64_t edge_value(const TriSetup& s, int k, std::int64_t px, std::int64_t py) {
  const int k1 = k == 2 ? 0 : k + 1;
  const int k2 = k == 0 ? 2 : k - 1;
  return static_cast<std::int64_t>(s.X[k2] - s.X[k1]) * (py - s.Y[k1]) -
         static_cast<std::int64_t>(s.Y[k2] - s.Y[k1]) * (px - s.X[k1]);
}

}  // namespace shadelab
