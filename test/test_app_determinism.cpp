/*
 * Determinism of pcl_loop_grasp (issue 6): the same input and parameters give a
 * byte-identical JSON report across runs, in process and as separate processes with
 * OMP_NUM_THREADS=1 and 2 (PCL's filters may use OpenMP), once --no-timings drops the
 * only run-dependent part (timings_ms).
 */
#include "loop_grasp_app.h"

#include <nlohmann/json.hpp>

#include "scratch_dir.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kSample = std::string(PCL_LOOPS_SOURCE_DIR) + "/samples/ycb_mug_4000.pcd";
const std::string kApp = std::string(PCL_LOOPS_BINARY_DIR) + "/apps/pcl_loop_grasp";

using pcl_loops::test::readAll;

int
runApp(std::vector<std::string> args)
{
  args.insert(args.begin(), "pcl_loop_grasp");
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  std::ostringstream out, err;
  const int code =
      pcl_loops::app::runLoopGrasp(static_cast<int>(argv.size()), argv.data(), out, err);
  EXPECT_EQ(code, 0) << err.str();
  return code;
}

using Determinism = pcl_loops::test::ScratchDirTest;

/** Filters (voxel grid, statistical outlier removal), all hands, and approximate mode
 *  too: every stage whose order could depend on scheduling. */
const std::vector<std::vector<std::string>> kConfigs = {
    {"--voxel", "0.003", "--sor", "10,2.0", "--all-hands"},
    {"--approximate", "--roots", "8", "--hand", "icub", "--loop-point-step", "0.01"},
};

} // namespace

TEST_F(Determinism, NoTimingsLeavesOutOnlyTheTimings)
{
  runApp({kSample, "--quiet", "--json", path("with.json")});
  runApp({kSample, "--quiet", "--no-timings", "--json", path("without.json")});
  auto with = nlohmann::json::parse(readAll(path("with.json")));
  const auto without = nlohmann::json::parse(readAll(path("without.json")));
  ASSERT_TRUE(with.contains("timings_ms"));
  EXPECT_FALSE(without.contains("timings_ms"));
  with.erase("timings_ms");
  EXPECT_EQ(with, without);
}

TEST_F(Determinism, SameReportAcrossRunsInProcess)
{
  for (std::size_t c = 0; c < kConfigs.size(); ++c) {
    std::vector<std::string> reports;
    for (int run = 0; run < 3; ++run) {
      std::vector<std::string> args = {kSample, "--quiet", "--no-timings", "--json",
                                       path("r" + std::to_string(run) + ".json")};
      args.insert(args.end(), kConfigs[c].begin(), kConfigs[c].end());
      runApp(args);
      reports.push_back(readAll(path("r" + std::to_string(run) + ".json")));
    }
    ASSERT_FALSE(reports[0].empty());
    EXPECT_GT(nlohmann::json::parse(reports[0])["loops"].size(), 0u) << "config " << c;
    for (int run = 1; run < 3; ++run)
      EXPECT_EQ(reports[static_cast<std::size_t>(run)], reports[0])
          << "config " << c << " run " << run;
  }
}

TEST_F(Determinism, SameReportWithOneAndTwoThreads)
{
  if (!fs::exists(kApp))
    GTEST_SKIP() << kApp << " is not built";
  for (std::size_t c = 0; c < kConfigs.size(); ++c) {
    std::vector<std::string> reports;
    for (const char* threads : {"1", "2", "1", "2"}) {
      const std::string out = path(std::string("t") + threads + "_" + std::to_string(reports.size()) + ".json");
      std::string cmd = std::string("OMP_NUM_THREADS=") + threads + " '" + kApp + "' '" + kSample +
                        "' --quiet --no-timings --json '" + out + "'";
      for (const auto& a : kConfigs[c])
        cmd += " '" + a + "'";
      ASSERT_EQ(std::system((cmd + " </dev/null").c_str()), 0) << cmd;
      reports.push_back(readAll(out));
    }
    ASSERT_FALSE(reports[0].empty());
    for (std::size_t i = 1; i < reports.size(); ++i)
      EXPECT_EQ(reports[i], reports[0]) << "config " << c << ", run " << i
                                        << " (OMP_NUM_THREADS alternates 1, 2)";
  }
}

// The loop search's own workers (--threads): the same loops, grasps and rejections for
// every count; only parameters.threads and parameters.slab_threads (the requests; the
// second follows the first by default) differ.
TEST_F(Determinism, SameReportForEveryLoopSearchWorkerCount)
{
  std::vector<nlohmann::json> reports;
  for (const char* threads : {"1", "2", "3", "0"}) {
    const std::string out = path(std::string("w") + threads + ".json");
    runApp({kSample, "--quiet", "--no-timings", "--all-hands", "--threads", threads, "--json", out});
    auto j = nlohmann::json::parse(readAll(out));
    EXPECT_EQ(j["parameters"]["threads"].get<int>(), std::atoi(threads));
    EXPECT_EQ(j["parameters"]["slab_threads"].get<int>(), std::atoi(threads));
    j["parameters"].erase("threads");
    j["parameters"].erase("slab_threads");
    reports.push_back(std::move(j));
  }
  ASSERT_GT(reports[0]["loops"].size(), 0u);
  for (std::size_t i = 1; i < reports.size(); ++i)
    EXPECT_EQ(reports[i].dump(), reports[0].dump()) << "report " << i;
}
