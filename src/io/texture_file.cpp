#include "shadelab/texture_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "shadelab/error.h"

// A private, internal-linkage copy of stb_image for textures (PNG and JPEG,
// no stdio), like image_io.cpp's; STBI_MAX_DIMENSIONS is a backstop only:
// the header's size is checked against Limits before decoding.
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_MAX_DIMENSIONS (1 << 16)
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace shadelab {

namespace {

// Texels of a texture and its mip chain (4/3 of the image) as float RGBA:
// the memory a texture costs, checked against Limits::max_memory_bytes.
constexpr std::uint64_t kBytesPerTexel = 4 * sizeof(float) * 4 / 3 + 1;

std::vector<unsigned char> read_file(const std::string& path, std::uint64_t max_bytes) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, 0, std::string("cannot open texture: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(path, 0, "texture is not a regular file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, std::string("cannot open texture: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) throw InputError(path, 0, "texture is not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size == 0) throw InputError(path, 0, "texture file is empty");
  if (size > max_bytes)
    throw InputError(path, 0, "texture file is " + std::to_string(size) + " bytes, over the limit of " +
                                  std::to_string(max_bytes) + " (raise it with --max-file-mb)");
  std::vector<unsigned char> data(static_cast<std::size_t>(size));
  std::size_t got = 0;
  while (got < data.size()) {
    const ssize_t r = ::read(fd, data.data() + got, data.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw InputError(path, 0, std::string("texture read failed: ") + std::strerror(errno));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  data.resize(got);
  return data;
}

}  // namespace

std::uint64_t texture_bytes(int width, int height) {
  return static_cast<std::uint64_t>(std::max(width, 0)) * static_cast<std::uint64_t>(std::max(height, 0)) *
         kBytesPerTexel;
}

Texture load_texture_file(const std::string& path, const Limits& limits, std::uint64_t bytes_in_use) {
  const std::vector<unsigned char> data = read_file(path, limits.max_file_bytes);
  if (data.size() > static_cast<std::size_t>(INT32_MAX)) throw InputError(path, 0, "texture file is too large");
  const int n = static_cast<int>(data.size());
  const auto too_large = [&](std::uint64_t w, std::uint64_t h) {
    return InputError(path, 0, "texture is " + std::to_string(w) + "x" + std::to_string(h) + ", over the limit of " +
                                   std::to_string(limits.max_image_side) + " per side (raise it with --max-size)");
  };
  // A PNG's size is read from its header first: stb_image refuses sides
  // above STBI_MAX_DIMENSIONS as an "unknown image type", which would hide
  // what is wrong.
  if (const std::uint64_t side = static_cast<std::uint64_t>(limits.max_image_side);
      data.size() >= 24 && std::memcmp(data.data(), "\x89PNG\r\n\x1a\n", 8) == 0 && std::memcmp(data.data() + 12, "IHDR", 4) == 0) {
    const auto be32 = [&](std::size_t at) {
      return std::uint64_t{data[at]} << 24 | std::uint64_t{data[at + 1]} << 16 | std::uint64_t{data[at + 2]} << 8 | data[at + 3];
    };
    if (be32(16) > side || be32(20) > side) throw too_large(be32(16), be32(20));
  }
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data.data(), n, &w, &h, &channels))
    throw InputError(path, 0, std::string("not a PNG or JPEG texture (") + stbi_failure_reason() + ")");
  if (w < 1 || h < 1 || w > limits.max_image_side || h > limits.max_image_side)
    throw too_large(static_cast<std::uint64_t>(std::max(w, 0)), static_cast<std::uint64_t>(std::max(h, 0)));
  const std::uint64_t bytes = texture_bytes(w, h);
  if (bytes > limits.max_memory_bytes || bytes_in_use > limits.max_memory_bytes - bytes) {
    const std::string others =
        bytes_in_use > 0 ? ", with the model's other textures (" + std::to_string(bytes_in_use >> 20) + " MiB)" : "";
    throw InputError(path, 0, "texture " + std::to_string(w) + "x" + std::to_string(h) + " needs about " +
                                  std::to_string(bytes >> 20) + " MiB" + others + ", over the limit of " +
                                  std::to_string(limits.max_memory_bytes >> 20) + " MiB (raise it with --max-memory-mb)");
  }
  int dw = 0, dh = 0, dc = 0;
  std::unique_ptr<unsigned char, void (*)(void*)> pixels(stbi_load_from_memory(data.data(), n, &dw, &dh, &dc, 4),
                                                          stbi_image_free);
  if (!pixels) throw InputError(path, 0, std::string("texture cannot be decoded (") + stbi_failure_reason() + ")");
  if (dw != w || dh != h) throw InputError(path, 0, "texture size changed while decoding");
  // The file's rows run top to bottom; the texture's from v = 0, the bottom.
  std::vector<glm::vec4> texels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int j = 0; j < h; ++j) {
    const unsigned char* row = pixels.get() + static_cast<std::size_t>(h - 1 - j) * static_cast<std::size_t>(w) * 4;
    for (int i = 0; i < w; ++i)
      texels[static_cast<std::size_t>(j) * w + i] =
          glm::vec4(row[4 * i], row[4 * i + 1], row[4 * i + 2], row[4 * i + 3]) / 255.0f;
  }
  return make_texture(w, h, std::move(texels), path);
}

}  // namespace shadelab
