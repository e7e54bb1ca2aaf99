/*
 * pcl_loops — explicit instantiations of ShortLoopExtractor, loop geometry.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl_loops/short_loop_extractor.h>
#include <pcl_loops/impl/short_loop_extractor.hpp>

#include <algorithm>
#include <cmath>

void
pcl_loops::loopGeometry(const LoopComplex& complex, const ShortLoop& in, Loop& out)
{
  out.vertices = in.vertices;
  out.edges = in.edges;
  out.length = in.length;
  out.component = in.component;
  out.certified = in.certified;
  out.point_indices.clear();
  out.center.setZero();
  for (int v : in.vertices) {
    out.point_indices.push_back(
        complex.vertex_to_point.empty() ? v
                                        : complex.vertex_to_point[static_cast<std::size_t>(v)]);
    const auto& p = complex.positions[static_cast<std::size_t>(v)];
    out.center += Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (!in.vertices.empty())
    out.center /= static_cast<double>(in.vertices.size());
  double d2 = 0;
  for (std::size_t i = 0; i < in.vertices.size(); ++i) {
    const auto& a = complex.positions[static_cast<std::size_t>(in.vertices[i])];
    for (std::size_t j = i + 1; j < in.vertices.size(); ++j) {
      const auto& b = complex.positions[static_cast<std::size_t>(in.vertices[j])];
      const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
      d2 = std::max(d2, dx * dx + dy * dy + dz * dz);
    }
  }
  out.diameter = std::sqrt(d2);
}

#ifndef PCL_NO_PRECOMPILE
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>
PCL_INSTANTIATE(ShortLoopExtractor, (pcl::PointXYZ)(pcl::PointXYZRGB)(pcl::PointXYZRGBA)(pcl::PointNormal))
#endif
