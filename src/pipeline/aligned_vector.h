// std::vector whose storage starts on a cache-line boundary. The resolve
// stage loads a vertex's varyings with one vector load; on 64-byte aligned
// storage with a stride of 4 or 8 floats such a load never spans two cache
// lines (glibc's malloc only guarantees 16 bytes).
#pragma once
#include <cstddef>
#include <new>
#include <vector>

namespace shadelab {

template <class T, std::size_t Align = 64>
struct AlignedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{Align})); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t{Align}); }
  friend bool operator==(const AlignedAllocator&, const AlignedAllocator&) { return true; }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace shadelab
