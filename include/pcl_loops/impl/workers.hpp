/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/pcl_loops_exports.h>

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <type_traits>
#include <vector>

namespace pcl_loops {
namespace detail {

/** Worker count for \a requested threads (0: one per hardware thread), in [1, 16]. */
inline std::size_t
workerCount(unsigned requested)
{
  const unsigned t = requested > 0 ? requested : std::thread::hardware_concurrency();
  return std::max<std::size_t>(1, std::min<std::size_t>(t, 16));
}

/** Runs fn(ctx, w) for w in [1, \a count) on the library's pool threads (kept between
 *  calls) and fn(ctx, 0) on the calling thread, and returns when all are done; fn must
 *  not throw. Returns false, having run nothing, when the pool is taken (a call from
 *  another thread, a nested call), in a forked child, or when no more threads can be
 *  started. Defined in src/worker_pool.cpp. */
PCL_LOOPS_EXPORTS bool
runOnPool(std::size_t count, void (*fn)(void*, std::size_t), void* ctx);

/** Runs f(w) for w in [0, \a count): worker 0 on the calling thread, the others on the
 *  library's pool threads (or, when the pool is taken, on threads of their own); rethrows
 *  the first exception after all have finished. */
template <typename F>
void
runWorkers(std::size_t count, F&& f)
{
  if (count <= 1) {
    f(std::size_t(0));
    return;
  }
  std::vector<std::exception_ptr> errors(count);
  struct Context
  {
    std::remove_reference_t<F>* f;
    std::vector<std::exception_ptr>* errors;
  } context{&f, &errors};
  auto call = [](void* p, std::size_t w) {
    Context& c = *static_cast<Context*>(p);
    try {
      (*c.f)(w);
    }
    catch (...) {
      (*c.errors)[w] = std::current_exception();
    }
  };
  if (!runOnPool(count, call, &context)) {
    std::vector<std::thread> threads;
    threads.reserve(count - 1);
    for (std::size_t w = 1; w < count; ++w)
      threads.emplace_back([&, w] { call(&context, w); });
    call(&context, 0);
    for (auto& t : threads)
      t.join();
  }
  for (auto& e : errors)
    if (e)
      std::rethrow_exception(e);
}

} // namespace detail
} // namespace pcl_loops
