// Small math helpers for illumination models. Everything here is plain float
// code without branches on data, so the per-pixel loops that call a model
// compile to SIMD (no -ffast-math needed; see CMakeLists.txt).
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace shadelab {

using glm::vec3;

// normalize(v), or the zero vector when |v| = 0 (never NaN): the lecture's
// vectors are all normalized, but h = l + e can vanish and an interpolated
// normal can cancel out.
inline vec3 safe_normalize(vec3 v) {
  const float len2 = glm::dot(v, v);
  const float inv = len2 > 0.0f ? 1.0f / std::sqrt(len2) : 0.0f;
  return v * inv;
}

// x^m for x in [0, 1] and m >= 0, as exp2(m * log2(x)), vectorizable.
// log2 uses the atanh series on the mantissa in [sqrt(1/2), sqrt(2)) and exp2
// a degree-7 Taylor polynomial: both truncation errors are below 1e-8, so the
// result is within a few float ulps of std::pow. Conventions: 0^0 = 1 (as
// std::pow), 0^m = 0 for m > 0, so results stay continuous in x and in m > 0.
inline float pow01(float x, float m) {
  // log2(x) = e + log2(f), x = f * 2^e, f in [sqrt(1/2), sqrt(2)).
  const float xs = x > 1.17549435e-38f ? x : 1.17549435e-38f;  // keep denormals/0 out of the bit tricks
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(xs);
  std::int32_t e = static_cast<std::int32_t>(bits >> 23) - 127;
  std::uint32_t mant = (bits & 0x007fffffu) | 0x3f800000u;  // f in [1, 2)
  float f = std::bit_cast<float>(mant);
  const bool big = f > 1.41421356f;
  f = big ? f * 0.5f : f;
  e = big ? e + 1 : e;
  // ln(f) = 2 atanh(s), s = (f-1)/(f+1), |s| <= 0.1716
  const float s = (f - 1.0f) / (f + 1.0f);
  const float s2 = s * s;
  const float series = s * (2.0f + s2 * (2.0f / 3.0f + s2 * (2.0f / 5.0f + s2 * (2.0f / 7.0f + s2 * (2.0f / 9.0f)))));
  const float log2x = static_cast<float>(e) + series * 1.44269504f;
  // exp2(y), y = m log2(x) clamped to [-126, 0]: y = k + r with k = ceil(y - 1/2)
  // (float->int truncation rounds toward zero, i.e. up for y - 1/2 < 0), r in [-1/2, 1/2).
  const float y_raw = m * log2x;
  const float y = y_raw < -126.0f ? -126.0f : (y_raw > 0.0f ? 0.0f : y_raw);
  const std::int32_t k = static_cast<std::int32_t>(y - 0.5f);
  // float(k), written as float(k + 127) - 127 (exact: k + 127 is in [1, 127]) so
  // that the compiler does not turn float(int(.)) into a trunc() call, which
  // with SSE4.1 and later stops it from vectorizing the callers' loops.
  const std::int32_t biased = k + 127;
  const float r = (y - (static_cast<float>(biased) - 127.0f)) * 0.693147181f;  // r in natural-log units
  const float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6.0f + r * (1.0f / 24.0f + r * (1.0f / 120.0f + r * (1.0f / 720.0f + r * (1.0f / 5040.0f)))))));
  const float scale = std::bit_cast<float>(static_cast<std::uint32_t>(biased) << 23);
  const float result = p * scale;
  // Exact conventions at the ends: x <= 0 gives 0 (1 when m == 0), y at the
  // underflow floor gives 0, x >= 1 gives 1.
  const float at_zero = m == 0.0f ? 1.0f : 0.0f;
  const float under = y_raw < -126.0f ? 0.0f : result;
  return x <= 0.0f ? at_zero : (x >= 1.0f ? 1.0f : under);
}

}  // namespace shadelab
