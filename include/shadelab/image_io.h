// Image files: PNG (8-bit), PFM (32-bit float), Radiance HDR. Writes go to a
// temporary file in the target directory that is renamed into place, so an
// error or a kill never leaves a truncated image.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "shadelab/frame.h"

namespace shadelab {

// A plain float RGB image (row 0 at the top), as read back for comparisons.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> rgb;
  bool has_alpha = false;                // PNG with alpha: alpha > 0 read as coverage
  std::vector<std::uint8_t> alpha_mask;  // 1 = covered, when has_alpha
};

// Quantization used for every 8-bit output: round(clamp(v, 0, 1) * 255).
std::uint8_t to_byte(float v);

// Writes by extension: .png, .pfm or .hdr. Throws OutputError.
void write_color(const std::string& path, int width, int height, const std::vector<glm::vec3>& rgb);
// The bytes of the PNG write_color writes for `rgb` (8-bit RGB). Throws OutputError.
std::vector<unsigned char> encode_png(int width, int height, const std::vector<glm::vec3>& rgb);
// Depth as a one-channel PFM ("Pf"), window depth in [0,1].
void write_depth_pfm(const std::string& path, const Frame& frame);
// Color with coverage as alpha in one RGBA PNG (alpha 255 = covered), the
// form the golden images use: `shadelab diff` reads the alpha as coverage.
void write_png_rgba_coverage(const std::string& path, const Frame& frame);
// Coverage as an 8-bit grey PNG: 255 covered, 0 background.
void write_coverage_png(const std::string& path, const Frame& frame);

// Reads .png (via stb_image) or .pfm (both "PF" and "Pf"). Throws InputError.
Image read_image(const std::string& path);

// Writes `bytes` to `path` atomically (temporary file + rename). Throws OutputError.
void write_file_atomic(const std::string& path, const void* bytes, std::size_t size);

}  // namespace shadelab
