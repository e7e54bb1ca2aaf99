// detail::runWorkers and the library's worker pool behind it (src/worker_pool.cpp):
// every index runs exactly once for any count, exceptions reach the caller and leave
// the pool usable, nested calls and calls from several user threads at once complete
// (they fall back to threads of their own), and a forked child can still run workers.
#include <pcl_loops/impl/workers.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

using pcl_loops::detail::runWorkers;

/** Runs runWorkers(count) and checks that every index ran once. */
bool
eachOnce(std::size_t count)
{
  std::vector<std::atomic<int>> hits(count);
  for (auto& h : hits)
    h = 0;
  runWorkers(count, [&](std::size_t w) { hits.at(w).fetch_add(1); });
  for (auto& h : hits)
    if (h.load() != 1)
      return false;
  return true;
}

TEST(Workers, EveryIndexOnceForAnyCount)
{
  for (int round = 0; round < 50; ++round)
    for (std::size_t count : {1u, 2u, 3u, 2u, 8u, 5u, 1u, 16u})
      ASSERT_TRUE(eachOnce(count)) << "count " << count << " round " << round;
}

TEST(Workers, WorkersRunConcurrently)
{
  // Worker 0 waits for worker 1: a pool that ran the indices one after another on the
  // calling thread would never finish this.
  for (int round = 0; round < 20; ++round) {
    std::atomic<bool> one_started{false};
    runWorkers(2, [&](std::size_t w) {
      if (w == 1)
        one_started = true;
      else
        while (!one_started.load())
          std::this_thread::yield();
    });
    EXPECT_TRUE(one_started.load());
  }
}

TEST(Workers, ExceptionsReachTheCallerAndThePoolStaysUsable)
{
  for (std::size_t thrower : {0u, 1u, 2u}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(runWorkers(3,
                            [&](std::size_t w) {
                              ++ran;
                              if (w == thrower)
                                throw std::runtime_error("worker failed");
                            }),
                 std::runtime_error);
    EXPECT_EQ(ran.load(), 3) << "all workers run even when one throws";
    EXPECT_TRUE(eachOnce(3));
  }
}

TEST(Workers, NestedCallsComplete)
{
  std::atomic<int> inner{0};
  runWorkers(2, [&](std::size_t) { runWorkers(3, [&](std::size_t) { ++inner; }); });
  EXPECT_EQ(inner.load(), 6);
}

TEST(Workers, CallsFromSeveralThreadsAtOnce)
{
  std::atomic<int> bad{0};
  std::vector<std::thread> users;
  for (int u = 0; u < 3; ++u)
    users.emplace_back([&] {
      for (int i = 0; i < 200; ++i)
        if (!eachOnce(2 + static_cast<std::size_t>(i % 3)))
          ++bad;
    });
  for (auto& t : users)
    t.join();
  EXPECT_EQ(bad.load(), 0);
}

TEST(Workers, ForkedChildRunsWorkers)
{
  ASSERT_TRUE(eachOnce(2)); // the pool's threads exist in the parent
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0)
    _exit(eachOnce(2) && eachOnce(4) ? 0 : 1); // the child has none of them
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

} // namespace
