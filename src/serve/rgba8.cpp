#include "serve/rgba8.h"

#include <stdexcept>
#include <string>

namespace shadelab::serve {

std::vector<std::uint8_t> encode_rgba8(int width, int height, const std::vector<glm::vec3>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("encode_rgba8: " + std::to_string(rgb.size()) + " pixels for " + std::to_string(width) +
                                "x" + std::to_string(height));
  std::vector<std::uint8_t> out(rgb.size() * 4);
  std::uint8_t* o = out.data();
  for (const glm::vec3& p : rgb) {
    o[0] = byte_of(p.r);
    o[1] = byte_of(p.g);
    o[2] = byte_of(p.b);
    o[3] = 255;
    o += 4;
  }
  return out;
}

}  // namespace shadelab::serve
