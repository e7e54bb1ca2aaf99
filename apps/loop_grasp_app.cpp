/*
 * pcl_loops — the pcl_loop_grasp app.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "loop_grasp_app.h"

#include "app_common.h"
#include "barcode_plot.h"
#include "grasp_json.h"
#include "render.h"
#include "viewer.h"

#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/end_effector.h>
#include <pcl_loops/grasp_frame_estimator.h>
#include <pcl_loops/loop_slice_volume.h>
#include <pcl_loops/mesh_io.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/search/kdtree.h>

#include <nlohmann/json.hpp>
#include <pcl/common/common.h>
#include <pcl/console/print.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <ostream>
#include <sstream>

namespace pcl_loops {
namespace app {

namespace {

using Clock = std::chrono::steady_clock;
double
ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

constexpr double kDefaultDFactor = 8.0;
constexpr double kDefaultMinLoopDiameter = 0.03;

void
printHelp(std::ostream& out)
{
  out << "Usage: pcl_loop_grasp INPUT [options]\n"
         "\n"
         "Finds a shortest basis of non-contractible loops (H1) of the object in INPUT,\n"
         "a .pcd or .ply point cloud (x, y, z of any point type; metres), or a mesh\n"
         "(.ply/.obj/.stl/.off) sampled with --sample N.\n"
         "\n"
         "Options:\n"
         "  -d D                    maximal edge length of K_d, metres (> 0)\n"
         "  --d-factor K            d = K x the mean nearest-neighbour spacing\n"
         "  --auto-d                (the default without -d / --d-factor) choose d from the\n"
         "                          H1 barcode of the whole Delaunay filtration: K_d\n"
         "                          connected, long-lived classes alive, short-lived ones\n"
         "                          dead; the choice and why go in the report\n"
         "  --min-persistence K     drop loops whose class lives less than K x the mean\n"
         "                          spacing (death - birth in the whole filtration; default\n"
         "                          with auto d: its long-lived threshold, 6 up to 4000\n"
         "                          points, x sqrt(ln n / ln 4000) above; else 0)\n"
         "  --persistence           compute the whole filtration's barcode also with -d\n"
         "                          (implied by --auto-d, --min-persistence, --barcode)\n"
         "  --barcode FILE.png      write the barcode plot (H0 components, H1 bars, d)\n"
         "  --max-memory MB         refuse clouds whose complex would need more (default:\n"
         "                          3/4 of the available memory); with d given, clouds that\n"
         "                          fit only in slabs (--block-points) get slabs instead\n"
         "  --block-points N        triangulate clouds of more than N points in slabs of\n"
         "                          about N (the same complex, the triangulation's memory\n"
         "                          bounded by a slab's, several times slower; not with\n"
         "                          auto d or persistence; default 0: one triangulation)\n"
         "  --slab-threads N        slabs triangulated at once, each holding its own\n"
         "                          triangulation (default: as --threads; 1 for the least\n"
         "                          memory, the loop search still on --threads)\n"
         "  --min-loop-diameter X   drop loops whose diameter (largest vertex distance) is\n"
         "                          below X metres (default 0.03; the paper uses 0.09)\n"
         "  --sample N              sample N points on the surface of a mesh input\n"
         "  --seed S                seed of the sampling (default 1)\n"
         "  --crop-box X0,Y0,Z0,X1,Y1,Z1  keep the points inside this box (metres)\n"
         "  --voxel SIZE            voxel-grid downsampling (metres; centroids per voxel)\n"
         "  --sor K,STD             statistical outlier removal: K neighbours, STD multiplier\n"
         "                          (filters run in this order, before everything else;\n"
         "                          point indices then refer to the filtered cloud)\n"
         "  --hand NAME|FILE        a hand for the grasps (repeatable): a preset (schunk_sdh,\n"
         "                          armar3, dlr1, icub, franka_panda, robotiq_2f85) or a JSON\n"
         "                          or YAML hand file (name, height, radius, phi, symmetric)\n"
         "  --all-hands             every preset (the default when no --hand is given)\n"
         "  --no-grasps             loops only\n"
         "  --loop-point-step S     a loop point every S metres of loop (default 0: every\n"
         "                          loop vertex)\n"
         "  --approximate           approximate loops (landmark roots; rarely faster than\n"
         "                          the exact search, see README)\n"
         "  --roots K               landmark roots per component with --approximate (32)\n"
         "  --work-limit W          bounded work: a component stops certifying once its\n"
         "                          searches settled W vertices per vertex and keeps the\n"
         "                          shortest loops found (a basis; \"exact\": false then,\n"
         "                          and \"certified\": false on the loops it did not prove);\n"
         "                          0 = no limit (default)\n"
         "  --threads N             worker threads of the loop search, the slice volumes\n"
         "                          and (unless --slab-threads) the slabs of --block-points\n"
         "                          (0 = all cores, default; the results do not depend on N)\n"
         "  --json FILE             write the JSON report to FILE ('-': stdout)\n"
         "  --render FILE.png       write a picture: three views, loops coloured\n"
         "  --render-size WxH       picture size in pixels (default 1500x560)\n"
         "  --render-hand NAME      the hand whose grasps the picture shows (default: the\n"
         "                          smallest phi with grasps)\n"
         "  --view                  open PCL's viewer on the result (when a display exists)\n"
         "  --quiet                 no summary on stdout\n"
         "  --no-timings            leave timings_ms out of the JSON (byte-identical reports)\n"
         "  -h, --help              this text\n"
         "\n"
         "Exit status: 0 success (also when no loop is found), 1 bad command line or\n"
         "parameter, 2 bad input file or empty cloud, 3 processing error, 4 output error.\n";
}

std::string
fmt(double v, int prec = 4)
{
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

/** The noise filters, in order: crop box, voxel grid, statistical outlier removal. */
bool
applyFilters(pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud,
             const std::vector<double>& crop,
             double voxel,
             const std::vector<double>& sor,
             nlohmann::json& log,
             std::string& error)
{
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  if (!crop.empty()) {
    pcl::CropBox<pcl::PointXYZ> box;
    box.setInputCloud(cloud);
    box.setMin(Eigen::Vector4f(static_cast<float>(crop[0]), static_cast<float>(crop[1]),
                               static_cast<float>(crop[2]), 1.f));
    box.setMax(Eigen::Vector4f(static_cast<float>(crop[3]), static_cast<float>(crop[4]),
                               static_cast<float>(crop[5]), 1.f));
    auto out = pcl::make_shared<Cloud>();
    box.filter(*out);
    log.push_back({{"filter", "crop_box"}, {"min", {crop[0], crop[1], crop[2]}},
                   {"max", {crop[3], crop[4], crop[5]}}, {"points_in", cloud->size()},
                   {"points_out", out->size()}});
    cloud = out;
  }
  if (voxel > 0 && !cloud->empty()) {
    // PCL's voxel grid refuses grids with more than 2^31 cells: check first.
    Eigen::Vector4f lo, hi;
    pcl::getMinMax3D(*cloud, lo, hi);
    const double cells = (std::floor((hi[0] - lo[0]) / voxel) + 1) *
                         (std::floor((hi[1] - lo[1]) / voxel) + 1) *
                         (std::floor((hi[2] - lo[2]) / voxel) + 1);
    if (!(cells < 2147483647.0)) {
      error = "--voxel " + fmt(voxel) + " m is too small for a cloud this large (" +
              fmt(cells, 3) + " voxels)";
      return false;
    }
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const float v = static_cast<float>(voxel);
    grid.setLeafSize(v, v, v);
    auto out = pcl::make_shared<Cloud>();
    grid.filter(*out);
    log.push_back({{"filter", "voxel_grid"}, {"leaf_size", voxel}, {"points_in", cloud->size()},
                   {"points_out", out->size()}});
    cloud = out;
  }
  if (!sor.empty() && !cloud->empty()) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> f;
    f.setInputCloud(cloud);
    f.setMeanK(static_cast<int>(sor[0]));
    f.setStddevMulThresh(sor[1]);
    auto out = pcl::make_shared<Cloud>();
    f.filter(*out);
    log.push_back({{"filter", "statistical_outlier_removal"}, {"mean_k", static_cast<int>(sor[0])},
                   {"stddev_mul", sor[1]}, {"points_in", cloud->size()},
                   {"points_out", out->size()}});
    cloud = out;
  }
  return true;
}


} // namespace

int
runLoopGrasp(int argc, char** argv, std::ostream& out, std::ostream& err)
{
  const auto t_start = Clock::now();
  ArgParser args({"-d", "--d-factor", "--min-loop-diameter", "--sample", "--seed", "--roots", "--threads", "--work-limit",
                  "--json", "--render", "--render-size", "--crop-box", "--voxel", "--sor",
                  "--hand", "--loop-point-step", "--render-hand", "--min-persistence", "--barcode",
                  "--max-memory", "--block-points", "--slab-threads"},
                 {"--approximate", "--quiet", "--all-hands", "--no-grasps", "--view", "--auto-d",
                  "--persistence", "--no-timings", "-h", "--help"});
  std::string error;
  auto usage_error = [&](const std::string& msg) {
    err << "pcl_loop_grasp: " << msg << "\n(run with --help for usage)\n";
    return kExitUsage;
  };
  if (!args.parse(argc, argv, error))
    return usage_error(error);
  if (args.has("-h") || args.has("--help")) {
    printHelp(out);
    return kExitOk;
  }
  if (args.positionals().size() != 1)
    return usage_error(args.positionals().empty() ? "no input file given"
                                                  : "exactly one input file expected");
  const std::string input = args.positionals()[0];

  double d = 0, d_factor = kDefaultDFactor, min_diam = kDefaultMinLoopDiameter;
  double sample = 0, seed = 1, roots = 32, threads = 0, work_limit = 0;
  if (!args.number("-d", d, error) || !args.number("--d-factor", d_factor, error) ||
      !args.number("--min-loop-diameter", min_diam, error) ||
      !args.number("--sample", sample, error) || !args.number("--seed", seed, error) ||
      !args.number("--roots", roots, error) || !args.number("--threads", threads, error) ||
      !args.number("--work-limit", work_limit, error))
    return usage_error(error);
  if (!(std::isfinite(work_limit) && work_limit >= 0))
    return usage_error("--work-limit must be finite and >= 0 (settled vertices per vertex; 0 = no limit)");
  if (work_limit > 0 && args.has("--approximate"))
    return usage_error("--work-limit bounds the exact search and has no effect with --approximate "
                       "(whose work --roots sets)");
  if (args.has("-d") && !(std::isfinite(d) && d > 0))
    return usage_error("-d must be a finite length > 0 (metres), got " + args.value("-d"));
  if (!(std::isfinite(d_factor) && d_factor > 0))
    return usage_error("--d-factor must be finite and > 0");
  if (!(std::isfinite(min_diam) && min_diam >= 0))
    return usage_error("--min-loop-diameter must be finite and >= 0 (metres)");
  if (args.has("--sample") && !(sample >= 1 && sample <= 5e7 && sample == std::floor(sample)))
    return usage_error("--sample must be a whole number of points in [1, 5e7]");
  if (!(seed >= 0 && seed <= 4294967295.0 && seed == std::floor(seed)))
    return usage_error("--seed must be a whole number in [0, 2^32)");
  if (!(roots >= 1 && roots <= 1e6 && roots == std::floor(roots)))
    return usage_error("--roots must be a whole number >= 1");
  if (!(threads >= 0 && threads <= 1024 && threads == std::floor(threads)))
    return usage_error("--threads must be a whole number in [0, 1024] (0 = all cores)");
  double slab_threads = threads;
  if (!args.number("--slab-threads", slab_threads, error))
    return usage_error(error);
  if (!(slab_threads >= 0 && slab_threads <= 1024 && slab_threads == std::floor(slab_threads)))
    return usage_error("--slab-threads must be a whole number in [0, 1024] (0 = all cores)");
  // d: given (-d), a multiple of the spacing (--d-factor), or chosen from the barcode
  // (--auto-d, the default).
  if (args.has("--auto-d") && (args.has("-d") || args.has("--d-factor")))
    return usage_error("--auto-d contradicts -d / --d-factor");
  if (args.has("-d") && args.has("--d-factor"))
    return usage_error("-d contradicts --d-factor");
  const bool auto_d = !args.has("-d") && !args.has("--d-factor");
  double min_persistence = 0, max_memory_mb = 0;
  if (!args.number("--min-persistence", min_persistence, error) ||
      !args.number("--max-memory", max_memory_mb, error))
    return usage_error(error);
  if (!(std::isfinite(min_persistence) && min_persistence >= 0))
    return usage_error("--min-persistence must be finite and >= 0 (units of the mean spacing)");
  // With auto d, only loops of long-lived classes are kept unless told otherwise (the
  // threshold of the rule, known once the cloud's size is: see below).
  const bool default_persistence = auto_d && !args.has("--min-persistence");
  if (args.has("--max-memory") && !(std::isfinite(max_memory_mb) && max_memory_mb >= 1))
    return usage_error("--max-memory must be a number of MiB >= 1");
  if (!args.has("--max-memory"))
    max_memory_mb = defaultMemoryBudgetMiB();
  double block_points = 0;
  if (!args.number("--block-points", block_points, error))
    return usage_error(error);
  if (!(std::isfinite(block_points) && block_points >= 0 && block_points <= 2e9 &&
        block_points == std::floor(block_points)))
    return usage_error("--block-points must be a whole number of points >= 0");
  const std::string barcode_path = args.value("--barcode");
  if (args.has("--barcode") && (barcode_path.empty() || extensionOf(barcode_path) != ".png"))
    return usage_error("--barcode needs a file name ending in .png");
  const bool want_persistence = auto_d || args.has("--persistence") || min_persistence > 0 ||
                                args.has("--barcode");
  int width = 1500, height = 560;
  if (args.has("--render-size")) {
    const std::string s = args.value("--render-size");
    char x = 0;
    std::istringstream is(s);
    if (!(is >> width >> x >> height) || x != 'x' || !is.eof() || width < 300 ||
        height < 200 || width > 8000 || height > 8000)
      return usage_error("--render-size expects WxH with 300 <= W, 200 <= H, both <= 8000");
  }
  // Noise filters (PCL), parsed up front so a typo costs nothing.
  auto parse_list = [&](const std::string& opt, std::size_t count, std::vector<double>& vals) {
    vals.clear();
    std::string s = args.value(opt);
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream is(s);
    double x;
    while (is >> x)
      vals.push_back(x);
    if (!is.eof() || vals.size() != count)
      return false;
    for (double v : vals)
      if (!std::isfinite(v))
        return false;
    return true;
  };
  std::vector<double> crop, sor;
  double voxel = 0;
  if (args.has("--crop-box")) {
    if (!parse_list("--crop-box", 6, crop) || crop[0] >= crop[3] || crop[1] >= crop[4] ||
        crop[2] >= crop[5])
      return usage_error("--crop-box expects X0,Y0,Z0,X1,Y1,Z1 with X0 < X1, Y0 < Y1, Z0 < Z1");
  }
  if (args.has("--voxel")) {
    if (!args.number("--voxel", voxel, error))
      return usage_error(error);
    if (!(std::isfinite(voxel) && voxel > 0))
      return usage_error("--voxel must be a finite size > 0 (metres)");
  }
  if (args.has("--sor")) {
    if (!parse_list("--sor", 2, sor) || sor[0] < 1 || sor[0] != std::floor(sor[0]) || sor[0] > 1000 ||
        !(sor[1] > 0))
      return usage_error("--sor expects K,STD with a whole K in [1, 1000] and STD > 0");
  }
  // Hands, resolved before any work so a typo costs nothing.
  std::vector<EndEffector> hands;
  double loop_step = 0;
  if (!args.number("--loop-point-step", loop_step, error))
    return usage_error(error);
  if (!(std::isfinite(loop_step) && loop_step >= 0))
    return usage_error("--loop-point-step must be finite and >= 0 (metres)");
  if (!args.has("--no-grasps")) {
    std::vector<std::string> names = args.values("--hand");
    if (args.has("--all-hands") || names.empty())
      for (const auto& n : endEffectorPresetNames())
        if (std::find(names.begin(), names.end(), n) == names.end())
          names.push_back(n);
    for (const auto& n : names) {
      EndEffector hand;
      std::string herr;
      if (!resolveEndEffector(n, hand, &herr)) {
        err << "pcl_loop_grasp: --hand " << n << ": " << herr << "\n";
        return std::filesystem::exists(n) ? kExitInput : kExitUsage;
      }
      hands.push_back(hand);
    }
  }
  else if (args.has("--hand") || args.has("--all-hands"))
    return usage_error("--no-grasps contradicts --hand / --all-hands");
  const std::string render_hand = args.value("--render-hand");
  if (args.has("--render-hand")) {
    bool found = false;
    for (const auto& h : hands)
      found = found || h.name == render_hand;
    if (!found)
      return usage_error("--render-hand " + render_hand + " is not one of the hands of this run");
  }
  const std::string json_path = args.value("--json");
  const std::string png_path = args.value("--render");
  if (args.has("--json") && json_path.empty())
    return usage_error("--json needs a file name or '-'");
  if (args.has("--render")) {
    if (png_path.empty() || extensionOf(png_path) != ".png")
      return usage_error("--render needs a file name ending in .png");
  }
  // Check outputs before the work, and never clobber the input.
  for (const std::string& o : {json_path, png_path, barcode_path}) {
    if (o.empty())
      continue;
    std::error_code ec;
    if (o != "-" && std::filesystem::exists(o, ec) && std::filesystem::exists(input, ec) &&
        std::filesystem::equivalent(o, input, ec))
      return usage_error("output '" + o + "' is the input file");
    if (!checkWritable(o, error)) {
      err << "pcl_loop_grasp: " << error << "\n";
      return kExitOutput;
    }
  }
  const bool quiet = args.has("--quiet") || json_path == "-";

  // ------------------------------------------------------------- load
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  LoadInfo info;
  const auto t0 = Clock::now();
  if (!loadCloud(input, static_cast<std::size_t>(sample), static_cast<unsigned>(seed), *cloud,
                 info, error)) {
    err << "pcl_loop_grasp: " << error << "\n";
    return kExitInput;
  }
  const auto t1 = Clock::now();
  const std::size_t loaded_points = cloud->size();
  nlohmann::json filters = nlohmann::json::array();
  {
    std::string ferr;
    if (!applyFilters(cloud, crop, voxel, sor, filters, ferr)) {
      err << "pcl_loop_grasp: " << ferr << "\n";
      return kExitInput;
    }
  }
  if (cloud->empty()) {
    err << "pcl_loop_grasp: no point is left after the filters (" << filters.dump()
        << "); loosen --crop-box / --sor\n";
    return kExitInput;
  }
  const auto t1f = Clock::now();

  // ------------------------------------------------------------- spacing, d
  std::vector<std::array<double, 3>> pts;
  pts.reserve(cloud->size());
  std::size_t finite = 0;
  for (const auto& p : *cloud)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
      pts.push_back({p.x, p.y, p.z});
      ++finite;
    }
  if (finite == 0) {
    err << "pcl_loop_grasp: '" << input << "' has no point with finite coordinates ("
        << cloud->size() << " points, all NaN/Inf)\n";
    return kExitInput;
  }
  const double spacing = meanNearestNeighbourDistance(pts);
  pts.clear();
  pts.shrink_to_fit();
  std::string d_source = auto_d ? "auto (H1 persistence)" : "command line (-d)";
  if (!args.has("-d")) {
    if (!(spacing > 0)) {
      err << "pcl_loop_grasp: cannot derive d: the cloud has fewer than two distinct points; "
             "give -d\n";
      return kExitInput;
    }
  }
  if (!args.has("-d") && !auto_d) {
    d = d_factor * spacing;
    d_source = fmt(d_factor) + " x mean nearest-neighbour spacing";
  }
  const auto t2 = Clock::now();

  // ------------------------------------------------------------- K_d
  const auto level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(d);
  // Tetrahedra kept: the loop stage clears positive triangles with them.
  refine.setAutoMaxEdgeLength(auto_d);
  refine.setComputePersistence(want_persistence);
  refine.setMemoryLimit(static_cast<std::size_t>(max_memory_mb * 1024.0 * 1024.0));
  refine.setBlockPoints(static_cast<std::size_t>(block_points));
  refine.setNumberOfThreads(static_cast<unsigned>(slab_threads)); // slabs at once
  auto complex = std::make_shared<LoopComplex>();
  const bool ok = refine.compute(*complex);
  const auto t3 = Clock::now();
  if (!ok) {
    pcl::console::setVerbosityLevel(level);
    err << "pcl_loop_grasp: " << refine.getLastError() << "\n";
    return kExitInput;
  }
  const FiltrationPersistenceConstPtr persistence = refine.getFiltrationPersistence();
  if (auto_d)
    d = refine.getUsedMaxEdgeLength();
  if (default_persistence && spacing > 0)
    min_persistence = refine.getAutoDResult().min_persistence / spacing;

  // ------------------------------------------------------------- loops
  ShortLoopExtractor<pcl::PointXYZ> extractor;
  extractor.setInputCloud(cloud);
  extractor.setInputComplex(complex);
  extractor.setMinLoopDiameter(min_diam);
  extractor.setExact(!args.has("--approximate"));
  extractor.setApproximateRoots(static_cast<int>(roots));
  extractor.setWorkLimit(work_limit);
  extractor.setNumberOfThreads(static_cast<unsigned>(threads));
  extractor.setFiltrationPersistence(persistence);
  extractor.setMinPersistence(min_persistence * spacing);
  std::vector<Loop> loops;
  const bool ok2 = extractor.compute(loops);
  pcl::console::setVerbosityLevel(level);
  const auto t4 = Clock::now();
  if (!ok2) {
    err << "pcl_loop_grasp: " << extractor.getLastError() << "\n";
    return kExitProcessing;
  }

  // ------------------------------------------------------------- volumes and frames
  struct HandResult
  {
    EndEffector hand;
    double search_radius = 0;
    std::vector<LoopVolume> volumes;
    std::vector<GraspFrame> accepted, rejected;
  };
  std::vector<HandResult> per_hand;
  double volumes_ms = 0, frames_ms = 0;
  if (!hands.empty() && !loops.empty()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    // Shared by the hands; the slicer builds it on first use (interpolated loop points
    // whose edge leaves the slab), so the default run never pays for it.
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(false);
    double max_diameter = 0;
    for (const auto& l : loops)
      max_diameter = std::max(max_diameter, l.diameter);
    for (const EndEffector& hand : hands) {
      HandResult hr;
      hr.hand = hand;
      // Search ball: the loop's neighbourhood, and beyond phi, so that a volume cut off
      // by the ball is known to be wider than the hand can hold.
      hr.search_radius = std::max(2 * hand.height + max_diameter, 1.25 * hand.phi);
      const auto v0 = Clock::now();
      LoopSliceVolume<pcl::PointXYZ> slicer;
      slicer.setInputCloud(cloud);
      slicer.setInputComplex(complex);
      slicer.setInputLoops(loops);
      slicer.setSliceWidth(hand.height);
      slicer.setExtentLimit(hand.phi);
      slicer.setLoopPointStep(loop_step);
      slicer.setMaxExtent(hr.search_radius);
      slicer.setSearchMethod(tree);
      slicer.setNumberOfThreads(static_cast<unsigned>(threads));
      if (!slicer.compute(hr.volumes)) {
        pcl::console::setVerbosityLevel(level);
        err << "pcl_loop_grasp: slice volumes for " << hand.name << ": " << slicer.getLastError()
            << "\n";
        return kExitProcessing;
      }
      const auto v1 = Clock::now();
      GraspFrameEstimator<pcl::PointXYZ> frames;
      frames.setInputCloud(cloud);
      frames.setInputLoops(loops);
      frames.setInputVolumes(hr.volumes);
      frames.setEndEffector(hand);
      if (!frames.compute(hr.accepted)) {
        pcl::console::setVerbosityLevel(level);
        err << "pcl_loop_grasp: grasp frames for " << hand.name << ": " << frames.getLastError()
            << "\n";
        return kExitProcessing;
      }
      hr.rejected = frames.getRejected();
      volumes_ms += ms(v0, v1);
      frames_ms += ms(v1, Clock::now());
      per_hand.push_back(std::move(hr));
    }
    pcl::console::setVerbosityLevel(level);
  }
  else
    for (const EndEffector& hand : hands)
      per_hand.push_back({hand, 0.0, {}, {}, {}});

  // ------------------------------------------------------------- picture
  double render_ms = 0;
  std::string png;
  if (!png_path.empty()) {
    const auto r0 = Clock::now();
    RenderScene scene;
    scene.title = std::filesystem::path(input).filename().string() + ": " +
                  std::to_string(cloud->size()) + " points, d = " + fmt(d, 3) +
                  " m, rank H1 = " + std::to_string(extractor.getRank()) + ", " +
                  std::to_string(loops.size()) + " loop(s) >= " + fmt(min_diam, 3) + " m";
    for (const auto& p : *cloud)
      scene.points.emplace_back(p.x, p.y, p.z);
    for (std::size_t i = 0; i < loops.size(); ++i) {
      RenderScene::Polyline pl;
      pl.color = paletteColor(static_cast<int>(i));
      for (int v : loops[i].vertices) {
        const auto& q = complex->positions[static_cast<std::size_t>(v)];
        pl.points.emplace_back(q[0], q[1], q[2]);
      }
      scene.polylines.push_back(pl);
      scene.markers.push_back({loops[i].center, pl.color, 8});
      scene.legend.push_back({"loop " + std::to_string(i) + ": length " +
                                  fmt(loops[i].length, 3) + " m, diameter " +
                                  fmt(loops[i].diameter, 3) + " m",
                              pl.color});
    }
    if (loops.empty())
      scene.legend.push_back({"no loop with diameter >= " + fmt(min_diam, 3) + " m", Rgb()});
    // Grasps of one hand (the paper's Fig. 5 colours): accepted frames as axes with a red
    // centre, rejected centres in yellow, and the accepted slice hulls. The hand drawn is
    // --render-hand, else the most local one that has grasps (smallest phi).
    const Rgb red{220, 20, 20}, yellow{235, 190, 0}, hull_color{90, 120, 200};
    const HandResult* shown = nullptr;
    for (const auto& hr : per_hand) {
      if (!render_hand.empty()) {
        if (hr.hand.name == render_hand)
          shown = &hr;
        continue;
      }
      if (!hr.accepted.empty() && (!shown || hr.hand.phi < shown->hand.phi))
        shown = &hr;
    }
    if (!shown && render_hand.empty() && !per_hand.empty())
      shown = &per_hand.front();
    if (shown) {
      Eigen::Vector3f lo3, hi3;
      {
        Eigen::Vector4f a4, b4;
        pcl::getMinMax3D(*cloud, a4, b4);
        lo3 = a4.head<3>();
        hi3 = b4.head<3>();
      }
      const double axis_len = 0.06 * static_cast<double>((hi3 - lo3).norm());
      for (const auto& f : shown->rejected)
        scene.markers.push_back({f.position, yellow, 5});
      for (const auto& f : shown->accepted) {
        RenderScene::Axes ax;
        ax.origin = f.position;
        ax.x = f.rotation.col(0);
        ax.y = f.rotation.col(1);
        ax.z = f.rotation.col(2);
        ax.length = axis_len;
        scene.frames.push_back(ax);
        scene.markers.push_back({f.position, red, 5});
        if (f.rotated || f.volume < 0 || static_cast<std::size_t>(f.volume) >= shown->volumes.size())
          continue;
        const auto& vol = shown->volumes[static_cast<std::size_t>(f.volume)];
        for (const auto& face : vol.hull_faces)
          for (int k2 = 0; k2 < 3; ++k2) {
            RenderScene::Polyline pl;
            pl.color = hull_color;
            pl.closed = false;
            pl.thickness = 1;
            pl.points = {vol.hull_vertices[static_cast<std::size_t>(face[static_cast<std::size_t>(k2)])],
                         vol.hull_vertices[static_cast<std::size_t>(face[static_cast<std::size_t>((k2 + 1) % 3)])]};
            scene.polylines.insert(scene.polylines.begin(), pl); // under the loops
          }
      }
      scene.legend.push_back({shown->hand.name + ": " + std::to_string(shown->accepted.size()) +
                                  " grasp frames (x red, y green, z = approach blue)",
                              red});
      scene.legend.push_back({shown->hand.name + ": " + std::to_string(shown->rejected.size()) +
                                  " rejected (volume wider than phi " + fmt(shown->hand.phi, 3) + " m)",
                              yellow});
      scene.legend.push_back({"slice hulls of the accepted frames", hull_color});
      std::string others;
      for (const auto& hr : per_hand)
        if (&hr != shown)
          others += (others.empty() ? "" : ", ") + hr.hand.name + " " + std::to_string(hr.accepted.size());
      if (!others.empty())
        scene.legend.push_back({"grasps of the other hands: " + others, Rgb{120, 120, 120}});
    }
    if (!renderPng(scene, width, height, png)) {
      err << "pcl_loop_grasp: could not encode the PNG picture\n";
      return kExitOutput;
    }
    render_ms = ms(r0, Clock::now());
  }

  // ------------------------------------------------------------- report
  nlohmann::json j;
  j["tool"] = "pcl_loop_grasp";
  j["version"] = "0.1.0";
  j["input"] = {{"file", input},
                {"format", info.format},
                {"points", loaded_points},
                {"points_after_filters", cloud->size()},
                {"finite_points", finite},
                {"sampled_from_mesh", info.sampled}};
  if (info.organized_width > 0)
    j["input"]["organized"] = {{"width", info.organized_width}, {"height", info.organized_height}};
  j["parameters"] = {{"d", d},
                     {"d_source", d_source},
                     {"mean_spacing", spacing},
                     {"min_loop_diameter", min_diam},
                     {"exact", extractor.isExact()},
                     {"work_limit", work_limit},
                     {"threads", static_cast<unsigned>(threads)},
                     {"filters", filters},
                     {"units", "metres"}};
  if (info.sampled)
    j["parameters"]["sample"] = {{"points", static_cast<std::size_t>(sample)},
                                 {"seed", static_cast<unsigned>(seed)}};
  j["complex"] = {{"vertices", complex->numVertices()},
                  {"edges", complex->edges.size()},
                  {"triangles", complex->triangles.size()},
                  {"tetrahedra", complex->num_tetrahedra},
                  {"components", extractor.getNumComponents()},
                  {"dimension", complex->dimension},
                  {"invalid_points_skipped", complex->num_invalid},
                  {"duplicate_points_merged", complex->num_duplicates}};
  j["rank_h1"] = extractor.getRank();
  j["parameters"]["min_persistence"] = min_persistence;
  j["parameters"]["block_points"] = static_cast<std::size_t>(block_points);
  j["parameters"]["slab_threads"] = static_cast<unsigned>(slab_threads);
  j["complex"]["slabs"] = refine.getStats().blocks;
  j["complex"]["slab_points"] = refine.getUsedBlockPoints();
  // The default budget depends on the machine's free memory: reported as such, so that the
  // report stays byte-identical across runs (--no-timings).
  j["parameters"]["max_memory_mib"] =
      args.has("--max-memory") ? nlohmann::json(max_memory_mb)
                               : nlohmann::json("default: 3/4 of the available memory");
  if (persistence)
    j["loops_short_lived"] = extractor.getNumShortLived();
  if (auto_d) {
    const AutoDResult& a = refine.getAutoDResult();
    const AutoDOptions opt;
    j["parameters"]["auto_d"] = {
        {"d", a.d},
        {"d_over_spacing", a.d / a.mean_spacing},
        {"mean_spacing", a.mean_spacing},
        {"d_connected", std::isfinite(a.d_connected) ? nlohmann::json(a.d_connected) : nlohmann::json(nullptr)},
        {"long_lived", a.long_lived.size()},
        {"long_lived_alive", a.long_lived_alive},
        {"short_lived_alive", a.short_lived_alive},
        {"reason", a.reason},
        {"rule", {{"min_ratio", opt.min_ratio},
                  {"min_persistence_spacings", opt.min_persistence},
        {"min_persistence_used", a.min_persistence},
                  {"connected_fraction", opt.connected_fraction},
                  {"margin", opt.margin},
                  {"min_factor", opt.min_factor},
                  {"max_factor", opt.max_factor}}}};
  }
  if (persistence) {
    nlohmann::json h1 = nlohmann::json::array();
    for (const auto& p : persistence->h1())
      h1.push_back({p.birth, std::isinf(p.death) ? nlohmann::json(nullptr) : nlohmann::json(p.death)});
    const auto& h0 = persistence->h0Deaths();
    std::size_t comps_at_d = persistence->numVertices();
    for (double v : h0)
      comps_at_d -= v < d ? 1 : 0;
    j["barcode"] = {{"note", "the whole Delaunay filtration: H1 [birth, death] in metres; "
                             "H0: every component is born at 0 and dies at a merge length"},
                    {"h1", h1},
                    {"h0_deaths", h0},
                    {"components_at_d", comps_at_d}};
  }
  j["loops_below_min_diameter"] = extractor.getNumBelowMinDiameter();
  j["loops"] = nlohmann::json::array();
  for (std::size_t i = 0; i < loops.size(); ++i) {
    j["loops"].push_back(loopToJson(loops[i], i));
  }
  j["parameters"]["loop_point_step"] = loop_step;
  j["parameters"]["hands"] = nlohmann::json::array();
  j["grasps"] = nlohmann::json::array();
  j["rejected"] = nlohmann::json::array();
  for (const auto& hr : per_hand) {
    j["parameters"]["hands"].push_back({{"name", hr.hand.name},
                                        {"height", hr.hand.height},
                                        {"radius", hr.hand.radius},
                                        {"phi", hr.hand.phi},
                                        {"symmetric", hr.hand.symmetric},
                                        {"source", hr.hand.source},
                                        {"search_radius", hr.search_radius},
                                        {"volumes", hr.volumes.size()},
                                        {"accepted", hr.accepted.size()},
                                        {"rejected", hr.rejected.size()}});
    for (const auto& f : hr.accepted)
      j["grasps"].push_back(graspToJson(f));
    for (const auto& f : hr.rejected)
      j["rejected"].push_back(rejectedToJson(f));
  }
  nlohmann::json bars = nlohmann::json::array();
  for (const auto& p : extractor.getPersistencePairs())
    bars.push_back({p.birth, std::isinf(p.death) ? nlohmann::json(nullptr) : nlohmann::json(p.death)});
  j["persistence_h1"] = {{"note", "[birth, death] in metres; death null = alive at d"},
                         {"pairs", bars}};
  const auto t5 = Clock::now();
  if (!args.has("--no-timings")) // the only run-dependent part of the report
    j["timings_ms"] = {{"load", ms(t0, t1)},
                     {"filters", ms(t1, t1f)},
                     {"spacing", ms(t1f, t2)},
                     {"delaunay", ms(t2, t3)},
                     {"loops", ms(t3, t4)},
                     {"volumes", volumes_ms},
                     {"frames", frames_ms},
                     {"render", render_ms},
                     {"total", ms(t_start, t5)}};
  if (persistence && !args.has("--no-timings")) // part of "delaunay": the whole barcode
    j["timings_ms"]["barcode"] = persistence->computeMs();
  if (!json_path.empty()) {
    if (!writeFileAtomic(json_path, j.dump(2) + "\n", error, &out)) {
      err << "pcl_loop_grasp: " << error << "\n";
      return kExitOutput;
    }
  }
  if (!png_path.empty() && !writeFileAtomic(png_path, png, error)) {
    err << "pcl_loop_grasp: " << error << "\n";
    return kExitOutput;
  }
  if (!barcode_path.empty() && persistence) {
    BarcodeScene bs;
    bs.title = std::filesystem::path(input).filename().string() + ": barcode of the Delaunay "
               "edge-length filtration, " + std::to_string(persistence->numVertices()) + " vertices";
    std::vector<char> is_long(persistence->h1().size(), 0);
    if (auto_d)
      for (std::size_t i : refine.getAutoDResult().long_lived)
        is_long[i] = 1;
    for (std::size_t i = 0; i < persistence->h1().size(); ++i) {
      const auto& p = persistence->h1()[i];
      bs.h1.emplace_back(p.birth, p.death);
      bs.highlight.push_back(auto_d ? is_long[i] != 0
                                    : p.death - p.birth >= std::max(min_persistence, 4.0) * spacing &&
                                          p.death >= 3 * p.birth);
    }
    bs.h0_deaths = persistence->h0Deaths();
    bs.num_vertices = persistence->numVertices();
    bs.d = d;
    bs.spacing = spacing;
    bs.d_label = "d = " + fmt(d, 3) + " m (" + fmt(d / spacing, 3) + " s)" + (auto_d ? ", auto" : "");
    std::string bpng;
    if (!renderBarcodePng(bs, 1200, 700, bpng)) {
      err << "pcl_loop_grasp: could not encode the barcode PNG\n";
      return kExitOutput;
    }
    if (!writeFileAtomic(barcode_path, bpng, error)) {
      err << "pcl_loop_grasp: " << error << "\n";
      return kExitOutput;
    }
  }

  if (!quiet) {
    out << input << ": " << cloud->size() << " points";
    if (complex->num_invalid)
      out << " (" << complex->num_invalid << " NaN/Inf skipped)";
    if (complex->num_duplicates)
      out << " (" << complex->num_duplicates << " duplicates merged)";
    out << ", mean spacing " << fmt(spacing) << " m, d = " << fmt(d) << " m (" << d_source
        << ")\n";
    if (auto_d)
      out << "auto d: " << refine.getAutoDResult().reason << "\n";
    out << "K_d: " << complex->numVertices() << " vertices, " << complex->edges.size()
        << " edges, " << complex->triangles.size() << " triangles, "
        << extractor.getNumComponents() << " component(s); rank H1 = " << extractor.getRank()
        << "\n";
    if (refine.getStats().blocks > 0)
      out << "  triangulated in " << refine.getStats().blocks << " slabs of about "
          << refine.getUsedBlockPoints() << " points"
          << (block_points == 0 ? " (chosen to fit the memory limit, --max-memory)" : "")
          << ", " << refine.getStats().block_workers << " at a time\n";
    for (std::size_t i = 0; i < loops.size(); ++i)
      out << "  loop " << i << ": length " << fmt(loops[i].length) << " m, diameter "
          << fmt(loops[i].diameter) << " m, " << loops[i].vertices.size()
          << " vertices, centre (" << fmt(loops[i].center.x()) << ", "
          << fmt(loops[i].center.y()) << ", " << fmt(loops[i].center.z()) << ")"
          << (persistence ? ", class dies at " + fmt(loops[i].death) + " m (born " +
                                fmt(loops[i].birth) + " m)"
                          : std::string())
          << (loops[i].certified ? std::string() : ", not certified shortest")
          << "\n";
    if (persistence && extractor.getNumShortLived() > 0)
      out << "  " << extractor.getNumShortLived() << " loop(s) dropped: their class lives less "
          << "than " << fmt(min_persistence) << " x the mean spacing\n";
    std::size_t total_grasps = 0, total_volumes = 0;
    for (const auto& hr : per_hand) {
      total_grasps += hr.accepted.size();
      total_volumes += hr.volumes.size();
      if (!loops.empty())
        out << "  hand " << hr.hand.name << " (phi " << fmt(hr.hand.phi, 3) << " m): "
            << hr.accepted.size() << " grasp frame(s), " << hr.rejected.size() << " rejected\n";
    }
    if (!loops.empty() && !per_hand.empty() && total_grasps == 0) {
      double max_phi = 0;
      for (const auto& hr : per_hand)
        max_phi = std::max(max_phi, hr.hand.phi);
      out << "No grasp: all " << total_volumes << " slice volumes are wider than phi of every "
          << "hand (largest phi " << fmt(max_phi, 3) << " m): the loops run through parts too "
          << "thick for these hands. Try a hand with a larger phi (--hand FILE), or check that "
          << "the loops are real handles (a larger -d closes sampling gaps).\n";
    }
    if (loops.empty()) {
      if (extractor.getRank() == 0)
        out << "No loop: K_d has no non-contractible loop at d = " << fmt(d)
            << " m. If the object has a hole, try a larger -d (or --d-factor).\n";
      else
        out << "No loop: all " << extractor.getRank() << " loops are below the minimum "
            << "diameter of " << fmt(min_diam) << " m (sampling gaps or small holes). "
            << "Try a larger -d to close sampling gaps, or a smaller --min-loop-diameter.\n";
    }
    out << "time: " << fmt(ms(t_start, Clock::now()), 4) << " ms (delaunay " << fmt(ms(t2, t3), 4)
        << ", loops " << fmt(ms(t3, t4), 4) << ", volumes " << fmt(volumes_ms, 4) << ", frames "
        << fmt(frames_ms, 4) << ")\n";
  }
  if (args.has("--view")) {
    std::vector<std::vector<Eigen::Vector3d>> polylines;
    for (const auto& l : loops) {
      polylines.emplace_back();
      for (int v : l.vertices) {
        const auto& q = complex->positions[static_cast<std::size_t>(v)];
        polylines.back().emplace_back(q[0], q[1], q[2]);
      }
    }
    std::vector<Eigen::Affine3d> poses;
    double size = 0.02;
    for (const auto& hr : per_hand)
      for (const auto& f : hr.accepted) {
        Eigen::Affine3d a = Eigen::Affine3d::Identity();
        a.linear() = f.rotation;
        a.translation() = f.position;
        poses.push_back(a);
        size = std::max(0.01, hr.hand.height / 4);
      }
    std::string msg;
    if (!showInViewer(cloud, polylines, poses, size, "pcl_loop_grasp: " + input, msg))
      err << "pcl_loop_grasp: " << msg << "\n";
  }
  return kExitOk;
}

} // namespace app
} // namespace pcl_loops
