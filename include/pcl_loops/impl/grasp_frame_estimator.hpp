/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/grasp_frame_estimator.h>

#include <pcl/console/print.h>

#include <cmath>

template <typename PointT>
bool
pcl_loops::GraspFrameEstimator<PointT>::compute(std::vector<GraspFrame>& accepted)
{
  accepted.clear();
  rejected_.clear();
  last_error_.clear();
  bool initialised = false;
  auto fail = [&](const std::string& msg) {
    last_error_ = msg;
    PCL_ERROR("[pcl_loops::%s::compute] %s\n", getClassName().c_str(), msg.c_str());
    accepted.clear();
    rejected_.clear();
    if (initialised)
      deinitCompute();
    return false;
  };
  if (!loops_set_)
    return fail("no loops given (setInputLoops)");
  if (!volumes_set_)
    return fail("no volumes given (setInputVolumes with the result of LoopSliceVolume)");
  if (!hand_set_)
    return fail("no end effector given (setEndEffector)");
  {
    // The whole hand, not phi alone: a NaN or negative height or radius is a bad hand
    // even though only phi decides here (found by test_app_bad_input_matrix).
    std::string why;
    if (!hand_.validate(&why))
      return fail(why.rfind("end effector", 0) == 0 ? why : "end effector: " + why);
  }
  if (input_) {
    if (!initCompute())
      return fail("initialisation failed (bad indices?)");
    initialised = true;
  }
  for (std::size_t i = 0; i < volumes_.size(); ++i) {
    const LoopVolume& v = volumes_[i];
    if (v.loop < 0 || static_cast<std::size_t>(v.loop) >= loops_.size())
      return fail("volume " + std::to_string(i) + " belongs to loop " +
                  std::to_string(v.loop) + ", but there are " +
                  std::to_string(loops_.size()) + " loops");
    if (!v.point.allFinite() || !v.tangent.allFinite() || !v.center.allFinite() ||
        !std::isfinite(v.extent))
      return fail("volume " + std::to_string(i) + " has non-finite coordinates");
    if (input_)
      for (int idx : v.slice_indices)
        if (idx < 0 || static_cast<std::size_t>(idx) >= input_->size())
          return fail("volume " + std::to_string(i) + " has slice index " +
                      std::to_string(idx) + ", outside the input cloud");
  }

  const double phi = hand_.phi;
  for (std::size_t i = 0; i < volumes_.size(); ++i) {
    const LoopVolume& v = volumes_[i];
    GraspFrame f;
    f.hand = hand_.name;
    f.loop = v.loop;
    f.volume = static_cast<int>(i);
    f.position = v.center;
    f.extent = v.truncated ? std::max(v.extent, v.extent_lower_bound) : v.extent;
    const Loop& loop = loops_[static_cast<std::size_t>(v.loop)];
    if (!graspFrameRotation(v.tangent, v.point, loop.center, f.rotation)) {
      f.rotation = Eigen::Matrix3d::Identity();
      f.reject_reason = "approach undefined (M_l - P parallel to the loop tangent)";
    }
    else if (f.extent > phi) {
      f.reject_reason = "volume extent " + formatMetres(f.extent) + " m > phi " +
                        formatMetres(phi) + " m";
      if (v.truncated)
        f.reject_reason += " (at least; truncated by the search ball)";
      else if (v.stopped_early)
        f.reject_reason += " (at least; the slice stopped growing there)";
      else if (v.hull_skipped)
        f.reject_reason += " (at least; hull not needed)";
    }
    else if (v.truncated) {
      f.reject_reason = "volume truncated by the search ball (radius " +
                        formatMetres(v.search_radius) + " m <= phi " +
                        formatMetres(phi) + " m): extent unknown";
    }
    else if (reject_filled_hole_ && volumeContains(v, loop.center)) {
      f.reject_reason = "volume covers the loop centre (the slab took in the hole: the hand "
                        "would hold the body, not close through the loop)";
    }
    if (!f.reject_reason.empty()) {
      rejected_.push_back(std::move(f));
      continue;
    }
    accepted.push_back(f);
    if (!hand_.symmetric) {
      GraspFrame g = f;
      g.rotated = true;
      g.rotation.col(0) = -f.rotation.col(0);
      g.rotation.col(1) = -f.rotation.col(1);
      accepted.push_back(std::move(g));
    }
  }
  if (initialised)
    deinitCompute();
  return true;
}

#define PCL_INSTANTIATE_GraspFrameEstimator(T)                                       \
  template class PCL_LOOPS_EXPORTS pcl_loops::GraspFrameEstimator<T>;
