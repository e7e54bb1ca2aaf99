/*
 * pcl_loops — explicit instantiations of DelaunayRefine.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/impl/delaunay_refine.hpp>

#include <algorithm>

#ifndef PCL_NO_PRECOMPILE
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>
PCL_INSTANTIATE(DelaunayRefine, (pcl::PointXYZ)(pcl::PointXYZRGB)(pcl::PointXYZRGBA)(pcl::PointNormal))
#endif

namespace pcl_loops {

std::size_t
estimateComplexMemory(std::size_t num_points, bool full, std::size_t block_points,
                      std::size_t concurrent_slabs)
{
  // Per point: CGAL's triangulation (measured 1.2-1.4 KB on surface samples) with some
  // head room, the arrays of K_d (edges 16 B, triangles 12 B, CSR adjacency, about 600 B
  // at d = 8 x spacing), and for the whole complex its edges, triangles, tetrahedra and
  // reduction (about 1.2 KB more).
  // In slabs (block_points > 0) the triangulation holds the largest slab with its
  // neighbourhood and the points added to it (taken as 1.5 slabs: 1.1-1.3 on the bench's
  // torus, up to 2.2 on its mug) at a time, and a kd-tree and marks for all.
  const double n = static_cast<double>(num_points);
  const bool slabs = block_points > 0 && !full && static_cast<double>(block_points) < n;
  const double triangulated =
      slabs ? std::min(n, 1.5 * static_cast<double>(block_points) *
                              static_cast<double>(std::max<std::size_t>(1, concurrent_slabs)))
            : n;
  const double bytes = 1600.0 * triangulated + (600.0 + (full ? 1200.0 : 0.0) + (slabs ? 64.0 : 0.0)) * n +
                       16.0 * 1024 * 1024;
  return bytes >= 1.8e19 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(bytes);
}

} // namespace pcl_loops
