// The OBJ models a server may read: the regular *.obj files under --models
// DIR, listed once at start. A request names a model by its listed name and
// nothing else is ever opened, so "../x", "/etc/passwd" or a symlink leading
// out of DIR cannot be read: they are not in the list.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace shadelab::serve {

class ModelDir {
 public:
  ModelDir() = default;  // no models
  // Lists `dir` (recursively, at most kMaxModels files). Files whose
  // canonical path lies outside the canonical `dir` (symlinks out) are left
  // out. Throws InputError if `dir` is not a readable directory.
  explicit ModelDir(const std::string& dir);

  // Names relative to DIR with '/' separators, sorted.
  std::vector<std::string> names() const;
  // The canonical path of a listed model, or nothing.
  std::optional<std::string> path_of(const std::string& name) const;
  const std::string& root() const { return root_; }

  static constexpr std::size_t kMaxModels = 1000;

 private:
  std::string root_;
  std::map<std::string, std::string> paths_;  // name -> canonical path
};

}  // namespace shadelab::serve
