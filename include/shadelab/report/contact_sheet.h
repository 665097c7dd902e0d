// Contact sheets: rows of image panels with captions and a title, written as
// an SVG that embeds each panel as a base64 PNG (captions are SVG text) or as
// one PNG with the captions drawn by the built-in bitmap font (and also
// stored as PNG tEXt chunks). Plus the pieces: base64 and box-filter
// downsampling for super-sampled renders; PNG encoding is image_io.h's.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "shadelab/frame.h"
#include "shadelab/image_io.h"

namespace shadelab {

struct SheetPanel {
  Image image;          // width 0 = an empty slot (keeps the columns aligned)
  std::string caption;  // printable ASCII; '\n' starts a second line
};

struct ContactSheet {
  std::string title;
  std::vector<std::vector<SheetPanel>> rows;
  std::vector<std::string> notes;  // lines of text under the panels
  glm::vec3 background{1.0f};
  glm::vec3 ink{0.08f};
};

// RFC 4648 base64 with padding; decode ignores whitespace and throws
// std::invalid_argument on any other character or bad padding.
std::string base64_encode(const std::uint8_t* data, std::size_t size);
std::string base64_encode(const std::vector<std::uint8_t>& data);
std::vector<std::uint8_t> base64_decode(std::string_view text);

// Every `factor` x `factor` block of `frame`'s color averaged into one pixel
// (the frame's size must be a multiple of factor).
Image box_downsample(const Frame& frame, int factor);
Image image_of(const Frame& frame);

std::string sheet_to_svg(const ContactSheet& sheet);
Image sheet_to_image(const ContactSheet& sheet);
// By extension: .svg or .png (PNG with "Title" and one "Caption" tEXt chunk
// per panel). Throws UsageError for another extension, OutputError if the
// file cannot be written.
void write_sheet(const std::string& path, const ContactSheet& sheet);

}  // namespace shadelab
