#include "serve/reuse_freed_memory.h"

#include <cstdlib>  // any C library header: defines __GLIBC__ under glibc
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace shadelab::serve {

void reuse_freed_memory() {
#if defined(__GLIBC__)
  // Threads' own arenas are a speed-up for allocation-heavy threads; the
  // server's threads allocate a few large buffers per request, and in one
  // arena a buffer freed by one thread is reused by the next request's,
  // whichever thread serves it. Small blocks still come from each thread's
  // cache (tcache), so the one arena's lock is taken per large buffer.
  // Settings are hints: a failure (0 returned) only loses the reuse.
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest (HEAP_MAX_SIZE / 2 on 64 bits)
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace shadelab::serve
