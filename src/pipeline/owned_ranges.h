// How the per-frame stages that run over numbered work items (vertex
// blocks, triangle chunks) share them between threads: item range [0, n)
// is cut into one contiguous part per thread, in thread order; a thread
// takes items from the front of its own part and, once that is empty, from
// the back of the others' parts. Every item is taken exactly once.
//
// Why not OpenMP's dynamic schedule: with the same cut in every stage and
// every frame, the vertices a thread transforms are the ones its triangle
// chunks use (triangles are ordered like their vertices in most meshes), so
// the lines the vertex stage writes are read by the core that wrote them;
// moving them between cores costs more than the stage's arithmetic on the
// VM this was measured on (docs/performance.md). Why not a static schedule:
// a thread the machine does not run would hold back its whole part; here
// the others take it over from its end.
//
// Results do not depend on who takes an item: each item's work is
// independent and writes only its own outputs.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

namespace shadelab {

class OwnedRanges {
 public:
  // Items [0, n) for `threads` parts (at least one).
  OwnedRanges(std::uint32_t n, int threads)
      : threads_(threads > 0 ? threads : 1), parts_(std::make_unique<Part[]>(static_cast<std::size_t>(threads_))) {
    const auto parts = static_cast<std::uint64_t>(threads_);
    for (std::uint64_t t = 0; t < parts; ++t) {
      const std::uint64_t lo = std::uint64_t{n} * t / parts, hi = std::uint64_t{n} * (t + 1) / parts;
      parts_[t].front_back.store(lo | (hi << 32), std::memory_order_relaxed);
    }
  }

  // The next item for thread `me`: from its own part's front, else from
  // another part's back (a thread without a part, me >= threads, only
  // takes from backs). False when none is left.
  bool next(int me, std::uint32_t& item) {
    const int own = me >= 0 && me < threads_ ? me : -1;
    if (own >= 0 && take(own, false, item)) return true;
    for (int k = 0; k < threads_; ++k)
      if (k != own && take(k, true, item)) return true;
    return false;
  }

 private:
  // front (low 32 bits) and back (high 32 bits, one past the last item) of
  // a part in one word, so that its owner and a thief never take the same
  // item; its own cache line, so that parts do not share one.
  struct alignas(64) Part {
    std::atomic<std::uint64_t> front_back{0};
  };

  bool take(int part, bool from_back, std::uint32_t& item) {
    std::atomic<std::uint64_t>& fb = parts_[static_cast<std::size_t>(part)].front_back;
    std::uint64_t cur = fb.load(std::memory_order_relaxed);
    for (;;) {
      const auto front = static_cast<std::uint32_t>(cur), back = static_cast<std::uint32_t>(cur >> 32);
      if (front >= back) return false;
      const std::uint64_t next = from_back ? (std::uint64_t{front} | (std::uint64_t{back - 1} << 32))
                                           : (std::uint64_t{front + 1} | (std::uint64_t{back} << 32));
      if (fb.compare_exchange_weak(cur, next, std::memory_order_relaxed)) {
        item = from_back ? back - 1 : front;
        return true;
      }
    }
  }

  int threads_;
  std::unique_ptr<Part[]> parts_;
};

}  // namespace shadelab
