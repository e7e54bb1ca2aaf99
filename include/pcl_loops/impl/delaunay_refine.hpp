/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/delaunay_refine.h>

#include <pcl_loops/mesh_io.h>
#include <pcl_loops/impl/workers.hpp>

#include <pcl/console/print.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

template <typename PointT>
bool
pcl_loops::DelaunayRefine<PointT>::compute(LoopComplex& complex)
{
  complex.clear();
  last_error_.clear();
  auto fail = [&](const std::string& msg) {
    last_error_ = msg;
    PCL_ERROR("[pcl_loops::%s::compute] %s\n", getClassName().c_str(), msg.c_str());
    complex.clear();
    return false;
  };
  if (!input_)
    return fail("no input cloud given (setInputCloud)");
  if (!initCompute())
    return fail("initialisation failed (bad indices?)");
  if (input_->empty() || indices_->empty()) {
    deinitCompute();
    return fail("the input cloud is empty");
  }
  // PCL's search (FLANN) subtracts float coordinates: beyond FLT_MAX / 2 the bounding box
  // spans overflow to Inf and its kd-tree build aborts (found by fuzz_load_cloud: an STL
  // mesh with 3.4e38 coordinates). No metric cloud comes near; refuse it up front.
  const double kMaxCoordinate = std::numeric_limits<float>::max() / 2;
  for (const auto idx : *indices_) {
    const PointT& p = (*input_)[static_cast<std::size_t>(idx)];
    for (const float c : {p.x, p.y, p.z})
      if (std::isfinite(c) && std::abs(c) > kMaxCoordinate) {
        deinitCompute();
        char value[32];
        std::snprintf(value, sizeof value, "%.3g", static_cast<double>(c));
        return fail("point " + std::to_string(idx) + " has a coordinate of " + value +
                    ": beyond +-1.7e38 float arithmetic overflows (rescale the cloud)");
      }
  }
  std::vector<double> xyz(3 * input_->size());
  for (std::size_t i = 0; i < input_->size(); ++i) {
    xyz[3 * i + 0] = (*input_)[i].x;
    xyz[3 * i + 1] = (*input_)[i].y;
    xyz[3 * i + 2] = (*input_)[i].z;
  }
  used_d_ = 0.0;
  stats_ = DelaunayStats();
  auto_result_ = AutoDResult();
  persistence_.reset();
  const bool full = auto_d_ || compute_persistence_;
  used_block_points_ = full ? 0 : block_points_;
  if (memory_limit_ > 0) {
    const std::size_t n_points = indices_->size();
    const std::size_t cores = detail::workerCount(threads_);
    // Slabs at once: as many as workers, at most one per slab.
    auto concurrent = [&](std::size_t bp) {
      return bp > 0 ? std::max<std::size_t>(1, std::min(cores, (n_points + bp - 1) / bp)) : 1;
    };
    std::size_t need =
        estimateComplexMemory(n_points, full, used_block_points_, concurrent(used_block_points_));
    // Too large for one triangulation with d given: slabs, the largest that fit (of at
    // least kMinAutoSlab points; smaller ones cost too much time for what they save).
    constexpr std::size_t kMinAutoSlab = 20000;
    if (need > memory_limit_ && !full && block_points_ == 0)
      for (std::size_t bp = n_points / 2; bp >= kMinAutoSlab; bp /= 2)
        if (estimateComplexMemory(n_points, false, bp, concurrent(bp)) <= memory_limit_) {
          used_block_points_ = bp;
          need = estimateComplexMemory(n_points, false, bp, concurrent(bp));
          break;
        }
    if (need > memory_limit_) {
      deinitCompute();
      return fail("the complex of " + std::to_string(indices_->size()) +
                  " points would need about " + std::to_string(need >> 20) +
                  " MiB, over the memory limit of " + std::to_string(memory_limit_ >> 20) +
                  " MiB: downsample the cloud (a voxel grid) or raise the limit");
    }
  }
  std::string err;
  bool ok = false;
  if (!full) {
    ok = buildDelaunayComplex(xyz.data(), input_->size(), indices_.get(), max_edge_length_,
                              complex, &err, keep_tetrahedra_, &stats_, used_block_points_,
                              threads_);
    used_d_ = max_edge_length_;
  }
  else {
    if (!auto_d_ && !(std::isfinite(max_edge_length_) && max_edge_length_ > 0)) {
      deinitCompute();
      return fail("maximal edge length d must be finite and > 0 (got " +
                  std::to_string(max_edge_length_) + ")");
    }
    // The whole Delaunay complex, kept with its persistence; K_d is a prefix of it.
    struct Holder
    {
      LoopComplex full;
      FiltrationPersistence ph;
    };
    auto holder = std::make_shared<Holder>();
    ok = buildFullDelaunayComplex(xyz.data(), input_->size(), indices_.get(), holder->full,
                                  &err, &stats_);
    if (ok && holder->full.numVertices() > 0) {
      const auto t0 = std::chrono::steady_clock::now();
      holder->ph.compute(holder->full);
      double d = max_edge_length_;
      if (auto_d_) {
        auto_result_ = chooseMaxEdgeLength(holder->ph,
                                           meanNearestNeighbourDistance(holder->full.positions),
                                           auto_options_);
        d = auto_result_.d;
        if (!(d > 0)) {
          deinitCompute();
          return fail("d could not be chosen automatically: " + auto_result_.reason);
        }
      }
      complex = restrictComplex(holder->full, d);
      if (!keep_tetrahedra_) {
        complex.tetrahedra.clear();
        complex.tetrahedra.shrink_to_fit();
      }
      used_d_ = d;
      stats_.extraction_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
              .count();
      persistence_ = FiltrationPersistenceConstPtr(holder, &holder->ph);
    }
    else if (ok)
      complex = holder->full;
  }
  deinitCompute();
  if (!ok)
    return fail(err);
  if (complex.numVertices() == 0)
    return fail("no point of the input has finite coordinates (" +
                std::to_string(complex.num_invalid) + " NaN/Inf points skipped)");
  return true;
}

#define PCL_INSTANTIATE_DelaunayRefine(T)                                            \
  template class PCL_LOOPS_EXPORTS pcl_loops::DelaunayRefine<T>;
