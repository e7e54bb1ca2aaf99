/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The threads behind detail::runWorkers, kept between calls: a parallel section wakes a
 * sleeping thread instead of creating one. On the 2-core benchmark VM a thread created
 * while its creator keeps working started about 2.4 ms late, a pool thread woken here
 * about 10 us (pcl_loops_bench_threads, bench/README.md "Worker threads"); the loop stage
 * on a 4k cloud runs about 30 sections of 0.1-3 ms each. (Polling for the next section
 * instead of sleeping was tried and made that loop stage slower on the VM.)
 */
#include <pcl_loops/impl/workers.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include <unistd.h>

namespace pcl_loops {
namespace detail {

namespace {

thread_local bool tl_in_pool_worker = false;

class WorkerPool
{
public:
  /** Runs fn(ctx, w) for w in [1, count) on the pool's threads and fn(ctx, 0) here;
   *  false (nothing run) when the pool is in use by another call, when called from one
   *  of its own threads, in a child process after fork (the pool's threads are not
   *  there), or when no more threads can be started: the caller then uses threads of
   *  its own (and gets the error if it cannot start them either). */
  bool
  run(std::size_t count, void (*fn)(void*, std::size_t), void* ctx)
  {
    if (tl_in_pool_worker || ::getpid() != pid_)
      return false;
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true, std::memory_order_acquire))
      return false;
    {
      std::lock_guard<std::mutex> lock(m_);
      try {
        while (threads_.size() + 1 < count) {
          const std::size_t index = threads_.size() + 1;
          threads_.emplace_back([this, index] { workerMain(index); });
        }
      }
      catch (...) { // no more threads (std::system_error): the pool stays as it is
        busy_.store(false, std::memory_order_release);
        return false;
      }
      fn_ = fn;
      ctx_ = ctx;
      active_ = count;
      remaining_ = count - 1;
      ++generation_;
    }
    work_.notify_all();
    fn(ctx, 0);
    {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [this] { return remaining_ == 0; });
      fn_ = nullptr;
      ctx_ = nullptr;
    }
    busy_.store(false, std::memory_order_release);
    return true;
  }

private:
  void
  workerMain(std::size_t index)
  {
    tl_in_pool_worker = true;
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      work_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (index >= active_)
        continue;
      void (*fn)(void*, std::size_t) = fn_;
      void* ctx = ctx_;
      lock.unlock();
      fn(ctx, index);
      lock.lock();
      if (--remaining_ == 0)
        done_.notify_one();
    }
  }

  const pid_t pid_ = ::getpid();
  std::atomic<bool> busy_{false};
  std::mutex m_;
  std::condition_variable work_, done_;
  std::vector<std::thread> threads_;
  std::uint64_t generation_ = 0;
  std::size_t active_ = 0, remaining_ = 0;
  void (*fn_)(void*, std::size_t) = nullptr;
  void* ctx_ = nullptr;
};

} // namespace

bool
runOnPool(std::size_t count, void (*fn)(void*, std::size_t), void* ctx)
{
  // Never destroyed: its threads sleep until the process ends, and no destructor runs
  // at exit (or in a forked child) while they might be waiting on its members.
  static WorkerPool* const pool = new WorkerPool();
  return pool->run(count, fn, ctx);
}

} // namespace detail
} // namespace pcl_loops
