/*
 * pcl_loops_bench: stage times and peak memory of K_d and the shortest loop basis on a
 * sampled torus or a sampled YCB mug. One configuration per process, so that the peak
 * resident memory belongs to it; bench/run_bench.sh runs the whole table.
 */
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/end_effector.h>
#include <pcl_loops/grasp_frame_estimator.h>
#include <pcl_loops/loop_complex.h>
#include <pcl_loops/loop_slice_volume.h>
#include <pcl_loops/mesh_io.h>
#include <pcl_loops/short_loop_extractor.h>
#include <pcl_loops/persistence.h>
#include <pcl_loops/topology.h>

#include <pcl/search/kdtree.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>

using namespace pcl_loops;

namespace {

long
rssKb()
{
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    in.ignore(1 << 20, '\n');
  }
  return 0;
}

/** CPU time of the whole process (all threads), ms. */
double
cpuMs()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1e3 * static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-3 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long
peakKb()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

std::vector<std::array<double, 3>>
torus(std::size_t n, unsigned seed)
{
  // Uniform by area on a torus R = 1, r = 0.35 (rejection on the tube angle).
  const double R = 1.0, r = 0.35;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<std::array<double, 3>> pts;
  pts.reserve(n);
  while (pts.size() < n) {
    const double u = 2 * M_PI * U(rng), v = 2 * M_PI * U(rng);
    if (U(rng) * (R + r) > R + r * std::cos(v))
      continue;
    pts.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                   r * std::sin(v)});
  }
  return pts;
}

void
usage()
{
  std::fprintf(stderr,
               "usage: pcl_loops_bench --shape torus|mug --points N --factor F\n"
               "                       [--mesh MUG.ply] [--seed S] [--threads N] [--no-sparse-probe]\n"
               "                       [--cocycle-passes N] [--no-class-caps] [--no-root-exclusion]\n"
               "                       [--no-cut-certificates] [--cut-max-vertices N] [--work-limit W]\n"
               "                       [--block-points N [--slab-threads N]] [--loop-repeat R]\n"
               "                       [--plain | --approximate |\n"
               "                        --cgal-only | --barcode] [--hand NAME [--min-loop-diameter X]]\n"
               "  --hand: the whole pipeline through the PCL classes (K_d, loops above the\n"
               "  minimum diameter, slice volumes and grasp frames for that hand)\n");
}

} // namespace

int
main(int argc, char** argv)
{
  std::string shape = "torus", mesh_path, hand_name;
  double min_diameter = 0;
  std::size_t n = 4000;
  double factor = 8;
  unsigned seed = 1;
  bool plain = false, approximate = false, cgal_only = false, barcode = false;
  int threads = 0;
  bool no_probe = false;
  bool no_caps = false;
  bool no_exclusion = false;
  bool no_cuts = false;
  std::size_t cut_max_vertices = ShortestBasisOptions{}.cut_certificate_max_vertices;
  double work_limit = 0;
  int cocycle_passes = ShortestBasisOptions().cocycle_passes;
  std::size_t block_points = 0;
  int slab_threads = -1; // -1: as --threads
  int loop_repeat = 1;    // --loop-repeat: the loop stage again on the same complex
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        usage();
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--shape")
      shape = next();
    else if (a == "--points")
      n = std::strtoul(next(), nullptr, 10);
    else if (a == "--factor")
      factor = std::atof(next());
    else if (a == "--mesh")
      mesh_path = next();
    else if (a == "--seed")
      seed = static_cast<unsigned>(std::strtoul(next(), nullptr, 10));
    else if (a == "--plain")
      plain = true;
    else if (a == "--approximate")
      approximate = true;
    else if (a == "--cgal-only")
      cgal_only = true;
    else if (a == "--barcode")
      barcode = true;
    else if (a == "--threads")
      threads = std::atoi(next());
    else if (a == "--no-sparse-probe")
      no_probe = true;
    else if (a == "--cocycle-passes")
      cocycle_passes = std::atoi(next());
    else if (a == "--no-class-caps")
      no_caps = true;
    else if (a == "--no-root-exclusion")
      no_exclusion = true;
    else if (a == "--no-cut-certificates")
      no_cuts = true;
    else if (a == "--work-limit") {
      const char* text = next();
      char* end = nullptr;
      work_limit = std::strtod(text, &end);
      if (end == text || *end != '\0' || !std::isfinite(work_limit) || work_limit < 0) {
        std::fprintf(stderr, "--work-limit: a finite number of settled vertices per vertex, at least 0 (0: none), not '%s'\n", text);
        return 1;
      }
    }
    else if (a == "--cut-max-vertices")
      cut_max_vertices = std::strtoul(next(), nullptr, 10);
    else if (a == "--block-points")
      block_points = std::strtoul(next(), nullptr, 10);
    else if (a == "--slab-threads")
      slab_threads = std::atoi(next());
    else if (a == "--loop-repeat") {
      const char* text = next();
      char* end = nullptr;
      const long r = std::strtol(text, &end, 10);
      if (end == text || *end != '\0' || r < 1 || r > 1000) {
        std::fprintf(stderr, "--loop-repeat: a count of at least 1 (at most 1000), not '%s'\n", text);
        return 1;
      }
      loop_repeat = static_cast<int>(r);
    }
    else if (a == "--hand")
      hand_name = next();
    else if (a == "--min-loop-diameter")
      min_diameter = std::atof(next());
    else {
      usage();
      return 1;
    }
  }
  if (loop_repeat > 1 && (cgal_only || barcode || !hand_name.empty())) {
    std::fprintf(stderr, "--loop-repeat repeats the loop stage (exact, plain or approximate); not with --cgal-only, --barcode or --hand\n");
    return 1;
  }
  std::vector<std::array<double, 3>> pts;
  if (shape == "torus")
    pts = torus(n, seed);
  else if (shape == "mug") {
    TriangleMesh mesh;
    std::string err;
    if (!readMesh(mesh_path, mesh, &err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 2;
    }
    pts = sampleMeshSurface(mesh, n, seed);
  }
  else {
    usage();
    return 1;
  }
  const double spacing = meanNearestNeighbourDistance(pts);
  const double d = factor * spacing;
  const long rss0 = rssKb();

  using Clock = std::chrono::steady_clock;
  if (cgal_only) {
    // Baseline: CGAL's triangulation alone, as the library inserts it.
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
    using Tds = CGAL::Triangulation_data_structure_3<Vb>;
    using DT = CGAL::Delaunay_triangulation_3<K, Tds>;
    std::vector<std::pair<K::Point_3, int>> in;
    for (std::size_t i = 0; i < pts.size(); ++i)
      in.emplace_back(K::Point_3(pts[i][0], pts[i][1], pts[i][2]), static_cast<int>(i));
    const auto t0 = Clock::now();
    DT dt;
    dt.insert(in.begin(), in.end());
    const double t = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::printf("{\"shape\":\"%s\",\"points\":%zu,\"mode\":\"cgal_only\",\"cells\":%zu,"
                "\"triangulation_ms\":%.2f,\"peak_above_input_bytes_per_point\":%.1f}\n",
                shape.c_str(), pts.size(), dt.number_of_finite_cells(), t,
                1024.0 * static_cast<double>(peakKb() - rss0) / static_cast<double>(pts.size()));
    return 0;
  }
  if (!hand_name.empty()) {
    // The whole pipeline as the app runs it, stage by stage.
    pcl_loops::EndEffector hand;
    if (!pcl_loops::endEffectorPreset(hand_name, hand)) {
      std::fprintf(stderr, "unknown hand %s\n", hand_name.c_str());
      return 1;
    }
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : pts)
      cloud->push_back(pcl::PointXYZ(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                     static_cast<float>(p[2])));
    const auto t0 = Clock::now();
    pcl_loops::DelaunayRefine<pcl::PointXYZ> refine;
    refine.setInputCloud(cloud);
    refine.setMaxEdgeLength(d);
    auto complex = std::make_shared<LoopComplex>();
    if (!refine.compute(*complex))
      return 3;
    const auto t1 = Clock::now();
    pcl_loops::ShortLoopExtractor<pcl::PointXYZ> ex;
    ex.setInputCloud(cloud);
    ex.setInputComplex(complex);
    ex.setMinLoopDiameter(min_diameter);
    ex.setExact(!approximate);
    ex.setNumberOfThreads(static_cast<unsigned>(threads));
    std::vector<pcl_loops::Loop> loops;
    ex.compute(loops);
    const auto t2 = Clock::now();
    double max_diameter = 0;
    for (const auto& l : loops)
      max_diameter = std::max(max_diameter, l.diameter);
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(false); // built on first use, as in the app
    pcl_loops::LoopSliceVolume<pcl::PointXYZ> slicer;
    slicer.setInputCloud(cloud);
    slicer.setInputComplex(complex);
    slicer.setInputLoops(loops);
    slicer.setSliceWidth(hand.height);
    slicer.setExtentLimit(hand.phi);
    slicer.setMaxExtent(std::max(2 * hand.height + max_diameter, 1.25 * hand.phi));
    slicer.setSearchMethod(tree);
    slicer.setNumberOfThreads(static_cast<unsigned>(threads));
    std::vector<pcl_loops::LoopVolume> volumes;
    slicer.compute(volumes);
    const auto t3 = Clock::now();
    pcl_loops::GraspFrameEstimator<pcl::PointXYZ> frames;
    frames.setInputLoops(loops);
    frames.setInputVolumes(volumes);
    frames.setEndEffector(hand);
    std::vector<pcl_loops::GraspFrame> accepted;
    frames.compute(accepted);
    const auto t4 = Clock::now();
    auto ms = [](Clock::time_point a, Clock::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    std::printf("{\"shape\":\"%s\",\"points\":%zu,\"factor\":%g,\"mode\":\"pipeline\","
                "\"hand\":\"%s\",\"min_loop_diameter\":%g,\"loops\":%zu,\"volumes\":%zu,"
                "\"grasps\":%zu,\"triangulation_ms\":%.2f,\"delaunay_stage_ms\":%.2f,"
                "\"loop_stage_ms\":%.2f,\"volumes_ms\":%.2f,\"frames_ms\":%.2f,"
                "\"pipeline_ms\":%.2f,\"pipeline_over_delaunay\":%.2f}\n",
                shape.c_str(), pts.size(), factor, hand_name.c_str(), min_diameter, loops.size(),
                volumes.size(), accepted.size(), refine.getStats().triangulation_ms, ms(t0, t1),
                ms(t1, t2), ms(t2, t3), ms(t3, t4), ms(t0, t4), ms(t0, t4) / ms(t0, t1));
    return 0;
  }
  if (barcode) {
    // The whole Delaunay filtration: its barcode, the automatic d, and K_d cut from it.
    LoopComplex full;
    DelaunayStats ds;
    std::string err;
    const auto t0 = Clock::now();
    if (!buildFullDelaunayComplex(&pts[0][0], pts.size(), nullptr, full, &err, &ds)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return 3;
    }
    const auto t1 = Clock::now();
    FiltrationPersistence ph;
    ph.compute(full);
    const auto t2 = Clock::now();
    const AutoDResult pick = chooseMaxEdgeLength(ph, spacing);
    const auto t3 = Clock::now();
    const LoopComplex kd = restrictComplex(full, pick.d);
    const auto t4 = Clock::now();
    auto ms = [](Clock::time_point a, Clock::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    std::printf("{\"shape\":\"%s\",\"points\":%zu,\"mode\":\"barcode\",\"spacing\":%.6g,"
                "\"full_edges\":%zu,\"full_triangles\":%zu,\"full_tetrahedra\":%zu,"
                "\"h1_bars\":%zu,\"long_lived\":%zu,\"auto_d_factor\":%.3f,"
                "\"triangulation_ms\":%.2f,\"full_extraction_ms\":%.2f,\"barcode_ms\":%.2f,"
                "\"choose_ms\":%.2f,\"restrict_ms\":%.2f,\"barcode_over_triangulation\":%.2f,"
                "\"kd_edges\":%zu,\"peak_rss_kb\":%ld}\n",
                shape.c_str(), pts.size(), spacing, full.edges.size(), full.triangles.size(),
                full.tetrahedra.size(), ph.h1().size(), pick.long_lived.size(), pick.d / spacing,
                ds.triangulation_ms, ms(t0, t1) - ds.triangulation_ms - ds.preprocess_ms,
                ms(t1, t2), ms(t2, t3), ms(t3, t4), ms(t1, t2) / ds.triangulation_ms,
                kd.edges.size(), peakKb());
    return 0;
  }
  LoopComplex c;
  DelaunayStats ds;
  std::string err;
  const auto t0 = Clock::now();
  if (!buildDelaunayComplex(&pts[0][0], pts.size(), nullptr, d, c, &err, true, &ds,
                            block_points,
                            static_cast<unsigned>(slab_threads >= 0 ? slab_threads : threads))) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 3;
  }
  const auto t1 = Clock::now();
  const long peak_delaunay = peakKb(); // the high-water mark of the Delaunay stage
  ShortestBasisOptions opt;
  opt.pruning = !plain;
  opt.exact = !approximate;
  opt.threads = threads;
  if (no_probe)
    opt.sparse_probe_min_roots = std::numeric_limits<std::size_t>::max();
  opt.cocycle_passes = cocycle_passes;
  opt.class_caps = !no_caps;
  opt.root_exclusion = !no_exclusion;
  opt.cut_certificates = !no_cuts;
  opt.cut_certificate_max_vertices = cut_max_vertices;
  opt.work_limit = work_limit;
  ShortestBasisResult res;
  const double cpu1 = cpuMs();
  computeShortestBasis(c, opt, res);
  const auto t2 = Clock::now();
  const double loop_cpu = cpuMs() - cpu1;
  const long peak = peakKb();
  auto basisLength = [](const ShortestBasisResult& r) {
    double sum = 0;
    for (const auto& l : r.loops)
      sum += l.length;
    return sum;
  };
  const double total = basisLength(res);
  // --loop-repeat: the fastest of the runs (the first included; the peak is the first's).
  double loop_min_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  for (int r = 1; r < loop_repeat; ++r) {
    ShortestBasisResult again;
    const auto a0 = Clock::now();
    computeShortestBasis(c, opt, again);
    loop_min_ms = std::min(loop_min_ms, std::chrono::duration<double, std::milli>(Clock::now() - a0).count());
    if (again.rank != res.rank || again.loops.size() != res.loops.size() || basisLength(again) != total) {
      std::fprintf(stderr, "--loop-repeat: a different result on the same complex\n");
      return 4;
    }
  }
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::printf("{\"shape\":\"%s\",\"points\":%zu,\"factor\":%g,\"mode\":\"%s\",\"spacing\":%.6g,"
              "\"d\":%.6g,\"vertices\":%zu,\"edges\":%zu,\"triangles\":%zu,\"tetrahedra\":%zu,"
              "\"components\":%d,\"rank\":%d,\"basis_length\":%.10g,"
              "\"triangulation_ms\":%.2f,\"extraction_ms\":%.2f,\"delaunay_stage_ms\":%.2f,"
              "\"annotation_ms\":%.2f,\"search_ms\":%.2f,\"loop_stage_ms\":%.2f,"
              "\"loop_stage_cpu_ms\":%.2f,\"loop_repeat\":%d,\"loop_stage_min_ms\":%.2f,\"threads\":%d,\"cocycle_passes\":%d,\"roots\":%zu,\"capped_roots\":%zu,\"excluding_roots\":%zu,\"settled\":%zu,"
              "\"cut_runs\":%zu,\"cut_settled\":%zu,\"cut_trees\":%zu,\"cut_certified\":%zu,\"cut_failures\":%zu,\"work_limit\":%g,\"work_limit_stops\":%zu,\"exact_result\":%s,\"complex_bytes\":%zu,"
              "\"rss_before_kb\":%ld,\"peak_rss_kb\":%ld,\"peak_above_input_bytes_per_point\":%.1f,"
              "\"delaunay_peak_above_input_bytes_per_point\":%.1f,\"block_points\":%zu,"
              "\"blocks\":%zu,\"largest_block\":%zu,\"block_points_total\":%zu,"
              "\"block_inserted\":%zu,\"block_workers\":%zu}\n",
              shape.c_str(), pts.size(), factor,
              plain ? "plain" : approximate ? "approximate" : "exact", spacing, d,
              c.numVertices(), c.edges.size(), c.triangles.size(), c.num_tetrahedra,
              res.num_components, res.rank, total, ds.triangulation_ms, ds.extraction_ms,
              ms(t0, t1), res.stats.annotation_ms, res.stats.search_ms, ms(t1, t2), loop_cpu, loop_repeat, loop_min_ms,
              threads, cocycle_passes, res.stats.phase1_roots + res.stats.phase2_roots, res.stats.capped_roots, res.stats.excluding_roots, res.stats.settled_vertices,
              res.stats.cut_runs, res.stats.cut_settled, res.stats.cut_trees, res.stats.cut_certified, res.stats.cut_failures,
              work_limit, res.stats.work_limit_stops, res.exact ? "true" : "false",
              c.memoryBytes(), rss0, peak,
              1024.0 * static_cast<double>(peak - rss0) / static_cast<double>(pts.size()),
              1024.0 * static_cast<double>(peak_delaunay - rss0) / static_cast<double>(pts.size()),
              block_points, ds.blocks, ds.largest_block, ds.block_points_total, ds.block_inserted, ds.block_workers);
  return 0;
}
