/*
 * pcl_loops — what a parallel section costs. How late a new std::thread and a woken pool
 * thread start; and two workers each doing a fixed piece of work, started (a) on a fresh
 * std::thread per section, as runWorkers did before the pool, (b) through
 * detail::runWorkers (the library's pool), (c) both pieces on the calling thread. Each
 * measurement follows a short idle gap (1 ms sleep, not timed), as the loop stage's
 * sections follow its serial parts. Manual time: only the measured part is timed. See
 * bench/README.md ("Worker threads").
 */
#include <pcl_loops/impl/workers.hpp>

#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace {

using Clock = std::chrono::steady_clock;

/** \a iterations steps of arithmetic (iterationsPerMicrosecond() per microsecond). */
double
work(long iterations)
{
  double x = 1.0;
  for (long i = 0; i < iterations; ++i)
    x = x * 1.0000001 + 1e-9;
  return x;
}

long
iterationsPerMicrosecond()
{
  static const long k = [] {
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(work(20000000));
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    return static_cast<long>(20000000 / us);
  }();
  return k;
}

template <typename Section>
void
runSections(benchmark::State& state, Section&& section)
{
  const long n = state.range(0) * iterationsPerMicrosecond();
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto t0 = Clock::now();
    section(n);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - t0).count());
  }
}

void
BM_SectionSerial(benchmark::State& state)
{
  runSections(state, [](long n) {
    benchmark::DoNotOptimize(work(n));
    benchmark::DoNotOptimize(work(n));
  });
}

void
BM_SectionFreshThread(benchmark::State& state)
{
  runSections(state, [](long n) {
    double a = 0;
    std::thread t([&] { a = work(n); });
    benchmark::DoNotOptimize(work(n));
    t.join();
    benchmark::DoNotOptimize(a);
  });
}

void
BM_SectionPool(benchmark::State& state)
{
  runSections(state, [](long n) {
    double r[2];
    pcl_loops::detail::runWorkers(2, [&](std::size_t w) { r[w] = work(n); });
    benchmark::DoNotOptimize(r[0] + r[1]);
  });
}

/** From creating a thread to its first instruction, while the creator keeps working
 *  (polls a flag), after the same idle gap (1 ms). */
void
BM_ThreadStartLatency(benchmark::State& state)
{
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::atomic<bool> started{false};
    const auto t0 = Clock::now();
    std::thread t([&] { started.store(true, std::memory_order_release); });
    while (!started.load(std::memory_order_acquire)) {
    }
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - t0).count());
    t.join();
  }
}

/** From calling runWorkers (which wakes a pool thread) to that thread's first
 *  instruction. */
void
BM_PoolWakeLatency(benchmark::State& state)
{
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    Clock::time_point t1;
    const auto t0 = Clock::now();
    pcl_loops::detail::runWorkers(2, [&](std::size_t w) {
      if (w == 1)
        t1 = Clock::now();
    });
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
  }
}

} // namespace

BENCHMARK(BM_ThreadStartLatency)->Iterations(200)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PoolWakeLatency)->Iterations(200)->UseManualTime()->Unit(benchmark::kMicrosecond);

// Work per worker: 50 us, 300 us, 2 ms.
BENCHMARK(BM_SectionSerial)->Arg(50)->Arg(300)->Arg(2000)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SectionFreshThread)->Arg(50)->Arg(300)->Arg(2000)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SectionPool)->Arg(50)->Arg(300)->Arg(2000)->UseManualTime()->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
