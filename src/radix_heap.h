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
#include <memory>
#include <utility>
#include <vector>

namespace pcl_loops {
namespace detail {

/** Monotone priority queue (radix heap) for Dijkstra: keys are non-negative doubles,
 *  ordered like their bit patterns, and never below the last key popped.
 *
 *  Each bucket is a list of fixed chunks of 64 entries, taken from the queue's own
 *  free chunks (allocated in slabs) and given back as soon as the bucket no longer
 *  needs them; an empty bucket keeps its first chunk. (With a std::vector per bucket,
 *  each kept the capacity of its own largest fill: a search passes through some 30
 *  buckets and most of the queue sits in each of them at some point, so the vectors
 *  held about 10 times the largest queue, e.g. 10-12 k entries for 1.1-1.2 k queued at
 *  once on the 4k mug at 8 x.) The entries keep the order they had with one vector per
 *  bucket: appended at a bucket's end, bucket 0 taken from its end, the others read
 *  first to last. */
class alignas(64) RadixHeap
{
public:
  // Not copied or moved: the buckets' pointers point into the chunks it owns.
  RadixHeap() = default;
  RadixHeap(const RadixHeap&) = delete;
  RadixHeap& operator=(const RadixHeap&) = delete;

  void
  clear()
  {
    release(0);
    release(64);
    for (std::uint64_t m = used_ & ~std::uint64_t(1); m; m &= m - 1)
      release(static_cast<std::size_t>(__builtin_ctzll(m)));
    used_ = 0;
    last_ = 0;
    size_ = 0;
  }
  bool
  empty() const
  {
    return size_ == 0;
  }
  /** Entries the queue has room for (its chunks): at most 64 per bucket used plus the
   *  most entries queued at once, rounded up to chunks of 64 and to slabs of 8 chunks. */
  std::size_t
  capacity() const
  {
    return owned_.size() * kSlab * kChunk;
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
    // Empty: its last chunk is its first, and empty. (Not tail == head alone: the end of
    // a full last chunk may be the start of the first one in memory.)
    if (tail_[0] == begin_[0] && begin_[0] == head_[0])
      refill();
    const Entry e = *--tail_[0];
    if (tail_[0] == begin_[0] && begin_[0] != head_[0]) // the last chunk is empty
      dropLastChunk(0);
    --size_;
    double key;
    std::memcpy(&key, &e.first, sizeof(key));
    return {key, e.second};
  }

private:
  using Entry = std::pair<std::uint64_t, int>;
  static constexpr std::size_t kChunk = 64; // entries per chunk (1 KB)
  static constexpr std::size_t kSlab = 8;   // chunks per allocation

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
  /** Bucket 0 is empty: the first non-empty bucket's entries go to lower buckets, the
   *  least of them to bucket 0. (Out of line, like the chunk hand-overs: push and pop
   *  stay small where they are inlined.) */
  __attribute__((noinline)) void
  refill()
  {
    // The first non-empty bucket (a bit per bucket: with double keys the scan would
    // pass some 40 empty ones, the mantissa's high bits, every time).
    const std::uint64_t rest = used_ & ~std::uint64_t(1);
    const std::size_t i = rest ? static_cast<std::size_t>(__builtin_ctzll(rest)) : 64;
    std::vector<Entry*>& ch = chunks_[i];
    const std::size_t nch = ch.size();
    const Entry* const tail = tail_[i];
    std::uint64_t m = head_[i]->first;
    if (nch == 1) { // the common case: one chunk
      for (const Entry* x = head_[i]; x != tail; ++x)
        m = std::min(m, x->first);
      last_ = m;
      if (i < 64)
        used_ &= ~(std::uint64_t(1) << i);
      for (const Entry* x = head_[i]; x != tail; ++x)
        put(bucketOf(x->first), *x);
      tail_[i] = head_[i];
      return;
    }
    for (std::size_t c = 0; c < nch; ++c)
      for (const Entry *x = ch[c], *xe = c + 1 < nch ? x + kChunk : tail; x != xe; ++x)
        m = std::min(m, x->first);
    last_ = m;
    if (i < 64)
      used_ &= ~(std::uint64_t(1) << i);
    // Each chunk but the first is given back once read (the lower buckets may take it).
    for (std::size_t c = 0; c < nch; ++c) {
      for (const Entry *x = ch[c], *xe = c + 1 < nch ? x + kChunk : tail; x != xe; ++x)
        put(bucketOf(x->first), *x);
      if (c > 0)
        free_.push_back(ch[c]);
    }
    ch.resize(1);
    tail_[i] = begin_[i] = head_[i];
    end_[i] = head_[i] + kChunk;
  }
  /** The last chunk of bucket \a i (not its first) is empty: given back. */
  __attribute__((noinline)) void
  dropLastChunk(std::size_t i)
  {
    free_.push_back(chunks_[i].back());
    chunks_[i].pop_back();
    begin_[i] = chunks_[i].back();
    tail_[i] = end_[i] = begin_[i] + kChunk;
  }
  void
  put(std::size_t i, const Entry& e)
  {
    if (tail_[i] == end_[i])
      grow(i);
    *tail_[i]++ = e;
    if (i < 64)
      used_ |= std::uint64_t(1) << i;
  }
  /** Bucket \a i's last chunk is full (or it has none): one more. */
  __attribute__((noinline)) void
  grow(std::size_t i)
  {
    if (free_.empty()) {
      // A slab of chunks, handed out from its end: a bucket's next chunk then often lies
      // just below the one before, so the end of one chunk is the start of another
      // (which the emptiness test in pop() must tell apart; the tests meet it at once).
      owned_.emplace_back(new Entry[kChunk * kSlab]);
      for (std::size_t c = 0; c < kSlab; ++c)
        free_.push_back(owned_.back().get() + c * kChunk);
    }
    chunks_[i].push_back(free_.back());
    free_.pop_back();
    tail_[i] = begin_[i] = chunks_[i].back();
    end_[i] = tail_[i] + kChunk;
    if (chunks_[i].size() == 1)
      head_[i] = tail_[i];
  }
  /** Empties bucket \a i; it keeps its first chunk. */
  void
  release(std::size_t i)
  {
    if (chunks_[i].size() > 1) {
      free_.insert(free_.end(), chunks_[i].begin() + 1, chunks_[i].end());
      chunks_[i].resize(1);
    }
    tail_[i] = begin_[i] = head_[i];
    end_[i] = head_[i] ? head_[i] + kChunk : nullptr;
  }

  // Bucket i: the chunks chunks_[i] (all full but the last), its first head_[i] (kept
  // while the bucket is empty), and in the last one begin_[i] <= tail_[i] (the next
  // free entry) <= end_[i]. All null before the bucket's first entry.
  Entry* tail_[65] = {};
  Entry* end_[65] = {};
  Entry* head_[65] = {};
  Entry* begin_[65] = {};
  std::vector<Entry*> chunks_[65];
  std::vector<std::unique_ptr<Entry[]>> owned_; // every chunk, in slabs of kSlab
  std::vector<Entry*> free_;                    // the chunks not in a bucket
  std::uint64_t used_ = 0; // bit b > 0: bucket b is not empty (bit 0 may stay set)
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

} // namespace detail
} // namespace pcl_loops
