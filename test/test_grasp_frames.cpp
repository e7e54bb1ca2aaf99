/*
 * LoopSliceVolume, GraspFrameEstimator and LoopGraspPipeline (paper Sec. III-C, III-D):
 * hull geometry in every dimension, frame invariants, 180-degree copies, phi rejection
 * on a thick torus, locality of the slices, the YCB mug handle, bad input.
 */
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/end_effector.h>
#include <pcl_loops/grasp_frame_estimator.h>
#include <pcl_loops/loop_grasp_pipeline.h>
#include <pcl_loops/loop_slice_volume.h>
#include <pcl_loops/mesh_io.h>
#include <pcl_loops/short_loop_extractor.h>

#include "cloud_helpers.h"
#include "shapes.h"

#include <gtest/gtest.h>
#include <iomanip>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

using namespace pcl_loops;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

using test::spacingOf;
using test::toCloud;

EndEffector
makeHand(const std::string& name, double height, double radius, double phi, bool symmetric)
{
  EndEffector h;
  h.name = name;
  h.height = height;
  h.radius = radius;
  h.phi = phi;
  h.symmetric = symmetric;
  return h;
}

// The paper's Fig. 3 values.
EndEffector
icub()
{
  return makeHand("icub", 0.085, 0.025, 0.0986, false);
}
EndEffector
dlr1()
{
  return makeHand("dlr1", 0.130, 0.060, 0.1697, false);
}
EndEffector
gripper(bool symmetric)
{
  return makeHand("gripper", 0.02, 0.04, std::sqrt(0.02 * 0.02 + 0.08 * 0.08), symmetric);
}

struct Scene
{
  Cloud::Ptr cloud;
  LoopComplexPtr complex;
  std::vector<Loop> loops;
};

Scene
makeScene(const Cloud::Ptr& cloud, double min_diameter = 0.0)
{
  Scene s;
  s.cloud = cloud;
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(8 * spacingOf(*cloud));
  s.complex = std::make_shared<LoopComplex>();
  EXPECT_TRUE(refine.compute(*s.complex)) << refine.getLastError();
  ShortLoopExtractor<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setInputComplex(s.complex);
  ex.setMinLoopDiameter(min_diameter);
  EXPECT_TRUE(ex.compute(s.loops)) << ex.getLastError();
  return s;
}

std::vector<LoopVolume>
sliceVolumes(const Scene& s, double lambda, double radius = 0.0, double step = 0.0,
             unsigned threads = 0, double extent_limit = 0.0)
{
  LoopSliceVolume<pcl::PointXYZ> slicer;
  slicer.setNumberOfThreads(threads);
  slicer.setExtentLimit(extent_limit);
  slicer.setInputCloud(s.cloud);
  slicer.setInputComplex(s.complex);
  slicer.setInputLoops(s.loops);
  slicer.setSliceWidth(lambda);
  slicer.setMaxExtent(radius);
  slicer.setLoopPointStep(step);
  std::vector<LoopVolume> v;
  EXPECT_TRUE(slicer.compute(v)) << slicer.getLastError();
  return v;
}

Eigen::Vector3d
vertexPos(const LoopComplex& c, int v)
{
  const auto& p = c.positions[static_cast<std::size_t>(v)];
  return {p[0], p[1], p[2]};
}

/** The invariants every accepted or rejected (non-degenerate) frame must satisfy. */
void
checkFrame(const GraspFrame& f, const LoopVolume& v, const Loop& loop, double lambda)
{
  const Eigen::Matrix3d& R = f.rotation;
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  const Eigen::Vector3d X = R.col(0), Y = R.col(1), Z = R.col(2);
  EXPECT_LT((Y - Z.cross(X)).norm(), 1e-9);
  // X is the loop tangent at P (up to the sign of the 180-degree copy).
  const double sign = f.rotated ? -1.0 : 1.0;
  EXPECT_LT((sign * X - v.tangent).norm(), 1e-12);
  // Z points from P towards M_l and is orthogonal to X.
  EXPECT_GT(Z.dot(loop.center - v.point), 0.0);
  EXPECT_LT(std::abs(Z.dot(X)), 1e-9);
  // Z lies in the plane of X and M_l - P.
  const Eigen::Vector3d a = (loop.center - v.point).normalized();
  EXPECT_LT(std::abs(Z.dot(X.cross(a))), 1e-9);
  // The origin is the volume centre and lies in the slab.
  EXPECT_EQ(f.position, v.center);
  EXPECT_LE(std::abs((f.position - v.point).dot(v.tangent)), lambda / 2 + 1e-9);
  // Accessors.
  const Eigen::Quaterniond q = f.quaternion();
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_LT((q.toRotationMatrix() - R).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::Matrix4d M = f.matrix4();
  EXPECT_EQ(Eigen::Matrix3d(M.topLeftCorner<3, 3>()), R);
  EXPECT_EQ(Eigen::Vector3d(M.block<3, 1>(0, 3)), f.position);
  EXPECT_EQ(Eigen::RowVector4d(M.row(3)), Eigen::RowVector4d(0, 0, 0, 1));
}

/** Thick torus used for the phi test (see ThickTorusPhiRejection for the sizes). */
constexpr double kTorusR = 0.15;
constexpr double kTorusr = 0.035;

} // namespace

// ------------------------------------------------------------------ hull geometry

TEST(HullGeometry, AllDimensions)
{
  EXPECT_EQ(computeHullGeometry({}).dimension, -1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(computeHullGeometry({Eigen::Vector3d(nan, 0, 0)}).dimension, -1);

  HullGeometry h0 = computeHullGeometry({Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)});
  EXPECT_EQ(h0.dimension, 0);
  EXPECT_EQ(h0.vertices.size(), 1u);
  EXPECT_EQ(h0.extent, 0.0);
  EXPECT_EQ(h0.center, Eigen::Vector3d(1, 2, 3));

  // Collinear: extreme points, extent = their distance.
  HullGeometry h1 = computeHullGeometry(
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 2), Eigen::Vector3d(1, 1, 1),
       Eigen::Vector3d(-1, -1, -1)});
  EXPECT_EQ(h1.dimension, 1);
  EXPECT_EQ(h1.vertices.size(), 2u);
  EXPECT_NEAR(h1.extent, 3 * std::sqrt(3.0), 1e-12);
  EXPECT_LT((h1.center - Eigen::Vector3d(0.5, 0.5, 0.5)).norm(), 1e-12);
  EXPECT_TRUE(h1.faces.empty());

  // Coplanar (tilted plane): a square with interior points.
  const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Vector3d w = Eigen::Vector3d(0, 0, 1);
  std::vector<Eigen::Vector3d> sq;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      sq.push_back(Eigen::Vector3d(1, 0, 0) + 0.5 * i * u + 0.5 * j * w);
  HullGeometry h2 = computeHullGeometry(sq);
  EXPECT_EQ(h2.dimension, 2);
  EXPECT_EQ(h2.vertices.size(), 4u);
  EXPECT_EQ(h2.faces.size(), 2u);
  EXPECT_NEAR(h2.extent, 2 * std::sqrt(2.0), 1e-9);
  EXPECT_LT((h2.center - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
  EXPECT_EQ(h2.volume, 0.0);

  // Solid: a square pyramid; the solid centroid (z = h/4) differs from the vertex mean.
  std::vector<Eigen::Vector3d> pyr = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0},
                                      {0, 0, 1},   {0, 0, 0.5}, {0.1, 0, 0.1}};
  HullGeometry h3 = computeHullGeometry(pyr);
  EXPECT_EQ(h3.dimension, 3);
  EXPECT_EQ(h3.vertices.size(), 5u);
  EXPECT_EQ(h3.faces.size(), 6u);
  EXPECT_NEAR(h3.volume, 4.0 / 3.0, 1e-12);
  EXPECT_LT((h3.center - Eigen::Vector3d(0, 0, 0.25)).norm(), 1e-12);
  EXPECT_NEAR(h3.extent, 2 * std::sqrt(2.0), 1e-12);
  // Faces are outward: every vertex is behind every face plane.
  for (const auto& f : h3.faces) {
    const Eigen::Vector3d a = h3.vertices[f[0]], b = h3.vertices[f[1]], c = h3.vertices[f[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (const auto& p : h3.vertices)
      EXPECT_LE(n.dot(p - a), 1e-12);
  }
}

// ------------------------------------------------------------------ torus

/** The slab component written plainly: the K_d vertices joined to \a seed by edges
 *  whose both ends lie in the slab |(x - P).T| <= half and the ball |x - P| <= radius,
 *  then every input point of those vertices, in increasing index order. */
std::vector<int>
referenceSlice(const LoopComplex& c, int seed, const Eigen::Vector3d& P, const Eigen::Vector3d& T,
               double half, double radius)
{
  const std::size_t n = c.positions.size();
  auto inside = [&](int v) {
    const Eigen::Vector3d x = vertexPos(c, v);
    return std::abs((x - P).dot(T)) <= half && (x - P).norm() <= radius;
  };
  std::vector<std::vector<int>> adj(n);
  for (const LoopComplex::Edge& e : c.edges) {
    adj[static_cast<std::size_t>(e.u)].push_back(e.v);
    adj[static_cast<std::size_t>(e.v)].push_back(e.u);
  }
  std::vector<char> in(n, 0);
  std::vector<int> stack{seed};
  in[static_cast<std::size_t>(seed)] = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int w : adj[static_cast<std::size_t>(v)])
      if (!in[static_cast<std::size_t>(w)] && inside(w)) {
        in[static_cast<std::size_t>(w)] = 1;
        stack.push_back(w);
      }
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < c.point_to_vertex.size(); ++i) {
    const int v = c.point_to_vertex[i];
    if (v >= 0 && in[static_cast<std::size_t>(v)])
      out.push_back(static_cast<int>(i));
  }
  return out;
}

TEST(LoopSliceVolume, TorusSlicesAreLocalAndContainP)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 4000, 1));
  const Scene s = makeScene(cloud);
  ASSERT_EQ(s.loops.size(), 2u);
  const double lambda = 0.03, radius = 0.08;
  const std::vector<LoopVolume> vols = sliceVolumes(s, lambda, radius);
  std::size_t expected = 0;
  for (const Loop& l : s.loops)
    expected += l.vertices.size();
  ASSERT_EQ(vols.size(), expected);
  int truncated = 0;
  for (const LoopVolume& v : vols) {
    const Loop& loop = s.loops[static_cast<std::size_t>(v.loop)];
    ASSERT_GE(v.loop_vertex, 0);
    const int n = static_cast<int>(loop.vertices.size());
    // P is the loop vertex; T_P the chord between the vertices 2 before and 2 after.
    EXPECT_EQ(v.point, vertexPos(*s.complex, loop.vertices[static_cast<std::size_t>(v.loop_vertex)]));
    const Eigen::Vector3d chord =
        vertexPos(*s.complex, loop.vertices[static_cast<std::size_t>((v.loop_vertex + 2) % n)]) -
        vertexPos(*s.complex, loop.vertices[static_cast<std::size_t>((v.loop_vertex + n - 2) % n)]);
    EXPECT_LT((chord.normalized() - v.tangent).norm(), 1e-12);
    EXPECT_NEAR(v.tangent.norm(), 1.0, 1e-12);
    // The slice holds P's point; every slice point is in the ball and the slab.
    const int p_idx = loop.point_indices[static_cast<std::size_t>(v.loop_vertex)];
    EXPECT_TRUE(std::binary_search(v.slice_indices.begin(), v.slice_indices.end(), p_idx));
    ASSERT_FALSE(v.slice_indices.empty());
    for (int idx : v.slice_indices) {
      const Eigen::Vector3d q = (*cloud)[static_cast<std::size_t>(idx)].getVector3fMap().cast<double>();
      EXPECT_LE((q - v.point).norm(), radius * (1 + 1e-6));
      EXPECT_LE(std::abs((q - v.point).dot(v.tangent)), lambda / 2 + 1e-9);
    }
    EXPECT_LT(v.slice_indices.size(), cloud->size() / 4);
    EXPECT_EQ(v.hull_dimension, 3);
    EXPECT_GT(v.volume, 0.0);
    EXPECT_LE(v.extent, 2 * radius + 1e-9);
    EXPECT_GE(v.extent_lower_bound, v.extent);
    EXPECT_EQ(v.search_radius, radius);
    EXPECT_LE(std::abs((v.center - v.point).dot(v.tangent)), lambda / 2 + 1e-9);
    if (v.truncated) {
      ++truncated;
      EXPECT_GT(v.extent_lower_bound, radius); // P is a loop vertex of the component
    }
    EXPECT_EQ(v.toPointIndices().indices, v.slice_indices);
    EXPECT_EQ(v.slice_indices,
              referenceSlice(*s.complex, loop.vertices[static_cast<std::size_t>(v.loop_vertex)], v.point,
                             v.tangent, lambda / 2, radius));
  }
  // The meridian's slab cuts a band around the whole torus: the ball truncates it.
  EXPECT_GT(truncated, 0);
}

// Workers share the loop points; the volumes must not depend on how many there are.
TEST(LoopSliceVolume, SameVolumesForEveryWorkerCount)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 4000, 3));
  const Scene s = makeScene(cloud);
  ASSERT_EQ(s.loops.size(), 2u);
  for (double step : {0.0, 0.013})
    for (double phi : {0.0, 0.05}) {
      const auto ref = sliceVolumes(s, 0.03, 0.08, step, 1, phi);
      ASSERT_GT(ref.size(), 40u);
      for (unsigned threads : {2u, 3u, 7u}) {
        const auto v = sliceVolumes(s, 0.03, 0.08, step, threads, phi);
        ASSERT_EQ(v.size(), ref.size()) << threads << " workers";
        for (std::size_t i = 0; i < v.size(); ++i) {
          EXPECT_EQ(v[i].loop, ref[i].loop);
          EXPECT_EQ(v[i].arc_length, ref[i].arc_length);
          EXPECT_EQ(v[i].slice_indices, ref[i].slice_indices) << "volume " << i;
          EXPECT_EQ(v[i].center, ref[i].center);
          EXPECT_EQ(v[i].extent, ref[i].extent);
          EXPECT_EQ(v[i].hull_skipped, ref[i].hull_skipped);
          EXPECT_EQ(v[i].truncated, ref[i].truncated);
        }
      }
    }
}

TEST(LoopSliceVolume, ArcLengthStepInterpolates)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 4000, 2));
  const Scene s = makeScene(cloud);
  ASSERT_EQ(s.loops.size(), 2u);
  const double step = 0.01;
  const std::vector<LoopVolume> vols = sliceVolumes(s, 0.03, 0.08, step);
  std::vector<int> per_loop(2, 0);
  for (const LoopVolume& v : vols) {
    const Loop& loop = s.loops[static_cast<std::size_t>(v.loop)];
    EXPECT_NEAR(v.arc_length, step * per_loop[static_cast<std::size_t>(v.loop)], 1e-12);
    ++per_loop[static_cast<std::size_t>(v.loop)];
    if (v.loop_vertex >= 0)
      EXPECT_EQ(v.point, vertexPos(*s.complex, loop.vertices[static_cast<std::size_t>(v.loop_vertex)]));
    // P is on the loop polygon: distance to the nearest loop edge ~ 0.
    double best = 1e9;
    const std::size_t n = loop.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d a = vertexPos(*s.complex, loop.vertices[i]);
      const Eigen::Vector3d b = vertexPos(*s.complex, loop.vertices[(i + 1) % n]);
      const double t = std::clamp((v.point - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - v.point).norm());
    }
    EXPECT_LT(best, 1e-12);
    EXPECT_FALSE(v.slice_indices.empty());
  }
  for (std::size_t l = 0; l < 2; ++l)
    EXPECT_EQ(per_loop[l], static_cast<int>(std::ceil(s.loops[l].length / step - 1e-9)))
        << "loop " << l << " length " << s.loops[l].length;
  EXPECT_EQ(vols.front().loop_vertex, 0);
}

TEST(GraspFrameEstimator, FramesAndHalfTurnCopies)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 4000, 3));
  const Scene s = makeScene(cloud);
  ASSERT_EQ(s.loops.size(), 2u);
  const EndEffector hand = dlr1();
  const std::vector<LoopVolume> vols = sliceVolumes(s, hand.height, 1.25 * hand.phi);
  for (bool symmetric : {false, true}) {
    EndEffector h = hand;
    h.symmetric = symmetric;
    GraspFrameEstimator<pcl::PointXYZ> est;
    est.setInputCloud(cloud);
    est.setInputLoops(s.loops);
    est.setInputVolumes(vols);
    est.setEndEffector(h);
    std::vector<GraspFrame> acc;
    ASSERT_TRUE(est.compute(acc)) << est.getLastError();
    const std::vector<GraspFrame>& rej = est.getRejected();
    std::size_t originals = 0, copies = 0;
    for (const GraspFrame& f : acc)
      (f.rotated ? copies : originals) += 1;
    EXPECT_EQ(originals + rej.size(), vols.size());
    EXPECT_GT(originals, 0u);
    EXPECT_GT(rej.size(), 0u);
    EXPECT_EQ(copies, symmetric ? 0u : originals);
    for (std::size_t i = 0; i < acc.size(); ++i) {
      const GraspFrame& f = acc[i];
      EXPECT_TRUE(f.accepted());
      EXPECT_EQ(f.hand, "dlr1");
      const LoopVolume& v = vols[static_cast<std::size_t>(f.volume)];
      EXPECT_EQ(f.loop, v.loop);
      EXPECT_LE(f.extent, h.phi);
      EXPECT_FALSE(v.truncated);
      checkFrame(f, v, s.loops[static_cast<std::size_t>(f.loop)], h.height);
      if (!symmetric && !f.rotated) {
        ASSERT_LT(i + 1, acc.size());
        const GraspFrame& g = acc[i + 1];
        ASSERT_TRUE(g.rotated);
        EXPECT_EQ(g.volume, f.volume);
        EXPECT_EQ(g.position, f.position);
        EXPECT_EQ(Eigen::Vector3d(g.rotation.col(0)), Eigen::Vector3d(-f.rotation.col(0)));
        EXPECT_EQ(Eigen::Vector3d(g.rotation.col(1)), Eigen::Vector3d(-f.rotation.col(1)));
        EXPECT_EQ(Eigen::Vector3d(g.rotation.col(2)), Eigen::Vector3d(f.rotation.col(2)));
        // A half turn about Z.
        const Eigen::Matrix3d half =
            Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        EXPECT_LT((f.rotation * half - g.rotation).cwiseAbs().maxCoeff(), 1e-12);
      }
    }
    for (const GraspFrame& f : rej) {
      EXPECT_FALSE(f.accepted());
      EXPECT_FALSE(f.rotated);
      const LoopVolume& v = vols[static_cast<std::size_t>(f.volume)];
      EXPECT_TRUE(f.extent > h.phi || v.truncated) << f.reject_reason;
      EXPECT_EQ(f.reject_reason.rfind("volume ", 0), 0u) << f.reject_reason;
      checkFrame(f, v, s.loops[static_cast<std::size_t>(f.loop)], h.height);
    }
    // The frames as a cloud: position and approach.
    const pcl::PointCloud<pcl::PointNormal> pn = toPointNormalCloud(acc);
    ASSERT_EQ(pn.size(), acc.size());
    for (std::size_t i = 0; i < acc.size(); ++i) {
      EXPECT_NEAR(pn[i].x, acc[i].position.x(), 1e-6);
      EXPECT_NEAR(pn[i].normal_z, acc[i].approach().z(), 1e-6);
    }
  }
}

TEST(GraspFrameEstimator, ApproachUndefined)
{
  Loop loop;
  loop.center = Eigen::Vector3d(1, 0, 0);
  LoopVolume v;
  v.loop = 0;
  v.point = Eigen::Vector3d::Zero();
  v.tangent = Eigen::Vector3d::UnitX(); // parallel to M_l - P
  v.center = Eigen::Vector3d(0.01, 0, 0);
  v.extent = 0.01;
  LoopVolume w = v;
  w.tangent = Eigen::Vector3d::UnitY(); // fine
  GraspFrameEstimator<pcl::PointXYZ> est;
  est.setInputLoops({loop});
  est.setInputVolumes({v, w});
  est.setEndEffector(gripper(true));
  std::vector<GraspFrame> acc;
  ASSERT_TRUE(est.compute(acc)) << est.getLastError();
  ASSERT_EQ(acc.size(), 1u);
  EXPECT_EQ(acc[0].volume, 1);
  EXPECT_LT((acc[0].approach() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((acc[0].rotation.col(1) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12); // Z x X
  ASSERT_EQ(est.getRejected().size(), 1u);
  EXPECT_EQ(est.getRejected()[0].reject_reason.rfind("approach undefined", 0), 0u);
}

TEST(GraspFrameEstimator, ThickTorusPhiRejection)
{
  // The brief's first torus, R = 0.1, r = 0.05, is rejected by both hands: its hole
  // (radius R - r = 0.05) is narrower than the DLR I slab half-width (0.065), so the
  // DLR slab around the inner loop joins both sides of the hole. R = 0.15, r = 0.04
  // keeps the hole open (0.11) and puts the inner-loop slices between the two phis:
  // extents ~0.12 for the iCub (> 0.0986) and ~0.155 for the DLR I (< 0.1697).
  for (const auto& size : {std::array<double, 2>{0.10, 0.05}, std::array<double, 2>{kTorusR, kTorusr}}) {
    auto cloud = toCloud(test::sampleTorus(size[0], size[1], 4000, 4));
    LoopGraspPipeline<pcl::PointXYZ> p;
    p.setInputCloud(cloud);
    p.setMaxEdgeLength(8 * spacingOf(*cloud));
    p.addEndEffector(icub());
    p.addEndEffector(dlr1());
    LoopGraspResult r;
    ASSERT_TRUE(p.compute(r)) << p.getLastError();
    ASSERT_EQ(r.rank, 2);
    ASSERT_EQ(r.loops.size(), 2u);
    ASSERT_EQ(r.hands.size(), 2u);
    EXPECT_GT(r.timings.total_ms, 0.0);
    EXPECT_GE(r.timings.total_ms, r.timings.delaunay_ms + r.timings.loops_ms +
                                       r.timings.volumes_ms + r.timings.frames_ms - 1e-6);
    for (const HandGrasps& hg : r.hands) {
      // Per loop: min / max extent of the volumes.
      for (std::size_t l = 0; l < r.loops.size(); ++l) {
        double lo = 1e9, hi = 0;
        int trunc = 0, n = 0;
        for (const LoopVolume& v : hg.volumes)
          if (v.loop == static_cast<int>(l)) {
            lo = std::min(lo, v.extent);
            hi = std::max(hi, v.extent);
            trunc += v.truncated;
            ++n;
          }
        std::cout << "[torus R " << size[0] << " r " << size[1] << "] " << hg.hand.name
                  << " loop " << l << " (diameter " << r.loops[l].diameter << "): " << n
                  << " volumes, extent " << lo << " .. " << hi << ", truncated " << trunc
                  << ", search radius " << hg.search_radius << "\n";
      }
      std::cout << "  accepted " << hg.accepted.size() << " rejected " << hg.rejected.size()
                << "\n";
      EXPECT_EQ(hg.volumes.size(), r.loops[0].vertices.size() + r.loops[1].vertices.size());
      for (const GraspFrame& f : hg.accepted) {
        const LoopVolume& v = hg.volumes[static_cast<std::size_t>(f.volume)];
        checkFrame(f, v, r.loops[static_cast<std::size_t>(f.loop)], hg.hand.height);
      }
      for (const GraspFrame& f : hg.rejected)
        EXPECT_FALSE(f.reject_reason.empty());
    }
    const HandGrasps& small = r.hands[0];
    const HandGrasps& large = r.hands[1];
    EXPECT_TRUE(small.accepted.empty()) << "the iCub cannot close around this tube";
    EXPECT_EQ(small.rejected.size(), small.volumes.size());
    for (const GraspFrame& f : small.rejected)
      EXPECT_EQ(f.reject_reason.rfind("volume extent ", 0), 0u) << f.reject_reason;
    if (size[0] == kTorusR) {
      EXPECT_FALSE(large.accepted.empty()) << "the DLR I hand grasps the tube";
      // Accepted frames sit on the inner loop (around the hole), not on the meridian.
      for (const GraspFrame& f : large.accepted) {
        const Loop& l = r.loops[static_cast<std::size_t>(f.loop)];
        EXPECT_LT(l.center.norm(), 0.02);
        // The GCP sits in the tube (distance to the core circle < r) and approaches
        // towards the axis.
        const double rho = std::hypot(f.position.x(), f.position.y());
        EXPECT_LT(std::hypot(rho - kTorusR, f.position.z()), kTorusr);
        const Eigen::Vector3d radial(f.position.x() / rho, f.position.y() / rho, 0);
        EXPECT_LT(f.approach().dot(radial), -0.9);
      }
      // Half of the accepted are the 180-degree copies (the DLR I is not symmetric).
      EXPECT_EQ(large.accepted.size() % 2, 0u);
    }
    else {
      EXPECT_TRUE(large.accepted.empty());
    }
  }
}

TEST(LoopSliceVolume, SmallBallTruncatesAndFramesAreRejected)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 4000, 5));
  const Scene s = makeScene(cloud);
  const EndEffector hand = dlr1();
  const double radius = 0.05; // far below the tube cross-section
  const std::vector<LoopVolume> vols = sliceVolumes(s, hand.height, radius);
  ASSERT_FALSE(vols.empty());
  for (const LoopVolume& v : vols) {
    EXPECT_TRUE(v.truncated);
    EXPECT_GT(v.extent_lower_bound, radius);
  }
  GraspFrameEstimator<pcl::PointXYZ> est;
  est.setInputLoops(s.loops);
  est.setInputVolumes(vols);
  est.setEndEffector(hand);
  std::vector<GraspFrame> acc;
  ASSERT_TRUE(est.compute(acc));
  EXPECT_TRUE(acc.empty());
  ASSERT_EQ(est.getRejected().size(), vols.size());
  for (const GraspFrame& f : est.getRejected())
    EXPECT_NE(f.reject_reason.find("truncated"), std::string::npos) << f.reject_reason;
}

// ------------------------------------------------------------------ bad input

TEST(LoopSliceVolume, BadInput)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 1500, 6));
  const Scene s = makeScene(cloud);
  ASSERT_FALSE(s.loops.empty());
  auto run = [&](auto&& configure) {
    LoopSliceVolume<pcl::PointXYZ> slicer;
    slicer.setInputCloud(s.cloud);
    slicer.setInputComplex(s.complex);
    slicer.setInputLoops(s.loops);
    slicer.setSliceWidth(0.05);
    configure(slicer);
    std::vector<LoopVolume> v(3);
    const bool ok = slicer.compute(v);
    EXPECT_TRUE(v.empty() || ok);
    EXPECT_EQ(ok, slicer.getLastError().empty());
    return ok;
  };
  EXPECT_TRUE(run([](auto&) {}));
  EXPECT_FALSE(run([](auto& x) { x.setInputComplex(nullptr); }));
  EXPECT_FALSE(run([](auto& x) { x = LoopSliceVolume<pcl::PointXYZ>(); }));
  for (double lambda : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()})
    EXPECT_FALSE(run([&](auto& x) { x.setSliceWidth(lambda); })) << lambda;
  EXPECT_FALSE(run([](auto& x) { x.setLoopPointStep(-1.0); }));
  EXPECT_FALSE(run([](auto& x) { x.setTangentWindow(0); }));
  EXPECT_FALSE(run([](auto& x) { x.setMaxExtent(std::numeric_limits<double>::quiet_NaN()); }));
  // A complex of another cloud.
  auto other = toCloud(test::sampleTorus(kTorusR, kTorusr, 1000, 7));
  EXPECT_FALSE(run([&](auto& x) { x.setInputCloud(other); }));
  // Loops that are not of this complex.
  std::vector<Loop> bad = s.loops;
  bad[0].vertices[0] = static_cast<int>(s.complex->numVertices());
  EXPECT_FALSE(run([&](auto& x) { x.setInputLoops(bad); }));
  // No input cloud.
  {
    LoopSliceVolume<pcl::PointXYZ> slicer;
    slicer.setInputComplex(s.complex);
    slicer.setInputLoops(s.loops);
    slicer.setSliceWidth(0.05);
    std::vector<LoopVolume> v;
    EXPECT_FALSE(slicer.compute(v));
  }
  // No loops at all is valid input: nothing to do.
  EXPECT_TRUE(run([](auto& x) { x.setInputLoops({}); }));
}

TEST(GraspFrameEstimator, BadInput)
{
  Loop loop;
  loop.center = Eigen::Vector3d(0, 0, 1);
  LoopVolume v;
  v.loop = 0;
  v.tangent = Eigen::Vector3d::UnitX();
  std::vector<GraspFrame> acc(2);
  {
    GraspFrameEstimator<pcl::PointXYZ> est; // nothing set
    EXPECT_FALSE(est.compute(acc));
    EXPECT_TRUE(acc.empty());
    EXPECT_FALSE(est.getLastError().empty());
  }
  {
    GraspFrameEstimator<pcl::PointXYZ> est; // no hand
    est.setInputLoops({loop});
    est.setInputVolumes({v});
    EXPECT_FALSE(est.compute(acc));
  }
  for (double phi : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    GraspFrameEstimator<pcl::PointXYZ> est;
    est.setInputLoops({loop});
    est.setInputVolumes({v});
    EndEffector h = gripper(false);
    h.phi = phi;
    est.setEndEffector(h);
    EXPECT_FALSE(est.compute(acc));
  }
  {
    GraspFrameEstimator<pcl::PointXYZ> est; // volume of a missing loop
    LoopVolume w = v;
    w.loop = 1;
    est.setInputLoops({loop});
    est.setInputVolumes({v, w});
    est.setEndEffector(gripper(false));
    EXPECT_FALSE(est.compute(acc));
    EXPECT_TRUE(est.getRejected().empty());
  }
  {
    GraspFrameEstimator<pcl::PointXYZ> est; // slice index outside the cloud
    auto cloud = toCloud({{0, 0, 0}});
    LoopVolume w = v;
    w.slice_indices = {5};
    est.setInputCloud(cloud);
    est.setInputLoops({loop});
    est.setInputVolumes({w});
    est.setEndEffector(gripper(false));
    EXPECT_FALSE(est.compute(acc));
  }
  {
    GraspFrameEstimator<pcl::PointXYZ> est; // fine: two accepted (asymmetric hand)
    est.setInputLoops({loop});
    est.setInputVolumes({v});
    est.setEndEffector(gripper(false));
    EXPECT_TRUE(est.compute(acc)) << est.getLastError();
    EXPECT_EQ(acc.size(), 2u);
  }
}

TEST(LoopGraspPipeline, BadInput)
{
  auto cloud = toCloud(test::sampleTorus(kTorusR, kTorusr, 1500, 8));
  LoopGraspResult r;
  {
    LoopGraspPipeline<pcl::PointXYZ> p; // no cloud
    p.addEndEffector(icub());
    p.setMaxEdgeLength(0.05);
    EXPECT_FALSE(p.compute(r));
    EXPECT_FALSE(p.getLastError().empty());
  }
  {
    LoopGraspPipeline<pcl::PointXYZ> p; // no hand
    p.setInputCloud(cloud);
    p.setMaxEdgeLength(0.05);
    EXPECT_FALSE(p.compute(r));
  }
  for (double d : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    LoopGraspPipeline<pcl::PointXYZ> p;
    p.setInputCloud(cloud);
    p.setMaxEdgeLength(d);
    p.addEndEffector(icub());
    EXPECT_FALSE(p.compute(r));
    EXPECT_FALSE(r.complex);
    EXPECT_TRUE(r.hands.empty());
  }
  {
    LoopGraspPipeline<pcl::PointXYZ> p; // a hand without a height
    p.setInputCloud(cloud);
    p.setMaxEdgeLength(0.05);
    EndEffector h = icub();
    h.height = 0;
    p.addEndEffector(h);
    EXPECT_FALSE(p.compute(r));
  }
  {
    // Indices: half of the cloud is used; the result refers to input indices.
    LoopGraspPipeline<pcl::PointXYZ> p;
    p.setInputCloud(cloud);
    auto idx = pcl::make_shared<pcl::Indices>();
    for (std::size_t i = 0; i < cloud->size(); i += 2)
      idx->push_back(static_cast<int>(i));
    p.setIndices(idx);
    p.setMaxEdgeLength(8 * spacingOf(*cloud));
    p.addEndEffector(dlr1());
    ASSERT_TRUE(p.compute(r)) << p.getLastError();
    for (const LoopVolume& v : r.hands[0].volumes)
      for (int i : v.slice_indices)
        EXPECT_EQ(i % 2, 0);
  }
}

// ------------------------------------------------------------------ YCB mug


TEST(LoopGraspPipeline, YcbMugHandleOnly)
{
  const std::string path = test::sharedDataPath("ycb/025_mug.ply");
  if (!test::haveSharedData("ycb/025_mug.ply"))
    GTEST_SKIP() << "shared data absent: " << path;
  TriangleMesh mesh;
  std::string err;
  ASSERT_TRUE(readMesh(path, mesh, &err)) << err;
  const test::MugGeometry geo = test::mugGeometry(mesh.vertices);
  for (unsigned seed : {1u, 2u, 3u}) {
    auto cloud = toCloud(sampleMeshSurface(mesh, 4000, seed));
   for (double step : {0.0, 0.004}) { // every loop vertex; one point every 4 mm of arc
    LoopGraspPipeline<pcl::PointXYZ> p;
    p.setInputCloud(cloud);
    p.setMaxEdgeLength(8 * spacingOf(*cloud));
    p.setLoopPointStep(step);
    // As the paper does (0.09 m for its objects), drop the small loops: the YCB mesh has
    // spurious micro-tunnels in the wall; their tilted slabs can be narrower than phi.
    p.setMinLoopDiameter(0.035);
    p.addEndEffector(gripper(false));
    LoopGraspResult r;
    ASSERT_TRUE(p.compute(r)) << p.getLastError();
    const HandGrasps& hg = r.hands[0];
    int handle_loops = 0;
    for (const Loop& l : r.loops)
      handle_loops += l.diameter > 0.035;
    ASSERT_EQ(handle_loops, 1) << "seed " << seed;
    // Regions of the handle loop's points P (the body's local radius on the handle side
    // is ~0.041 m, the handle bar stands ~0.063 m from the axis):
    //  - handle bar: P more than 1 cm outside the body cylinder, the loop running up or
    //    down the bar (|T_z| > 0.95): the slab is a cross-section of the bar (more
    //    tilted slabs near the arms reach the arm and through it the body);
    //  - body run: P on the body, the loop running up the body (|T_z| > 0.9): the slab is
    //    a horizontal ring of the body, wider than phi;
    //  - the corners in between, where the loop turns (handle arms, handle-body
    //    junctions): tilted slabs that may or may not cut into the body; not asserted.
    std::size_t bar = 0, bar_accepted = 0, body = 0, body_rejected = 0, corner = 0,
                corner_accepted = 0, small_loop_volumes = 0;
    double bar_min = 1e9, bar_max = 0, body_min = 1e9, body_max = 0;
    std::vector<int> accepted_volume(hg.volumes.size(), 0);
    for (const GraspFrame& f : hg.accepted)
      accepted_volume[static_cast<std::size_t>(f.volume)] = 1;
    for (std::size_t i = 0; i < hg.volumes.size(); ++i) {
      const LoopVolume& v = hg.volumes[i];
      if (r.loops[static_cast<std::size_t>(v.loop)].diameter <= 0.035) {
        ++small_loop_volumes;
        EXPECT_FALSE(accepted_volume[i]) << "accepted frame on a small loop, seed " << seed << " extent " << v.extent
            << " P " << v.point.transpose() << " T " << v.tangent.transpose() << " lv " << v.loop_vertex
            << " arc " << v.arc_length << " C " << v.center.transpose() << " n " << v.slice_indices.size();
        continue;
      }
      const double ad = geo.axisDistance(v.point.x(), v.point.y());
      if (ad > geo.body_radius + 0.01 && std::abs(v.tangent.z()) > 0.95) {
        ++bar;
        bar_accepted += accepted_volume[i];
        bar_min = std::min(bar_min, v.extent);
        bar_max = std::max(bar_max, v.extent);
        EXPECT_TRUE(accepted_volume[i]) << "handle bar point rejected, extent " << v.extent
            << " P " << v.point.transpose() << " T " << v.tangent.transpose() << " lv " << v.loop_vertex
            << " arc " << v.arc_length << " C " << v.center.transpose() << " n " << v.slice_indices.size();
      }
      else if (ad < geo.body_radius && std::abs(v.tangent.z()) > 0.9) {
        ++body;
        body_rejected += !accepted_volume[i];
        body_min = std::min(body_min, v.extent);
        body_max = std::max(body_max, v.extent);
        EXPECT_FALSE(accepted_volume[i]) << "body slice accepted, extent " << v.extent;
      }
      else {
        ++corner;
        corner_accepted += accepted_volume[i];
      }
    }
    for (const GraspFrame& f : hg.accepted) {
      const Loop& l = r.loops[static_cast<std::size_t>(f.loop)];
      EXPECT_GT(l.diameter, 0.035);
      const LoopVolume& v = hg.volumes[static_cast<std::size_t>(f.volume)];
      checkFrame(f, v, l, hg.hand.height);
      EXPECT_LE(f.extent, hg.hand.phi);
      // Near the handle: on the handle's half of the mug, and within phi / 2 of a
      // vertex of the handle loop.
      EXPECT_GT(f.position.x(), geo.cx) << "seed " << seed;
      double near = 1e9;
      for (int lv : l.vertices)
        near = std::min(near, (vertexPos(*r.complex, lv) - f.position).norm());
      EXPECT_LT(near, hg.hand.phi / 2) << "seed " << seed;
      if (geo.axisDistance(v.point.x(), v.point.y()) > geo.body_radius + 0.01)
        EXPECT_GT(geo.axisDistance(f.position.x(), f.position.y()), geo.body_radius) << "seed " << seed;
    }
    std::cout << "[mug seed " << seed << " step " << step << "] loops " << r.loops.size() << " (rank " << r.rank
              << "), volumes " << hg.volumes.size() << " (" << small_loop_volumes
              << " on small loops), accepted " << hg.accepted.size() << ", rejected "
              << hg.rejected.size() << "; handle bar " << bar_accepted << "/" << bar
              << " accepted, extents " << bar_min << " .. " << bar_max << "; body run "
              << body_rejected << "/" << body << " rejected, extents " << body_min << " .. "
              << body_max << "; corners " << corner_accepted << "/" << corner
              << " accepted; search radius " << hg.search_radius << "; ms: delaunay "
              << r.timings.delaunay_ms << " loops " << r.timings.loops_ms << " volumes "
              << r.timings.volumes_ms << " frames " << r.timings.frames_ms << " total "
              << r.timings.total_ms << "\n";
    EXPECT_GE(bar, 2u) << "seed " << seed;
    EXPECT_GE(body, 2u) << "seed " << seed;
    EXPECT_EQ(bar_accepted, bar);
    EXPECT_EQ(body_rejected, body) << "frames on the body must be rejected";
   }
  }
}

TEST(GraspFrameEstimator, VolumeContains)
{
  // A unit cube hull with faces in arbitrary orientation.
  LoopVolume v;
  v.hull_dimension = 3;
  v.extent = std::sqrt(3.0);
  for (int i = 0; i < 8; ++i)
    v.hull_vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 7, 5}, {4, 6, 7}, {0, 5, 1}, {0, 4, 5},
                            {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 7, 3}, {1, 5, 7}};
  for (const auto& f : faces)
    v.hull_faces.push_back({f[0], f[1], f[2]});
  EXPECT_TRUE(volumeContains(v, Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_TRUE(volumeContains(v, Eigen::Vector3d(0.01, 0.99, 0.5)));
  EXPECT_FALSE(volumeContains(v, Eigen::Vector3d(1.5, 0.5, 0.5)));
  EXPECT_FALSE(volumeContains(v, Eigen::Vector3d(0.5, 0.5, -0.01)));
  EXPECT_FALSE(volumeContains(v, Eigen::Vector3d(1.0, 0.5, 0.5))) << "the boundary is outside";
  v.hull_dimension = 2;
  EXPECT_FALSE(volumeContains(v, Eigen::Vector3d(0.5, 0.5, 0.5))) << "flat hulls hold nothing";
}

TEST(GraspFrameEstimator, LargeHandOnSmallMugHoldsTheBodyNotTheHandle)
{
  // The Schunk SDH's 12 cm slab takes in the whole 11.7 cm YCB mug: by the paper's rule
  // alone (extent <= phi 0.156 m) every frame is accepted, centred on the body; the
  // filled-hole rule rejects them all, while a gripper keeps its handle grasps.
  const std::string path = test::sharedDataPath("ycb/025_mug.ply");
  if (!test::haveSharedData("ycb/025_mug.ply"))
    GTEST_SKIP() << "shared data absent: " << path;
  TriangleMesh mesh;
  std::string err;
  ASSERT_TRUE(readMesh(path, mesh, &err)) << err;
  auto cloud = toCloud(sampleMeshSurface(mesh, 4000, 1));
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(8 * spacingOf(*cloud));
  auto complex = std::make_shared<LoopComplex>();
  ASSERT_TRUE(refine.compute(*complex));
  ShortLoopExtractor<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setInputComplex(complex);
  ex.setMinLoopDiameter(0.035);
  std::vector<Loop> loops;
  ASSERT_TRUE(ex.compute(loops));
  ASSERT_EQ(loops.size(), 1u);
  for (const char* name : {"schunk_sdh", "franka_panda"}) {
    EndEffector hand;
    ASSERT_TRUE(endEffectorPreset(name, hand));
    LoopSliceVolume<pcl::PointXYZ> slicer;
    slicer.setInputCloud(cloud);
    slicer.setInputComplex(complex);
    slicer.setInputLoops(loops);
    slicer.setSliceWidth(hand.height);
    slicer.setMaxExtent(std::max(2 * hand.height + loops[0].diameter, 1.25 * hand.phi));
    std::vector<LoopVolume> volumes;
    ASSERT_TRUE(slicer.compute(volumes));
    GraspFrameEstimator<pcl::PointXYZ> paper_rule, with_hole_rule;
    for (auto* est : {&paper_rule, &with_hole_rule}) {
      est->setInputLoops(loops);
      est->setInputVolumes(volumes);
      est->setEndEffector(hand);
    }
    paper_rule.setRejectFilledHole(false);
    std::vector<GraspFrame> a, b;
    ASSERT_TRUE(paper_rule.compute(a));
    ASSERT_TRUE(with_hole_rule.compute(b));
    if (std::string(name) == "schunk_sdh") {
      EXPECT_GT(a.size(), 0u) << "the paper's rule accepts the whole-mug slices";
      EXPECT_EQ(b.size(), 0u) << "they all cover the handle's hole";
      for (const auto& f : with_hole_rule.getRejected())
        EXPECT_NE(f.reject_reason.find("covers the loop centre"), std::string::npos) << f.reject_reason;
    }
    else {
      EXPECT_GT(b.size(), 0u) << "the gripper closes through the handle";
      EXPECT_LE(b.size(), a.size());
      for (const auto& f : b)
        EXPECT_FALSE(volumeContains(volumes[static_cast<std::size_t>(f.volume)], loops[0].center));
    }
  }
}

TEST(LoopSliceVolume, ExtentLimitSkipsHullsWithoutChangingDecisions)
{
  // A torus whose tube is thinner than the hole: some slices are accepted, some not.
  auto cloud = toCloud(test::sampleTorus(0.15, 0.035, 4000, 3));
  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(8 * spacingOf(*cloud));
  auto complex = std::make_shared<LoopComplex>();
  ASSERT_TRUE(refine.compute(*complex));
  ShortLoopExtractor<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setInputComplex(complex);
  std::vector<Loop> loops;
  ASSERT_TRUE(ex.compute(loops));
  ASSERT_FALSE(loops.empty());
  for (const char* name : {"icub", "dlr1", "franka_panda"}) {
    EndEffector hand;
    ASSERT_TRUE(endEffectorPreset(name, hand));
    std::vector<GraspFrame> acc[2], rej[2];
    std::vector<LoopVolume> vols[2];
    std::size_t skipped = 0, stopped = 0;
    for (int limited = 0; limited < 2; ++limited) {
      LoopSliceVolume<pcl::PointXYZ> slicer;
      slicer.setInputCloud(cloud);
      slicer.setInputComplex(complex);
      slicer.setInputLoops(loops);
      slicer.setSliceWidth(hand.height);
      slicer.setMaxExtent(1.25 * hand.phi + 2 * hand.height);
      if (limited)
        slicer.setExtentLimit(hand.phi);
      std::vector<LoopVolume> volumes;
      ASSERT_TRUE(slicer.compute(volumes));
      for (std::size_t i = 0; i < volumes.size(); ++i) {
        const auto& v = volumes[i];
        if (v.hull_skipped) {
          ++skipped;
          EXPECT_GT(v.extent, hand.phi);
          EXPECT_TRUE(v.hull_vertices.empty());
          // A lower bound of the hull's diameter (computed without the limit).
          ASSERT_LT(i, vols[0].size());
          EXPECT_FALSE(vols[0][i].hull_skipped);
          EXPECT_LE(v.extent, vols[0][i].extent + 1e-12) << name << " volume " << i;
          if (v.stopped_early) {
            // The part grown: P's side of the component, a proper subset of it.
            ++stopped;
            EXPECT_FALSE(v.truncated);
            ASSERT_FALSE(v.slice_indices.empty());
            EXPECT_LT(v.slice_indices.size(), vols[0][i].slice_indices.size());
            EXPECT_TRUE(std::includes(vols[0][i].slice_indices.begin(), vols[0][i].slice_indices.end(),
                                      v.slice_indices.begin(), v.slice_indices.end()))
                << name << " volume " << i;
          }
          else
            EXPECT_EQ(v.slice_indices, vols[0][i].slice_indices);
        }
        else if (limited) {
          // Within the limit: the same volume as without one.
          ASSERT_LT(i, vols[0].size());
          EXPECT_FALSE(v.stopped_early);
          EXPECT_EQ(v.slice_indices, vols[0][i].slice_indices);
          EXPECT_EQ(v.extent, vols[0][i].extent);
          EXPECT_EQ(v.truncated, vols[0][i].truncated);
        }
      }
      vols[limited] = volumes;
      GraspFrameEstimator<pcl::PointXYZ> est;
      est.setInputLoops(loops);
      est.setInputVolumes(volumes);
      est.setEndEffector(hand);
      ASSERT_TRUE(est.compute(acc[limited]));
      rej[limited] = est.getRejected();
    }
    ASSERT_EQ(acc[0].size(), acc[1].size()) << name;
    ASSERT_EQ(rej[0].size(), rej[1].size()) << name;
    for (std::size_t i = 0; i < acc[0].size(); ++i) {
      EXPECT_EQ(acc[0][i].volume, acc[1][i].volume);
      EXPECT_LT((acc[0][i].position - acc[1][i].position).norm(), 1e-12);
    }
    if (std::string(name) == "icub") {
      EXPECT_GT(skipped, 0u) << "the iCub rejects wide slices: their hulls are skipped";
      EXPECT_GT(stopped, 0u) << "and the widest stop growing before their end";
    }
  }
}
