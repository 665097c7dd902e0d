// The last few rendered frames, by what determined them. The page asks for
// each mode's panel and its heatmap separately, and every heatmap needs the
// same exact render: without a cache one slider step costs 6 mesh renders
// and 7 ray casts; with it, 3 and 1. Bounded by bytes; the oldest goes first.
#pragma once
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "shadelab/diff.h"
#include "shadelab/image_io.h"

namespace shadelab::serve {

struct CachedFrame {
  Image image;
  Coverage coverage;
  double ms = 0;  // how long the render took when it was made
};

class FrameCache {
 public:
  explicit FrameCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  std::shared_ptr<const CachedFrame> get(const std::string& key);
  void put(const std::string& key, std::shared_ptr<const CachedFrame> frame);

 private:
  static std::size_t bytes_of(const CachedFrame& f) { return f.image.rgb.size() * sizeof(glm::vec3) + f.coverage.size(); }
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const CachedFrame>>> entries_;  // newest first
  std::size_t bytes_ = 0, max_bytes_;
};

}  // namespace shadelab::serve
