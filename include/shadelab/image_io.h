// Image files: PNG (8-bit), PFM (32-bit float), Radiance HDR. Writes go to a
// temporary file in the target directory that is renamed into place, so an
// error or a kill never leaves a truncated image.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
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

// The PNG file write_color writes for a .png path, in memory (a notebook's
// inline image, the server's answers). Throws OutputError.
std::vector<std::uint8_t> encode_png(int width, int height, const std::vector<glm::vec3>& rgb);
// The same for an Image, with optional tEXt chunks (keyword, text) after IHDR
// (the contact sheets' captions).
std::vector<std::uint8_t> encode_png(const Image& image,
                                     const std::vector<std::pair<std::string, std::string>>& text_chunks = {});
// The tEXt chunks of a PNG file's bytes (empty if none or not a PNG).
std::vector<std::pair<std::string, std::string>> png_text_chunks(const std::vector<std::uint8_t>& png);

// Writes by extension: .png, .pfm or .hdr. Throws OutputError.
void write_color(const std::string& path, int width, int height, const std::vector<glm::vec3>& rgb);
// Depth as a one-channel PFM ("Pf"), window depth in [0,1].
void write_depth_pfm(const std::string& path, const Frame& frame);
// Color with coverage as alpha in one RGBA PNG (alpha 255 = covered), the
// form the golden images use: `shadelab diff` reads the alpha as coverage.
void write_png_rgba_coverage(const std::string& path, const Frame& frame);
// Coverage as an 8-bit grey PNG: 255 covered, 0 background.
void write_coverage_png(const std::string& path, const Frame& frame);
// Frame::primitive as a NumPy .npy file (format 1.0): little-endian uint32
// ('<u4'), shape (height, width), C order, row 0 the top row; background
// 0xffffffff. Exact for every id (a float image is not above 2^24).
void write_primitive_npy(const std::string& path, const Frame& frame);
// Frame::normal as an RGB PFM ("PF"): RGB = the normal's x, y, z.
void write_normal_pfm(const std::string& path, const Frame& frame);

// Reads .png (via stb_image) or .pfm (both "PF" and "Pf"). Throws InputError.
Image read_image(const std::string& path);

// What an image file holds, from its header alone (PNG IHDR, PFM header):
// nothing is decoded, so a caller can refuse a decompression bomb first.
// Throws InputError as read_image does for a bad header or size.
struct ImageInfo {
  int width = 0, height = 0;
  int channels = 0;          // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA (PFM: 1 or 3)
  int bytes_per_sample = 1;  // 1 or 2 (PNG), 4 (PFM)
  std::uint64_t pixels() const { return static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height); }
  std::uint64_t decoded_bytes() const { return pixels() * static_cast<std::uint64_t>(channels * bytes_per_sample); }
};
ImageInfo read_image_info(const std::string& path);

// An image as stored, not widened to float RGB: the decoder's own buffer of
// 8- or 16-bit PNG samples, or PFM floats, row 0 at the top. A quarter to a
// twelfth of an Image's memory; read_image is this, converted.
struct PackedImage {
  ImageInfo info;
  std::shared_ptr<const void> samples;  // info.channels samples per pixel
  bool has_alpha() const { return info.channels == 2 || info.channels == 4; }
  float sample(std::size_t k) const {
    switch (info.bytes_per_sample) {
      case 1: return static_cast<const std::uint8_t*>(samples.get())[k] * (1.0f / 255.0f);
      case 2: return static_cast<const std::uint16_t*>(samples.get())[k] * (1.0f / 65535.0f);
      default: return static_cast<const float*>(samples.get())[k];
    }
  }
  glm::vec3 rgb(std::size_t i) const {
    const std::size_t base = i * static_cast<std::size_t>(info.channels);
    if (info.channels <= 2) return glm::vec3(sample(base));
    return {sample(base), sample(base + 1), sample(base + 2)};
  }
  // Alpha > 0; true without alpha.
  bool covered(std::size_t i) const {
    return !has_alpha() || sample(i * static_cast<std::size_t>(info.channels) + static_cast<std::size_t>(info.channels - 1)) > 0.0f;
  }
};
// Throws InputError as read_image.
PackedImage read_packed_image(const std::string& path);
// The float Image of a packed one (alpha read as coverage).
Image unpack_image(const PackedImage& packed);

// Writes `bytes` to `path` atomically (temporary file + rename). Throws OutputError.
void write_file_atomic(const std::string& path, const void* bytes, std::size_t size);

}  // namespace shadelab
