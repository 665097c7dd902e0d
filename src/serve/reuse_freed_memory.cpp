#include "serve/reuse_freed_memory.h"

#include <malloc.h>

namespace shadelab::serve {

void reuse_freed_memory() {
  // Threads' own arenas are a speed-up for allocation-heavy threads; the
  // server's threads allocate a few large buffers per request, and in one
  // arena a buffer freed by one thread is reused by the next request's,
  // whichever thread serves it.
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest (HEAP_MAX_SIZE / 2 on 64 bits)
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace shadelab::serve
