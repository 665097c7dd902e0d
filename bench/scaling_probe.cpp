// What 1 -> 2 threads can give on this machine at best, for the kinds of work
// the pipeline does, independent of shadelab: each thread runs the same fixed
// amount of work on its own data, so "throughput x" is the speed-up a
// perfectly parallel stage of that kind would get.
//
//   scaling_probe            (about 15 s)
//
//   clock       the core clock while running: a chain of dependent integer
//               adds, one cycle each on every x86 core, so adds / second is
//               cycles / second (the VM's /proc/cpuinfo shows the base clock,
//               not the boost clock the cost model in docs/performance.md
//               needs)
//   alu chain   dependent integer multiply-adds (latency-bound, like setup's
//               scalar integer code)
//   fp lanes    independent float vector multiply-adds (throughput-bound, like
//               the shading kernels)
//   chase N KB  dependent loads in a random cycle of N KB per thread (like the
//               rasterizer's and resolve stage's accesses to tile buffers and
//               setup records that live in L1, L2 or memory)
//
// If two hardware threads share a core (SMT) or its caches, the fp and chase
// rows show it: per-thread time grows when the other thread runs. Each row is
// the best of 3 runs, since the machine is shared.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

// 16 dependent adds an iteration: the loop's own increment and branch run
// beside them on other ALUs, so an iteration takes 16 cycles.
std::uint64_t add_chain(std::uint64_t iterations) {
  std::uint64_t x = 0;
  for (std::uint64_t i = 0; i < iterations; ++i) {
    asm volatile(
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
        : "+r"(x));
  }
  return x;
}

std::uint64_t alu_chain(std::uint64_t n, std::uint64_t seed) {
  std::uint64_t x = seed;
  for (std::uint64_t i = 0; i < n; ++i) x = x * 6364136223846793005ull + 1442695040888963407ull;
  return x;
}

typedef float F4 __attribute__((vector_size(16)));  // one SSE register (baseline build)

float fp_lanes(std::uint64_t n) {
  F4 a[12];
  for (int k = 0; k < 12; ++k) a[k] = F4{} + static_cast<float>(k);
  const F4 m = F4{} + 0.9999999f, c = F4{} + 1e-7f;
  for (std::uint64_t i = 0; i < n; ++i) {
    for (int k = 0; k < 12; ++k) a[k] = a[k] * m + c;
    // Keeps the twelve independent chains in registers and in the loop.
    asm volatile("" : "+x"(a[0]), "+x"(a[1]), "+x"(a[2]), "+x"(a[3]), "+x"(a[4]), "+x"(a[5]));
    asm volatile("" : "+x"(a[6]), "+x"(a[7]), "+x"(a[8]), "+x"(a[9]), "+x"(a[10]), "+x"(a[11]));
  }
  float s = 0;
  for (int k = 0; k < 12; ++k)
    for (int l = 0; l < 4; ++l) s += a[k][l];
  return s;
}

// A random cyclic permutation: every load depends on the previous one.
std::vector<std::uint32_t> make_cycle(std::size_t n, unsigned seed) {
  std::vector<std::uint32_t> order(n), next(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin() + 1, order.end(), std::mt19937(seed));
  for (std::size_t i = 0; i < n; ++i) next[order[i]] = order[(i + 1) % n];
  return next;
}

std::uint32_t chase(const std::vector<std::uint32_t>& next, std::uint64_t steps) {
  std::uint32_t i = 0;
  for (std::uint64_t s = 0; s < steps; ++s) i = next[i];
  return i;
}

// Milliseconds for `threads` threads each running body(thread index) once.
template <class Body>
double run(int threads, Body body) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
#pragma omp parallel num_threads(threads)
    body(omp_get_thread_num());
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return best;
}

volatile std::uint64_t g_sink;

void report(const char* name, double t1, double t2) {
  // Each thread did the same work: throughput ratio = 2 t1 / t2.
  std::printf("%-14s 1 thread %8.1f ms   2 threads %8.1f ms   per-thread slowdown %5.2fx   throughput x%.2f\n", name,
              t1, t2, t2 / t1, 2.0 * t1 / t2);
}

}  // namespace

int main() {
  std::printf("scaling_probe: %d hardware threads; each row: the same work per thread, run by 1 and by 2 threads\n",
              omp_get_num_procs());
  {
    const std::uint64_t n = 100'000'000;  // 1.6 G cycles: about 0.5 s
    const auto body = [&](int) { g_sink = add_chain(n); };
    const double t1 = run(1, body), t2 = run(2, body);
    report("clock", t1, t2);
    std::printf("%-14s %.2f GHz with 1 thread running, %.2f GHz with 2\n", "", 16.0 * static_cast<double>(n) / (t1 * 1e6),
                16.0 * static_cast<double>(n) / (t2 * 1e6));
  }
  {
    const std::uint64_t n = 200'000'000;
    const auto body = [&](int t) { g_sink = alu_chain(n, static_cast<std::uint64_t>(t) + 1); };
    report("alu chain", run(1, body), run(2, body));
  }
  {
    const std::uint64_t n = 40'000'000;
    const auto body = [&](int) { g_sink = static_cast<std::uint64_t>(fp_lanes(n)); };
    report("fp lanes", run(1, body), run(2, body));
  }
  for (const std::size_t kb : {24u, 40u, 256u, 768u, 65536u}) {
    const std::size_t n = kb * 1024 / sizeof(std::uint32_t);
    const std::vector<std::uint32_t> cycles[2] = {make_cycle(n, 1), make_cycle(n, 2)};
    const std::uint64_t steps = kb >= 65536 ? 5'000'000 : 30'000'000;
    const auto body = [&](int t) { g_sink = chase(cycles[t], steps); };
    char name[32];
    std::snprintf(name, sizeof name, "chase %zu KB", kb);
    const double t1 = run(1, body), t2 = run(2, body);
    report(name, t1, t2);
    std::printf("%-14s %.2f ns a load alone, %.2f ns with the other thread running\n", "", t1 * 1e6 / static_cast<double>(steps),
                t2 * 1e6 / static_cast<double>(steps));
  }
  return 0;
}
