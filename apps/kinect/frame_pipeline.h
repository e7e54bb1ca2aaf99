/*
 * pcl_loops — the per-frame work of pcl_loop_grasp_stream: noise filters, supporting
 * plane removal, Euclidean clusters, then the loop grasp pipeline on each cluster.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/end_effector.h>
#include <pcl_loops/loop_grasp_pipeline.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace pcl_loops {
namespace app {

/** \brief Settings of processFrame(); defaults for a Kinect looking at a tabletop
 *  0.5 - 2 m away. All lengths in metres, in the camera frame (z forward). */
struct FramePipelineOptions
{
  bool depth_crop = true;       ///< PassThrough on z
  double z_min = 0.3, z_max = 2.0;
  std::vector<double> crop_box; ///< X0,Y0,Z0,X1,Y1,Z1; empty: no box
  double voxel = 0.004;         ///< voxel grid leaf size; 0: off
  int sor_k = 12;               ///< statistical outlier removal: neighbours; 0: off
  double sor_std = 2.0;         ///< ... and standard deviation multiplier
  /** \brief Run the outlier removal before the plane removal (on the whole voxelized
   *  scene) instead of after it (on what the plane leaves: the default, faster). */
  bool sor_before_plane = false;
  int planes = 1;               ///< supporting planes removed by RANSAC; 0: off
  double plane_threshold = 0.008;  ///< RANSAC inlier distance
  int plane_iterations = 200;   ///< RANSAC iterations
  double plane_min_fraction = 0.15; ///< a plane must hold this share of the points
  double cluster_tolerance = 0.012; ///< Euclidean cluster distance
  int cluster_min = 150, cluster_max = 30000; ///< cluster sizes (points)
  int max_clusters = 4;          ///< the largest clusters get the loop grasp pipeline
  double max_cluster_size = 0.5; ///< clusters with a larger bounding-box diagonal are skipped
  double d = 0;                  ///< K_d edge length; 0: d_factor x the cluster's spacing
  double d_factor = 8.0;
  /** \brief Choose d per cluster from the H1 barcode of its whole Delaunay filtration
   *  (LoopGraspPipeline::setAutoMaxEdgeLength) instead of d / d_factor. */
  bool auto_d = false;
  /** \brief Drop loops whose class lives less than this many mean spacings (death -
   *  birth in the whole filtration); used with auto_d (default as pcl_loop_grasp). */
  double min_persistence = 6.0;
  double min_loop_diameter = 0.035;
  double loop_point_step = 0;
  /** \brief Worker threads of the loop search and the slice volumes per cluster
   *  (0: one per core; the results do not depend on it). */
  unsigned threads = 0;
  std::vector<EndEffector> hands; ///< empty: loops only
};

/** \brief One cluster and what the loop grasp pipeline found on it. */
struct ClusterResult
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud; ///< the cluster's points (filtered cloud)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), min_pt, max_pt;
  bool processed = false;      ///< false: skipped (see note)
  std::string note;            ///< why skipped / why the pipeline failed
  double d = 0, mean_spacing = 0;
  bool auto_d = false;  ///< d was chosen from the barcode (see grasps.auto_d)
  LoopGraspResult grasps;
  double ms = 0;
};

/** \brief Everything processFrame() did with one frame. */
struct FrameResult
{
  bool ok = false;
  std::string error; ///< why the frame failed (empty after filtering, ...)
  /** \brief Point counts after each stage: input, finite, depth_crop, crop_box, voxel,
   *  plane, sor (named, in the order they ran; sor before plane with sor_before_plane). */
  std::vector<std::pair<std::string, std::size_t>> counts;
  /** \brief Removed planes: a, b, c, d of ax + by + cz + d = 0, and the inliers. */
  std::vector<std::pair<std::array<double, 4>, std::size_t>> planes;
  std::vector<ClusterResult> clusters;
  /** \brief Stage times in milliseconds (named, in order). */
  std::vector<std::pair<std::string, double>> timings;
  /** \brief The same stages in CPU time of the calling thread (milliseconds): what a
   *  stage costs on one core, whatever else the machine runs. */
  std::vector<std::pair<std::string, double>> cpu_timings;
};

/** \brief Runs the filters, plane removal, clustering and the loop grasp pipeline on
 *  one frame. Never throws; a frame with no point left sets ok = false and error. */
void
processFrame(const pcl::PointCloud<pcl::PointXYZRGBA>& frame,
             const FramePipelineOptions& options,
             FrameResult& result);

/** \brief JSON of a frame result: "points" (per stage), "planes", "clusters" (each with
 *  "points", "centroid", "min", "max", "d", "mean_spacing", "rank_h1", "loops",
 *  "loops_below_min_diameter", "hands", "grasps", "rejected", "timings_ms"),
 *  "timings_ms" (wall clock), "cpu_ms" (thread CPU time); "error" when it failed. */
nlohmann::json
frameResultToJson(const FrameResult& result);

} // namespace app
} // namespace pcl_loops
