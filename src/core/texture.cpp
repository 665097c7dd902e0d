#include "shadelab/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace shadelab {

namespace {

// The next mip level: each texel the mean of the 2x2 block it covers (a
// 1-wide side keeps its texels; an odd side drops its last row or column
// into the block before it, so every source texel is counted).
TextureLevel half_level(const TextureLevel& a) {
  TextureLevel b;
  b.width = std::max(1, a.width / 2);
  b.height = std::max(1, a.height / 2);
  b.texels.assign(static_cast<std::size_t>(b.width) * b.height, glm::vec4(0.0f));
  for (int j = 0; j < a.height; ++j)
    for (int i = 0; i < a.width; ++i) {
      const int bi = std::min(i / 2, b.width - 1), bj = std::min(j / 2, b.height - 1);
      b.texels[static_cast<std::size_t>(bj) * b.width + bi] += a.at(i, j);
    }
  for (int j = 0; j < b.height; ++j)
    for (int i = 0; i < b.width; ++i) {
      const int x0 = 2 * i, x1 = i == b.width - 1 ? a.width : std::min(a.width, 2 * i + 2);
      const int y0 = 2 * j, y1 = j == b.height - 1 ? a.height : std::min(a.height, 2 * j + 2);
      const int n = (std::max(x1, x0 + 1) - x0) * (std::max(y1, y0 + 1) - y0);
      b.texels[static_cast<std::size_t>(j) * b.width + i] /= static_cast<float>(n);
    }
  return b;
}

int wrap(int i, int n) {  // GL_REPEAT on texel indices
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

Texture make_texture(int width, int height, std::vector<glm::vec4> texels, std::string name) {
  if (width < 1 || height < 1 || texels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("texture: size and texel count do not match");
  Texture t;
  t.name = std::move(name);
  t.levels.push_back({width, height, std::move(texels)});
  while (t.levels.back().width > 1 || t.levels.back().height > 1) t.levels.push_back(half_level(t.levels.back()));
  return t;
}

glm::vec4 sample_bilinear(const TextureLevel& level, glm::vec2 uv) {
  // Texel centers at (i + 1/2) / W: the texel-space point, minus 1/2, has
  // the lower-left of its four texels at its floor.
  const double x = static_cast<double>(uv.x) * level.width - 0.5;
  const double y = static_cast<double>(uv.y) * level.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float a = static_cast<float>(x - fx), b = static_cast<float>(y - fy);
  // Indices reduced modulo the size first, so huge coordinates cannot
  // overflow int: an integer remainder where the floor fits in 62 bits (the
  // same value as fmod, which is exact, at a fraction of its cost), fmod beyond.
  const auto reduce = [](double f, int n) {
    constexpr double kExactInt = 4.0e18;
    return std::fabs(f) < kExactInt ? static_cast<int>(static_cast<std::int64_t>(f) % n)
                                    : static_cast<int>(std::fmod(f, n));
  };
  const int i0 = wrap(reduce(fx, level.width), level.width);
  const int j0 = wrap(reduce(fy, level.height), level.height);
  const int i1 = wrap(i0 + 1, level.width), j1 = wrap(j0 + 1, level.height);
  return (1.0f - b) * ((1.0f - a) * level.at(i0, j0) + a * level.at(i1, j0)) +
         b * ((1.0f - a) * level.at(i0, j1) + a * level.at(i1, j1));
}

float texture_lod(const Texture& t, glm::vec2 dx, glm::vec2 dy) {
  if (t.empty()) return 0.0f;
  const float w = static_cast<float>(t.levels[0].width), h = static_cast<float>(t.levels[0].height);
  // lambda = log2 max(|dx|, |dy|) = 0.5 log2 max(|dx|^2, |dy|^2): squared
  // lengths (summed in double: no overflow or underflow) and one log2f, no
  // hypot. A max past float's range is inf (lambda inf: the last level), one
  // below it 0 (magnified), as the lengths themselves would give.
  const double ax = static_cast<double>(dx.x * w), ay = static_cast<double>(dx.y * h);
  const double bx = static_cast<double>(dy.x * w), by = static_cast<double>(dy.y * h);
  const float rho2 = static_cast<float>(std::max(ax * ax + ay * ay, bx * bx + by * by));
  return rho2 > 0.0f ? 0.5f * std::log2(rho2) : -1e30f;
}

glm::vec4 sample_texture(const Texture& t, glm::vec2 uv, float lod) {
  if (t.empty()) return glm::vec4(1.0f);
  if (!(std::isfinite(uv.x) && std::isfinite(uv.y))) return t.levels.back().texels[0];  // the image's mean
  if (!(lod > 0.0f)) return sample_bilinear(t.levels[0], uv);  // magnified (NaN lod too)
  const int last = static_cast<int>(t.levels.size()) - 1;
  if (lod >= static_cast<float>(last)) return sample_bilinear(t.levels[static_cast<std::size_t>(last)], uv);
  const int d = static_cast<int>(std::floor(lod));
  const float f = lod - static_cast<float>(d);
  const glm::vec4 c0 = sample_bilinear(t.levels[static_cast<std::size_t>(d)], uv);
  const glm::vec4 c1 = sample_bilinear(t.levels[static_cast<std::size_t>(d + 1)], uv);
  return (1.0f - f) * c0 + f * c1;
}

}  // namespace shadelab
