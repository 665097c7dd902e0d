// A tiny built-in 5x7 bitmap font for the heatmap legend's numbers, so no
// font library or font file is needed. Only the characters a number printed
// with %g can contain: digits, '.', '-', '+', 'e' (others draw as blank).
// Header-only because the legend is its one user.
#pragma once
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace shadelab::font {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kAdvance = kGlyphWidth + 1;  // one column of spacing

// One byte per row, top row first; bit 4 is the leftmost column.
using Glyph = std::array<std::uint8_t, kGlyphHeight>;

inline const Glyph* glyph(char c) {
  static constexpr Glyph kDigits[10] = {
      {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E},  // 0
      {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},  // 1
      {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F},  // 2
      {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},  // 3
      {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02},  // 4
      {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},  // 5
      {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E},  // 6
      {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},  // 7
      {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E},  // 8
      {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C},  // 9
  };
  static constexpr Glyph kDot = {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C};
  static constexpr Glyph kMinus = {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00};
  static constexpr Glyph kPlus = {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00};
  static constexpr Glyph kE = {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E};
  if (c >= '0' && c <= '9') return &kDigits[c - '0'];
  switch (c) {
    case '.': return &kDot;
    case '-': return &kMinus;
    case '+': return &kPlus;
    case 'e': return &kE;
    default: return nullptr;
  }
}

// Width in pixels of `text` (no trailing spacing column).
inline int text_width(std::string_view text) {
  return text.empty() ? 0 : static_cast<int>(text.size()) * kAdvance - 1;
}

// Draws `text` with its top-left corner at (x, y) into a row-major RGB image,
// clipping at the image borders.
inline void draw_text(std::vector<glm::vec3>& rgb, int width, int height, int x, int y, std::string_view text,
                      glm::vec3 color) {
  for (char c : text) {
    if (const Glyph* g = glyph(c)) {
      for (int row = 0; row < kGlyphHeight; ++row)
        for (int col = 0; col < kGlyphWidth; ++col) {
          if (!((*g)[row] & (0x10 >> col))) continue;
          const int px = x + col, py = y + row;
          if (px < 0 || py < 0 || px >= width || py >= height) continue;
          rgb[static_cast<std::size_t>(py) * static_cast<std::size_t>(width) + px] = color;
        }
    }
    x += kAdvance;
  }
}

}  // namespace shadelab::font
