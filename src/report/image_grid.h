// Composing raster figures: panels copied into rows on a plain canvas, with
// one-line captions and labels drawn by the built-in bitmap font. Used by
// the studies' figures and by contact sheets (blit).
#pragma once
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "shadelab/image_io.h"

namespace shadelab::report {

inline const glm::vec3 kGridCanvas{0.08f};  // dark background between panels
inline const glm::vec3 kGridInk{0.85f};     // label text on that background

// A w x h image filled with `color`.
Image blank(int w, int h, glm::vec3 color = kGridCanvas);
// Copies `src` into `dst` with its top-left corner at (x0, y0); it must fit.
void blit(Image& dst, const Image& src, int x0, int y0);
// Rows of panels, each row left to right, top-aligned, `gap` pixels apart.
Image grid(const std::vector<std::vector<Image>>& rows, int gap = 4);
// `panel` with a one-line caption centred above it ("m = 10", "exact").
Image caption_above(const Image& panel, const std::string& text);
// A grid (as grid()) with a title line, a label above each column of the
// first row and one left of each row, so that a teaching figure says what
// its panels are. Empty label lists leave that side bare.
Image labelled_grid(const std::vector<std::vector<Image>>& rows, const std::vector<std::string>& row_labels,
                    const std::vector<std::string>& column_labels, const std::string& title, int gap = 4);

}  // namespace shadelab::report
