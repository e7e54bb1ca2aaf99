// The monotone priority queue under every shortest-path search of the loop basis
// (src/radix_heap.h, internal): pops against a sorted reference, in Dijkstra-like use
// (pushes never below the last key popped) and with ties, zeros, huge ranges,
// subnormals and infinity; reuse after clear(); a fixed order among equal keys.
#include "../src/radix_heap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstddef>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

using pcl_loops::detail::RadixHeap;

// Runs a random monotone workload; returns the popped (key, value) sequence.
std::vector<std::pair<double, int>>
randomWorkload(RadixHeap& heap, unsigned seed, int steps)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::multiset<double> reference;
  std::map<int, double> key_of;
  std::vector<std::pair<double, int>> popped;
  double last = 0.0;
  int next_value = 0;
  for (int s = 0; s < steps; ++s) {
    const double u = unit(rng);
    if (u < 0.55 || reference.empty()) {
      // A key at or above the last one popped: equal (ties), the next double, a small or
      // a huge step.
      double key = last;
      const double kind = unit(rng);
      if (kind < 0.15)
        key = last;
      else if (kind < 0.25)
        key = std::nextafter(last, std::numeric_limits<double>::infinity());
      else if (kind < 0.8)
        key = last + unit(rng) * 0.01;
      else if (kind < 0.97)
        key = last + unit(rng) * 1e6;
      else
        key = std::numeric_limits<double>::infinity();
      heap.push(key, next_value);
      key_of[next_value] = key;
      reference.insert(key);
      ++next_value;
    }
    else {
      EXPECT_FALSE(heap.empty());
      const auto top = heap.pop();
      EXPECT_EQ(top.first, *reference.begin()) << "step " << s;
      EXPECT_EQ(key_of.at(top.second), top.first) << "the value popped was pushed with another key";
      reference.erase(reference.begin());
      key_of.erase(top.second);
      last = top.first; // (after an infinite key, only infinite ones may follow)
      popped.push_back(top);
    }
  }
  while (!reference.empty()) {
    const auto top = heap.pop();
    EXPECT_EQ(top.first, *reference.begin());
    EXPECT_EQ(key_of.at(top.second), top.first);
    reference.erase(reference.begin());
    key_of.erase(top.second);
    popped.push_back(top);
  }
  EXPECT_TRUE(heap.empty());
  return popped;
}

TEST(RadixHeap, PopsTheMinimumUnderMonotonePushes)
{
  for (unsigned seed = 1; seed <= 20; ++seed) {
    RadixHeap heap;
    const auto popped = randomWorkload(heap, seed, 4000);
    for (std::size_t i = 1; i < popped.size(); ++i)
      ASSERT_LE(popped[i - 1].first, popped[i].first) << "seed " << seed;
  }
}

TEST(RadixHeap, DrainsABatchInSortedOrder)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RadixHeap heap;
  std::vector<double> keys;
  for (int i = 0; i < 10000; ++i) {
    // Keys across many binary orders of magnitude, zeros and subnormals included.
    double k = unit(rng) * std::pow(10.0, static_cast<int>(unit(rng) * 40) - 20);
    if (i % 97 == 0)
      k = 0.0;
    if (i % 101 == 0)
      k = std::numeric_limits<double>::denorm_min() * (1 + i % 5);
    keys.push_back(k);
    heap.push(k, i);
  }
  std::vector<double> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> seen(keys.size(), 0);
  for (double expected : sorted) {
    ASSERT_FALSE(heap.empty());
    const auto top = heap.pop();
    ASSERT_EQ(top.first, expected);
    ASSERT_EQ(keys[static_cast<std::size_t>(top.second)], expected);
    ASSERT_FALSE(seen[static_cast<std::size_t>(top.second)]) << "a value popped twice";
    seen[static_cast<std::size_t>(top.second)] = 1;
  }
  EXPECT_TRUE(heap.empty());
}

TEST(RadixHeap, ClearStartsOverBelowTheLastKey)
{
  RadixHeap heap;
  heap.push(5.0, 1);
  heap.push(7.0, 2);
  heap.push(1e9, 3);
  EXPECT_EQ(heap.pop().second, 1); // last key now 5
  heap.clear();
  EXPECT_TRUE(heap.empty());
  // After clear() the keys may start below the previous ones again.
  heap.push(2.0, 4);
  heap.push(0.5, 5);
  heap.push(3.0, 6);
  EXPECT_EQ(heap.pop(), std::make_pair(0.5, 5));
  EXPECT_EQ(heap.pop(), std::make_pair(2.0, 4));
  EXPECT_EQ(heap.pop(), std::make_pair(3.0, 6));
  EXPECT_TRUE(heap.empty());
  // And a cleared heap behaves like a new one (same workload, same pops).
  RadixHeap fresh;
  heap.push(1.0, 9);
  heap.clear();
  const auto a = randomWorkload(heap, 3, 2000);
  const auto b = randomWorkload(fresh, 3, 2000);
  EXPECT_EQ(a, b);
}

TEST(RadixHeap, EqualKeysComeOutInAFixedOrder)
{
  // The searches' trees (and so the loops reported) depend on the order among equal
  // keys: it must follow from the pushes alone.
  auto run = [] {
    RadixHeap heap;
    std::vector<int> order;
    for (int i = 0; i < 50; ++i)
      heap.push(1.0 + (i % 3), i);
    for (int i = 0; i < 20; ++i)
      order.push_back(heap.pop().second);
    for (int i = 50; i < 80; ++i)
      heap.push(2.0 + (i % 2), i);
    while (!heap.empty())
      order.push_back(heap.pop().second);
    return order;
  };
  const auto first = run();
  EXPECT_EQ(first.size(), 80u);
  EXPECT_EQ(first, run());
  std::set<int> distinct(first.begin(), first.end());
  EXPECT_EQ(distinct.size(), 80u);
}

// The queue as it was before its buckets became chunk lists: one std::vector per
// bucket. The chunk lists must give the same pops in the same order (the searches'
// trees, and so the loops reported, follow the order among equal keys).
class VectorBucketHeap
{
public:
  void clear()
  {
    for (auto& b : buckets_)
      b.clear();
    last_ = 0;
    size_ = 0;
  }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const
  {
    std::size_t n = 0;
    for (const auto& b : buckets_)
      n += b.capacity();
    return n;
  }
  void push(double key, int value)
  {
    std::uint64_t k;
    std::memcpy(&k, &key, sizeof k);
    buckets_[bucketOf(k)].push_back({k, value});
    ++size_;
  }
  std::pair<double, int> pop()
  {
    if (buckets_[0].empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty())
        ++i;
      std::uint64_t m = buckets_[i][0].first;
      for (const auto& e : buckets_[i])
        m = std::min(m, e.first);
      last_ = m;
      for (const auto& e : buckets_[i])
        buckets_[bucketOf(e.first)].push_back(e);
      buckets_[i].clear();
    }
    const auto e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    double key;
    std::memcpy(&key, &e.first, sizeof key);
    return {key, e.second};
  }

private:
  std::size_t bucketOf(std::uint64_t k) const
  {
    return k == last_ ? 0 : static_cast<std::size_t>(64 - __builtin_clzll(k ^ last_));
  }
  std::vector<std::pair<std::uint64_t, int>> buckets_[65];
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

TEST(RadixHeap, PopsInTheOrderOfOneVectorPerBucket)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RadixHeap heap;
  VectorBucketHeap reference;
  for (int round = 0; round < 6; ++round) {
    // Batches of several hundred entries with many ties (a few distinct steps), so that
    // buckets take several chunks of 64 and bucket 0 holds long runs of equal keys.
    double last = 0.0;
    int value = 0;
    for (int step = 0; step < 3000; ++step) {
      if (unit(rng) < 0.1 || reference.empty()) {
        // Keys on a coarse grid ahead of the last one (ties), rarely the last one itself.
        const int n = 1 + static_cast<int>(unit(rng) * (round % 2 ? 300 : 20));
        const double grid = round < 3 ? 0.25 : 1e-3 * (1 + unit(rng));
        for (int j = 0; j < n; ++j) {
          const double k = last + (unit(rng) < 0.05 ? 0.0 : grid * (1 + std::floor(unit(rng) * 3)));
          heap.push(k, value);
          reference.push(k, value);
          ++value;
        }
      }
      else {
        ASSERT_FALSE(heap.empty());
        const auto a = heap.pop();
        const auto b = reference.pop();
        ASSERT_EQ(a, b) << "round " << round << ", step " << step;
        last = a.first;
      }
    }
    if (round % 2 == 0) {
      while (!reference.empty()) {
        ASSERT_FALSE(heap.empty());
        ASSERT_EQ(heap.pop(), reference.pop());
      }
      EXPECT_TRUE(heap.empty());
    }
    // Odd rounds leave entries behind: clear() must drop them all.
    heap.clear();
    reference.clear();
  }
}

TEST(RadixHeap, BucketsOfWholeChunks)
{
  // Equal keys filling whole chunks of 64 (the bucket's last chunk full: its end may be
  // the start of its first chunk in memory, which must not read as an empty bucket),
  // straight into bucket 0 or through a refill, against the reference.
  for (int n : {64, 128, 192, 256, 65, 127}) {
    for (bool through_refill : {false, true}) {
      RadixHeap heap;
      VectorBucketHeap reference;
      const double key = through_refill ? 1.0 : 0.0;
      for (int i = 0; i < n; ++i) {
        heap.push(key, i);
        reference.push(key, i);
      }
      heap.push(2.0, n);
      reference.push(2.0, n);
      for (int i = 0; i <= n; ++i) {
        ASSERT_FALSE(heap.empty()) << n;
        ASSERT_EQ(heap.pop(), reference.pop()) << "n " << n << ", pop " << i;
      }
      EXPECT_TRUE(heap.empty());
    }
  }
}

TEST(RadixHeap, HoldsRoomForTheLargestQueueNotForEveryBucketsLargest)
{
  // A Dijkstra-like sweep: a frontier of ~F keys just ahead of the last popped key,
  // crossing many binary orders of magnitude, so that most of the queue passes through
  // some 30 buckets in turn. One vector per bucket kept each bucket's own largest fill
  // (about ten times F); the chunks are shared.
  RadixHeap heap;
  VectorBucketHeap reference; // the same workload, to show what it costs there
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int F = 2000;
  for (int i = 0; i < F; ++i) {
    const double k = unit(rng) * 1e-3;
    heap.push(k, i);
    reference.push(k, i);
  }
  for (int step = 0; step < 200000; ++step) {
    const auto top = heap.pop();
    ASSERT_EQ(top, reference.pop());
    // Each pop pushes one key a little ahead (a relaxed neighbour): the queue stays F.
    const double k = top.first * (1.0 + 0.01 * unit(rng)) + 1e-4 * unit(rng);
    heap.push(k, top.second);
    reference.push(k, top.second);
  }
  const std::size_t bound = F + 65 * 64 + 8 * 64; // + a slab's worth of chunks
  EXPECT_GT(heap.capacity(), 0u);
  EXPECT_LE(heap.capacity(), bound);
  EXPECT_GT(reference.capacity(), 2 * bound) << "the workload does not show the vectors' growth";
}

} // namespace
