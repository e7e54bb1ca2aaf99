/*
 * DelaunayRefine / buildDelaunayComplex: bad input, lower dimensions, invariants.
 */
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/console/print.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>

using namespace pcl_loops;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr
cloudOf(const std::vector<std::array<float, 3>>& pts)
{
  auto c = pcl::make_shared<Cloud>();
  for (const auto& p : pts)
    c->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  return c;
}

Cloud::Ptr
randomCube(std::size_t n, unsigned seed, float scale = 1.f)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, scale);
  auto c = pcl::make_shared<Cloud>();
  for (std::size_t i = 0; i < n; ++i)
    c->push_back(pcl::PointXYZ(u(rng), u(rng), u(rng)));
  return c;
}

bool
build(const Cloud::Ptr& cloud, double d, LoopComplex& out, std::string* err = nullptr,
      const std::vector<int>* indices = nullptr)
{
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  if (indices)
    refine.setIndices(pcl::make_shared<pcl::Indices>(indices->begin(), indices->end()));
  refine.setMaxEdgeLength(d);
  const bool ok = refine.compute(out);
  if (err)
    *err = refine.getLastError();
  return ok;
}

class Quiet : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
};

double
det3(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c)
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

} // namespace

using DelaunayRefineTest = Quiet;

TEST_F(DelaunayRefineTest, RejectsBadMaxEdgeLength)
{
  auto cloud = randomCube(20, 1);
  for (double d : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    LoopComplex c;
    c.positions.push_back({1, 2, 3}); // must be cleared
    std::string err;
    EXPECT_FALSE(build(cloud, d, c, &err)) << d;
    EXPECT_NE(err.find("maximal edge length d"), std::string::npos) << err;
    EXPECT_EQ(c.numVertices(), 0u);
    EXPECT_TRUE(c.edges.empty());
  }
}

TEST_F(DelaunayRefineTest, EmptyMissingAndAllNaNInput)
{
  LoopComplex c;
  std::string err;
  DelaunayRefine<pcl::PointXYZ> no_input;
  no_input.setMaxEdgeLength(1.0);
  EXPECT_FALSE(no_input.compute(c));
  EXPECT_NE(no_input.getLastError().find("no input cloud"), std::string::npos);

  EXPECT_FALSE(build(pcl::make_shared<Cloud>(), 1.0, c, &err));
  EXPECT_NE(err.find("empty"), std::string::npos) << err;

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(build(cloudOf({{nan, 0, 0}, {0, inf, 0}, {nan, nan, nan}}), 1.0, c, &err));
  EXPECT_NE(err.find("finite"), std::string::npos) << err;
  EXPECT_NE(err.find("3 NaN/Inf"), std::string::npos) << err;
  EXPECT_EQ(c.numVertices(), 0u);
}

TEST_F(DelaunayRefineTest, NaNPointsSkippedAndCounted)
{
  auto cloud = randomCube(50, 2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  (*cloud)[3].x = nan;
  (*cloud)[10].z = std::numeric_limits<float>::infinity();
  (*cloud)[11].y = -std::numeric_limits<float>::infinity();
  LoopComplex c;
  ASSERT_TRUE(build(cloud, 0.5, c));
  EXPECT_EQ(c.num_invalid, 3u);
  EXPECT_EQ(c.numVertices(), 47u);
  EXPECT_EQ(c.point_to_vertex[3], -1);
  EXPECT_EQ(c.point_to_vertex[10], -1);
  for (std::size_t v = 0; v < c.numVertices(); ++v)
    for (double x : c.positions[v])
      EXPECT_TRUE(std::isfinite(x));
}

TEST_F(DelaunayRefineTest, DuplicatesMergedWithMapping)
{
  auto cloud = randomCube(30, 3);
  // 3 copies of point 5, 1 copy of point 7, appended.
  cloud->push_back((*cloud)[5]);
  cloud->push_back((*cloud)[5]);
  cloud->push_back((*cloud)[7]);
  cloud->push_back((*cloud)[5]);
  LoopComplex c;
  ASSERT_TRUE(build(cloud, 0.6, c));
  EXPECT_EQ(c.num_duplicates, 4u);
  EXPECT_EQ(c.numVertices(), 30u);
  for (int i : {30, 31, 33})
    EXPECT_EQ(c.point_to_vertex[static_cast<std::size_t>(i)], c.point_to_vertex[5]);
  EXPECT_EQ(c.point_to_vertex[32], c.point_to_vertex[7]);
  // The representative is the first index.
  EXPECT_EQ(c.vertex_to_point[static_cast<std::size_t>(c.point_to_vertex[5])], 5);
  // No zero-length edge.
  for (const auto& e : c.edges)
    EXPECT_GT(e.length, 0.0);
  // Many exact duplicates of few points.
  auto dup = pcl::make_shared<Cloud>();
  for (int k = 0; k < 1000; ++k)
    dup->push_back((*cloud)[static_cast<std::size_t>(k % 4)]);
  ASSERT_TRUE(build(dup, 10.0, c));
  EXPECT_EQ(c.numVertices(), 4u);
  EXPECT_EQ(c.num_duplicates, 996u);
  EXPECT_EQ(c.dimension, 3);
  EXPECT_EQ(c.edges.size(), 6u);
  EXPECT_EQ(c.triangles.size(), 4u);
  EXPECT_EQ(c.num_tetrahedra, 1u);
}

TEST_F(DelaunayRefineTest, FewPointsAndLowerDimensions)
{
  LoopComplex c;
  ASSERT_TRUE(build(cloudOf({{0, 0, 0}}), 1.0, c));
  EXPECT_EQ(c.dimension, 0);
  EXPECT_EQ(c.numVertices(), 1u);
  EXPECT_TRUE(c.edges.empty());

  ASSERT_TRUE(build(cloudOf({{0, 0, 0}, {1, 0, 0}}), 2.0, c));
  EXPECT_EQ(c.dimension, 1);
  EXPECT_EQ(c.edges.size(), 1u);
  EXPECT_DOUBLE_EQ(c.edges[0].length, 1.0);
  ASSERT_TRUE(build(cloudOf({{0, 0, 0}, {1, 0, 0}}), 1.0, c)); // strict: length < d
  EXPECT_TRUE(c.edges.empty());

  ASSERT_TRUE(build(cloudOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), 2.0, c));
  EXPECT_EQ(c.dimension, 2);
  EXPECT_EQ(c.edges.size(), 3u);
  EXPECT_EQ(c.triangles.size(), 1u);

  // Collinear: a path, no triangle, no loop.
  std::vector<std::array<float, 3>> line;
  for (int i = 0; i < 20; ++i)
    line.push_back({0.1f * static_cast<float>(i), 0.2f * static_cast<float>(i), -0.05f * static_cast<float>(i)});
  ASSERT_TRUE(build(cloudOf(line), 1.0, c));
  EXPECT_EQ(c.dimension, 1);
  EXPECT_EQ(c.edges.size(), 19u);
  EXPECT_TRUE(c.triangles.empty());

  // Coplanar: a planar Delaunay triangulation of a 6x6 grid with a hole made by d.
  std::vector<std::array<float, 3>> plane;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < 60; ++i)
    plane.push_back({u(rng), u(rng), 0.5f});
  ASSERT_TRUE(build(cloudOf(plane), 10.0, c));
  EXPECT_EQ(c.dimension, 2);
  EXPECT_EQ(c.num_tetrahedra, 0u);
  // Planar triangulation of a convex region: V - E + F = 1.
  EXPECT_EQ(static_cast<long>(c.numVertices()) - static_cast<long>(c.edges.size()) +
                static_cast<long>(c.triangles.size()),
            1);
  ShortestBasisResult res;
  computeShortestBasis(c, {}, res);
  EXPECT_EQ(res.rank, 0);

  // A planar ring of points: at the right d, one loop around the hole.
  std::vector<std::array<float, 3>> ring;
  for (int i = 0; i < 40; ++i) {
    const float a = static_cast<float>(2 * M_PI * i / 40);
    for (float r : {1.0f, 1.1f})
      ring.push_back({r * std::cos(a + (r > 1.05f ? 0.07f : 0.f)), r * std::sin(a + (r > 1.05f ? 0.07f : 0.f)), 0.f});
  }
  ASSERT_TRUE(build(cloudOf(ring), 0.3, c));
  EXPECT_EQ(c.dimension, 2);
  computeShortestBasis(c, {}, res);
  EXPECT_EQ(res.rank, 1);
  ASSERT_EQ(res.loops.size(), 1u);
  EXPECT_NEAR(res.loops[0].length, 2 * M_PI, 0.05 * 2 * M_PI);
}

TEST_F(DelaunayRefineTest, FullTriangulationIsDelaunayAndABall)
{
  for (unsigned seed = 1; seed <= 20; ++seed) {
    auto cloud = randomCube(10 + 3 * seed, seed);
    LoopComplex c;
    ASSERT_TRUE(build(cloud, 1e9, c));
    ASSERT_EQ(c.dimension, 3);
    // Euler characteristic of a triangulated ball: V - E + F - T = 1.
    EXPECT_EQ(static_cast<long>(c.numVertices()) - static_cast<long>(c.edges.size()) +
                  static_cast<long>(c.triangles.size()) - static_cast<long>(c.num_tetrahedra),
              1);
    ASSERT_EQ(c.tetrahedra.size(), c.num_tetrahedra);
    // Empty circumsphere: no vertex strictly inside any tetrahedron's circumsphere.
    for (const auto& t : c.tetrahedra) {
      const auto& a = c.positions[static_cast<std::size_t>(t[0])];
      std::array<std::array<double, 3>, 3> m;
      std::array<double, 3> rhs;
      for (int k = 0; k < 3; ++k) {
        const auto& b = c.positions[static_cast<std::size_t>(t[static_cast<std::size_t>(k) + 1])];
        double n2 = 0;
        for (int x = 0; x < 3; ++x) {
          m[static_cast<std::size_t>(k)][static_cast<std::size_t>(x)] = b[static_cast<std::size_t>(x)] - a[static_cast<std::size_t>(x)];
          n2 += m[static_cast<std::size_t>(k)][static_cast<std::size_t>(x)] * m[static_cast<std::size_t>(k)][static_cast<std::size_t>(x)];
        }
        rhs[static_cast<std::size_t>(k)] = n2 / 2;
      }
      const double D = det3(m[0], m[1], m[2]);
      ASSERT_GT(std::abs(D), 1e-12);
      std::array<double, 3> centre;
      for (int x = 0; x < 3; ++x) {
        auto mm = m;
        for (int k = 0; k < 3; ++k)
          mm[static_cast<std::size_t>(k)][static_cast<std::size_t>(x)] = rhs[static_cast<std::size_t>(k)];
        centre[static_cast<std::size_t>(x)] = det3(mm[0], mm[1], mm[2]) / D;
      }
      const double r2 = centre[0] * centre[0] + centre[1] * centre[1] + centre[2] * centre[2];
      for (std::size_t v = 0; v < c.numVertices(); ++v) {
        double q2 = 0;
        for (int x = 0; x < 3; ++x) {
          const double dd = c.positions[v][static_cast<std::size_t>(x)] - a[static_cast<std::size_t>(x)] - centre[static_cast<std::size_t>(x)];
          q2 += dd * dd;
        }
        EXPECT_GE(q2, r2 * (1 - 1e-9)) << "vertex inside a circumsphere, seed " << seed;
      }
    }
  }
}

TEST_F(DelaunayRefineTest, RefinementKeepsExactlyTheShortSimplices)
{
  auto cloud = randomCube(200, 9);
  LoopComplex full, kd;
  ASSERT_TRUE(build(cloud, 1e9, full));
  for (double d : {0.05, 0.12, 0.2, 0.35}) {
    ASSERT_TRUE(build(cloud, d, kd));
    std::set<std::pair<int, int>> expect, got;
    for (const auto& e : full.edges)
      if (e.length < d)
        expect.insert({e.u, e.v});
    for (const auto& e : kd.edges) {
      got.insert({e.u, e.v});
      EXPECT_LT(e.length, d);
    }
    EXPECT_EQ(expect, got) << "d " << d;
    // The same triangles as vertex triples (the full complex's with all edges < d).
    auto triple = [](const LoopComplex& c, const std::array<int, 3>& t) {
      std::set<int> v;
      for (int e : t) {
        v.insert(c.edges[static_cast<std::size_t>(e)].u);
        v.insert(c.edges[static_cast<std::size_t>(e)].v);
      }
      return std::vector<int>(v.begin(), v.end());
    };
    std::set<std::vector<int>> expect_tri, got_tri;
    for (const auto& t : full.triangles)
      if (full.edges[static_cast<std::size_t>(t[2])].length < d)
        expect_tri.insert(triple(full, t));
    for (const auto& t : kd.triangles) {
      const auto v = triple(kd, t);
      ASSERT_EQ(v.size(), 3u);
      got_tri.insert(v);
    }
    EXPECT_EQ(expect_tri, got_tri) << "d " << d;
    EXPECT_EQ(kd.triangles.size(), expect_tri.size());
    // The arrays are allocated at their exact size (no growth slack in the complex).
    EXPECT_EQ(kd.edges.capacity(), kd.edges.size());
    EXPECT_EQ(kd.triangles.capacity(), kd.triangles.size());
    EXPECT_EQ(kd.positions.capacity(), kd.positions.size());
    std::size_t tets = 0;
    for (const auto& t : full.tetrahedra) {
      bool all = true;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          all = all && full.findEdge(t[static_cast<std::size_t>(a)], t[static_cast<std::size_t>(b)]) >= 0 &&
                full.edges[static_cast<std::size_t>(full.findEdge(t[static_cast<std::size_t>(a)], t[static_cast<std::size_t>(b)]))].length < d;
      tets += all ? 1 : 0;
    }
    EXPECT_EQ(kd.num_tetrahedra, tets);
    // Edges sorted by length; CSR consistent.
    for (std::size_t e = 1; e < kd.edges.size(); ++e)
      EXPECT_LE(kd.edges[e - 1].length, kd.edges[e].length);
    for (std::size_t e = 0; e < kd.edges.size(); ++e)
      EXPECT_EQ(kd.findEdge(kd.edges[e].u, kd.edges[e].v), static_cast<int>(e));
  }
}

TEST_F(DelaunayRefineTest, IndicesHonouredAndChecked)
{
  auto cloud = randomCube(100, 11);
  std::vector<int> idx;
  for (int i = 0; i < 100; i += 2)
    idx.push_back(i);
  LoopComplex c;
  ASSERT_TRUE(build(cloud, 0.5, c, nullptr, &idx));
  EXPECT_EQ(c.numVertices(), 50u);
  for (std::size_t v = 0; v < c.numVertices(); ++v)
    EXPECT_EQ(c.vertex_to_point[v] % 2, 0);
  for (int i = 1; i < 100; i += 2)
    EXPECT_EQ(c.point_to_vertex[static_cast<std::size_t>(i)], -1);
  // Out-of-range index: clear error (the raw builder checks them).
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0};
  std::vector<int> bad = {0, 5};
  std::string err;
  EXPECT_FALSE(buildDelaunayComplex(xyz.data(), 2, &bad, 1.0, c, &err));
  EXPECT_NE(err.find("out of range"), std::string::npos) << err;
}

TEST_F(DelaunayRefineTest, ExtremeCoordinates)
{
  for (float scale : {1e30f, 1e-30f, 1e-6f, 1e6f}) {
    auto cloud = randomCube(80, 13, scale);
    LoopComplex c;
    ASSERT_TRUE(build(cloud, 0.3 * static_cast<double>(scale), c)) << scale;
    EXPECT_EQ(c.numVertices(), 80u);
    for (const auto& e : c.edges) {
      EXPECT_TRUE(std::isfinite(e.length));
      EXPECT_LT(e.length, 0.3 * static_cast<double>(scale));
    }
    ShortestBasisResult r;
    computeShortestBasis(c, {}, r);
    EXPECT_EQ(static_cast<int>(r.loops.size()), r.rank);
  }
}

TEST_F(DelaunayRefineTest, ExtractorBadParameters)
{
  auto cloud = randomCube(50, 17);
  auto complex = std::make_shared<LoopComplex>();
  ASSERT_TRUE(build(cloud, 0.4, *complex));
  ShortLoopExtractor<pcl::PointXYZ> ex;
  std::vector<Loop> loops(3);
  EXPECT_FALSE(ex.compute(loops));
  EXPECT_TRUE(loops.empty());
  EXPECT_NE(ex.getLastError().find("no complex"), std::string::npos);
  ex.setInputCloud(cloud);
  ex.setInputComplex(complex);
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    ex.setMinLoopDiameter(bad);
    EXPECT_FALSE(ex.compute(loops));
    EXPECT_NE(ex.getLastError().find("minimum loop diameter"), std::string::npos);
  }
  ex.setMinLoopDiameter(0);
  EXPECT_TRUE(ex.compute(loops));
  // A complex of another cloud.
  ex.setInputCloud(randomCube(10, 1));
  EXPECT_FALSE(ex.compute(loops));
  EXPECT_NE(ex.getLastError().find("built from a cloud of 50"), std::string::npos);
}
