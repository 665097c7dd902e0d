// A bounded queue in front of the renderer. cpp-httplib 0.11 hands requests
// to a worker pool whose task queue has no bound, so under a flood every
// request would wait its turn however long that takes. Here at most
// `slots` renders run at once and at most `capacity` wait; a request that
// finds the queue full, or is still waiting when its deadline passes, is
// refused at once (HTTP 503) instead of piling up.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>

namespace shadelab::serve {

class RenderQueue {
 public:
  using Clock = std::chrono::steady_clock;
  RenderQueue(int slots, std::size_t capacity);

  // Holds a render slot while it lives.
  class Slot {
   public:
    explicit Slot(RenderQueue* q) : q_(q) {}
    Slot(Slot&& o) noexcept : q_(o.q_) { o.q_ = nullptr; }
    Slot& operator=(Slot&&) = delete;
    ~Slot();
    explicit operator bool() const { return q_ != nullptr; }

   private:
    RenderQueue* q_;
  };

  // A slot, or an empty Slot when the queue is full or the deadline passes first.
  Slot acquire(Clock::time_point deadline);

  std::size_t waiting() const;
  int running() const;

 private:
  void release();
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  int slots_;
  std::size_t capacity_;
  int running_ = 0;
  std::size_t waiting_ = 0;
};

}  // namespace shadelab::serve
