// Raster figure composition (see image_grid.h).
#include "report/image_grid.h"

#include <algorithm>

#include "report/bitmap_font.h"

namespace shadelab::report {

Image blank(int w, int h, glm::vec3 color) {
  Image im;
  im.width = w, im.height = h;
  im.rgb.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), color);
  return im;
}

void blit(Image& dst, const Image& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x)
      dst.rgb[static_cast<std::size_t>(y0 + y) * dst.width + static_cast<std::size_t>(x0 + x)] =
          src.rgb[static_cast<std::size_t>(y) * src.width + static_cast<std::size_t>(x)];
}

Image grid(const std::vector<std::vector<Image>>& rows, int gap) {
  int w = 0, h = gap;
  for (const auto& r : rows) {
    int rw = gap, rh = 0;
    for (const Image& p : r) rw += p.width + gap, rh = std::max(rh, p.height);
    w = std::max(w, rw), h += rh + gap;
  }
  Image out = blank(w, h);
  int y = gap;
  for (const auto& r : rows) {
    int x = gap, rh = 0;
    for (const Image& p : r) {
      blit(out, p, x, y);
      x += p.width + gap, rh = std::max(rh, p.height);
    }
    y += rh + gap;
  }
  return out;
}

namespace {
constexpr int kLabelLine = font::kGlyphHeight + 6;  // one line of 5x7 text with padding
}  // namespace

Image caption_above(const Image& panel, const std::string& text) {
  const int w = std::max(panel.width, font::text_width(text) + 4);
  Image out = blank(w, panel.height + kLabelLine);
  font::draw_text(out.rgb, out.width, out.height, (w - font::text_width(text)) / 2, 3, text, kGridInk);
  blit(out, panel, (w - panel.width) / 2, kLabelLine);
  return out;
}

Image labelled_grid(const std::vector<std::vector<Image>>& rows, const std::vector<std::string>& row_labels,
                    const std::vector<std::string>& column_labels, const std::string& title, int gap) {
  int left = 0;
  for (const std::string& l : row_labels) left = std::max(left, font::text_width(l) + 2 * gap);
  const int top = (title.empty() ? 0 : kLabelLine + gap) + (column_labels.empty() ? 0 : kLabelLine);
  const Image body = grid(rows, gap);
  int w = left + body.width;
  w = std::max(w, font::text_width(title) + 2 * gap);
  Image out = blank(w, top + body.height);
  blit(out, body, left, top);
  if (!title.empty()) font::draw_text(out.rgb, out.width, out.height, gap, gap + 3, title, kGridInk);
  if (!rows.empty()) {
    int x = left + gap;
    for (std::size_t c = 0; c < rows[0].size() && c < column_labels.size(); ++c) {
      const int pw = rows[0][c].width;
      const int tw = font::text_width(column_labels[c]);
      font::draw_text(out.rgb, out.width, out.height, x + (pw - tw) / 2, top - kLabelLine + 3, column_labels[c], kGridInk);
      x += pw + gap;
    }
  }
  int y = top + gap;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int rh = 0;
    for (const Image& p : rows[r]) rh = std::max(rh, p.height);
    if (r < row_labels.size()) font::draw_text(out.rgb, out.width, out.height, gap, y + rh / 2 - font::kGlyphHeight / 2, row_labels[r], kGridInk);
    y += rh + gap;
  }
  return out;
}

}  // namespace shadelab::report
