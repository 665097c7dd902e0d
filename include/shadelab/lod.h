// Levels of detail of a triangle mesh, simplified with meshoptimizer
// (meshopt_simplify: edge collapses ordered by quadric error). Every level is
// simplified from the original, never from the previous level, so errors do
// not accumulate down a ladder.
#pragma once
#include <cstddef>
#include <vector>

#include "shadelab/mesh.h"

namespace shadelab {

// Where a level's normals come from.
//   carried:    each corner keeps an original vertex's normal: of the
//               original vertices at that position (and material), the one
//               whose normal is closest to the new face's normal, so creases
//               and hard edges of the original survive.
//   recomputed: area-weighted smooth normals of the simplified mesh
//               (compute_smooth_normals), as the loader does for a file
//               without normals and no crease angle.
//   creased:    area-weighted normals of the simplified mesh that do not
//               smooth across edges sharper than `crease_angle_deg`: each
//               corner sums only the faces around its vertex within that
//               angle of its own face (a vertex splits where they differ).
enum class LodNormals { carried, recomputed, creased };

struct LodOptions {
  LodNormals normals = LodNormals::carried;
  // Keep the topological border (open edges, material boundaries) where it
  // is (meshopt_SimplifyLockBorder). When a budget cannot be met that way the
  // border is unlocked, and then the sloppy simplifier is tried.
  bool lock_border = true;
  float crease_angle_deg = 60.0f;  // creased normals only
};

struct LodLevel {
  Mesh mesh;
  std::size_t budget = 0;  // the triangle budget asked for
  bool border_locked = true;  // false: the border had to move to meet the budget
  bool sloppy = false;        // true: only meshopt_simplifySloppy met the budget
  float relative_error = 0;   // meshoptimizer's geometric error, relative to the mesh extent
};

// One level with at most `max_triangles` triangles (when meshoptimizer can
// get there; otherwise the smallest it reached). Vertices are welded by
// position and material first, so seams of split normals do not stop
// collapses. Materials carry over. Throws UsageError for max_triangles < 1 or
// an empty mesh.
LodLevel simplify_mesh(const Mesh& original, std::size_t max_triangles, const LodOptions& options = {});

// Triangle budgets for a ladder of `steps` levels below the original:
// geometric from the original's count down to `min_triangles` (or 1/256 of
// the original, whichever is larger), each strictly smaller than the one
// before. Fewer when the mesh is too small to have that many distinct counts.
std::vector<std::size_t> lod_budgets(std::size_t original_triangles, int steps, std::size_t min_triangles = 32);

// The ladder: the original first, then one simplified level per budget,
// keeping only levels with strictly fewer triangles than the level before
// (and not above their budget). Throws UsageError when the model cannot get
// smaller at all (no level with fewer triangles than the original).
std::vector<LodLevel> lod_ladder(const Mesh& original, int steps, const LodOptions& options = {},
                                 std::size_t min_triangles = 32);

}  // namespace shadelab
