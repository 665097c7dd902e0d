#include "serve/render_queue.h"

namespace shadelab::serve {

RenderQueue::RenderQueue(int slots, std::size_t capacity) : slots_(slots < 1 ? 1 : slots), capacity_(capacity) {}

RenderQueue::Slot::~Slot() {
  if (q_) q_->release();
}

RenderQueue::Slot RenderQueue::acquire(Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  if (running_ < slots_ && waiting_ == 0) {
    ++running_;
    return Slot(this);
  }
  if (waiting_ >= capacity_) return Slot(nullptr);
  ++waiting_;
  const bool got = freed_.wait_until(lock, deadline, [&] { return running_ < slots_; });
  --waiting_;
  if (!got) return Slot(nullptr);
  ++running_;
  return Slot(this);
}

void RenderQueue::release() {
  {
    std::lock_guard lock(mutex_);
    --running_;
  }
  freed_.notify_one();
}

std::size_t RenderQueue::waiting() const {
  std::lock_guard lock(mutex_);
  return waiting_;
}

int RenderQueue::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

}  // namespace shadelab::serve
