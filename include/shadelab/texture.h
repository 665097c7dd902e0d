// Texture images with OpenGL's sampling conventions, for MTL texture maps:
//   - texture coordinates (u, v) = OBJ `vt`, v = 0 at the image's bottom row;
//   - texel (i, j) has its center at ((i + 1/2) / W, (j + 1/2) / H);
//   - GL_REPEAT wrapping in both directions;
//   - GL_LINEAR when magnified, GL_LINEAR_MIPMAP_LINEAR (trilinear) when
//     minified, with a box-filtered mip chain down to 1x1;
//   - texel values used as stored (byte / 255), no sRGB decoding.
#pragma once
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace shadelab {

struct TextureLevel {
  int width = 0, height = 0;
  std::vector<glm::vec4> texels;  // row 0 is the BOTTOM row (t = 0), rows of `width`
  const glm::vec4& at(int i, int j) const { return texels[static_cast<std::size_t>(j) * width + i]; }
};

struct Texture {
  std::vector<TextureLevel> levels;  // levels[0] is the image; each next one half the size, to 1x1
  std::string name;                  // for messages
  bool empty() const { return levels.empty(); }
};

// A texture from bottom-up RGBA texels (width * height of them), with its
// mip chain. Throws std::invalid_argument for a size < 1 or a count mismatch.
Texture make_texture(int width, int height, std::vector<glm::vec4> texels_bottom_up, std::string name = "");

// GL_LINEAR with GL_REPEAT on one level.
glm::vec4 sample_bilinear(const TextureLevel& level, glm::vec2 uv);
// The level of detail OpenGL uses for a pixel whose texture coordinates
// change by duv_dx and duv_dy per pixel: log2 of the larger texel-space
// length (lambda; <= 0 means magnified).
float texture_lod(const Texture& t, glm::vec2 duv_dx, glm::vec2 duv_dy);
// GL_LINEAR when lod <= 0, else GL_LINEAR_MIPMAP_LINEAR (clamped to the last level).
glm::vec4 sample_texture(const Texture& t, glm::vec2 uv, float lod);

}  // namespace shadelab
