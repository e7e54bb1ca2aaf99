/*
 * pcl_loops — the per-frame work of pcl_loop_grasp_stream.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "frame_pipeline.h"

#include "grasp_json.h"

#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/mesh_io.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/console/print.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <time.h>

namespace pcl_loops {
namespace app {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Clock = std::chrono::steady_clock;

double
msSince(Clock::time_point t)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

std::string
fmt(double v)
{
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

/** Loop grasp pipeline on one cluster, d from its spacing unless given. */
void
processCluster(ClusterResult& c, const FramePipelineOptions& o)
{
  const auto t0 = Clock::now();
  std::vector<std::array<double, 3>> pts;
  pts.reserve(c.cloud->size());
  for (const auto& p : *c.cloud)
    pts.push_back({p.x, p.y, p.z});
  c.mean_spacing = meanNearestNeighbourDistance(pts);
  c.auto_d = o.auto_d;
  c.d = o.d > 0 ? o.d : o.d_factor * c.mean_spacing;
  if (!(c.d > 0)) {
    c.note = "cannot derive d: the cluster has fewer than two distinct points";
    c.ms = msSince(t0);
    return;
  }
  const auto level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  bool ok = false;
  std::string why;
  if (!o.hands.empty()) {
    LoopGraspPipeline<pcl::PointXYZ> p;
    p.setInputCloud(c.cloud);
    p.setMaxEdgeLength(c.d);
    p.setAutoMaxEdgeLength(o.auto_d);
    if (o.auto_d)
      p.setMinPersistence(o.min_persistence * c.mean_spacing);
    p.setMinLoopDiameter(o.min_loop_diameter);
    p.setLoopPointStep(o.loop_point_step);
    p.setNumberOfThreads(o.threads);
    for (const auto& h : o.hands)
      p.addEndEffector(h);
    ok = p.compute(c.grasps);
    why = p.getLastError();
    if (ok && o.auto_d)
      c.d = c.grasps.d;
  }
  else { // loops only: the topology stages of the pipeline
    const auto t1 = Clock::now();
    DelaunayRefine<pcl::PointXYZ> refine;
    refine.setInputCloud(c.cloud);
    refine.setMaxEdgeLength(c.d);
    refine.setAutoMaxEdgeLength(o.auto_d);
    c.grasps.complex = std::make_shared<LoopComplex>();
    ok = refine.compute(*c.grasps.complex);
    why = refine.getLastError();
    if (ok && o.auto_d) {
      c.d = refine.getUsedMaxEdgeLength();
      c.grasps.d = c.d;
      c.grasps.auto_d = refine.getAutoDResult();
      c.grasps.persistence = refine.getFiltrationPersistence();
    }
    c.grasps.timings.delaunay_ms = msSince(t1);
    if (ok) {
      const auto t2 = Clock::now();
      ShortLoopExtractor<pcl::PointXYZ> extractor;
      extractor.setInputCloud(c.cloud);
      extractor.setInputComplex(c.grasps.complex);
      extractor.setMinLoopDiameter(o.min_loop_diameter);
      extractor.setNumberOfThreads(o.threads);
      if (o.auto_d) {
        extractor.setFiltrationPersistence(c.grasps.persistence);
        extractor.setMinPersistence(o.min_persistence * c.mean_spacing);
      }
      ok = extractor.compute(c.grasps.loops);
      why = extractor.getLastError();
      c.grasps.rank = extractor.getRank();
      c.grasps.num_components = extractor.getNumComponents();
      c.grasps.num_below_min_diameter = extractor.getNumBelowMinDiameter();
      c.grasps.num_short_lived = extractor.getNumShortLived();
      c.grasps.timings.loops_ms = msSince(t2);
    }
    c.grasps.timings.total_ms = msSince(t1);
  }
  pcl::console::setVerbosityLevel(level);
  c.processed = ok;
  if (!ok)
    c.note = "loop grasp pipeline failed: " + why;
  c.ms = msSince(t0);
}

/** Wall-clock and thread CPU time of a stage start. */
struct Stamp
{
  Clock::time_point wall;
  double cpu_ms;
};

double
threadCpuMs()
{
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

Stamp
stamp()
{
  return {Clock::now(), threadCpuMs()};
}

void
mark(FrameResult& r, const char* name, const Stamp& since)
{
  r.timings.emplace_back(name, msSince(since.wall));
  r.cpu_timings.emplace_back(name, threadCpuMs() - since.cpu_ms);
}

} // namespace

void
processFrame(const pcl::PointCloud<pcl::PointXYZRGBA>& frame,
             const FramePipelineOptions& o,
             FrameResult& r)
{
  r = FrameResult();
  const Stamp t_all = stamp();
  auto fail = [&](const std::string& stage) {
    r.ok = false;
    r.error = "no point left after " + stage;
    mark(r, "total", t_all);
  };
  // finite points as XYZ (the colour stays with the frame for the picture)
  Stamp t = stamp();
  auto cloud = pcl::make_shared<Cloud>();
  cloud->reserve(frame.size());
  for (const auto& p : frame)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      cloud->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  r.counts.emplace_back("input", frame.size());
  r.counts.emplace_back("finite", cloud->size());
  if (cloud->empty())
    return fail("removing invalid (NaN) points: the frame has no depth");
  if (o.depth_crop) {
    pcl::PassThrough<pcl::PointXYZ> pass;
    pass.setInputCloud(cloud);
    pass.setFilterFieldName("z");
    pass.setFilterLimits(static_cast<float>(o.z_min), static_cast<float>(o.z_max));
    auto out = pcl::make_shared<Cloud>();
    pass.filter(*out);
    cloud = out;
    r.counts.emplace_back("depth_crop", cloud->size());
  }
  mark(r, "depth_crop", t);
  if (cloud->empty())
    return fail("the depth crop (z in [" + fmt(o.z_min) + ", " + fmt(o.z_max) + "] m)");
  if (o.crop_box.size() == 6) {
    t = stamp();
    pcl::CropBox<pcl::PointXYZ> box;
    box.setInputCloud(cloud);
    box.setMin(Eigen::Vector4f(static_cast<float>(o.crop_box[0]), static_cast<float>(o.crop_box[1]),
                               static_cast<float>(o.crop_box[2]), 1.f));
    box.setMax(Eigen::Vector4f(static_cast<float>(o.crop_box[3]), static_cast<float>(o.crop_box[4]),
                               static_cast<float>(o.crop_box[5]), 1.f));
    auto out = pcl::make_shared<Cloud>();
    box.filter(*out);
    cloud = out;
    r.counts.emplace_back("crop_box", cloud->size());
    mark(r, "crop_box", t);
    if (cloud->empty())
      return fail("the crop box");
  }
  if (o.voxel > 0) {
    t = stamp();
    Eigen::Vector4f lo, hi;
    pcl::getMinMax3D(*cloud, lo, hi);
    const double cells = (std::floor((hi[0] - lo[0]) / o.voxel) + 1) *
                         (std::floor((hi[1] - lo[1]) / o.voxel) + 1) *
                         (std::floor((hi[2] - lo[2]) / o.voxel) + 1);
    if (cells < 2147483647.0) {
      pcl::VoxelGrid<pcl::PointXYZ> grid;
      grid.setInputCloud(cloud);
      const float v = static_cast<float>(o.voxel);
      grid.setLeafSize(v, v, v);
      auto out = pcl::make_shared<Cloud>();
      grid.filter(*out);
      cloud = out;
    }
    else {
      r.ok = false;
      r.error = "the voxel grid of " + fmt(o.voxel) + " m is too fine for this frame (" +
                fmt(cells) + " voxels); crop it or use a larger --voxel";
      mark(r, "total", t_all);
      return;
    }
    r.counts.emplace_back("voxel", cloud->size());
    mark(r, "voxel", t);
  }
  // Statistical outlier removal. By default it runs after the plane removal, on what
  // is left of the scene (the objects and the outliers near them): on a tabletop frame
  // the plane holds most points, and SOR's k-nearest-neighbour search over all of them
  // cost more than the rest of the frame together. The plane fit is RANSAC, which the
  // outliers do not disturb.
  auto outlierRemoval = [&]() {
    if (!(o.sor_k > 0 && cloud->size() > static_cast<std::size_t>(o.sor_k)))
      return true;
    const Stamp ts = stamp();
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(o.sor_k);
    sor.setStddevMulThresh(o.sor_std);
    auto out = pcl::make_shared<Cloud>();
    sor.filter(*out);
    cloud = out;
    r.counts.emplace_back("sor", cloud->size());
    mark(r, "sor", ts);
    return !cloud->empty();
  };
  if (o.sor_before_plane && !outlierRemoval())
    return fail("the statistical outlier removal");
  // supporting plane(s)
  t = stamp();
  for (int k = 0; k < o.planes && cloud->size() >= 3; ++k) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(o.plane_threshold);
    seg.setMaxIterations(o.plane_iterations);
    seg.setInputCloud(cloud);
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coeff;
    const auto level = pcl::console::getVerbosityLevel();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    seg.segment(*inliers, coeff);
    pcl::console::setVerbosityLevel(level);
    if (inliers->indices.empty() || coeff.values.size() != 4 ||
        static_cast<double>(inliers->indices.size()) <
            o.plane_min_fraction * static_cast<double>(cloud->size()))
      break; // no dominant plane
    pcl::ExtractIndices<pcl::PointXYZ> ex;
    ex.setInputCloud(cloud);
    ex.setIndices(inliers);
    ex.setNegative(true);
    auto out = pcl::make_shared<Cloud>();
    ex.filter(*out);
    r.planes.push_back({{coeff.values[0], coeff.values[1], coeff.values[2], coeff.values[3]},
                        inliers->indices.size()});
    cloud = out;
  }
  if (o.planes > 0) {
    r.counts.emplace_back("plane", cloud->size());
    mark(r, "plane", t);
    if (cloud->empty())
      return fail("the plane removal");
  }
  if (!o.sor_before_plane && !outlierRemoval())
    return fail("the statistical outlier removal");
  // clusters
  t = stamp();
  std::vector<pcl::PointIndices> found;
  {
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(false);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(o.cluster_tolerance);
    ec.setMinClusterSize(o.cluster_min);
    ec.setMaxClusterSize(o.cluster_max);
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    ec.extract(found); // largest first
  }
  for (const auto& idx : found) {
    ClusterResult c;
    c.cloud = pcl::make_shared<Cloud>(*cloud, idx.indices);
    Eigen::Vector4f lo, hi, cen;
    pcl::getMinMax3D(*c.cloud, lo, hi);
    pcl::compute3DCentroid(*c.cloud, cen);
    c.min_pt = lo.head<3>().cast<double>();
    c.max_pt = hi.head<3>().cast<double>();
    c.centroid = cen.head<3>().cast<double>();
    r.clusters.push_back(std::move(c));
  }
  mark(r, "clusters", t);
  // loop grasp pipeline per cluster
  t = stamp();
  int done = 0;
  for (auto& c : r.clusters) {
    const double diag = (c.max_pt - c.min_pt).norm();
    if (diag > o.max_cluster_size)
      c.note = "skipped: bounding box diagonal " + fmt(diag) + " m > --max-object-size " +
               fmt(o.max_cluster_size) + " m";
    else if (done >= o.max_clusters)
      c.note = "skipped: --max-clusters " + std::to_string(o.max_clusters) + " reached";
    else {
      processCluster(c, o);
      ++done;
    }
  }
  mark(r, "loop_grasp", t);
  mark(r, "total", t_all);
  r.ok = true;
}

nlohmann::json
frameResultToJson(const FrameResult& r)
{
  nlohmann::json j;
  j["points"] = nlohmann::json::object();
  for (const auto& c : r.counts)
    j["points"][c.first] = c.second;
  j["planes"] = nlohmann::json::array();
  for (const auto& p : r.planes)
    j["planes"].push_back({{"coefficients", p.first}, {"inliers", p.second}});
  j["clusters"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.clusters.size(); ++i) {
    const ClusterResult& c = r.clusters[i];
    nlohmann::json cj = {{"id", i},
                         {"points", c.cloud->size()},
                         {"centroid", {c.centroid.x(), c.centroid.y(), c.centroid.z()}},
                         {"min", {c.min_pt.x(), c.min_pt.y(), c.min_pt.z()}},
                         {"max", {c.max_pt.x(), c.max_pt.y(), c.max_pt.z()}},
                         {"processed", c.processed}};
    if (!c.note.empty())
      cj["note"] = c.note;
    if (c.processed) {
      const LoopGraspResult& g = c.grasps;
      cj["d"] = c.d;
      cj["mean_spacing"] = c.mean_spacing;
      if (c.auto_d)
        cj["auto_d"] = {{"d_connected", g.auto_d.d_connected},
                        {"long_lived_alive", g.auto_d.long_lived_alive},
                        {"short_lived_alive", g.auto_d.short_lived_alive},
                        {"reason", g.auto_d.reason}};
      if (c.auto_d)
        cj["loops_short_lived"] = g.num_short_lived;
      cj["rank_h1"] = g.rank;
      cj["components"] = g.num_components;
      cj["loops_below_min_diameter"] = g.num_below_min_diameter;
      cj["loops"] = nlohmann::json::array();
      for (std::size_t k = 0; k < g.loops.size(); ++k)
        cj["loops"].push_back(loopToJson(g.loops[k], k));
      cj["hands"] = nlohmann::json::array();
      cj["grasps"] = nlohmann::json::array();
      cj["rejected"] = nlohmann::json::array();
      for (const auto& h : g.hands) {
        cj["hands"].push_back({{"name", h.hand.name},
                               {"phi", h.hand.phi},
                               {"volumes", h.volumes.size()},
                               {"accepted", h.accepted.size()},
                               {"rejected", h.rejected.size()}});
        for (const auto& f : h.accepted)
          cj["grasps"].push_back(graspToJson(f));
        for (const auto& f : h.rejected)
          cj["rejected"].push_back(rejectedToJson(f));
      }
      cj["timings_ms"] = {{"delaunay", g.timings.delaunay_ms},
                          {"loops", g.timings.loops_ms},
                          {"volumes", g.timings.volumes_ms},
                          {"frames", g.timings.frames_ms},
                          {"total", c.ms}};
    }
    j["clusters"].push_back(cj);
  }
  j["timings_ms"] = nlohmann::json::object();
  for (const auto& t : r.timings)
    j["timings_ms"][t.first] = t.second;
  j["cpu_ms"] = nlohmann::json::object();
  for (const auto& t : r.cpu_timings)
    j["cpu_ms"][t.first] = t.second;
  if (!r.ok)
    j["error"] = r.error;
  return j;
}

} // namespace app
} // namespace pcl_loops
