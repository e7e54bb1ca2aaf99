/*
 * Fuzz target: DelaunayRefine + ShortLoopExtractor on arbitrary points and parameters.
 *
 * Input layout: a flags byte, then d, the minimum loop diameter and the landmark roots,
 * then points. Flags: bit 0 exact (else approximate), bit 1 raw points (3 x float32 per
 * point, any bit pattern: NaN, Inf, 1e38, denormals) else grid points (3 x int8 times
 * 1/64: duplicates, coplanar and collinear sets are frequent), bit 2 keep tetrahedra,
 * bit 3 raw float32 d (else a byte / 256: 0 to 64 grid steps), bit 4 raw minimum
 * diameter (else a byte times 1/64), bit 5 slabs of 8 + (a byte after the roots) % 33
 * points (DelaunayRefine::setBlockPoints). At most kMaxPoints points.
 *
 * Checked: compute() returns false only with a message and an empty output; on success
 * with slabs the complex is that of one triangulation, array by array; the complex and
 * the loops are consistent (indices in range, closed cycles, finite
 * geometry, diameter filter honoured, loops + dropped = rank).
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "fuzz_common.h"

#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/short_loop_extractor.h>

#include <cmath>
#include <memory>
#include <vector>

using namespace pcl_loops;

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  fuzz::quietPcl();
  fuzz::Bytes in(data, size);
  const std::uint8_t flags = in.byte();
  const bool exact = flags & 1, raw_points = flags & 2, keep_tets = flags & 4;
  const double d = (flags & 8) ? static_cast<double>(in.f32()) : in.byte() / 32.0 / 64.0 * 8;
  const double min_diam = (flags & 16) ? static_cast<double>(in.f32()) : in.byte() / 64.0;
  const int roots = 1 + in.byte() % 64;
  // Slabs of 8-40 points: the same complex as one triangulation (checked below). (Slabs
  // of 1-32 points halved the target's executions; the unit tests have slabs of one.)
  const std::size_t block_points = (flags & 32) ? 8 + in.byte() % 33 : 0;

  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  while (cloud->size() < fuzz::kMaxPoints && in.remaining() >= (raw_points ? 12u : 3u)) {
    pcl::PointXYZ p;
    if (raw_points) {
      p.x = in.f32();
      p.y = in.f32();
      p.z = in.f32();
    }
    else {
      p.x = static_cast<std::int8_t>(in.byte()) / 64.f;
      p.y = static_cast<std::int8_t>(in.byte()) / 64.f;
      p.z = static_cast<std::int8_t>(in.byte()) / 64.f;
    }
    cloud->push_back(p);
  }

  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(d);
  refine.setKeepTetrahedra(keep_tets);
  refine.setBlockPoints(block_points);
  auto complex = std::make_shared<LoopComplex>();
  if (!refine.compute(*complex)) {
    PCL_LOOPS_FUZZ_CHECK(!refine.getLastError().empty(), "DelaunayRefine failed silently");
    PCL_LOOPS_FUZZ_CHECK(complex->numVertices() == 0 && complex->edges.empty(),
                         "failed DelaunayRefine left a complex");
    return 0;
  }
  if (block_points > 0) {
    LoopComplex one;
    refine.setBlockPoints(0);
    PCL_LOOPS_FUZZ_CHECK(refine.compute(one), "one triangulation failed where slabs did not");
    PCL_LOOPS_FUZZ_CHECK(one.triangles == complex->triangles && one.tetrahedra == complex->tetrahedra &&
                             one.num_tetrahedra == complex->num_tetrahedra &&
                             one.adjacency_edges == complex->adjacency_edges &&
                             one.edges.size() == complex->edges.size(),
                         "slabs gave another complex than one triangulation");
    for (std::size_t e = 0; e < one.edges.size(); ++e)
      PCL_LOOPS_FUZZ_CHECK(one.edges[e].u == complex->edges[e].u && one.edges[e].v == complex->edges[e].v,
                           "slabs gave another edge than one triangulation");
  }
  const int nv = static_cast<int>(complex->numVertices());
  PCL_LOOPS_FUZZ_CHECK(complex->numVertices() <= cloud->size(), "more vertices than points");
  for (const auto& e : complex->edges) {
    PCL_LOOPS_FUZZ_CHECK(e.u >= 0 && e.u < nv && e.v >= 0 && e.v < nv && e.u != e.v,
                         "edge end out of range");
    PCL_LOOPS_FUZZ_CHECK(e.length >= 0 && e.length < d, "edge not shorter than d");
  }
  const int ne = static_cast<int>(complex->edges.size());
  for (const auto& t : complex->triangles)
    for (int e : t)
      PCL_LOOPS_FUZZ_CHECK(e >= 0 && e < ne, "triangle edge out of range");

  ShortLoopExtractor<pcl::PointXYZ> extractor;
  extractor.setInputCloud(cloud);
  extractor.setInputComplex(complex);
  extractor.setMinLoopDiameter(min_diam);
  extractor.setExact(exact);
  extractor.setApproximateRoots(roots);
  std::vector<Loop> loops;
  if (!extractor.compute(loops)) {
    PCL_LOOPS_FUZZ_CHECK(!extractor.getLastError().empty(), "ShortLoopExtractor failed silently");
    PCL_LOOPS_FUZZ_CHECK(loops.empty(), "failed ShortLoopExtractor left loops");
    return 0;
  }
  PCL_LOOPS_FUZZ_CHECK(extractor.getRank() >= 0, "negative rank");
  PCL_LOOPS_FUZZ_CHECK(static_cast<int>(loops.size()) + extractor.getNumBelowMinDiameter() ==
                           extractor.getRank(),
                       "loops + dropped != rank");
  for (const auto& l : loops) {
    PCL_LOOPS_FUZZ_CHECK(l.vertices.size() >= 3 && l.edges.size() == l.vertices.size() &&
                             l.point_indices.size() == l.vertices.size(),
                         "malformed loop");
    for (std::size_t i = 0; i < l.vertices.size(); ++i) {
      const int v = l.vertices[i], w = l.vertices[(i + 1) % l.vertices.size()];
      const int e = l.edges[i];
      PCL_LOOPS_FUZZ_CHECK(v >= 0 && v < nv && e >= 0 && e < ne, "loop index out of range");
      const auto& ed = complex->edges[static_cast<std::size_t>(e)];
      PCL_LOOPS_FUZZ_CHECK((ed.u == v && ed.v == w) || (ed.u == w && ed.v == v),
                           "loop edge does not join its vertices");
      const int p = l.point_indices[i];
      PCL_LOOPS_FUZZ_CHECK(p >= 0 && static_cast<std::size_t>(p) < cloud->size(),
                           "loop point index out of range");
    }
    PCL_LOOPS_FUZZ_CHECK(std::isfinite(l.length) && l.length > 0 && std::isfinite(l.diameter),
                         "non-finite loop geometry");
    PCL_LOOPS_FUZZ_CHECK(l.diameter >= min_diam, "loop below the minimum diameter kept");
  }
  return 0;
}
