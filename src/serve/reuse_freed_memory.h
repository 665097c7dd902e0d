// Keeps the memory a request frees for the next one. A 7-panel state
// allocates about 20 MB (frames, diffs, heatmaps, PNGs, the answer), freed
// once it is sent. glibc's defaults give most of that back to the kernel
// (blocks over 128 KiB are mmap'ed and unmapped on free, the heap top is
// trimmed, each thread has an arena of its own), so every state would touch
// fresh pages, and a first touch is a page fault, which on the VM this runs
// on costs more than the state's rendering (docs/serve.md, "Latency").
#pragma once

namespace shadelab::serve {

// One malloc arena for every thread, blocks up to 32 MiB from the heap,
// and up to 256 MiB of free heap kept. Call before any thread starts.
void reuse_freed_memory();

}  // namespace shadelab::serve
