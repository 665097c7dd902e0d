// OwnedRanges (src/pipeline/owned_ranges.h) shares numbered work items
// between threads: every item exactly once, whatever the item and thread
// counts, whichever threads run; each thread first takes its own part in
// order; a thread that never asks leaves its part to the others.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "pipeline/owned_ranges.h"

using shadelab::OwnedRanges;

namespace {

// Runs `active` of `threads` threads over the items; returns how often each
// item was taken and, per thread, the items it took in order.
std::vector<int> run(std::uint32_t n, int threads, int active, std::vector<std::vector<std::uint32_t>>* taken_by) {
  OwnedRanges ranges(n, threads);
  std::vector<std::atomic<int>> count(n);
  std::vector<std::vector<std::uint32_t>> taken(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  std::atomic<int> ready{0};
  for (int t = 0; t < active; ++t)
    pool.emplace_back([&, t] {
      ready.fetch_add(1);
      while (ready.load() < active) std::this_thread::yield();  // start together, so that parts are contended
      for (std::uint32_t item; ranges.next(t, item);) {
        EXPECT_LT(item, n);
        if (item < n) count[item].fetch_add(1);
        taken[static_cast<std::size_t>(t)].push_back(item);
      }
    });
  for (auto& th : pool) th.join();
  if (taken_by) *taken_by = taken;
  std::vector<int> out(n);
  for (std::uint32_t i = 0; i < n; ++i) out[i] = count[i].load();
  return out;
}

}  // namespace

TEST(OwnedRanges, EveryItemExactlyOnceForAnyCounts) {
  for (std::uint32_t n : {0u, 1u, 2u, 3u, 7u, 64u, 245u, 10000u})
    for (int threads : {1, 2, 3, 8})
      for (int round = 0; round < 5; ++round) {
        SCOPED_TRACE("n " + std::to_string(n) + ", threads " + std::to_string(threads));
        const std::vector<int> count = run(n, threads, threads, nullptr);
        for (std::uint32_t i = 0; i < n; ++i) ASSERT_EQ(count[i], 1) << "item " << i;
      }
}

TEST(OwnedRanges, AThreadThatNeverRunsLeavesItsPartToTheOthers) {
  for (int threads : {2, 3, 8}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::vector<std::vector<std::uint32_t>> taken;
    const std::vector<int> count = run(1000, threads, threads - 1, &taken);  // the last thread never asks
    for (std::uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(count[i], 1) << "item " << i;
  }
}

TEST(OwnedRanges, AThreadAloneTakesItsOwnPartInOrderThenTheOthersFromTheirEnds) {
  OwnedRanges ranges(10, 2);  // parts [0, 5) and [5, 10)
  std::vector<std::uint32_t> got;
  for (std::uint32_t item; ranges.next(1, item);) got.push_back(item);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{5, 6, 7, 8, 9, 4, 3, 2, 1, 0}));
  std::uint32_t item = 0;
  EXPECT_FALSE(ranges.next(0, item));
}

TEST(OwnedRanges, ThreadsWithoutAPartOnlyTakeFromTheEnds) {
  OwnedRanges ranges(6, 2);  // parts [0, 3) and [3, 6); thread 5 has none
  std::vector<std::uint32_t> got;
  for (std::uint32_t item; ranges.next(5, item);) got.push_back(item);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{2, 1, 0, 5, 4, 3}));
  OwnedRanges one(3, 0);  // no thread count: one part
  got.clear();
  for (std::uint32_t item; one.next(0, item);) got.push_back(item);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0, 1, 2}));
}
