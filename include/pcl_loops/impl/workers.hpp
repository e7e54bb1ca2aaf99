/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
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

/** Runs f(w) for w in [0, \a count): worker 0 on the calling thread, the others on their
 *  own threads; rethrows the first exception after all have joined. */
template <typename F>
void
runWorkers(std::size_t count, F&& f)
{
  if (count <= 1) {
    f(std::size_t(0));
    return;
  }
  std::vector<std::exception_ptr> errors(count);
  std::vector<std::thread> threads;
  threads.reserve(count - 1);
  for (std::size_t w = 1; w < count; ++w)
    threads.emplace_back([&, w] {
      try {
        f(w);
      }
      catch (...) {
        errors[w] = std::current_exception();
      }
    });
  try {
    f(std::size_t(0));
  }
  catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& t : threads)
    t.join();
  for (auto& e : errors)
    if (e)
      std::rethrow_exception(e);
}

} // namespace detail
} // namespace pcl_loops
