// Keeps the memory a request frees for the next one. A 7-panel state
// allocates about 20 MB (frames, diffs, heatmaps, the panels' bytes, the
// answer), freed when it is sent. glibc's defaults give most of that back
// to the kernel (blocks over 128 KiB are mmap'ed and unmapped on free, the
// heap top is trimmed, and each thread has an arena of its own), so every
// state touches fresh pages, and a first touch is a page fault: on the
// 2-core VM this runs on about 18 us a page (9.5 ms to copy a 480x360
// float image into a new buffer against 0.1 ms into a used one), 4700
// faults and ~50 ms of CPU a state (docs/serve.md, "Latency").
#pragma once

namespace shadelab::serve {

// One malloc arena for every thread, blocks up to 32 MiB from the heap,
// and up to 256 MiB of free heap kept. Call before any thread starts.
void reuse_freed_memory();

}  // namespace shadelab::serve
