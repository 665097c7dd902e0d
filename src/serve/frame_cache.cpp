#include "serve/frame_cache.h"

namespace shadelab::serve {

std::shared_ptr<const CachedFrame> FrameCache::get(const std::string& key) {
  std::lock_guard lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->first == key) {
      entries_.splice(entries_.begin(), entries_, it);
      return entries_.front().second;
    }
  return nullptr;
}

void FrameCache::put(const std::string& key, std::shared_ptr<const CachedFrame> frame) {
  const std::size_t size = bytes_of(*frame);
  if (size > max_bytes_) return;
  std::lock_guard lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->first == key) {
      bytes_ -= bytes_of(*it->second);
      entries_.erase(it);
      break;
    }
  entries_.emplace_front(key, std::move(frame));
  bytes_ += size;
  while (bytes_ > max_bytes_) {
    bytes_ -= bytes_of(*entries_.back().second);
    entries_.pop_back();
  }
}

}  // namespace shadelab::serve
