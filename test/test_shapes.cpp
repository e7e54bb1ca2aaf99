/*
 * Known shapes through the PCL classes: torus, genus-2/3 surfaces, sphere, bunny scan,
 * the YCB mug (sampled from its real scan mesh).
 */
#include <cstdio>
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/mesh_io.h>
#include <pcl_loops/short_loop_extractor.h>
#include <pcl_loops/topology.h>

#include "cloud_helpers.h"
#include "shapes.h"

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

using namespace pcl_loops;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

using test::spacingOf;
using test::toCloud;

struct LoopRun
{
  int rank = -1;
  int components = -1;
  std::vector<Loop> loops;
  LoopComplexPtr complex;
};

LoopRun
runLoops(const Cloud::Ptr& cloud, double d, double min_diameter = 0.0)
{
  LoopRun r;
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(d);
  r.complex = std::make_shared<LoopComplex>();
  EXPECT_TRUE(refine.compute(*r.complex)) << refine.getLastError();
  ShortLoopExtractor<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setInputComplex(r.complex);
  ex.setMinLoopDiameter(min_diameter);
  EXPECT_TRUE(ex.compute(r.loops)) << ex.getLastError();
  r.rank = ex.getRank();
  r.components = ex.getNumComponents();
  return r;
}

} // namespace

TEST(Shapes, TorusMeridianAndInnerLongitude)
{
  const double R = 1.0, r = 0.35;
  for (unsigned seed : {1u, 2u, 3u}) {
    auto cloud = toCloud(test::sampleTorus(R, r, 4000, seed));
    const LoopRun run = runLoops(cloud, 8 * spacingOf(*cloud));
    ASSERT_EQ(run.components, 1) << "K_d must be connected at 8 x spacing";
    ASSERT_EQ(run.rank, 2);
    ASSERT_EQ(run.loops.size(), 2u);
    // Sorted by length: the meridian (2 pi r) then the inner longitude (2 pi (R - r)).
    EXPECT_NEAR(run.loops[0].length, 2 * M_PI * r, 0.05 * 2 * M_PI * r) << "seed " << seed;
    EXPECT_NEAR(run.loops[1].length, 2 * M_PI * (R - r), 0.05 * 2 * M_PI * (R - r));
    // The meridian circles the tube: its centre lies near the core circle (radius R),
    // the inner longitude circles the axis: its centre is near the origin.
    const Eigen::Vector3d m = run.loops[0].center;
    EXPECT_NEAR(std::hypot(m.x(), m.y()), R, 0.1);
    EXPECT_LT(run.loops[1].center.norm(), 0.1);
    EXPECT_NEAR(run.loops[0].diameter, 2 * r, 0.1 * 2 * r);
    EXPECT_NEAR(run.loops[1].diameter, 2 * (R - r), 0.1 * 2 * (R - r));
    // point_indices are input indices of the loop's vertices, in cycle order.
    for (const Loop& l : run.loops) {
      ASSERT_EQ(l.point_indices.size(), l.vertices.size());
      for (std::size_t i = 0; i < l.vertices.size(); ++i)
        EXPECT_EQ(run.complex->vertex_to_point[static_cast<std::size_t>(l.vertices[i])],
                  l.point_indices[i]);
    }
  }
}

TEST(Shapes, WorkLimitKeepsABasisOfTheTorusAndSaysItIsNotExact)
{
  // The 4k torus at 8 x spacing: past a work limit of 4 settled vertices per vertex (its
  // six first trees settle 6), it stops at its first level's first block with the
  // shortest candidates of those trees: still the meridian and the inner longitude (a
  // basis, each loop within 5 % of its circle), reported as not exact, for less work;
  // without the limit the same cloud gives the exact basis, no longer than this one.
  const double R = 1.0, r = 0.35;
  auto cloud = toCloud(test::sampleTorus(R, r, 4000, 1));
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(8 * spacingOf(*cloud));
  auto complex = std::make_shared<LoopComplex>();
  ASSERT_TRUE(refine.compute(*complex)) << refine.getLastError();
  double total[2] = {0, 0};
  std::size_t settled[2] = {0, 0};
  for (int limited = 0; limited < 2; ++limited) {
    ShortLoopExtractor<pcl::PointXYZ> ex;
    ex.setInputCloud(cloud);
    ex.setInputComplex(complex);
    ex.setWorkLimit(limited ? 4.0 : 0.0);
    EXPECT_EQ(ex.getWorkLimit(), limited ? 4.0 : 0.0);
    std::vector<Loop> loops;
    ASSERT_TRUE(ex.compute(loops)) << ex.getLastError();
    EXPECT_EQ(ex.isExact(), !limited);
    EXPECT_EQ(ex.getStats().work_limit_stops, limited ? 1u : 0u);
    ASSERT_EQ(ex.getRank(), 2);
    ASSERT_EQ(loops.size(), 2u);
    EXPECT_NEAR(loops[0].length, 2 * M_PI * r, 0.05 * 2 * M_PI * r);
    EXPECT_NEAR(loops[1].length, 2 * M_PI * (R - r), 0.05 * 2 * M_PI * (R - r));
    // (It stops before the first level certified anything: neither loop is certified.)
    for (const Loop& l : loops)
      EXPECT_EQ(l.certified, !limited);
    total[limited] = loops[0].length + loops[1].length;
    settled[limited] = ex.getStats().settled_vertices;
  }
  EXPECT_GE(total[1], total[0] * (1 - 1e-12));
  EXPECT_LT(settled[1], settled[0]);
  // Bad values are taken as no limit.
  ShortLoopExtractor<pcl::PointXYZ> ex;
  ex.setWorkLimit(-1);
  EXPECT_EQ(ex.getWorkLimit(), 0.0);
  ex.setWorkLimit(std::nan(""));
  EXPECT_EQ(ex.getWorkLimit(), 0.0);
}

TEST(Shapes, GenusTwoAndThreeSurfaces)
{
  for (int genus : {2, 3}) {
    auto cloud = toCloud(test::sampleGenusSurface(genus, 3000 * static_cast<std::size_t>(genus), 7));
    const LoopRun run = runLoops(cloud, 8 * spacingOf(*cloud));
    ASSERT_EQ(run.components, 1);
    ASSERT_EQ(run.rank, 2 * genus) << "rank H1 of a genus-" << genus << " surface";
    ASSERT_EQ(static_cast<int>(run.loops.size()), 2 * genus);
    // genus meridians around the tubes (2 pi r), then genus loops around the holes,
    // each shorter than the free hole circle 2 pi (R - r) (the neighbours cut in).
    const double meridian = 2 * M_PI * test::kGenusTubeRadius;
    const double hole = 2 * M_PI * (test::kGenusMajorRadius - test::kGenusTubeRadius);
    for (int i = 0; i < genus; ++i)
      EXPECT_NEAR(run.loops[static_cast<std::size_t>(i)].length, meridian, 0.05 * meridian);
    for (int i = genus; i < 2 * genus; ++i) {
      EXPECT_LT(run.loops[static_cast<std::size_t>(i)].length, 1.02 * hole);
      EXPECT_GT(run.loops[static_cast<std::size_t>(i)].length, 0.85 * hole);
    }
    // Each hole loop encircles the centre of a different torus.
    std::vector<int> hit;
    for (int i = genus; i < 2 * genus; ++i) {
      const Eigen::Vector3d c = run.loops[static_cast<std::size_t>(i)].center;
      int best = -1;
      double bd = 1e9;
      for (int t = 0; t < genus; ++t) {
        const auto tc = test::genusTorusCentre(t);
        const double dd = std::hypot(c.x() - tc[0], c.y() - tc[1]);
        if (dd < bd) {
          bd = dd;
          best = t;
        }
      }
      EXPECT_LT(bd, 0.25);
      hit.push_back(best);
    }
    std::sort(hit.begin(), hit.end());
    EXPECT_EQ(std::unique(hit.begin(), hit.end()), hit.end());
  }
}

TEST(Shapes, SphereHasNoLoop)
{
  for (unsigned seed : {1u, 2u}) {
    auto cloud = toCloud(test::sampleSphere(1.0, 2000, seed));
    const LoopRun run = runLoops(cloud, 8 * spacingOf(*cloud), 0.1);
    EXPECT_EQ(run.components, 1);
    EXPECT_TRUE(run.loops.empty()) << run.loops.size() << " loops on a sphere";
  }
}

TEST(Shapes, BunnyScanHasNoLargeLoop)
{
  const std::string path = test::sharedDataPath("scans/bun0.pcd");
  if (!test::haveSharedData("scans/bun0.pcd"))
    GTEST_SKIP() << "shared data absent: " << path;
  auto cloud = pcl::make_shared<Cloud>();
  ASSERT_EQ(pcl::io::loadPCDFile(path, *cloud), 0);
  ASSERT_EQ(cloud->size(), 397u);
  const double s = spacingOf(*cloud);
  // At 8 x spacing the partial scan is one piece without loops; at 4 x a few sampling
  // gaps remain, all far smaller than the bunny (about 0.15 m).
  const LoopRun r8 = runLoops(cloud, 8 * s, 0.0);
  EXPECT_EQ(r8.components, 1);
  EXPECT_EQ(r8.rank, 0);
  const LoopRun r4 = runLoops(cloud, 4 * s, 0.0);
  for (const Loop& l : r4.loops)
    EXPECT_LT(l.diameter, 0.04);
}


TEST(Shapes, YcbMugHandleLoop)
{
  const std::string path = test::sharedDataPath("ycb/025_mug.ply");
  if (!test::haveSharedData("ycb/025_mug.ply"))
    GTEST_SKIP() << "shared data absent: " << path;
  TriangleMesh mesh;
  std::string err;
  ASSERT_TRUE(readMesh(path, mesh, &err)) << err;
  const test::MugGeometry geo = test::mugGeometry(mesh.vertices);
  ASSERT_GT(geo.body_radius, 0.035);
  ASSERT_LT(geo.body_radius, 0.055);
  for (std::size_t n : {4000u, 16000u}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      auto cloud = toCloud(sampleMeshSurface(mesh, n, seed));
      const LoopRun run = runLoops(cloud, 8 * spacingOf(*cloud), 0.035);
      ASSERT_GE(run.rank, 1);
      // Exactly one loop above 3.5 cm: the handle loop, through the handle's hole.
      ASSERT_EQ(run.loops.size(), 1u) << "n " << n << " seed " << seed;
      const Loop& l = run.loops[0];
      int on_handle = 0;
      for (int i : l.point_indices)
        on_handle += geo.onHandle((*cloud)[static_cast<std::size_t>(i)].x, (*cloud)[static_cast<std::size_t>(i)].y) ? 1 : 0;
      EXPECT_GE(on_handle, 3) << "the loop must run through the handle";
      EXPECT_GT(l.length, 0.09);
      EXPECT_LT(l.length, 0.14);
      // Its centre lies in the handle's hole, just outside the body wall.
      const double rc = geo.axisDistance(l.center.x(), l.center.y());
      EXPECT_GT(rc, geo.body_radius - 0.01);
      EXPECT_LT(rc, geo.body_radius + 0.03);
    }
  }
}

// The exact search on complexes large enough for its levels, bounds and workers to
// matter: the same loops for every worker count, and the plain exact method's total.
/** The same annotation and barcode, entry for entry. */
static void
expectSameAnnotation(const Annotation& got, const Annotation& want, const char* what)
{
  EXPECT_EQ(got.rank, want.rank) << what;
  EXPECT_EQ(got.offsets, want.offsets) << what;
  EXPECT_EQ(got.ids, want.ids) << what;
  EXPECT_EQ(got.class_birth_edge, want.class_birth_edge) << what;
  ASSERT_EQ(got.pairs.size(), want.pairs.size()) << what;
  for (std::size_t i = 0; i < want.pairs.size(); ++i) {
    EXPECT_EQ(got.pairs[i].birth_edge, want.pairs[i].birth_edge) << what;
    EXPECT_EQ(got.pairs[i].death_triangle, want.pairs[i].death_triangle) << what;
  }
}

TEST(Shapes, AnnotationIsTheSameWithoutClearing)
{
  // Without the tetrahedra the annotation cannot clear the positive triangles: all of
  // them are reduced, most to zero through long columns (the reduction's dense path).
  // The annotation, the barcode and the loops must not change.
  for (const double factor : {6.0, 8.0}) {
    auto cloud = toCloud(test::sampleTorus(1.0, 0.35, 3000, 5));
    DelaunayRefine<pcl::PointXYZ> refine;
    refine.setInputCloud(cloud);
    refine.setMaxEdgeLength(factor * spacingOf(*cloud));
    LoopComplex k;
    ASSERT_TRUE(refine.compute(k)) << refine.getLastError();
    ASSERT_FALSE(k.tetrahedra.empty());
    LoopComplex bare = k;
    bare.tetrahedra.clear();
    Annotation a, b;
    computeAnnotation(k, a);
    computeAnnotation(bare, b);
    ASSERT_GT(a.rank, 0) << factor;
    expectSameAnnotation(b, a, "without clearing");
    ShortestBasisOptions o;
    ShortestBasisResult ra, rb;
    computeShortestBasis(k, o, ra);
    computeShortestBasis(bare, o, rb);
    ASSERT_EQ(ra.loops.size(), rb.loops.size());
    for (std::size_t i = 0; i < ra.loops.size(); ++i)
      EXPECT_EQ(ra.loops[i].edges, rb.loops[i].edges);
    // Every column that ever has more than one entry reduced in the dense bit vector
    // (zero and non-zero results alike): the same annotation and barcode.
    ASSERT_EQ(setenv("PCL_LOOPS_DENSE_COLUMN", "1", 1), 0);
    for (const LoopComplex* x : {&k, &bare}) {
      Annotation c;
      computeAnnotation(*x, c);
      expectSameAnnotation(c, a, x == &k ? "all columns dense" : "all columns dense, without clearing");
    }
    ASSERT_EQ(unsetenv("PCL_LOOPS_DENSE_COLUMN"), 0);
  }
}

/** K_d of \a cloud with d = \a factor x its mean nearest-neighbour spacing. */
static ::testing::AssertionResult
complexAt(const Cloud::ConstPtr& cloud, double factor, LoopComplex& k)
{
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(factor * spacingOf(*cloud));
  if (!refine.compute(k))
    return ::testing::AssertionFailure() << refine.getLastError();
  return ::testing::AssertionSuccess();
}

/** The plain exact method's basis of \a k (every root, full trees, one thread). */
static ShortestBasisResult
plainBasis(const LoopComplex& k)
{
  ShortestBasisOptions plain;
  plain.pruning = false;
  plain.threads = 1;
  ShortestBasisResult ref;
  computeShortestBasis(k, plain, ref);
  return ref;
}

/** The exact search on \a k with 1, 2 and 3 workers against the plain method's result
 *  \a ref: the same rank, the same total length (1e-9) and loop by loop the same lengths
 *  (every shortest basis of a matroid has the same sorted weights), and the same loops
 *  for every worker count. Returns the runs' stats. */
static std::vector<ShortestBasisStats>
expectPlainBasisForEveryWorkerCount(const LoopComplex& k, const ShortestBasisResult& ref, const std::string& where,
                                    bool cut_certificates = true, double cut_trigger = ShortestBasisOptions{}.cut_certificate_trigger)
{
  double ref_total = 0;
  for (const auto& l : ref.loops)
    ref_total += l.length;
  std::vector<ShortLoop> first;
  std::vector<ShortestBasisStats> stats;
  for (int threads : {1, 2, 3}) {
    ShortestBasisOptions o;
    o.threads = threads;
    o.parallel_min_vertices = 0;
    o.overlap_min_vertices = 0; // the tracing and the trees' overlap on the workers too
    o.cut_certificates = cut_certificates;
    o.cut_certificate_trigger = cut_trigger;
    ShortestBasisResult r;
    computeShortestBasis(k, o, r);
    stats.push_back(r.stats);
    const std::string run = where + ", " + std::to_string(threads) + " workers";
    EXPECT_EQ(r.rank, ref.rank) << run;
    if (r.loops.size() != ref.loops.size()) {
      ADD_FAILURE() << run << ": " << r.loops.size() << " loops, plain " << ref.loops.size();
      continue;
    }
    double total = 0;
    for (std::size_t i = 0; i < r.loops.size(); ++i) {
      total += r.loops[i].length;
      EXPECT_NEAR(r.loops[i].length, ref.loops[i].length, 1e-9 * ref.loops[i].length) << run << ", loop " << i;
    }
    EXPECT_NEAR(total, ref_total, 1e-9 * ref_total) << run;
    if (threads == 1) {
      first = r.loops;
      continue;
    }
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(r.loops[i].edges, first[i].edges) << run << ", loop " << i;
      EXPECT_EQ(r.loops[i].length, first[i].length) << run << ", loop " << i;
    }
  }
  return stats;
}

TEST(Shapes, ExactSearchMatchesPlainAndIsIndependentOfWorkers)
{
  struct Case
  {
    std::size_t points;
    double factor;
  };
  // 2500 points at 4.5 x: about a hundred sampling-gap classes, so the first dense level
  // has more classes than the far cuts take but several trees (thinnest supports).
  // The class caps shorten trees on the many-class levels (4 and 4.5 x); without them
  // the same lengths. So does the root exclusion (the searches leave out earlier roots),
  // and without it the same lengths too.
  std::size_t capped = 0, excluding = 0;
  for (const Case cs : {Case{2000, 8.0}, Case{2000, 4.0}, Case{3000, 6.0}, Case{2500, 4.5}}) {
    LoopComplex k;
    ASSERT_TRUE(complexAt(toCloud(test::sampleTorus(1.0, 0.35, cs.points, 11)), cs.factor, k));
    const std::string where = std::to_string(cs.points) + " points, " + std::to_string(cs.factor) + " x spacing";
    const ShortestBasisResult ref = plainBasis(k);
    ASSERT_GT(ref.rank, 0) << where;
    const auto stats = expectPlainBasisForEveryWorkerCount(k, ref, where);
    ASSERT_FALSE(stats.empty());
    capped += stats[0].capped_roots;
    excluding += stats[0].excluding_roots;
    // Each pruning switched off alone: the plain method's lengths, and its counter 0.
    for (const bool caps_off : {true, false}) {
      ShortestBasisOptions o;
      o.class_caps = !caps_off;
      o.root_exclusion = caps_off;
      const std::string run = where + (caps_off ? ", no class caps" : ", no root exclusion");
      ShortestBasisResult r;
      computeShortestBasis(k, o, r);
      EXPECT_EQ(caps_off ? r.stats.capped_roots : r.stats.excluding_roots, 0u) << run;
      ASSERT_EQ(r.loops.size(), ref.loops.size()) << run;
      for (std::size_t i = 0; i < r.loops.size(); ++i)
        EXPECT_NEAR(r.loops[i].length, ref.loops[i].length, 1e-9 * ref.loops[i].length) << run << ", loop " << i;
    }
  }
  EXPECT_GT(capped, 0u);
  EXPECT_GT(excluding, 0u);
}

// The first sparse level's probe (every 16th root at the first radius): where it shows
// the level would certify few classes, the level is skipped and the next one, at twice
// the radius, certifies them. Sampling gaps at 4 x spacing, through the sparse levels
// whatever the class width: with the default first radius the first level certifies a
// tenth of the classes (the probe skips it), with twice that radius most (the probe
// runs it). The plain method's basis either way, with and without the probe.
TEST(Shapes, SparseLevelProbeKeepsTheBasisExact)
{
  LoopComplex k;
  ASSERT_TRUE(complexAt(toCloud(test::sampleTorus(1.0, 0.35, 3000, 5)), 4.0, k));
  const ShortestBasisResult ref = plainBasis(k);
  ASSERT_GT(ref.rank, 100);
  std::size_t skipped = 0, ran = 0;
  for (const double first_radius : {0.0, 5.0}) {
    for (const std::size_t min_roots : {std::numeric_limits<std::size_t>::max(), std::size_t(0)}) {
      ShortestBasisOptions o;
      o.dense_words_max = 0;
      o.first_phase_radius = first_radius;
      o.sparse_probe_min_roots = min_roots;
      o.threads = 2;
      o.parallel_min_vertices = 0;
      ShortestBasisResult r;
      computeShortestBasis(k, o, r);
      const std::string run = "first radius " + std::to_string(first_radius) + (min_roots == 0 ? ", probed" : ", not probed");
      ASSERT_EQ(r.loops.size(), ref.loops.size()) << run;
      for (std::size_t i = 0; i < r.loops.size(); ++i)
        EXPECT_NEAR(r.loops[i].length, ref.loops[i].length, 1e-9 * ref.loops[i].length) << run << ", loop " << i;
      if (min_roots != 0) {
        EXPECT_EQ(r.stats.sparse_probes, 0u) << run;
        continue;
      }
      EXPECT_EQ(r.stats.sparse_probes, 1u) << run;
      skipped += r.stats.sparse_levels_skipped;
      ran += r.stats.sparse_probes - r.stats.sparse_levels_skipped;
    }
  }
  // Both decisions were taken (else the test would not test the skip or the run).
  EXPECT_EQ(skipped, 1u);
  EXPECT_EQ(ran, 1u);
}

// The roots of the sparse levels and of the many-class dense levels come from cocycle
// supports; relabelling the annotation (CocycleLabels) thins them. Sampling gaps at 4 x
// spacing (hundreds of classes), through the sparse levels (dense_words_max = 0) and
// through the dense ones: the plain method's basis with the trees' cocycles only (-1),
// the annotation as it is (0) and after 1 or 3 relabelling passes, and the relabelled
// supports give the sparse level fewer roots than the trees' (a third to a half fewer
// on such gaps; a fifth is asked).
TEST(Shapes, RelabelledCocyclesKeepTheBasisExactWithFewerRoots)
{
  LoopComplex k;
  ASSERT_TRUE(complexAt(toCloud(test::sampleTorus(1.0, 0.35, 3000, 5)), 4.0, k));
  const ShortestBasisResult ref = plainBasis(k);
  ASSERT_GT(ref.rank, 100);
  for (const std::size_t dense_max : {std::size_t(0), std::size_t(4)}) {
    std::size_t tree_roots = 0;
    for (const int passes : {-1, 0, 1, 3}) {
      ShortestBasisOptions o;
      o.dense_words_max = dense_max;
      o.sparse_probe_min_roots = std::numeric_limits<std::size_t>::max();
      o.cocycle_passes = passes;
      o.threads = 2;
      o.parallel_min_vertices = 0;
      ShortestBasisResult r;
      computeShortestBasis(k, o, r);
      const std::string run = std::string(dense_max == 0 ? "sparse" : "dense") + " levels, cocycle passes " + std::to_string(passes);
      ASSERT_EQ(r.loops.size(), ref.loops.size()) << run;
      for (std::size_t i = 0; i < r.loops.size(); ++i)
        EXPECT_NEAR(r.loops[i].length, ref.loops[i].length, 1e-9 * ref.loops[i].length) << run << ", loop " << i;
      if (dense_max != 0)
        continue;
      ASSERT_GT(r.stats.phase1_roots, 0u) << run;
      std::printf("%s: %zu sparse-level roots\n", run.c_str(), r.stats.phase1_roots);
      if (passes < 0)
        tree_roots = r.stats.phase1_roots;
      else
        EXPECT_LT(static_cast<double>(r.stats.phase1_roots), 0.8 * static_cast<double>(tree_roots)) << run;
    }
  }
}

// A torus whose tube narrows to half and widens to 1.5 times its mean radius: its
// meridians range from 0.94 to 2.83 long, so on the level that certifies the shortest one
// most roots on the meridian class's cut have no loop near the level's radius, and the
// per-class detour bounds skip their neighbours. The basis must be the plain method's,
// the same for every worker count, and the bounds must have skipped some roots.
TEST(Shapes, PerClassBoundsSkipRootsAndKeepTheBasisExact)
{
  const double R = 1.0, r0 = 0.3;
  auto tube = [&](double u) { return r0 * (1.0 + 0.5 * std::cos(u)); };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Cloud::Ptr cloud(new Cloud);
  const double wmax = 1.5 * r0 * (R + 1.5 * r0);
  while (cloud->size() < 3000) {
    // Rejection by the area density r(u) (R + r(u) cos v) (the tube's slope neglected).
    const double u = 2 * M_PI * unit(rng), v = 2 * M_PI * unit(rng);
    const double r = tube(u);
    if (unit(rng) * wmax > r * (R + r * std::cos(v)))
      continue;
    cloud->push_back(pcl::PointXYZ(static_cast<float>((R + r * std::cos(v)) * std::cos(u)),
                                   static_cast<float>((R + r * std::cos(v)) * std::sin(u)),
                                   static_cast<float>(r * std::sin(v))));
  }
  LoopComplex k;
  ASSERT_TRUE(complexAt(cloud, 8.0, k));
  const ShortestBasisResult ref = plainBasis(k);
  ASSERT_EQ(ref.rank, 2);
  ASSERT_EQ(ref.loops.size(), 2u);
  // The shortest loop is a meridian of the thin side (2 pi r0 / 2 = 0.94 on the smooth
  // surface; shorter here, where K_d's chords cut across a tube 0.15 in radius).
  EXPECT_LT(ref.loops[0].length, M_PI * r0 * 1.02);
  EXPECT_GT(ref.loops[0].length, 0.6 * M_PI * r0);

  // (Without the cut certificates, which show both loops here before any level runs.)
  const auto stats = expectPlainBasisForEveryWorkerCount(k, ref, "varying tube", false);
  for (std::size_t i = 0; i < stats.size(); ++i)
    EXPECT_GT(stats[i].class_skipped_roots, 0u) << "run " << i;
  // With them before every level's roots: the same loops, both shown by certificates, no
  // level's roots searched.
  const auto cut_stats = expectPlainBasisForEveryWorkerCount(k, ref, "varying tube, cut certificates first", true, -1);
  for (std::size_t i = 0; i < cut_stats.size(); ++i) {
    EXPECT_EQ(cut_stats[i].cut_certified, 2u) << "run " << i;
    EXPECT_EQ(cut_stats[i].phase2_roots, 0u) << "run " << i;
    EXPECT_EQ(cut_stats[i].cut_failures, 0u) << "run " << i;
  }
  // Tried within a level (after its first 16 roots; by default only where the rest of
  // them project to settle more than 16 vertices per vertex, which this level does not):
  // it ends the level with the meridian shown, fewer settled vertices than without them.
  const auto mid_stats = expectPlainBasisForEveryWorkerCount(k, ref, "varying tube, cut certificates mid-level", true, 0.0);
  for (std::size_t i = 0; i < mid_stats.size(); ++i) {
    EXPECT_GE(mid_stats[i].cut_certified, 1u) << "run " << i;
    EXPECT_LT(mid_stats[i].settled_vertices, stats[i].settled_vertices) << "run " << i;
  }
}
