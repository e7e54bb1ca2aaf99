/*
 * K_d from slabs (buildDelaunayComplex's block_points, DelaunayRefine::setBlockPoints):
 * the very same complex as from one triangulation, on random, surface, degenerate
 * (lattice: many cospherical points) and partly flat clouds.
 */
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/loop_complex.h>
#include <pcl_loops/mesh_io.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/console/print.h>

#include <gtest/gtest.h>

#include "shapes.h"

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace pcl_loops;

namespace {

std::vector<double>
flat(const std::vector<std::array<double, 3>>& pts)
{
  std::vector<double> xyz;
  xyz.reserve(3 * pts.size());
  for (const auto& p : pts)
    xyz.insert(xyz.end(), p.begin(), p.end());
  return xyz;
}

/** Builds K_d both ways and asserts the two are the same complex, array by array;
 *  returns the slabbed build's stats. */
DelaunayStats
expectSameComplex(const std::vector<std::array<double, 3>>& pts, double d, std::size_t block,
                  const std::string& what)
{
  SCOPED_TRACE(what + ", " + std::to_string(pts.size()) + " points, d " + std::to_string(d) +
               ", slabs of " + std::to_string(block));
  const std::vector<double> xyz = flat(pts);
  LoopComplex one, slabs, slabs2;
  std::string err;
  DelaunayStats s1, s2, s3;
  EXPECT_TRUE(buildDelaunayComplex(xyz.data(), pts.size(), nullptr, d, one, &err, true, &s1));
  EXPECT_TRUE(buildDelaunayComplex(xyz.data(), pts.size(), nullptr, d, slabs, &err, true, &s2, block, 1))
      << err;
  // Two slabs at a time: the same again.
  EXPECT_TRUE(buildDelaunayComplex(xyz.data(), pts.size(), nullptr, d, slabs2, &err, true, &s3, block, 2))
      << err;
  EXPECT_EQ(s2.blocks, s3.blocks);
  if (s2.blocks > 0) {
    EXPECT_EQ(s2.block_workers, 1u);
    EXPECT_EQ(s3.block_workers, 2u);
  }
  EXPECT_EQ(slabs.triangles, slabs2.triangles);
  EXPECT_EQ(slabs.tetrahedra, slabs2.tetrahedra);
  EXPECT_EQ(slabs.adjacency_edges, slabs2.adjacency_edges);
  EXPECT_EQ(s1.blocks, 0u);
  EXPECT_EQ(one.dimension, slabs.dimension);
  EXPECT_EQ(one.vertex_to_point, slabs.vertex_to_point);
  EXPECT_EQ(one.num_tetrahedra, slabs.num_tetrahedra);
  EXPECT_EQ(one.tetrahedra, slabs.tetrahedra);
  EXPECT_EQ(one.triangles, slabs.triangles);
  EXPECT_EQ(one.adjacency_offsets, slabs.adjacency_offsets);
  EXPECT_EQ(one.adjacency_edges, slabs.adjacency_edges);
  EXPECT_EQ(one.edges.size(), slabs.edges.size());
  std::size_t differing = 0;
  if (one.edges.size() == slabs.edges.size())
    for (std::size_t e = 0; e < one.edges.size(); ++e)
      differing += one.edges[e].u != slabs.edges[e].u || one.edges[e].v != slabs.edges[e].v ||
                   one.edges[e].length != slabs.edges[e].length;
  EXPECT_EQ(differing, 0u);
  return s2;
}

std::vector<std::array<double, 3>>
randomCube(std::size_t n, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::array<double, 3>> pts(n);
  for (auto& p : pts)
    p = {u(rng), u(rng), u(rng)};
  return pts;
}

} // namespace

TEST(DelaunayBlocks, RandomCloudsGiveTheSameComplex)
{
  std::mt19937 rng(7);
  std::size_t sliced = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 200 + static_cast<std::size_t>(rng() % 1200);
    auto pts = randomCube(n, rng);
    // Some clouds stretched along one axis (many slabs), some flattened.
    const int shape = trial % 4;
    for (auto& p : pts) {
      if (shape == 1)
        p[0] *= 5.0;
      if (shape == 2)
        p[2] *= 0.05;
    }
    const double spacing = meanNearestNeighbourDistance(pts);
    std::uniform_real_distribution<double> f(1.0, 10.0);
    const double d = f(rng) * spacing;
    const std::size_t block = 40 + rng() % (n / 2);
    const DelaunayStats s = expectSameComplex(pts, d, block, "random trial " + std::to_string(trial));
    if (s.blocks >= 2) {
      ++sliced;
      EXPECT_LE(s.largest_block, n);
      EXPECT_GE(s.block_points_total, n); // every point in some slab, margins on top
    }
  }
  EXPECT_GE(sliced, 35u); // the slabbed path did run
}

TEST(DelaunayBlocks, SurfaceSamplesGiveTheSameComplex)
{
  const auto torus = test::sampleTorus(1.0, 0.3, 3000, 3);
  const double st = meanNearestNeighbourDistance(torus);
  for (const double f : {2.0, 4.0, 8.0})
    EXPECT_GE(expectSameComplex(torus, f * st, 700, "torus x" + std::to_string(f)).blocks, 2u);
  const auto sphere = test::sampleSphere(1.0, 1500, 4);
  EXPECT_GE(expectSameComplex(sphere, 6 * meanNearestNeighbourDistance(sphere), 400, "sphere").blocks, 2u);
  const auto genus3 = test::sampleGenusSurface(3, 3000, 5);
  EXPECT_GE(expectSameComplex(genus3, 8 * meanNearestNeighbourDistance(genus3), 700, "genus 3").blocks, 2u);
}

TEST(DelaunayBlocks, LatticeWithCosphericalPointsGivesTheSameComplex)
{
  // Every unit cube of a lattice has 8 cospherical corners: the triangulation is decided
  // by CGAL's symbolic perturbation, which must come out the same in every slab.
  std::vector<std::array<double, 3>> grid;
  for (int x = 0; x < 14; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 6; ++z)
        grid.push_back({0.1 * x, 0.1 * y, 0.1 * z});
  for (const double d : {0.105, 0.145, 0.175, 0.25})
    EXPECT_GE(expectSameComplex(grid, d, 100, "lattice d " + std::to_string(d)).blocks, 2u);
  // A lattice on a cylinder (cocircular rings).
  std::vector<std::array<double, 3>> rings;
  for (int k = 0; k < 40; ++k)
    for (int a = 0; a < 24; ++a) {
      const double t = 2 * M_PI * a / 24;
      rings.push_back({0.05 * k, std::cos(t), std::sin(t)});
    }
  EXPECT_GE(expectSameComplex(rings, 0.4, 120, "rings").blocks, 2u);
}

TEST(DelaunayBlocks, FlatSlabFallsBackToOneTriangulation)
{
  // Points on the plane z = 0 except a small blob at one end: the slabs away from it are
  // flat, so the build falls back to one triangulation (still the same complex).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 800; ++i)
    pts.push_back({10 * u(rng), u(rng), 0.0});
  for (int i = 0; i < 50; ++i)
    pts.push_back({u(rng), u(rng), u(rng)});
  const DelaunayStats s = expectSameComplex(pts, 0.5, 100, "flat");
  EXPECT_EQ(s.blocks, 0u);
  // Entirely planar and collinear clouds: the lower-dimensional complex, as without slabs.
  std::vector<std::array<double, 3>> plane, line;
  for (int i = 0; i < 300; ++i) {
    plane.push_back({u(rng), u(rng), 0.0});
    line.push_back({u(rng), 2 * u(rng), 0.0});
    line.back()[1] = 2 * line.back()[0];
  }
  EXPECT_EQ(expectSameComplex(plane, 0.2, 50, "plane").blocks, 0u);
  EXPECT_EQ(expectSameComplex(line, 0.2, 50, "line").blocks, 0u);
}

TEST(DelaunayBlocks, SmallCloudsAndBadInput)
{
  std::mt19937 rng(5);
  const auto pts = randomCube(300, rng);
  // No more points than a slab: one triangulation.
  EXPECT_EQ(expectSameComplex(pts, 0.2, 300, "one slab").blocks, 0u);
  EXPECT_EQ(expectSameComplex(pts, 0.2, 100000, "huge slab").blocks, 0u);
  // Slabs of one point: about as many slabs as points, still right.
  const auto few = randomCube(60, rng);
  EXPECT_GE(expectSameComplex(few, 0.3, 1, "slabs of one point").blocks, 2u);
  // d is still checked first.
  const std::vector<double> xyz = flat(pts);
  LoopComplex c;
  std::string err;
  EXPECT_FALSE(buildDelaunayComplex(xyz.data(), pts.size(), nullptr, -1.0, c, &err, true, nullptr, 50));
  EXPECT_NE(err.find("d must be finite"), std::string::npos);
  EXPECT_EQ(c.numVertices(), 0u);
}

TEST(DelaunayBlocks, DelaunayRefineWithSlabsGivesTheSameLoops)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const auto pts = test::sampleTorus(1.0, 0.3, 5000, 9);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pts)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                   static_cast<float>(p[2])));
  // NaN points and duplicates pass through the same handling.
  cloud->push_back(pcl::PointXYZ(std::nanf(""), 0.f, 0.f));
  cloud->push_back((*cloud)[17]);
  const double d = 8 * meanNearestNeighbourDistance(pts);
  auto run = [&](std::size_t block, LoopComplex& k, std::vector<double>& lengths) {
    DelaunayRefine<pcl::PointXYZ> refine;
    refine.setInputCloud(cloud);
    refine.setMaxEdgeLength(d);
    refine.setBlockPoints(block);
    EXPECT_EQ(refine.getBlockPoints(), block);
    ASSERT_TRUE(refine.compute(k)) << refine.getLastError();
    if (block > 0)
      EXPECT_GE(refine.getStats().blocks, 2u);
    ShortLoopExtractor<pcl::PointXYZ> ex;
    ex.setInputCloud(cloud);
    ex.setInputComplex(std::make_shared<const LoopComplex>(k));
    std::vector<Loop> loops;
    ASSERT_TRUE(ex.compute(loops));
    for (const auto& l : loops)
      lengths.push_back(l.length);
  };
  LoopComplex a, b;
  std::vector<double> la, lb;
  run(0, a, la);
  run(700, b, lb);
  EXPECT_EQ(a.num_invalid, 1u);
  EXPECT_EQ(b.num_invalid, 1u);
  EXPECT_EQ(a.num_duplicates, b.num_duplicates);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(la, lb);
  EXPECT_EQ(lb.size(), 2u);
}

TEST(DelaunayBlocks, MemoryLimitChoosesSlabsWhenOneTriangulationWouldNotFit)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const std::size_t n = 60000;
  const auto pts = test::sampleTorus(1.0, 0.3, n, 21);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pts)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                   static_cast<float>(p[2])));
  const double d = 3 * meanNearestNeighbourDistance(pts);
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(d);
  refine.setNumberOfThreads(1); // one slab at a time: the estimate counts one
  LoopComplex whole, slabs;
  ASSERT_TRUE(refine.compute(whole)) << refine.getLastError();
  EXPECT_EQ(refine.getUsedBlockPoints(), 0u);
  EXPECT_EQ(refine.getStats().blocks, 0u);
  // A limit one triangulation exceeds but slabs of n / 2 points fit: slabs of n / 2.
  ASSERT_GT(estimateComplexMemory(n, false), estimateComplexMemory(n, false, n / 2));
  refine.setMemoryLimit(estimateComplexMemory(n, false, n / 2));
  ASSERT_TRUE(refine.compute(slabs)) << refine.getLastError();
  EXPECT_EQ(refine.getUsedBlockPoints(), n / 2);
  EXPECT_GE(refine.getStats().blocks, 2u);
  EXPECT_EQ(whole.triangles, slabs.triangles);
  EXPECT_EQ(whole.tetrahedra, slabs.tetrahedra);
  EXPECT_EQ(whole.edges.size(), slabs.edges.size());
  EXPECT_EQ(whole.adjacency_edges, slabs.adjacency_edges);
  // A limit that not even slabs of 20,000 points meet: refused as before, nothing built.
  refine.setMemoryLimit(estimateComplexMemory(n, false, 20000) - 1);
  EXPECT_FALSE(refine.compute(slabs));
  EXPECT_NE(refine.getLastError().find("over the memory limit"), std::string::npos);
  EXPECT_EQ(slabs.numVertices(), 0u);
  EXPECT_EQ(refine.getUsedBlockPoints(), 0u);
  // Auto d needs the whole complex: no slabs for it.
  refine.setMemoryLimit(estimateComplexMemory(n, false, n / 2));
  refine.setComputePersistence(true);
  EXPECT_FALSE(refine.compute(slabs));
  EXPECT_NE(refine.getLastError().find("over the memory limit"), std::string::npos);
}
