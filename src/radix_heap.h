/*
 * pcl_loops — the monotone priority queue of the shortest-path searches (topology.cpp).
 * Internal header: not installed.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace pcl_loops {
namespace detail {

/** Monotone priority queue (radix heap) for Dijkstra: keys are non-negative doubles,
 *  ordered like their bit patterns, and never below the last key popped. */
class RadixHeap
{
public:
  void
  clear()
  {
    for (std::uint64_t m = used_; m; m &= m - 1)
      buckets_[__builtin_ctzll(m)].clear();
    buckets_[64].clear();
    used_ = 0;
    last_ = 0;
    size_ = 0;
  }
  bool
  empty() const
  {
    return size_ == 0;
  }
  void
  push(double key, int value)
  {
    const std::uint64_t k = bits(key);
    put(bucketOf(k), {k, value});
    ++size_;
  }
  /** Pops a minimum (the heap must not be empty); returns its key and value. Among
   *  equal keys the order is fixed by the pushes (no dependence on addresses). */
  std::pair<double, int>
  pop()
  {
    if (buckets_[0].empty()) {
      // The first non-empty bucket (a bit per bucket: with double keys the scan would
      // pass some 40 empty ones, the mantissa's high bits, every time).
      const std::uint64_t rest = used_ & ~std::uint64_t(1);
      const std::size_t i = rest ? static_cast<std::size_t>(__builtin_ctzll(rest)) : 64;
      std::uint64_t m = buckets_[i][0].first;
      for (const auto& e : buckets_[i])
        m = std::min(m, e.first);
      last_ = m;
      if (i < 64)
        used_ &= ~(std::uint64_t(1) << i);
      for (const auto& e : buckets_[i])
        put(bucketOf(e.first), e); // to a lower bucket than i
      buckets_[i].clear();
    }
    const auto e = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    double key;
    std::memcpy(&key, &e.first, sizeof(key));
    return {key, e.second};
  }

private:
  static std::uint64_t
  bits(double x)
  {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof(u));
    return u;
  }
  std::size_t
  bucketOf(std::uint64_t k) const
  {
    return k == last_ ? 0 : static_cast<std::size_t>(64 - __builtin_clzll(k ^ last_));
  }
  void
  put(std::size_t b, std::pair<std::uint64_t, int> e)
  {
    buckets_[b].push_back(e);
    if (b < 64)
      used_ |= std::uint64_t(1) << b;
  }
  std::vector<std::pair<std::uint64_t, int>> buckets_[65];
  std::uint64_t used_ = 0; // bit b > 0: buckets_[b] is not empty (bit 0 may stay set)
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

} // namespace detail
} // namespace pcl_loops
