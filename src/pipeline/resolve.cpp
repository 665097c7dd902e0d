#include "pipeline/resolve.h"

namespace shadelab {

glm::vec3 pixel_weights(const TriSetup& t, const std::vector<SetupChunk>& chunks, int x, int y,
                        bool perspective_correct) {
  const std::int64_t px = std::int64_t{x} * kSubpixel + kHalfPixel;
  const std::int64_t py = std::int64_t{y} * kSubpixel + kHalfPixel;
  // Screen-space barycentrics are E_k / area. Attributes divided by w are
  // affine in screen space, so the perspective-correct weight of vertex k is
  // (E_k / w_k) / sum_j (E_j / w_j)  (Heckbert & Moreton 1991).
  float w0 = static_cast<float>(edge_value(t, 0, px, py));
  float w1 = static_cast<float>(edge_value(t, 1, px, py));
  float w2 = static_cast<float>(edge_value(t, 2, px, py));
  if (perspective_correct) {
    w0 *= t.q[0];
    w1 *= t.q[1];
    w2 *= t.q[2];
  }
  const float inv = 1.0f / (w0 + w1 + w2);
  glm::vec3 b(w0 * inv, w1 * inv, w2 * inv);
  if (t.remap != kNoRemap) {  // clipped piece: weights of the input triangle's vertices
    const ClipRemap& r = chunks[t.chunk].remaps[t.remap];
    b = b.x * r.bary[0] + b.y * r.bary[1] + b.z * r.bary[2];
  }
  return b;
}

namespace {

struct PhongBatcher {
  const ResolveInput& in;
  Frame& frame;
  ShadeBatch batch;
  std::size_t pixel[kShadeBatch];
  std::uint32_t material = 0;
  int n = 0;

  void add(std::size_t frame_index, std::uint32_t mat, const glm::vec3& p, glm::vec3 nrm) {
    if (n == kShadeBatch || (n > 0 && mat != material)) flush();
    material = mat;
    batch.px[n] = p.x, batch.py[n] = p.y, batch.pz[n] = p.z;
    batch.nx[n] = nrm.x, batch.ny[n] = nrm.y, batch.nz[n] = nrm.z;
    pixel[n++] = frame_index;
  }
  void flush() {
    if (n == 0) return;
    const std::size_t mi = material < in.materials->size() ? material : 0;
    in.shade(*in.env, (*in.materials)[mi], batch, n);
    for (int k = 0; k < n; ++k) frame.color[pixel[k]] = glm::vec3(batch.r[k], batch.g[k], batch.b[k]);
    n = 0;
  }
};

// The true normal of the input triangle, for pixels whose interpolated
// normal cancels to zero (opposite vertex normals).
glm::vec3 face_normal(const ResolveInput& in, const TriSetup& t) {
  const glm::uvec3 idx = in.mesh->triangles[t.tri];
  const float* v = in.vb->varyings.data();
  const int s = in.vb->stride;
  auto pos = [&](std::uint32_t i) { return glm::vec3(v[i * s], v[i * s + 1], v[i * s + 2]); };
  return safe_normalize(glm::cross(pos(idx.y) - pos(idx.x), pos(idx.z) - pos(idx.x)));
}

}  // namespace

std::uint64_t resolve_tile(const ResolveInput& in, const TileBuffers& tile, Frame& frame) {
  const float* var = in.vb->varyings.data();
  const std::size_t stride = static_cast<std::size_t>(in.vb->stride);
  const auto& vmat = in.mesh->vertex_material;
  PhongBatcher phong{in, frame, {}, {}, 0, 0};
  std::uint64_t visible = 0;

  for (int ty = 0; ty < tile.h; ++ty) {
    const int y = tile.y0 + ty;
    for (int tx = 0; tx < tile.w; ++tx) {
      const int x = tile.x0 + tx;
      const std::size_t ti = static_cast<std::size_t>(ty) * static_cast<std::size_t>(tile.w) + static_cast<std::size_t>(tx);
      const std::size_t fi = frame.index(x, y);
      const TriSetup* t = tile.vis[ti];
      frame.depth[fi] = tile.depth[ti];
      frame.coverage[fi] = t ? 1 : 0;
      if (!t) {
        frame.color[fi] = in.background;
        continue;
      }
      ++visible;
      switch (in.shading) {
        case Shading::mask: frame.color[fi] = glm::vec3(1.0f); break;
        case Shading::flat: frame.color[fi] = in.flat_colors[t->tri]; break;
        case Shading::gouraud: {
          const glm::vec3 b = pixel_weights(*t, *in.chunks, x, y, in.perspective_correct);
          const float* c0 = var + t->v[0] * stride;
          const float* c1 = var + t->v[1] * stride;
          const float* c2 = var + t->v[2] * stride;
          frame.color[fi] = glm::vec3(b.x * c0[0] + b.y * c1[0] + b.z * c2[0], b.x * c0[1] + b.y * c1[1] + b.z * c2[1],
                                      b.x * c0[2] + b.y * c1[2] + b.z * c2[2]);
          break;
        }
        case Shading::phong: {
          const glm::vec3 b = pixel_weights(*t, *in.chunks, x, y, in.perspective_correct);
          const float* a0 = var + t->v[0] * stride;
          const float* a1 = var + t->v[1] * stride;
          const float* a2 = var + t->v[2] * stride;
          float a[6];
          for (int c = 0; c < 6; ++c) a[c] = b.x * a0[c] + b.y * a1[c] + b.z * a2[c];
          glm::vec3 nrm(a[3], a[4], a[5]);
          if (in.renormalize) {
            nrm = safe_normalize(nrm);
            if (nrm == glm::vec3(0.0f)) nrm = face_normal(in, *t);
          }
          // Material is a flat attribute of the provoking (first) vertex, as in OpenGL.
          const std::uint32_t mat = vmat.empty() ? 0u : vmat[in.mesh->triangles[t->tri].x];
          phong.add(fi, mat, glm::vec3(a[0], a[1], a[2]), nrm);
          break;
        }
      }
    }
  }
  phong.flush();
  return visible;
}

}  // namespace shadelab
