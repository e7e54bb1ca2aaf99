/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/loop_grasp_pipeline.h>

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>

template <typename PointT>
bool
pcl_loops::LoopGraspPipeline<PointT>::compute(LoopGraspResult& result)
{
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const Clock::time_point t0 = Clock::now();
  result.clear();
  last_error_.clear();
  bool initialised = false;
  auto fail = [&](const std::string& msg) {
    last_error_ = msg;
    PCL_ERROR("[pcl_loops::%s::compute] %s\n", getClassName().c_str(), msg.c_str());
    result.clear();
    if (initialised)
      deinitCompute();
    return false;
  };
  if (!input_)
    return fail("no input cloud given (setInputCloud)");
  if (hands_.empty())
    return fail("no end effector given (addEndEffector)");
  for (const EndEffector& h : hands_)
    if (!std::isfinite(h.height) || h.height <= 0 || !std::isfinite(h.phi) || h.phi <= 0)
      return fail("end effector '" + h.name +
                  "': height and phi must be finite and > 0 (got " +
                  std::to_string(h.height) + ", " + std::to_string(h.phi) + ")");
  if (!std::isfinite(max_extent_) || max_extent_ < 0)
    return fail("max extent must be finite and >= 0");
  if (!initCompute())
    return fail("initialisation failed (bad indices?)");
  initialised = true;

  // K_d
  Clock::time_point t = Clock::now();
  DelaunayRefine<PointT> refine;
  refine.setInputCloud(input_);
  refine.setIndices(indices_);
  refine.setMaxEdgeLength(max_edge_length_);
  refine.setAutoMaxEdgeLength(auto_d_, auto_options_);
  refine.setComputePersistence(compute_persistence_);
  auto complex = std::make_shared<LoopComplex>();
  if (!refine.compute(*complex))
    return fail("Delaunay stage: " + refine.getLastError());
  result.d = refine.getUsedMaxEdgeLength();
  result.auto_d = refine.getAutoDResult();
  result.persistence = refine.getFiltrationPersistence();
  result.timings.delaunay_ms = ms(t, Clock::now());

  // Loops
  t = Clock::now();
  ShortLoopExtractor<PointT> extractor;
  extractor.setInputCloud(input_);
  extractor.setIndices(indices_);
  extractor.setInputComplex(complex);
  extractor.setMinLoopDiameter(min_loop_diameter_);
  extractor.setFiltrationPersistence(result.persistence);
  extractor.setMinPersistence(min_persistence_);
  extractor.setNumberOfThreads(threads_);
  std::vector<Loop> loops;
  if (!extractor.compute(loops))
    return fail("loop stage: " + extractor.getLastError());
  result.timings.loops_ms = ms(t, Clock::now());
  result.rank = extractor.getRank();
  result.num_components = extractor.getNumComponents();
  result.num_below_min_diameter = extractor.getNumBelowMinDiameter();
  result.num_short_lived = extractor.getNumShortLived();

  // Volumes and frames per hand; one KdTree for all hands.
  typename pcl::search::Search<PointT>::Ptr tree;
  std::vector<HandGrasps> hands;
  double volumes_ms = 0.0, frames_ms = 0.0;
  double max_diameter = 0.0;
  for (const Loop& l : loops)
    max_diameter = std::max(max_diameter, l.diameter);
  for (const EndEffector& hand : hands_) {
    HandGrasps hg;
    hg.hand = hand;
    t = Clock::now();
    if (!tree && !loops.empty()) // built by the first slicer that needs it (if any)
      tree.reset(new pcl::search::KdTree<PointT>(false));
    hg.search_radius = max_extent_ > 0
                           ? max_extent_
                           : std::max(2 * hand.height + max_diameter, 1.25 * hand.phi);
    LoopSliceVolume<PointT> slicer;
    slicer.setInputCloud(input_);
    slicer.setIndices(indices_);
    slicer.setInputComplex(complex);
    slicer.setInputLoops(loops);
    slicer.setSliceWidth(hand.height);
    slicer.setExtentLimit(hand.phi);
    slicer.setLoopPointStep(loop_point_step_);
    slicer.setTangentWindow(tangent_window_);
    slicer.setNumberOfThreads(threads_);
    slicer.setMaxExtent(hg.search_radius);
    if (tree)
      slicer.setSearchMethod(tree);
    if (!slicer.compute(hg.volumes))
      return fail("volume stage (" + hand.name + "): " + slicer.getLastError());
    volumes_ms += ms(t, Clock::now());

    t = Clock::now();
    GraspFrameEstimator<PointT> frames;
    frames.setInputCloud(input_);
    frames.setIndices(indices_);
    frames.setInputLoops(loops);
    frames.setInputVolumes(hg.volumes);
    frames.setEndEffector(hand);
    if (!frames.compute(hg.accepted))
      return fail("frame stage (" + hand.name + "): " + frames.getLastError());
    hg.rejected = frames.getRejected();
    frames_ms += ms(t, Clock::now());
    hands.push_back(std::move(hg));
  }
  deinitCompute();
  result.complex = complex;
  result.loops = std::move(loops);
  result.hands = std::move(hands);
  result.timings.volumes_ms = volumes_ms;
  result.timings.frames_ms = frames_ms;
  result.timings.total_ms = ms(t0, Clock::now());
  return true;
}

#define PCL_INSTANTIATE_LoopGraspPipeline(T)                                         \
  template class PCL_LOOPS_EXPORTS pcl_loops::LoopGraspPipeline<T>;
