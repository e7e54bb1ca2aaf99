/*
 * pcl_loops — JSON of loops and grasp frames, shared by the apps' reports.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/grasp_frame_estimator.h>
#include <pcl_loops/short_loop_extractor.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>

namespace pcl_loops {
namespace app {

/** \brief One loop: id, length and diameter (metres), centre M_l (cloud frame), persistence,
 *  component, certified (provably of a shortest basis), point indices (into the cloud
 *  the loop was computed on, cycle order). */
inline nlohmann::json
loopToJson(const Loop& l, std::size_t id)
{
  nlohmann::json j = {{"id", id},
                      {"length", l.length},
                      {"diameter", l.diameter},
                      {"center", {l.center.x(), l.center.y(), l.center.z()}},
                      {"component", l.component},
                      {"certified", l.certified},
                      {"point_indices", l.point_indices}};
  // Persistence of the loop's class in the whole Delaunay filtration, when computed.
  if (!std::isnan(l.birth)) {
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["persistence"] = {{"birth", l.birth},
                        {"death", num(l.death)},
                        {"death_over_birth", l.birth > 0 ? num(l.death / l.birth) : nlohmann::json(nullptr)}};
  }
  return j;
}

/** \brief An accepted grasp frame: position (metres), quaternion (x y z w), row-major
 *  4 x 4 matrix (p_cloud = R p_grasp + position), extent (metres), rotated copy flag. */
inline nlohmann::json
graspToJson(const GraspFrame& f)
{
  const Eigen::Quaterniond q = f.quaternion();
  const Eigen::Matrix4d m = f.matrix4();
  nlohmann::json mat = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    mat.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return {{"hand", f.hand},
          {"loop", f.loop},
          {"volume", f.volume},
          {"position", {f.position.x(), f.position.y(), f.position.z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"matrix", mat},
          {"extent", f.extent},
          {"rotated", f.rotated}};
}

/** \brief A rejected grasp frame: position, extent (metres) and the reason. */
inline nlohmann::json
rejectedToJson(const GraspFrame& f)
{
  return {{"hand", f.hand},
          {"loop", f.loop},
          {"volume", f.volume},
          {"position", {f.position.x(), f.position.y(), f.position.z()}},
          {"extent", f.extent},
          {"reason", f.reject_reason}};
}

} // namespace app
} // namespace pcl_loops
