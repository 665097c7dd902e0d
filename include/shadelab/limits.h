// Resource limits for untrusted input. Each has a default and a CLI flag to
// raise it (see `shadelab render --help`); a request over a limit fails before
// anything large is allocated, with the number it would need.
#pragma once
#include <cstdint>

namespace shadelab {

struct Limits {
  std::uint64_t max_file_bytes = 1ull << 30;        // --max-file-mb: any input file (1 GiB)
  std::uint64_t max_line_bytes = 1ull << 20;        // --max-line: one line of an OBJ/MTL file (1 MiB)
  std::uint64_t max_polygon_corners = 1024;         // --max-corners: corners of one face
  std::uint64_t max_triangles = 50'000'000;         // --max-triangles: after triangulation
  std::uint64_t max_memory_bytes = 8ull << 30;      // --max-memory-mb: estimated mesh + frame memory (8 GiB)
  int max_image_side = 16384;                       // --max-size: width and height
};

}  // namespace shadelab
