// Texture maps from PNG or JPEG files (stb_image), with the loader's rules:
// regular files only, the file-size limit, and the image's size checked
// from its header before anything is decoded.
#pragma once
#include <cstdint>
#include <string>

#include "shadelab/limits.h"
#include "shadelab/texture.h"

namespace shadelab {

// Throws InputError (path, what is wrong) for a file that cannot be a
// texture: missing, not a regular file, over the size limits, not a PNG or
// JPEG, truncated or corrupt. Texel values are byte / 255 (no sRGB decoding);
// grey and grey+alpha images are expanded to RGBA, alpha 1 when absent.
// `bytes_in_use` is what the textures already loaded for the same model
// cost (texture_bytes): the memory limit counts all of them together.
Texture load_texture_file(const std::string& path, const Limits& limits, std::uint64_t bytes_in_use = 0);

// The memory a texture of this size costs with its mip chain, in bytes: the
// amount load_texture_file checks against Limits::max_memory_bytes.
std::uint64_t texture_bytes(int width, int height);

}  // namespace shadelab
