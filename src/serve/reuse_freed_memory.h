// Keeps the memory a request frees for the next one. A state allocates its
// frames, diffs, heatmaps, PNGs and the answer, and frees them once it is
// sent. glibc's defaults give most of that back to the kernel (blocks over
// 128 KiB are mmap'ed and unmapped on free, the heap top is trimmed, each
// thread has an arena of its own), so every state would touch fresh pages,
// and a first touch is a page fault, which on a VM can cost more than the
// state's rendering (docs/serve.md, "Latency"). The price: the server's
// resident memory stays at its largest request's (up to the 256 MiB kept).
// Without glibc it does nothing.
#pragma once

namespace shadelab::serve {

// One malloc arena for every thread, blocks up to 32 MiB from the heap,
// and up to 256 MiB of free heap kept. Call before any thread starts: a
// thread that already has an arena of its own keeps it.
void reuse_freed_memory();

}  // namespace shadelab::serve
