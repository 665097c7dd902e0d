#include "shadelab/lod.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <meshoptimizer.h>

#include "shadelab/error.h"

namespace shadelab {
namespace {

// The key vertices are welded by: the same position and the same material
// are one vertex for the simplifier, whatever their normals say.
struct WeldKey {
  glm::vec3 position;
  std::uint32_t material;
};
static_assert(sizeof(WeldKey) == 16, "WeldKey is hashed bytewise by meshoptimizer");

struct Welded {
  std::vector<glm::vec3> positions;      // one per welded vertex
  std::vector<std::uint32_t> indices;    // 3 per triangle, into positions; degenerate ones dropped
  std::vector<std::uint32_t> first, members;  // original vertices of welded vertex w: members[first[w] .. first[w+1])
};

Welded weld(const Mesh& m) {
  const std::size_t n = m.positions.size();
  std::vector<WeldKey> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::memset(&keys[i], 0, sizeof(WeldKey));
    keys[i].position = m.positions[i];
    keys[i].material = m.vertex_material.empty() ? 0u : m.vertex_material[i];
  }
  std::vector<std::uint32_t> remap(n);
  const std::size_t unique = meshopt_generateVertexRemap(remap.data(), nullptr, n, keys.data(), n, sizeof(WeldKey));
  Welded w;
  w.positions.resize(unique);
  for (std::size_t i = 0; i < n; ++i) w.positions[remap[i]] = m.positions[i];
  w.first.assign(unique + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++w.first[remap[i] + 1];
  for (std::size_t v = 0; v < unique; ++v) w.first[v + 1] += w.first[v];
  w.members.resize(n);
  std::vector<std::uint32_t> fill(w.first.begin(), w.first.end() - 1);
  for (std::size_t i = 0; i < n; ++i) w.members[fill[remap[i]]++] = static_cast<std::uint32_t>(i);
  w.indices.reserve(m.triangles.size() * 3);
  for (const glm::uvec3& t : m.triangles) {
    const std::uint32_t a = remap[t.x], b = remap[t.y], c = remap[t.z];
    if (a == b || b == c || a == c) continue;  // collapsed by welding: nothing to draw
    w.indices.insert(w.indices.end(), {a, b, c});
  }
  return w;
}

std::size_t simplify(const Welded& w, std::size_t target_triangles, unsigned options, bool sloppy,
                     std::vector<std::uint32_t>& out, float& error) {
  out.resize(w.indices.size());
  // target_error 1 = the whole extent: the triangle budget, not an error
  // bound, decides where the collapses stop.
  const float kAnyError = 1.0f;
  const float* pos = &w.positions[0].x;
  const std::size_t n = sloppy ? meshopt_simplifySloppy(out.data(), w.indices.data(), w.indices.size(), pos, w.positions.size(),
                                                       sizeof(glm::vec3), target_triangles * 3, kAnyError, &error)
                               : meshopt_simplify(out.data(), w.indices.data(), w.indices.size(), pos, w.positions.size(),
                                                  sizeof(glm::vec3), target_triangles * 3, kAnyError, options, &error);
  out.resize(n);
  return n / 3;
}

// Splits `m`'s shared vertices where the faces around them meet at more than
// crease_deg: each corner's normal is the area-weighted sum of the faces
// around its vertex that lie within crease_deg of the corner's own face.
void crease_normals(Mesh& m, float crease_deg) {
  const std::size_t nv = m.positions.size(), nt = m.triangles.size();
  std::vector<glm::dvec3> area(nt);   // un-normalized: length = 2 x area
  std::vector<glm::dvec3> unit(nt, glm::dvec3(0.0));
  std::vector<std::uint32_t> first(nv + 1, 0), faces(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const glm::uvec3 f = m.triangles[t];
    area[t] = glm::cross(glm::dvec3(m.positions[f.y]) - glm::dvec3(m.positions[f.x]),
                         glm::dvec3(m.positions[f.z]) - glm::dvec3(m.positions[f.x]));
    const double len = glm::length(area[t]);
    if (len > 0 && std::isfinite(len)) unit[t] = area[t] / len;
    for (int k = 0; k < 3; ++k) ++first[f[k] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) faces[fill[m.triangles[t][k]]++] = static_cast<std::uint32_t>(t);

  const double cos_limit = std::cos(double(crease_deg) * 3.14159265358979323846 / 180.0);
  Mesh out;
  out.materials = m.materials;
  const bool has_materials = !m.vertex_material.empty();
  // copies[v]: the output vertices made from v so far (one per distinct normal).
  std::vector<std::uint32_t> copy_first(nv, 0xffffffffu), copy_next;
  out.triangles.resize(nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = m.triangles[t][k];
      glm::dvec3 sum(0.0);
      for (std::uint32_t i = first[v]; i < first[v + 1]; ++i)
        if (glm::dot(unit[faces[i]], unit[t]) >= cos_limit) sum += area[faces[i]];
      const double len = glm::length(sum);
      const glm::vec3 n = len > 0 && std::isfinite(len) ? glm::vec3(sum / len)
                          : glm::length(unit[t]) > 0   ? glm::vec3(unit[t])
                                                       : glm::vec3(0.0f, 0.0f, 1.0f);
      std::uint32_t found = 0xffffffffu;
      for (std::uint32_t c = copy_first[v]; c != 0xffffffffu; c = copy_next[c])
        if (out.normals[c] == n) found = c;
      if (found == 0xffffffffu) {
        found = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(m.positions[v]);
        out.normals.push_back(n);
        if (has_materials) out.vertex_material.push_back(m.vertex_material[v]);
        copy_next.push_back(copy_first[v]);
        copy_first[v] = found;
      }
      out.triangles[t][k] = found;
    }
  m = std::move(out);
}

}  // namespace

LodLevel simplify_mesh(const Mesh& original, std::size_t max_triangles, const LodOptions& options) {
  if (max_triangles < 1) throw UsageError("lod: the triangle budget must be at least 1");
  if (original.triangles.empty() || original.positions.empty()) throw UsageError("lod: the mesh has no triangles");
  const Welded w = weld(original);
  LodLevel level;
  level.budget = max_triangles;
  std::vector<std::uint32_t> idx;
  float error = 0;
  std::size_t tris = simplify(w, max_triangles, options.lock_border ? unsigned(meshopt_SimplifyLockBorder) : 0u, false, idx, error);
  level.border_locked = options.lock_border;
  if (tris > max_triangles && options.lock_border) {
    tris = simplify(w, max_triangles, 0u, false, idx, error);
    level.border_locked = false;
  }
  if (tris > max_triangles) {
    std::vector<std::uint32_t> s;
    float se = 0;
    const std::size_t st = simplify(w, max_triangles, 0u, true, s, se);
    if (st > 0 && st < tris) idx = std::move(s), error = se, level.sloppy = true, level.border_locked = false;
  }
  level.relative_error = error;

  // Build the output mesh: new vertices only for the original vertices used.
  const bool carry = options.normals == LodNormals::carried && original.normals.size() == original.positions.size();
  const bool has_materials = !original.vertex_material.empty();
  Mesh& out = level.mesh;
  out.materials = original.materials;
  constexpr std::uint32_t kUnset = 0xffffffffu;
  // carried: one output vertex per original vertex used; recomputed, creased: one per welded vertex.
  std::vector<std::uint32_t> new_index(carry ? original.positions.size() : w.positions.size(), kUnset);
  auto emit = [&](std::uint32_t key, std::uint32_t source) {
    if (new_index[key] == kUnset) {
      new_index[key] = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(original.positions[source]);
      if (carry) out.normals.push_back(original.normals[source]);
      if (has_materials) out.vertex_material.push_back(original.vertex_material[source]);
    }
    return new_index[key];
  };
  out.triangles.reserve(idx.size() / 3);
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const std::uint32_t c[3] = {idx[t], idx[t + 1], idx[t + 2]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    const glm::vec3 face = glm::cross(w.positions[c[1]] - w.positions[c[0]], w.positions[c[2]] - w.positions[c[0]]);
    glm::uvec3 tri;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t best = w.members[w.first[c[k]]];
      if (carry) {
        // The original normal at this position that agrees best with the new face.
        float best_dot = -2.0f;
        for (std::uint32_t i = w.first[c[k]]; i < w.first[c[k] + 1]; ++i) {
          const float d = glm::dot(original.normals[w.members[i]], face);
          if (d > best_dot) best_dot = d, best = w.members[i];
        }
        tri[k] = emit(best, best);
      } else {
        tri[k] = emit(c[k], best);
      }
    }
    out.triangles.push_back(tri);
  }
  if (options.normals == LodNormals::creased) crease_normals(out, options.crease_angle_deg);
  else if (!carry) compute_smooth_normals(out);
  return level;
}

std::vector<std::size_t> lod_budgets(std::size_t original, int steps, std::size_t min_triangles) {
  std::vector<std::size_t> out;
  if (steps < 1) return out;
  const std::size_t lo = std::max<std::size_t>({min_triangles, original / 256, 1});
  if (lo >= original) return out;
  const double ratio = double(lo) / double(original);
  for (int k = 1; k <= steps; ++k) {
    const auto b = static_cast<std::size_t>(std::llround(double(original) * std::pow(ratio, double(k) / steps)));
    const std::size_t prev = out.empty() ? original : out.back();
    if (b < prev && b >= 1) out.push_back(b);
  }
  return out;
}

std::vector<LodLevel> lod_ladder(const Mesh& original, int steps, const LodOptions& options, std::size_t min_triangles) {
  std::vector<LodLevel> ladder;
  LodLevel top;
  top.mesh = original;
  top.budget = original.triangle_count();
  ladder.push_back(std::move(top));
  for (std::size_t budget : lod_budgets(original.triangle_count(), steps, min_triangles)) {
    LodLevel l = simplify_mesh(original, budget, options);
    const std::size_t n = l.mesh.triangle_count();
    if (n == 0 || n > budget || n >= ladder.back().mesh.triangle_count()) continue;
    ladder.push_back(std::move(l));
  }
  if (ladder.size() < 2)
    throw UsageError("lod: the model (" + std::to_string(original.triangle_count()) +
                     " triangles) cannot get smaller: no level of detail below it (budgets down to " +
                     std::to_string(std::max<std::size_t>(min_triangles, 1)) + " triangles)");
  return ladder;
}

}  // namespace shadelab
