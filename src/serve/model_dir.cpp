#include "serve/model_dir.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "shadelab/error.h"

namespace shadelab::serve {
namespace fs = std::filesystem;

namespace {

bool inside(const fs::path& root, const fs::path& p) {
  const auto [r, q] = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
  return r == root.end();
}

bool is_obj(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj";
}

}  // namespace

ModelDir::ModelDir(const std::string& dir) {
  std::error_code ec;
  const fs::path root = fs::canonical(dir, ec);
  if (ec || !fs::is_directory(root, ec)) throw InputError(dir, 0, "--models: not a readable directory");
  root_ = root.string();
  // Symlinked folders are not followed; a symlinked file is kept only when
  // its target is inside DIR.
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw InputError(dir, 0, "--models: cannot list: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const fs::path p = it->path();
    if (!is_obj(p)) continue;
    const fs::path target = fs::canonical(p, ec);
    if (ec || !fs::is_regular_file(target, ec) || !inside(root, target)) {
      ec.clear();
      continue;
    }
    paths_.emplace(p.lexically_relative(root).generic_string(), target.string());  // the name as listed, not the target
    if (paths_.size() >= kMaxModels) break;
  }
}

std::vector<std::string> ModelDir::names() const {
  std::vector<std::string> out;
  for (const auto& [name, path] : paths_) out.push_back(name);
  return out;
}

std::optional<std::string> ModelDir::path_of(const std::string& name) const {
  const auto it = paths_.find(name);
  if (it == paths_.end()) return std::nullopt;
  return it->second;
}

}  // namespace shadelab::serve
