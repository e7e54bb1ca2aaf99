/*
 * pcl_loops — bench_kinect: median time per frame and per stage of the per-frame work
 * of pcl_loop_grasp_stream (filters, RANSAC plane, clusters, loop grasps per cluster)
 * with the app's defaults, on the first frame of each source given.
 *
 *   bench_kinect [--repeats N] [--rendered-mug] [--sor-before-plane] [--auto-d] SOURCE...
 *
 * SOURCE: as pcl_loop_grasp_stream's INPUT. --rendered-mug adds a frame rendered here
 * with pcl_loop_sample's sequence mode: the procedural mug on its table, 640 x 480,
 * Kinect noise on, 0.8 m away, 30 deg above, 40 deg round from the handle side (the
 * hole is seen), TUM depth PNG. --sor-before-plane and --auto-d set those options of
 * pcl_loop_grasp_stream.
 *
 * Run on one core: taskset -c 0 build/bench/bench_kinect --repeats 21 SOURCE...
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "frame_pipeline.h"
#include "frame_source.h"
#include "sample_app.h"

#include <pcl_loops/end_effector.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <sstream>

#include <time.h>
#include <unistd.h>

using namespace pcl_loops::app;

namespace {

double
median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double
cpuMs()
{
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

/** One rendered frame of the mug on its table (a TUM directory); empty on failure. */
std::string
renderMugFrame()
{
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("pcl_loops_bench_kinect_mug_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<std::string> args = {"pcl_loop_sample", "--mode", "sequence", "--object", "mug",
                                   dir.string(), "--frames", "1", "--azimuth", "40",
                                   "--elevation", "30", "--distance-min", "0.8",
                                   "--distance-max", "0.8", "--seed", "1"};
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  std::ostringstream out, err;
  if (pcl_loops::app::runSample(static_cast<int>(argv.size()), argv.data(), out, err) != 0) {
    std::cerr << "bench_kinect: rendering the mug failed: " << err.str();
    return {};
  }
  return dir.string();
}

} // namespace

int
main(int argc, char** argv)
{
  int repeats = 15;
  std::vector<std::string> sources;
  FramePipelineOptions o; // the app's defaults: franka_panda hand
  o.threads = 1;          // one worker: the thread CPU time below is then the whole cost
  std::string rendered;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--sor-before-plane")
      o.sor_before_plane = true;
    else if (a == "--auto-d")
      o.auto_d = true;
    else if (a == "--rendered-mug") {
      rendered = renderMugFrame();
      if (rendered.empty())
        return 2;
      sources.push_back(rendered);
    }
    else
      sources.push_back(a);
  }
  if (sources.empty()) {
    std::cerr << "usage: bench_kinect [--repeats N] [--rendered-mug] [--sor-before-plane] "
                 "[--auto-d] SOURCE...\n";
    return 1;
  }
  pcl_loops::EndEffector hand;
  pcl_loops::endEffectorPreset("franka_panda", hand);
  o.hands.push_back(hand);
  std::printf("| source | points (input / finite / into the plane fit / into the clusters) | clusters | "
              "loops | grasps | read | depth crop | voxel | SOR | plane | clusters | "
              "loop grasps | total without read (median ms, %d runs) |\n"
              "|---|---|---|---|---|---|---|---|"
              "---|---|---|---|---|\n",
              repeats);
  for (const auto& s : sources) {
    std::string error;
    std::map<std::string, std::vector<double>> t, cpu;
    FrameResult r;
    RgbdFrame f;
    for (int k = 0; k < repeats; ++k) {
      auto src = openFrameSource(s, "auto", TumOptions(), error);
      if (!src) {
        std::cerr << "bench_kinect: " << error << "\n";
        return 2;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpuMs();
      if (src->next(f, error) != FrameSource::kFrame) {
        std::cerr << "bench_kinect: " << s << ": " << error << "\n";
        return 2;
      }
      t["read"].push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu["read"].push_back(cpuMs() - c0);
      processFrame(*f.cloud, o, r);
      for (const auto& st : r.timings)
        t[st.first].push_back(st.second);
      for (const auto& st : r.cpu_timings)
        cpu[st.first].push_back(st.second);
    }
    std::size_t loops = 0, grasps = 0;
    for (const auto& c : r.clusters) {
      loops += c.grasps.loops.size();
      for (const auto& h : c.grasps.hands)
        grasps += h.accepted.size();
    }
    std::map<std::string, std::size_t> n(r.counts.begin(), r.counts.end());
    const std::size_t filtered = o.sor_before_plane ? n["sor"] : n["voxel"];
    const std::size_t left = o.sor_before_plane ? n["plane"] : n["sor"];
    const std::string name = s == rendered ? "rendered mug on a table (0.8 m)" : s;
    for (auto* tab : {&cpu, &t}) {
      auto m = [&](const char* k) { return tab->count(k) ? median((*tab)[k]) : 0.0; };
      std::printf("| %s (%s) | %zu / %zu / %zu / %zu | %zu | %zu | %zu | %.1f | %.1f | %.1f | "
                  "%.1f | %.1f | %.1f | %.1f | **%.1f** |\n",
                  name.c_str(), tab == &cpu ? "CPU" : "wall", n["input"], n["finite"], filtered,
                  left, r.clusters.size(), loops, grasps, m("read"),
                  m("depth_crop"), m("voxel"), m("sor"), m("plane"), m("clusters"),
                  m("loop_grasp"), m("total"));
    }
  }
  if (!rendered.empty())
    std::filesystem::remove_all(rendered);
  return 0;
}
