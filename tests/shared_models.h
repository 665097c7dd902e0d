// The real OBJ models of ../shared/models (SHADELAB_SHARED_MODELS), for the
// tests that run on them; empty when the folder is absent, and those tests
// then skip with a message.
#pragma once
#include <algorithm>
#include <filesystem>
#include <system_error>
#include <vector>

namespace shadelab::testing {

// Every .obj below the folder, sorted (so test output is in a stable order).
inline std::vector<std::filesystem::path> shared_models() {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  const fs::path root(SHADELAB_SHARED_MODELS);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root, ec))
    if (e.path().extension() == ".obj") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace shadelab::testing
