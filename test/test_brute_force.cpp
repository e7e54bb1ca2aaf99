/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The fast path (computeShortestBasis, computeAnnotation, rankZ2, persistence pairs)
 * against the brute-force reference of test/support/brute_force.h, on hundreds of small
 * random complexes (Delaunay complexes of random point clouds and random abstract
 * complexes). Only the public API is used.
 *
 * Reproduce / dump one case: PCL_LOOPS_BF_CASE=<index> test_brute_force
 *   --gtest_filter=BruteForce.RandomComplexesAgainstReference
 * On a disagreement the failing case is shrunk (points or simplices removed while it
 * still fails) and printed in full.
 */
#include "brute_force.h"
#include "shapes.h"

#include <pcl_loops/loop_complex.h>
#include <pcl_loops/topology.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace pcl_loops;
using namespace pcl_loops::test;

namespace {

using Point = std::array<double, 3>;
using Points = std::vector<Point>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ============================================================== random helpers

double
uniform(std::mt19937& rng, double a, double b)
{
  return std::uniform_real_distribution<double>(a, b)(rng);
}

int
uniformInt(std::mt19937& rng, int a, int b) // inclusive
{
  return std::uniform_int_distribution<int>(a, b)(rng);
}

double
gauss(std::mt19937& rng, double sigma)
{
  return std::normal_distribution<double>(0.0, sigma)(rng);
}

bool
coin(std::mt19937& rng, double p)
{
  return uniform(rng, 0.0, 1.0) < p;
}

/** Random rotation matrix (Gram-Schmidt of Gaussian vectors). */
std::array<Point, 3>
randomRotation(std::mt19937& rng)
{
  std::array<Point, 3> m;
  for (int i = 0; i < 3; ++i) {
    for (;;) {
      Point v{gauss(rng, 1), gauss(rng, 1), gauss(rng, 1)};
      for (int j = 0; j < i; ++j) {
        const double dot = v[0] * m[j][0] + v[1] * m[j][1] + v[2] * m[j][2];
        for (int k = 0; k < 3; ++k)
          v[k] -= dot * m[j][k];
      }
      const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (len < 1e-3)
        continue;
      for (int k = 0; k < 3; ++k)
        v[k] /= len;
      m[i] = v;
      break;
    }
  }
  return m;
}

Point
rotate(const std::array<Point, 3>& m, const Point& p)
{
  Point q{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      q[k] += p[i] * m[i][k];
  return q;
}

double
dist(const Point& a, const Point& b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/** Mean distance to the nearest distinct point. */
double
meanNearestNeighbour(const Points& pts)
{
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double best = kInf;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const double dd = dist(pts[i], pts[j]);
      if (dd > 0.0)
        best = std::min(best, dd);
    }
    if (best < kInf) {
      sum += best;
      ++count;
    }
  }
  return count ? sum / count : 1.0;
}

// ============================================================== point clouds

Points
noisyCircle(std::mt19937& rng, int n, const Point& c, double radius, double noise, bool planar)
{
  const auto rot = planar ? std::array<Point, 3>{Point{1, 0, 0}, Point{0, 1, 0}, Point{0, 0, 1}}
                          : randomRotation(rng);
  // Mostly stratified angles (even gaps, so that d of a few nearest-neighbour distances
  // closes the ring), sometimes i.i.d. uniform.
  const bool stratified = coin(rng, 0.75);
  const double jitter = uniform(rng, 0.0, 0.6);
  Points out;
  for (int i = 0; i < n; ++i) {
    const double t = stratified ? 2 * kPi * (i + jitter * uniform(rng, -0.5, 0.5)) / n
                                : uniform(rng, 0, 2 * kPi);
    Point p{radius * std::cos(t) + gauss(rng, noise),
            radius * std::sin(t) + gauss(rng, noise),
            planar ? 0.0 : gauss(rng, noise)};
    p = rotate(rot, p);
    out.push_back({p[0] + c[0], p[1] + c[1], p[2] + c[2]});
  }
  return out;
}

Points
uniformCube(std::mt19937& rng, int n, const Point& c, double side)
{
  Points out;
  for (int i = 0; i < n; ++i)
    out.push_back({c[0] + uniform(rng, 0, side), c[1] + uniform(rng, 0, side),
                   c[2] + uniform(rng, 0, side)});
  return out;
}

struct CloudCase
{
  std::string kind;
  Points points;
  double factor = 1.0; // d / mean NN distance
  double d = 1.0;
};

CloudCase
randomCloud(std::mt19937& rng, int variant)
{
  CloudCase cc;
  int n = uniformInt(rng, 6, 60);
  switch (variant % 9) {
  case 0:
    cc.kind = "cube";
    cc.points = uniformCube(rng, n, {0, 0, 0}, 1.0);
    break;
  case 1:
    cc.kind = "circle";
    cc.points = noisyCircle(rng, n, {0, 0, 0}, 1.0, uniform(rng, 0.0, 0.12), false);
    break;
  case 2: {
    cc.kind = "circles";
    const int k = uniformInt(rng, 2, 4);
    for (int i = 0; i < k; ++i) {
      const Point c{uniform(rng, 0, 3), uniform(rng, 0, 3), uniform(rng, 0, 3)};
      const auto part = noisyCircle(rng, std::max(4, n / k), c, uniform(rng, 0.5, 1.5),
                                    uniform(rng, 0.0, 0.08), false);
      cc.points.insert(cc.points.end(), part.begin(), part.end());
    }
    break;
  }
  case 3:
    cc.kind = "torus";
    if (coin(rng, 0.4)) {
      cc.points = sampleTorus(1.0, uniform(rng, 0.25, 0.5), static_cast<std::size_t>(n),
                              static_cast<unsigned>(rng()));
    } else {
      // Jittered (u, v) grid on a torus: a well-spread sample of up to 60 points.
      const double r = uniform(rng, 0.2, 0.45);
      const int nv = uniformInt(rng, 3, 5), nu = std::max(3, std::min(15, 60 / nv));
      const double jit = uniform(rng, 0.0, 0.4);
      for (int a = 0; a < nu; ++a)
        for (int b = 0; b < nv; ++b) {
          const double u = 2 * kPi * (a + jit * uniform(rng, -0.5, 0.5)) / nu;
          const double v = 2 * kPi * (b + jit * uniform(rng, -0.5, 0.5)) / nv;
          cc.points.push_back({(1 + r * std::cos(v)) * std::cos(u),
                               (1 + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
        }
    }
    break;
  case 4:
    cc.kind = "sphere";
    cc.points = sampleSphere(1.0, static_cast<std::size_t>(n), static_cast<unsigned>(rng()));
    break;
  case 5:
  case 6: {
    // Separated clusters: disconnected complexes, mostly with loops.
    cc.kind = "clusters";
    const int k = uniformInt(rng, 2, 4);
    for (int i = 0; i < k; ++i) {
      const Point c{25.0 * i, uniform(rng, -1, 1), uniform(rng, -1, 1)};
      const int m = std::max(5, n / k);
      Points part;
      const int shape = uniformInt(rng, 0, 3);
      if (shape == 0)
        part = uniformCube(rng, m, c, 1.0);
      else if (shape == 1)
        part = noisyCircle(rng, m, c, uniform(rng, 0.6, 1.2), 0.0, true); // planar ring
      else
        part = noisyCircle(rng, m, c, uniform(rng, 0.6, 1.2), uniform(rng, 0.0, 0.06), false);
      cc.points.insert(cc.points.end(), part.begin(), part.end());
    }
    break;
  }
  case 7: {
    // Exactly coplanar sets (dimension 2): annuli, rings, squares.
    cc.kind = "planar";
    const int shape = uniformInt(rng, 0, 2);
    if (shape == 0) {
      for (int i = 0; i < n; ++i) {
        const double t = uniform(rng, 0, 2 * kPi), r = uniform(rng, 0.7, 1.0);
        cc.points.push_back({r * std::cos(t), r * std::sin(t), 0.0});
      }
    } else if (shape == 1) {
      const int k = uniformInt(rng, 1, 3);
      for (int i = 0; i < k; ++i) {
        const auto part = noisyCircle(rng, std::max(5, n / k),
                                      {3.0 * i, uniform(rng, -0.3, 0.3), 0.0},
                                      uniform(rng, 0.5, 1.2), uniform(rng, 0.0, 0.05), true);
        cc.points.insert(cc.points.end(), part.begin(), part.end());
      }
    } else {
      for (int i = 0; i < n; ++i)
        cc.points.push_back({uniform(rng, 0, 1), uniform(rng, 0, 1), 0.0});
    }
    break;
  }
  default: {
    // Degenerate: integer grids (co-spherical points), sometimes collinear.
    const int shape = uniformInt(rng, 0, 5);
    if (shape == 0) {
      cc.kind = "collinear";
      for (int i = 0; i < n; ++i)
        cc.points.push_back({uniform(rng, 0, 5), 0.0, 0.0});
    } else {
      cc.kind = "grid";
      const int a = uniformInt(rng, 2, 4), b = uniformInt(rng, 2, 4), c = uniformInt(rng, 1, 3);
      for (int x = 0; x < a; ++x)
        for (int y = 0; y < b; ++y)
          for (int z = 0; z < c; ++z)
            if (!coin(rng, 0.15))
              cc.points.push_back({double(x), double(y), double(z)});
      // A ring around the grid for loops.
      if (coin(rng, 0.5)) {
        for (int i = 0; i < 12; ++i) {
          const double t = 2 * kPi * i / 12;
          cc.points.push_back({a / 2.0 + 3.0 * std::cos(t), b / 2.0 + 3.0 * std::sin(t), 0.0});
        }
      }
    }
    break;
  }
  }
  // Modifiers: exact duplicates; an exactly coplanar patch added to a 3D cloud.
  if (coin(rng, 0.2) && !cc.points.empty()) {
    const int k = uniformInt(rng, 1, 6);
    for (int i = 0; i < k; ++i)
      cc.points.push_back(cc.points[static_cast<std::size_t>(
          uniformInt(rng, 0, static_cast<int>(cc.points.size()) - 1))]);
    cc.kind += "+dup";
  }
  if (coin(rng, 0.12)) {
    const int k = uniformInt(rng, 3, 10);
    for (int i = 0; i < k; ++i)
      cc.points.push_back({uniform(rng, 0, 1), uniform(rng, 0, 1), 0.5});
    cc.kind += "+plane";
  }
  if (coin(rng, 0.05)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    cc.points.push_back({nan, 0.0, 0.0});
    cc.points.push_back({0.0, kInf, 0.0});
    cc.kind += "+invalid";
  }
  std::shuffle(cc.points.begin(), cc.points.end(), rng);
  cc.factor = uniform(rng, 0.3, 3.0);
  cc.d = cc.factor * meanNearestNeighbour(cc.points);
  return cc;
}

LoopComplex
buildCloud(const Points& pts, double d)
{
  std::vector<double> xyz;
  for (const auto& p : pts)
    xyz.insert(xyz.end(), p.begin(), p.end());
  LoopComplex k;
  std::string err;
  const bool ok = buildDelaunayComplex(xyz.data(), pts.size(), nullptr, d, k, &err, true);
  EXPECT_TRUE(ok) << err;
  return k;
}

/** Checks of a Delaunay complex against its input that need no topology. */
std::vector<std::string>
checkCloudComplex(const Points& pts, double d, const LoopComplex& k)
{
  std::vector<std::string> errors;
  const std::size_t n = k.numVertices();
  if (k.max_edge_length != d)
    errors.push_back("max_edge_length != d");
  for (const auto& e : k.edges)
    if (!(e.length < d)) {
      errors.push_back("an edge is not shorter than d");
      break;
    }
  std::size_t invalid = 0;
  for (const auto& p : pts)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      ++invalid;
  if (k.num_invalid != invalid)
    errors.push_back("num_invalid " + std::to_string(k.num_invalid) + ", expected " +
                     std::to_string(invalid));
  if (n + k.num_duplicates + k.num_invalid != pts.size())
    errors.push_back("vertices + duplicates + invalid != number of points");
  if (k.vertex_to_point.size() != n || k.point_to_vertex.size() != pts.size()) {
    errors.push_back("vertex_to_point / point_to_vertex have the wrong size");
    return errors;
  }
  for (std::size_t v = 0; v < n; ++v) {
    const int p = k.vertex_to_point[v];
    if (p < 0 || static_cast<std::size_t>(p) >= pts.size() || pts[p] != k.positions[v] ||
        k.point_to_vertex[static_cast<std::size_t>(p)] != static_cast<int>(v)) {
      errors.push_back("vertex " + std::to_string(v) + " does not match its input point");
      return errors;
    }
  }
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const int v = k.point_to_vertex[p];
    const bool valid = std::isfinite(pts[p][0]) && std::isfinite(pts[p][1]) && std::isfinite(pts[p][2]);
    if (!valid ? v != -1
               : (v < 0 || static_cast<std::size_t>(v) >= n || k.positions[v] != pts[p] ||
                  k.vertex_to_point[static_cast<std::size_t>(v)] > static_cast<int>(p))) {
      errors.push_back("point_to_vertex wrong for point " + std::to_string(p));
      break;
    }
  }
  // Distinct vertices have distinct positions (exact duplicates merged).
  {
    Points sorted = k.positions;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      errors.push_back("two vertices have the same position");
  }
  // Tetrahedra: counted = kept, increasing vertex ids, all faces and edges in the complex.
  if (k.tetrahedra.size() != k.num_tetrahedra)
    errors.push_back("tetrahedra.size() != num_tetrahedra");
  std::set<std::array<int, 3>> tri_verts;
  for (const auto& t : k.triangles) {
    std::set<int> vs;
    for (int e : t) {
      vs.insert(k.edges[static_cast<std::size_t>(e)].u);
      vs.insert(k.edges[static_cast<std::size_t>(e)].v);
    }
    if (vs.size() == 3)
      tri_verts.insert({*vs.begin(), *std::next(vs.begin()), *vs.rbegin()});
  }
  for (const auto& t : k.tetrahedra) {
    bool ok = t[0] >= 0 && t[0] < t[1] && t[1] < t[2] && t[2] < t[3] &&
              static_cast<std::size_t>(t[3]) < n;
    for (int a = 0; ok && a < 4; ++a)
      for (int b = a + 1; ok && b < 4; ++b)
        ok = k.findEdge(t[a], t[b]) >= 0;
    for (int skip = 0; ok && skip < 4; ++skip) {
      std::array<int, 3> f{};
      int j = 0;
      for (int a = 0; a < 4; ++a)
        if (a != skip)
          f[j++] = t[a];
      ok = tri_verts.count(f) > 0;
    }
    if (!ok) {
      errors.push_back("a tetrahedron has a missing face or edge, or bad ids");
      break;
    }
  }
  // Without keeping the tetrahedra: the same complex, the same count.
  std::vector<double> xyz;
  for (const auto& p : pts)
    xyz.insert(xyz.end(), p.begin(), p.end());
  LoopComplex k2;
  std::string err;
  if (!buildDelaunayComplex(xyz.data(), pts.size(), nullptr, d, k2, &err, false)) {
    errors.push_back("keep_tetrahedra = false fails: " + err);
    return errors;
  }
  bool same_edges = k2.edges.size() == k.edges.size();
  for (std::size_t e = 0; same_edges && e < k.edges.size(); ++e)
    same_edges = k2.edges[e].u == k.edges[e].u && k2.edges[e].v == k.edges[e].v &&
                 k2.edges[e].length == k.edges[e].length;
  if (!same_edges || k2.triangles != k.triangles || k2.dimension != k.dimension)
    errors.push_back("keep_tetrahedra = false gives another complex (" +
                     std::to_string(k2.edges.size()) + " edges, " +
                     std::to_string(k2.triangles.size()) + " triangles vs " +
                     std::to_string(k.edges.size()) + ", " + std::to_string(k.triangles.size()) + ")");
  if (k2.num_tetrahedra != k.num_tetrahedra)
    errors.push_back("keep_tetrahedra = false counts " + std::to_string(k2.num_tetrahedra) +
                     " tetrahedra, true counts " + std::to_string(k.num_tetrahedra));
  if (!k2.tetrahedra.empty())
    errors.push_back("keep_tetrahedra = false keeps tetrahedra");
  return errors;
}

// ============================================================== abstract complexes

struct AbstractCase
{
  std::string kind = "abstract";
  Points positions;
  std::vector<std::array<int, 2>> edges;
  std::vector<std::array<int, 3>> triangles;
  double d = kInf;
};

AbstractCase
randomAbstract(std::mt19937& rng)
{
  AbstractCase ac;
  const int n = coin(rng, 0.2) ? uniformInt(rng, 60, 80) : uniformInt(rng, 6, 60);
  const int k = coin(rng, 0.4) ? uniformInt(rng, 2, 4) : 1;
  ac.positions = uniformCube(rng, n, {0, 0, 0}, 1.0);
  // Split the vertices into k consecutive blocks (components unless edges are dropped).
  std::vector<int> start{0};
  for (int i = 1; i < k; ++i)
    start.push_back(n * i / k);
  start.push_back(n);
  const double fill = std::array<double, 5>{0.0, 0.1, 0.3, 0.6, 0.95}[uniformInt(rng, 0, 4)];
  for (int c = 0; c < k; ++c) {
    const int a = start[c], b = start[c + 1], m = b - a;
    if (m < 2)
      continue;
    std::set<std::pair<int, int>> es;
    auto add = [&](int u, int v) {
      if (u == v)
        return;
      es.insert({std::min(u, v), std::max(u, v)});
    };
    if (coin(rng, 0.8))
      for (int v = a + 1; v < b; ++v)
        add(v, uniformInt(rng, a, v - 1)); // random spanning tree
    const int extra = uniformInt(rng, 0, 3 * m);
    for (int i = 0; i < extra; ++i)
      add(uniformInt(rng, a, b - 1), uniformInt(rng, a, b - 1));
    for (const auto& [u, v] : es) {
      if (coin(rng, 0.1))
        ac.edges.push_back({v, u}); // reversed duplicate later or alone
      else
        ac.edges.push_back({u, v});
      if (coin(rng, 0.05))
        ac.edges.push_back({v, u}); // duplicate
    }
    // Triangles of the graph, each kept with probability `fill`.
    for (const auto& [u, v] : es)
      for (int w = v + 1; w < b; ++w)
        if (es.count({u, w}) && es.count({v, w}) && coin(rng, fill)) {
          std::array<int, 3> t{u, v, w};
          std::shuffle(t.begin(), t.end(), rng);
          ac.triangles.push_back(t);
          if (coin(rng, 0.05))
            ac.triangles.push_back({t[2], t[0], t[1]}); // duplicate
        }
    // A few triangles on random triples (their edges are added by makeComplex).
    const int free_tris = coin(rng, 0.5) ? uniformInt(rng, 1, 4) : 0;
    for (int i = 0; i < free_tris && m >= 3; ++i) {
      int u = uniformInt(rng, a, b - 1), v = uniformInt(rng, a, b - 1), w = uniformInt(rng, a, b - 1);
      if (u != v && v != w && u != w)
        ac.triangles.push_back({u, v, w});
    }
  }
  if (coin(rng, 0.4)) {
    // Finite d: a quantile of the edge lengths (drops edges and triangles).
    std::vector<double> lens;
    for (const auto& e : ac.edges)
      lens.push_back(dist(ac.positions[e[0]], ac.positions[e[1]]));
    if (!lens.empty()) {
      std::sort(lens.begin(), lens.end());
      const double q = uniform(rng, 0.5, 1.0);
      ac.d = lens[std::min(lens.size() - 1, static_cast<std::size_t>(q * lens.size()))];
      if (!(ac.d > 0.0))
        ac.d = kInf;
    }
  }
  return ac;
}

LoopComplex
buildAbstract(const AbstractCase& ac)
{
  return makeComplex(ac.positions, ac.edges, ac.triangles, ac.d);
}

// ============================================================== comparison

bool
closeRel(double a, double b, double rel, double abs_tol)
{
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + abs_tol;
}

std::string
fmt(double x)
{
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

std::string
fmtList(const std::vector<double>& v)
{
  std::ostringstream s;
  s << std::setprecision(12) << "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

std::vector<int>
bitsToEdges(const Bits& b, std::size_t m)
{
  std::vector<int> out;
  for (std::size_t e = 0; e < m; ++e)
    if (testBit(b, e))
      out.push_back(static_cast<int>(e));
  return out;
}

bool
classIsZero(const std::vector<std::uint64_t>& c)
{
  for (auto w : c)
    if (w)
      return false;
  return true;
}

struct CaseInfo
{
  int rank = -1;
  int components = 0;
  int components_with_loops = 0;
  int dimension = -1;
  std::size_t edges = 0;
  bool approx_longer = false; // approximate mode found a strictly longer basis
  std::size_t capped_roots = 0; // roots whose trees the class caps shortened
  std::size_t excluding_roots = 0; // searches that left out an earlier root
  std::size_t sparse_excluding_roots = 0; // the same in the rerun through the sparse level
  std::size_t cut_certified = 0; // loops shown by cut certificates
  std::size_t cut_trees = 0;     // trees from the shorter walks their searches closed
  std::size_t cut_failures = 0;  // levels where they gave up (and the roots ran)
  std::size_t cut_level_ends = 0; // in the rerun: levels they ended mid-way
  std::size_t work_stops = 0; // components stopped at the work limit
  bool work_longer = false;   // and a strictly longer basis for it
  bool work_mixed = false;    // and both certified and uncertified loops
};

/** Checks of the pairs that need no threshold sweep. */
void
checkPairs(const LoopComplex& k, const std::vector<PersistencePair>& pairs, int rank,
           std::vector<std::string>& errors)
{
  int essential = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const std::string where = "pair " + std::to_string(i) + " (" + fmt(p.birth) + ", " +
                              fmt(p.death) + "): ";
    if (std::isinf(p.death)) {
      ++essential;
      if (p.death_triangle != -1)
        errors.push_back(where + "essential pair with a death triangle");
    } else if (p.death_triangle < 0 ||
               static_cast<std::size_t>(p.death_triangle) >= k.triangles.size()) {
      errors.push_back(where + "finite death without a valid death triangle");
    } else if (k.triangleFiltration(static_cast<std::size_t>(p.death_triangle)) != p.death) {
      errors.push_back(where + "death != filtration of its death triangle");
    }
    if (!(p.death > p.birth))
      errors.push_back(where + "death <= birth");
    if (p.birth_edge < 0 || static_cast<std::size_t>(p.birth_edge) >= k.edges.size())
      errors.push_back(where + "birth edge out of range");
    else if (k.edges[static_cast<std::size_t>(p.birth_edge)].length != p.birth)
      errors.push_back(where + "birth != length of its birth edge");
    if (i > 0) {
      const auto& q = pairs[i - 1];
      if (q.birth > p.birth || (q.birth == p.birth && q.death > p.death))
        errors.push_back(where + "pairs not sorted by birth then death");
    }
  }
  if (essential != rank)
    errors.push_back("essential pairs " + std::to_string(essential) + " != rank " +
                     std::to_string(rank));
}

/** Everything the fast path must agree on with the reference. Returns the problems. */
std::vector<std::string>
compareWithReference(const LoopComplex& k, std::mt19937* rng = nullptr, CaseInfo* info = nullptr)
{
  std::vector<std::string> errors;
  std::string why;
  if (!checkComplexInvariants(k, &why)) {
    errors.push_back("complex invariants: " + why);
    return errors;
  }
  const std::size_t m = k.edges.size();
  std::vector<int> comp;
  const int C = countComponents(k, &comp);
  BruteForceBasis ref;
  bruteForceShortestBasisLength(k, nullptr, &ref);
  const int g = ref.rank;
  if (info) {
    info->rank = g;
    info->components = C;
    info->dimension = k.dimension;
    info->edges = m;
  }
  // Self-check of the reference: accepted cycles are exactly as long as their weights.
  for (std::size_t i = 0; i < ref.weights.size(); ++i)
    if (!closeRel(ref.weights[i], ref.cycle_lengths[i], 1e-9, 1e-12))
      errors.push_back("REFERENCE self-check: weight " + fmt(ref.weights[i]) +
                       " != cycle length " + fmt(ref.cycle_lengths[i]));

  // ---- exact shortest basis
  ShortestBasisResult res;
  ShortestBasisOptions opt;
  opt.cut_certificate_min_vertices = 0; // (these complexes are small, their levels cheap)
  opt.cut_certificate_trigger = -1;
  computeShortestBasis(k, opt, res);
  if (info) {
    info->capped_roots = res.stats.capped_roots;
    info->excluding_roots = res.stats.excluding_roots;
    info->cut_certified = res.stats.cut_certified;
    info->cut_trees = res.stats.cut_trees;
    info->cut_failures = res.stats.cut_failures;
  }
  if (!res.exact)
    errors.push_back("exact mode reports exact == false");
  if (res.rank != g)
    errors.push_back("rank: expected " + std::to_string(g) + ", got " + std::to_string(res.rank));
  if (static_cast<int>(res.loops.size()) != g)
    errors.push_back("number of loops: expected " + std::to_string(g) + ", got " +
                     std::to_string(res.loops.size()));
  if (res.num_components != C)
    errors.push_back("num_components: expected " + std::to_string(C) + ", got " +
                     std::to_string(res.num_components));
  std::vector<double> lengths;
  double total = 0.0;
  for (const auto& l : res.loops) {
    lengths.push_back(l.length);
    total += l.length;
  }
  for (std::size_t i = 1; i < lengths.size(); ++i)
    if (lengths[i] < lengths[i - 1]) {
      errors.push_back("loops not sorted by length");
      break;
    }
  std::vector<double> sorted = lengths;
  std::sort(sorted.begin(), sorted.end());
  if (!closeRel(total, ref.total_length, 1e-9, 1e-12))
    errors.push_back("total length: expected " + fmt(ref.total_length) + ", got " + fmt(total) +
                     "; expected lengths " + fmtList(ref.weights) + ", got " + fmtList(sorted));
  else if (sorted.size() == ref.weights.size())
    for (std::size_t i = 0; i < sorted.size(); ++i)
      if (!closeRel(sorted[i], ref.weights[i], 1e-9, 1e-12)) {
        errors.push_back("sorted lengths differ at " + std::to_string(i) + ": expected " +
                         fmtList(ref.weights) + ", got " + fmtList(sorted));
        break;
      }
  std::set<int> loop_components;
  for (std::size_t i = 0; i < res.loops.size(); ++i) {
    const auto& l = res.loops[i];
    if (!isClosedCycle(k, l, &why)) {
      errors.push_back("loop " + std::to_string(i) + " not a closed cycle: " + why);
      continue;
    }
    if (!l.certified)
      errors.push_back("loop " + std::to_string(i) + " of the exact mode not certified");
    // A loop of a shortest basis is a simple cycle (edge lengths are > 0).
    std::set<int> vs(l.vertices.begin(), l.vertices.end());
    if (vs.size() != l.vertices.size())
      errors.push_back("loop " + std::to_string(i) + " repeats a vertex");
    for (int v : l.vertices)
      if (comp[static_cast<std::size_t>(v)] != comp[static_cast<std::size_t>(l.vertices[0])]) {
        errors.push_back("loop " + std::to_string(i) + " spans two components");
        break;
      }
    if (l.root < 0 || static_cast<std::size_t>(l.root) >= k.numVertices() ||
        comp[static_cast<std::size_t>(l.root)] != comp[static_cast<std::size_t>(l.vertices[0])])
      errors.push_back("loop " + std::to_string(i) + " root " + std::to_string(l.root) +
                       " is not a vertex of the loop's component");
    loop_components.insert(comp[static_cast<std::size_t>(l.vertices[0])]);
  }
  if (info)
    info->components_with_loops = static_cast<int>(loop_components.size());
  if (!independentModBoundaries(k, res.loops))
    errors.push_back("loops are not independent modulo the triangle boundaries");

  // ---- annotation
  Annotation ann;
  computeAnnotation(k, ann);
  if (ann.rank != g)
    errors.push_back("annotation rank: expected " + std::to_string(g) + ", got " +
                     std::to_string(ann.rank));
  if (ann.offsets.size() != m + 1 ||
      static_cast<std::size_t>(ann.offsets.back()) != ann.ids.size()) {
    errors.push_back("annotation offsets malformed");
    return errors;
  }
  for (int id : ann.ids)
    if (id < 0 || id >= ann.rank) {
      errors.push_back("annotation coordinate out of range");
      return errors;
    }
  if (ann.num_components != C)
    errors.push_back("annotation num_components: expected " + std::to_string(C) + ", got " +
                     std::to_string(ann.num_components));
  if (ann.vertex_component.size() != k.numVertices()) {
    errors.push_back("annotation vertex_component has the wrong size");
  } else {
    // Same partition as the BFS.
    std::map<int, int> a2b, b2a;
    bool same = true;
    for (std::size_t v = 0; v < k.numVertices(); ++v) {
      const int a = ann.vertex_component[v], b = comp[v];
      if (a < 0 || a >= ann.num_components)
        same = false;
      if (a2b.count(a) && a2b[a] != b)
        same = false;
      if (b2a.count(b) && b2a[b] != a)
        same = false;
      a2b[a] = b;
      b2a[b] = a;
    }
    if (!same)
      errors.push_back("annotation vertex_component is not the component partition");
    for (std::size_t i = 0; i < res.loops.size(); ++i) {
      const auto& l = res.loops[i];
      if (!l.vertices.empty() && l.vertices[0] >= 0 &&
          static_cast<std::size_t>(l.vertices[0]) < k.numVertices() &&
          l.component != ann.vertex_component[static_cast<std::size_t>(l.vertices[0])])
        errors.push_back("loop " + std::to_string(i) + " component " +
                         std::to_string(l.component) + " != annotation component " +
                         std::to_string(ann.vertex_component[static_cast<std::size_t>(
                             l.vertices[0])]));
    }
  }
  if (static_cast<int>(ann.class_component.size()) != ann.rank ||
      static_cast<int>(ann.class_birth_edge.size()) != ann.rank) {
    errors.push_back("class_component / class_birth_edge sizes != rank");
  } else {
    std::set<int> finished;
    for (int c = 0; c < ann.rank; ++c) {
      if (c > 0 && ann.class_component[c] != ann.class_component[c - 1]) {
        finished.insert(ann.class_component[c - 1]);
        if (finished.count(ann.class_component[c]))
          errors.push_back("classes of one component are not contiguous");
      }
      const int e = ann.class_birth_edge[c];
      if (e < 0 || static_cast<std::size_t>(e) >= m)
        errors.push_back("class_birth_edge out of range");
      else if (ann.vertex_component.size() == k.numVertices() &&
               ann.vertex_component[static_cast<std::size_t>(k.edges[e].u)] !=
                   ann.class_component[c])
        errors.push_back("class_birth_edge not in the class component");
    }
  }
  // Triangles: XOR of the three edge annotations (read directly) is zero, and cycleClass
  // of the boundary is zero.
  for (std::size_t t = 0; t < k.triangles.size(); ++t) {
    std::vector<int> x;
    for (int e : k.triangles[t])
      for (int j = ann.offsets[e]; j < ann.offsets[e + 1]; ++j) {
        auto it = std::find(x.begin(), x.end(), ann.ids[j]);
        if (it == x.end())
          x.push_back(ann.ids[j]);
        else
          x.erase(it);
      }
    if (!x.empty()) {
      errors.push_back("annotation of triangle " + std::to_string(t) + " boundary is not zero");
      break;
    }
    const auto& tr = k.triangles[t];
    if (!classIsZero(cycleClass(ann, {tr[0], tr[1], tr[2]}))) {
      errors.push_back("cycleClass of triangle " + std::to_string(t) + " boundary is not zero");
      break;
    }
  }
  // Loops: non-zero classes of full rank.
  std::vector<std::vector<std::uint64_t>> classes;
  for (std::size_t i = 0; i < res.loops.size(); ++i) {
    auto c = cycleClass(ann, res.loops[i].edges);
    if (classIsZero(c))
      errors.push_back("loop " + std::to_string(i) + " has class zero");
    classes.push_back(c);
  }
  if (rankZ2(classes) != g)
    errors.push_back("rankZ2 of the loop classes != rank");
  // The reference basis: its classes have full rank too. With the triangle check this
  // proves that the annotation induces an isomorphism H1 -> Z2^g.
  std::vector<std::vector<std::uint64_t>> ref_classes;
  for (const Bits& b : ref.cycles)
    ref_classes.push_back(cycleClass(ann, bitsToEdges(b, m)));
  if (rankZ2(ref_classes) != g)
    errors.push_back("rankZ2 of the classes of the reference basis != rank");
  // Random boundary sums have class zero.
  if (rng && !k.triangles.empty()) {
    for (int trial = 0; trial < 5; ++trial) {
      Bits b(wordsFor(m), 0);
      const int count = uniformInt(*rng, 1, 8);
      for (int j = 0; j < count; ++j) {
        const Bits tb = triangleBoundary(
            k, static_cast<std::size_t>(uniformInt(*rng, 0, static_cast<int>(k.triangles.size()) - 1)));
        for (std::size_t w = 0; w < b.size(); ++w)
          b[w] ^= tb[w];
      }
      if (!classIsZero(cycleClass(ann, bitsToEdges(b, m)))) {
        errors.push_back("a sum of triangle boundaries has a non-zero class");
        break;
      }
    }
  }
  // ---- pairs
  checkPairs(k, res.pairs, g, errors);
  if (ann.pairs.size() != res.pairs.size()) {
    errors.push_back("annotation pairs and result pairs differ in number");
  } else {
    for (std::size_t i = 0; i < ann.pairs.size(); ++i)
      if (ann.pairs[i].birth != res.pairs[i].birth || ann.pairs[i].death != res.pairs[i].death) {
        errors.push_back("annotation pairs and result pairs differ");
        break;
      }
  }

  // ---- exact mode with another first-phase radius: the same lengths.
  if (rng && g > 0) {
    ShortestBasisOptions o2;
    o2.first_phase_radius = std::array<double, 5>{0.1, 0.5, 1.0, 3.0, 1e6}[uniformInt(*rng, 0, 4)];
    // Half of the time through the sparse first level (classes of any width).
    if (uniformInt(*rng, 0, 1) == 1) {
      o2.dense_words_max = 0;
      // Half of those with the first sparse level's probe on whatever the root count
      // (on these small complexes it samples few roots or none, and mostly skips it).
      if (uniformInt(*rng, 0, 1) == 1)
        o2.sparse_probe_min_roots = 0;
      // Its roots from the trees' cocycles or the annotation relabelled 0-3 times.
      o2.cocycle_passes = std::array<int, 4>{-1, 0, 1, 3}[uniformInt(*rng, 0, 3)];
    }
    // Half of the time split over 1-4 workers even on these small components.
    if (uniformInt(*rng, 0, 1) == 1) {
      o2.threads = uniformInt(*rng, 1, 4);
      o2.parallel_min_vertices = 0;
      o2.overlap_min_vertices = 0;
    }
    // Half of the time with the roots' class caps off (on in the main run above).
    if (uniformInt(*rng, 0, 1) == 1)
      o2.class_caps = false;
    // Half of the time without the root exclusion (on in the main run above).
    if (uniformInt(*rng, 0, 1) == 1)
      o2.root_exclusion = false;
    // Half of the time without the cut certificates (on in the main run above): the
    // levels' roots then certify every loop.
    o2.cut_certificate_min_vertices = 0;
    // Before every level's roots, or from within the level's root loop.
    o2.cut_certificate_trigger = uniformInt(*rng, 0, 1) == 1 ? -1.0 : 0.0;
    o2.cut_certificate_trigger_roots = 0;
    if (uniformInt(*rng, 0, 1) == 1)
      o2.cut_certificates = false;
    ShortestBasisResult r2;
    computeShortestBasis(k, o2, r2);
    if (info && o2.dense_words_max == 0)
      info->sparse_excluding_roots = r2.stats.excluding_roots;
    if (info)
      info->cut_level_ends = r2.stats.cut_level_ends;
    std::vector<double> l2;
    for (const auto& l : r2.loops)
      l2.push_back(l.length);
    std::sort(l2.begin(), l2.end());
    bool same = l2.size() == ref.weights.size();
    for (std::size_t i = 0; same && i < l2.size(); ++i)
      same = closeRel(l2[i], ref.weights[i], 1e-9, 1e-12);
    if (!same)
      errors.push_back("first_phase_radius " + fmt(o2.first_phase_radius) +
                       (o2.dense_words_max == 0 ? " (sparse first level)" : "") +
                       (o2.sparse_probe_min_roots == 0 ? " (probed)" : "") +
                       (o2.dense_words_max == 0 ? " (cocycle passes " + std::to_string(o2.cocycle_passes) + ")" : std::string()) +
                       (o2.parallel_min_vertices == 0 ? " (" + std::to_string(o2.threads) + " workers)" : std::string()) +
                       (o2.class_caps ? "" : " (no class caps)") +
                       (o2.root_exclusion ? "" : " (no root exclusion)") +
                       (r2.stats.cut_level_ends > 0 ? " (levels ended by cut certificates)" : "") +
                       (o2.cut_certificates ? (o2.cut_certificate_trigger < 0 ? "" : " (cut certificates within levels)")
                                            : " (no cut certificates)") +
                       ": expected lengths " + fmtList(ref.weights) + ", got " + fmtList(l2));
    if (!independentModBoundaries(k, r2.loops))
      errors.push_back("first_phase_radius " + fmt(o2.first_phase_radius) +
                       ": loops not independent");
  }

  // A basis that need not be the shortest (approximate mode, work limit): the rank's
  // number of closed, independent loops, never shorter than the reference in total.
  // Returns the total.
  auto checkSomeBasis = [&](const std::string& where, const ShortestBasisResult& r) {
    if (r.rank != g || static_cast<int>(r.loops.size()) != g)
      errors.push_back(where + "rank " + std::to_string(r.rank) + ", loops " +
                       std::to_string(r.loops.size()) + ", expected " + std::to_string(g));
    double total = 0.0;
    for (std::size_t i = 0; i < r.loops.size(); ++i) {
      total += r.loops[i].length;
      if (!isClosedCycle(k, r.loops[i], &why))
        errors.push_back(where + "loop " + std::to_string(i) + " not closed: " + why);
    }
    if (!(total >= ref.total_length - 1e-9 * std::max(1.0, ref.total_length)))
      errors.push_back(where + "total " + fmt(total) + " < exact total " + fmt(ref.total_length));
    if (!independentModBoundaries(k, r.loops))
      errors.push_back(where + "loops not independent modulo boundaries");
    // In length order, no loop is shorter than the reference's loop of the same place
    // (every basis of a matroid against a minimum one).
    std::vector<double> sorted;
    for (const auto& l : r.loops)
      sorted.push_back(l.length);
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size() && i < ref.weights.size(); ++i)
      if (sorted[i] < ref.weights[i] - 1e-9 * std::max(1.0, ref.weights[i])) {
        errors.push_back(where + "its loop " + std::to_string(i) + " in length order is shorter than the reference's: " +
                         fmtList(sorted) + " against " + fmtList(ref.weights));
        break;
      }
    // The loops it says are certified: in each component, as long as the shortest loops
    // of the reference's basis there.
    for (int cc = 0; cc < C; ++cc) {
      std::vector<double> cert, refc;
      for (const auto& l : r.loops)
        if (l.certified && !l.vertices.empty() && comp[static_cast<std::size_t>(l.vertices[0])] == cc)
          cert.push_back(l.length);
      for (std::size_t i = 0; i < ref.cycles.size(); ++i) {
        const std::vector<int> es = bitsToEdges(ref.cycles[i], m);
        if (!es.empty() && comp[static_cast<std::size_t>(k.edges[static_cast<std::size_t>(es[0])].u)] == cc)
          refc.push_back(ref.weights[i]);
      }
      std::sort(cert.begin(), cert.end());
      bool same = cert.size() <= refc.size();
      for (std::size_t i = 0; same && i < cert.size(); ++i)
        same = closeRel(cert[i], refc[i], 1e-9, 1e-12);
      if (!same)
        errors.push_back(where + "component " + std::to_string(cc) + ": certified loops " + fmtList(cert) +
                         " are not the shortest of the reference's " + fmtList(refc));
    }
    return total;
  };

  // ---- approximate mode: a basis, never shorter than the exact one.
  {
    ShortestBasisOptions oa;
    oa.exact = false;
    oa.approximate_roots = rng ? std::array<int, 4>{1, 2, 4, 32}[uniformInt(*rng, 0, 3)] : 32;
    ShortestBasisResult ra;
    computeShortestBasis(k, oa, ra);
    const std::string where = "approximate (roots " + std::to_string(oa.approximate_roots) + "): ";
    if (ra.exact)
      errors.push_back(where + "reports exact == true");
    const double ta = checkSomeBasis(where, ra);
    if (info && ta > ref.total_length * (1 + 1e-9) + 1e-12)
      info->approx_longer = true;
  }

  // ---- work limit: a basis, never shorter than the exact one; the exact one itself
  //      (and reported exact) when no component stopped.
  {
    ShortestBasisOptions ow;
    ow.work_limit = rng ? std::array<double, 4>{0.25, 1.0, 2.5, 6.0}[uniformInt(*rng, 0, 3)] : 1.0;
    ShortestBasisResult rw;
    computeShortestBasis(k, ow, rw);
    const std::string where = "work limit " + fmt(ow.work_limit) + ": ";
    if (rw.exact != (rw.stats.work_limit_stops == 0))
      errors.push_back(where + "exact " + std::to_string(rw.exact) + " with " +
                       std::to_string(rw.stats.work_limit_stops) + " stopped components");
    const double tw = checkSomeBasis(where, rw);
    if (rw.exact && !(std::fabs(tw - ref.total_length) <= 1e-9 * std::max(1.0, ref.total_length)))
      errors.push_back(where + "reported exact, total " + fmt(tw) + " against " + fmt(ref.total_length));
    if (info) {
      info->work_stops = rw.stats.work_limit_stops;
      info->work_longer = tw > ref.total_length * (1 + 1e-9) + 1e-12;
      std::size_t nc = 0;
      for (const auto& l : rw.loops)
        nc += l.certified;
      info->work_mixed = nc > 0 && nc < rw.loops.size();
      if (rw.exact != (nc == rw.loops.size()))
        errors.push_back(where + "exact " + std::to_string(rw.exact) + " with " + std::to_string(nc) + " of " +
                         std::to_string(rw.loops.size()) + " loops certified");
    }
  }
  return errors;
}

std::string
joinErrors(const std::vector<std::string>& errors)
{
  std::string s;
  for (const auto& e : errors)
    s += "\n  - " + e;
  return s;
}

// ============================================================== shrinking failures

std::string
dumpCloud(const Points& pts, double d)
{
  std::ostringstream s;
  s << std::setprecision(17) << "points (" << pts.size() << "), d = " << d << ":\n";
  for (const auto& p : pts)
    s << "  {" << p[0] << ", " << p[1] << ", " << p[2] << "},\n";
  return s.str();
}

std::string
dumpAbstract(const AbstractCase& ac)
{
  std::ostringstream s;
  s << std::setprecision(17) << "makeComplex(positions, edges, triangles, d = " << ac.d
    << ")\npositions (" << ac.positions.size() << "):\n";
  for (const auto& p : ac.positions)
    s << "  {" << p[0] << ", " << p[1] << ", " << p[2] << "},\n";
  s << "edges (" << ac.edges.size() << "):";
  for (const auto& e : ac.edges)
    s << " {" << e[0] << "," << e[1] << "}";
  s << "\ntriangles (" << ac.triangles.size() << "):";
  for (const auto& t : ac.triangles)
    s << " {" << t[0] << "," << t[1] << "," << t[2] << "}";
  s << "\n";
  return s.str();
}

bool
cloudFails(const Points& pts, double d, std::vector<std::string>* errors = nullptr)
{
  const LoopComplex k = buildCloud(pts, d);
  auto e = compareWithReference(k);
  if (errors)
    *errors = e;
  return !e.empty();
}

bool
abstractFails(const AbstractCase& ac, std::vector<std::string>* errors = nullptr)
{
  const LoopComplex k = buildAbstract(ac);
  auto e = compareWithReference(k);
  if (errors)
    *errors = e;
  return !e.empty();
}

/** Greedily removes points while the case still fails; returns the report. */
std::string
shrinkCloud(Points pts, double d)
{
  bool progress = true;
  while (progress) {
    progress = false;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Points smaller = pts;
      smaller.erase(smaller.begin() + static_cast<long>(i));
      if (cloudFails(smaller, d)) {
        pts = smaller;
        progress = true;
        --i;
      }
    }
  }
  std::vector<std::string> errors;
  cloudFails(pts, d, &errors);
  const LoopComplex k = buildCloud(pts, d);
  std::ostringstream s;
  s << "MINIMISED FAILING CLOUD (" << k.numVertices() << " vertices, " << k.edges.size()
    << " edges, " << k.triangles.size() << " triangles, rank " << bruteForceRank(k) << ")\n"
    << dumpCloud(pts, d) << "problems:" << joinErrors(errors) << "\n";
  return s.str();
}

std::string
shrinkAbstract(AbstractCase ac)
{
  bool progress = true;
  while (progress) {
    progress = false;
    for (std::size_t i = 0; i < ac.triangles.size(); ++i) {
      AbstractCase smaller = ac;
      smaller.triangles.erase(smaller.triangles.begin() + static_cast<long>(i));
      if (abstractFails(smaller)) {
        ac = smaller;
        progress = true;
        --i;
      }
    }
    for (std::size_t i = 0; i < ac.edges.size(); ++i) {
      AbstractCase smaller = ac;
      smaller.edges.erase(smaller.edges.begin() + static_cast<long>(i));
      if (abstractFails(smaller)) {
        ac = smaller;
        progress = true;
        --i;
      }
    }
  }
  // Drop unused vertices (renumber).
  std::vector<int> used(ac.positions.size(), -1);
  for (const auto& e : ac.edges)
    for (int v : e)
      used[v] = 0;
  for (const auto& t : ac.triangles)
    for (int v : t)
      used[v] = 0;
  AbstractCase compact = ac;
  compact.positions.clear();
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v] == 0) {
      used[v] = static_cast<int>(compact.positions.size());
      compact.positions.push_back(ac.positions[v]);
    }
  for (auto& e : compact.edges)
    for (int& v : e)
      v = used[v];
  for (auto& t : compact.triangles)
    for (int& v : t)
      v = used[v];
  if (abstractFails(compact))
    ac = compact;
  std::vector<std::string> errors;
  abstractFails(ac, &errors);
  std::ostringstream s;
  s << "MINIMISED FAILING ABSTRACT COMPLEX\n" << dumpAbstract(ac) << "problems:"
    << joinErrors(errors) << "\n";
  return s.str();
}

} // namespace

// ============================================================== Z2 arithmetic

namespace {

/** A second, naive elimination (bool matrix, column by column) to check the reference. */
int
naiveRank(std::vector<std::vector<bool>> a)
{
  int rank = 0;
  const std::size_t cols = a.empty() ? 0 : a[0].size();
  for (std::size_t c = 0; c < cols; ++c) {
    std::size_t p = static_cast<std::size_t>(rank);
    while (p < a.size() && !a[p][c])
      ++p;
    if (p == a.size())
      continue;
    std::swap(a[p], a[static_cast<std::size_t>(rank)]);
    for (std::size_t r = 0; r < a.size(); ++r)
      if (r != static_cast<std::size_t>(rank) && a[r][c])
        for (std::size_t j = 0; j < cols; ++j)
          a[r][j] = a[r][j] != a[static_cast<std::size_t>(rank)][j];
    ++rank;
  }
  return rank;
}

} // namespace

TEST(BruteForceZ2, SmallKnownRanks)
{
  // Independent over Q, dependent over Z2 (their sum is zero).
  std::vector<std::vector<std::uint64_t>> rows{{0b011}, {0b110}, {0b101}};
  EXPECT_EQ(rankZ2(rows), 2);
  EXPECT_EQ(denseRankZ2({Bits{0b011}, Bits{0b110}, Bits{0b101}}, 3), 2);
  EXPECT_EQ(rankZ2({}), 0);
  EXPECT_EQ(rankZ2({{0}, {0}}), 0);
  EXPECT_EQ(rankZ2({{5}, {5}}), 1);
  for (int n : {1, 2, 5, 63, 64, 65, 130, 200}) {
    std::vector<std::vector<std::uint64_t>> id(static_cast<std::size_t>(n),
                                               std::vector<std::uint64_t>(wordsFor(n), 0));
    for (int i = 0; i < n; ++i)
      id[static_cast<std::size_t>(i)][static_cast<std::size_t>(i / 64)] |= std::uint64_t{1} << (i % 64);
    EXPECT_EQ(rankZ2(id), n) << "identity " << n;
    // Identity plus the all-ones row (the sum of all rows): still n.
    std::vector<std::uint64_t> ones(wordsFor(n), 0);
    for (int i = 0; i < n; ++i)
      ones[static_cast<std::size_t>(i / 64)] |= std::uint64_t{1} << (i % 64);
    id.push_back(ones);
    EXPECT_EQ(rankZ2(id), n) << "identity + sum " << n;
  }
}

TEST(BruteForceZ2, RandomMatricesAgainstDenseElimination)
{
  std::mt19937 rng(777);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int bits = uniformInt(rng, 1, 200);
    const int nrows = uniformInt(rng, 0, 80);
    const int words = static_cast<int>(wordsFor(static_cast<std::size_t>(bits)));
    const double density = std::array<double, 4>{0.02, 0.1, 0.5, 0.9}[uniformInt(rng, 0, 3)];
    std::vector<Bits> rows;
    const bool low_rank = coin(rng, 0.4);
    std::vector<Bits> base;
    if (low_rank)
      for (int i = 0, r = uniformInt(rng, 0, 10); i < r; ++i) {
        Bits b(static_cast<std::size_t>(words), 0);
        for (int j = 0; j < bits; ++j)
          if (coin(rng, density))
            flipBit(b, static_cast<std::size_t>(j));
        base.push_back(b);
      }
    for (int i = 0; i < nrows; ++i) {
      Bits b(static_cast<std::size_t>(words), 0);
      if (low_rank) {
        for (const Bits& x : base)
          if (coin(rng, 0.5))
            for (int w = 0; w < words; ++w)
              b[static_cast<std::size_t>(w)] ^= x[static_cast<std::size_t>(w)];
      } else {
        for (int j = 0; j < bits; ++j)
          if (coin(rng, density))
            flipBit(b, static_cast<std::size_t>(j));
      }
      rows.push_back(b);
    }
    std::vector<std::vector<bool>> dense;
    for (const Bits& b : rows) {
      std::vector<bool> r(static_cast<std::size_t>(bits));
      for (int j = 0; j < bits; ++j)
        r[static_cast<std::size_t>(j)] = testBit(b, static_cast<std::size_t>(j));
      dense.push_back(r);
    }
    const int expected = denseRankZ2(rows, static_cast<std::size_t>(bits));
    ASSERT_EQ(expected, naiveRank(dense)) << "reference elimination, trial " << trial;
    EXPECT_EQ(rankZ2(rows), expected) << "trial " << trial << ": " << nrows << " rows of "
                                      << bits << " bits";
    ++checked;
  }
  EXPECT_EQ(checked, 400);
}

// ============================================================== hand-made complexes

namespace {

Points
randomPositions(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  return uniformCube(rng, n, {0, 0, 0}, 1.0);
}

} // namespace

TEST(BruteForce, HandMadeComplexes)
{
  // Square of side 1, no triangles: one loop of length 4.
  {
    const LoopComplex k = makeComplex({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                                      {{0, 1}, {1, 2}, {2, 3}, {3, 0}}, {}, kInf);
    EXPECT_EQ(bruteForceRank(k), 1);
    std::vector<double> w;
    EXPECT_NEAR(bruteForceShortestBasisLength(k, &w), 4.0, 1e-12);
    auto errors = compareWithReference(k);
    EXPECT_TRUE(errors.empty()) << joinErrors(errors);
  }
  // Boundary of a tetrahedron: a sphere, g = 0.
  {
    const LoopComplex k = makeComplex(randomPositions(4, 1), {},
                                      {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}, kInf);
    EXPECT_EQ(bruteForceRank(k), 0);
    auto errors = compareWithReference(k);
    EXPECT_TRUE(errors.empty()) << joinErrors(errors);
  }
  // The 6-vertex real projective plane: H1(RP2; Z2) = Z2 (while H1(RP2; Q) = 0).
  {
    const std::vector<std::array<int, 3>> rp2{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5},
                                              {0, 5, 1}, {1, 2, 4}, {2, 3, 5}, {3, 4, 1},
                                              {4, 5, 2}, {5, 1, 3}};
    const LoopComplex k = makeComplex(randomPositions(6, 2), {}, rp2, kInf);
    EXPECT_EQ(k.edges.size(), 15u);
    EXPECT_EQ(bruteForceRank(k), 1);
    auto errors = compareWithReference(k);
    EXPECT_TRUE(errors.empty()) << joinErrors(errors);
  }
  // The 7-vertex torus: g = 2.
  {
    std::vector<std::array<int, 3>> torus;
    for (int i = 0; i < 7; ++i) {
      torus.push_back({i, (i + 1) % 7, (i + 3) % 7});
      torus.push_back({i, (i + 2) % 7, (i + 3) % 7});
    }
    const LoopComplex k = makeComplex(randomPositions(7, 3), {}, torus, kInf);
    EXPECT_EQ(k.edges.size(), 21u);
    EXPECT_EQ(bruteForceRank(k), 2);
    auto errors = compareWithReference(k);
    EXPECT_TRUE(errors.empty()) << joinErrors(errors);
  }
  // Two disjoint triangles without faces plus an isolated vertex: g = 2, 3 components.
  {
    const LoopComplex k = makeComplex(randomPositions(7, 4),
                                      {{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}, {}, kInf);
    EXPECT_EQ(bruteForceRank(k), 2);
    EXPECT_EQ(countComponents(k), 3);
    auto errors = compareWithReference(k);
    EXPECT_TRUE(errors.empty()) << joinErrors(errors);
  }
  // Empty graph on a few vertices.
  {
    const LoopComplex k = makeComplex(randomPositions(5, 5), {}, {}, kInf);
    EXPECT_EQ(bruteForceRank(k), 0);
    auto errors = compareWithReference(k);
    EXPECT_TRUE(errors.empty()) << joinErrors(errors);
  }
}

// ============================================================== the random sweep

TEST(BruteForce, RandomComplexesAgainstReference)
{
  constexpr int kClouds = 1400;
  constexpr int kAbstract = 600;
  const char* only_env = std::getenv("PCL_LOOPS_BF_CASE");
  const int only = only_env && *only_env ? std::atoi(only_env) : -1;

  std::mt19937 master(20240917u);
  int g0 = 0, g1 = 0, g2_5 = 0, g_big = 0, g_ge3 = 0;
  int disconnected = 0, disconnected_loops = 0, multi_component_loops = 0;
  int max_g = 0, num_cases = 0, failures = 0, approx_longer = 0;
  std::size_t capped_roots = 0, excluding_roots = 0, sparse_excluding_roots = 0;
  int capped_cases = 0, excluding_cases = 0, sparse_excluding_cases = 0;
  std::size_t cut_certified = 0;
  int cut_cases = 0, cut_tree_cases = 0, cut_failure_cases = 0, cut_level_end_cases = 0;
  int work_stop_cases = 0, work_longer_cases = 0, work_mixed_cases = 0;
  std::map<int, int> dims;
  std::map<std::string, int> kinds;
  std::map<std::string, std::array<int, 4>> kind_g; // g = 0, 1, 2..5, > 5
  std::size_t max_edges = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kClouds + kAbstract; ++i) {
    const unsigned seed = master();
    if (only >= 0 && i != only)
      continue;
    std::mt19937 rng(seed);
    const bool is_cloud = i < kClouds;
    CloudCase cc;
    AbstractCase ac;
    LoopComplex k;
    if (is_cloud) {
      cc = randomCloud(rng, i);
      k = buildCloud(cc.points, cc.d);
    } else {
      ac = randomAbstract(rng);
      k = buildAbstract(ac);
    }
    const std::string kind = is_cloud ? cc.kind : ac.kind;
    if (only >= 0)
      std::cout << "case " << i << " (" << kind << ")\n"
                << (is_cloud ? dumpCloud(cc.points, cc.d) : dumpAbstract(ac));
    CaseInfo info;
    auto errors = compareWithReference(k, &rng, &info);
    if (is_cloud)
      for (const auto& e : checkCloudComplex(cc.points, cc.d, k))
        errors.push_back("Delaunay complex: " + e);
    ++num_cases;
    kinds[kind.substr(0, kind.find('+'))]++;
    dims[k.dimension]++;
    max_edges = std::max(max_edges, k.edges.size());
    const int g = info.rank;
    if (g < 0) { // the complex itself is malformed: reported below, no statistics
      ++failures;
      ADD_FAILURE() << "case " << i << " (" << kind << ", seed " << seed << ")"
                    << joinErrors(errors);
      if (failures <= 3)
        std::cout << (is_cloud ? shrinkCloud(cc.points, cc.d) : shrinkAbstract(ac)) << std::flush;
      continue;
    }
    max_g = std::max(max_g, g);
    (g == 0 ? g0 : g == 1 ? g1 : g <= 5 ? g2_5 : g_big)++;
    kind_g[kind.substr(0, kind.find('+'))][g == 0 ? 0 : g == 1 ? 1 : g <= 5 ? 2 : 3]++;
    if (g >= 3)
      ++g_ge3;
    if (info.components > 1) {
      ++disconnected;
      if (g > 0)
        ++disconnected_loops;
    }
    approx_longer += info.approx_longer;
    capped_roots += info.capped_roots;
    capped_cases += info.capped_roots > 0;
    excluding_roots += info.excluding_roots;
    excluding_cases += info.excluding_roots > 0;
    sparse_excluding_roots += info.sparse_excluding_roots;
    sparse_excluding_cases += info.sparse_excluding_roots > 0;
    cut_certified += info.cut_certified;
    cut_cases += info.cut_certified > 0;
    cut_tree_cases += info.cut_trees > 0;
    cut_failure_cases += info.cut_failures > 0;
    cut_level_end_cases += info.cut_level_ends > 0;
    work_stop_cases += info.work_stops > 0;
    work_longer_cases += info.work_longer;
    work_mixed_cases += info.work_mixed;
    if (info.components_with_loops > 1)
      ++multi_component_loops;
    if (!errors.empty()) {
      ++failures;
      ADD_FAILURE() << "case " << i << " (" << kind << ", seed " << seed << ", "
                    << k.numVertices() << " vertices, " << k.edges.size() << " edges, "
                    << k.triangles.size() << " triangles, g = " << g
                    << (is_cloud ? ", d/nn = " + fmt(cc.factor) : std::string()) << ")"
                    << joinErrors(errors);
      if (failures <= 3)
        std::cout << (is_cloud ? shrinkCloud(cc.points, cc.d) : shrinkAbstract(ac)) << std::flush;
    }
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::ostringstream report;
  report << "brute-force sweep: " << num_cases << " complexes in " << std::fixed
         << std::setprecision(2) << secs << " s; g = 0: " << g0 << ", g = 1: " << g1
         << ", g = 2..5: " << g2_5 << ", g > 5: " << g_big << " (g >= 3: " << g_ge3
         << ", max g " << max_g << "); disconnected: " << disconnected
         << " (with g > 0: " << disconnected_loops
         << ", loops in >= 2 components: " << multi_component_loops << "); max edges "
         << max_edges << "; approximate mode strictly longer: " << approx_longer
         << "; class caps: " << capped_roots << " roots in " << capped_cases << " complexes"
         << "; root exclusion: " << excluding_roots << " searches in " << excluding_cases
         << " complexes (sparse first level: " << sparse_excluding_roots << " in "
         << sparse_excluding_cases << ")"
         << "; cut certificates: " << cut_certified << " loops in " << cut_cases
         << " complexes (trees from shorter walks in " << cut_tree_cases << ", given up in "
         << cut_failure_cases << ", levels ended by them in " << cut_level_end_cases << " reruns)"
         << "; work limit: stopped in " << work_stop_cases << " complexes (longer in " << work_longer_cases
         << ", some loops certified in " << work_mixed_cases << ")"
         << "; dimensions:";
  for (const auto& [dim, c] : dims)
    report << " " << dim << ":" << c;
  report << "; kinds:";
  for (const auto& [kd, c] : kinds)
    report << " " << kd << ":" << c << " (g " << kind_g[kd][0] << "/" << kind_g[kd][1] << "/"
           << kind_g[kd][2] << "/" << kind_g[kd][3] << ")";
  std::cout << report.str() << std::endl;
  RecordProperty("g0", g0);
  RecordProperty("g1", g1);
  RecordProperty("g2to5", g2_5);
  RecordProperty("gOver5", g_big);
  RecordProperty("disconnected", disconnected);
  RecordProperty("disconnectedWithLoops", disconnected_loops);
  RecordProperty("failures", failures);
  if (only < 0) {
    EXPECT_GE(num_cases, 300);
    EXPECT_GE(g_ge3, 50);
    EXPECT_GE(disconnected_loops, 30);
    EXPECT_GE(multi_component_loops, 15);
    EXPECT_GE(g0, 20);
    EXPECT_GE(g1, 20);
    EXPECT_GE(capped_cases, 20); // the caps' path is reached, and checked above
    EXPECT_GE(excluding_cases, 20); // so is the root exclusion's, on both kinds of level
    EXPECT_GE(sparse_excluding_cases, 20);
    EXPECT_GE(cut_cases, 20); // the certificates' path, its shorter walks and its fallback
    EXPECT_GE(cut_tree_cases, 5);
    EXPECT_GE(cut_failure_cases, 5);
    EXPECT_GE(cut_level_end_cases, 5);
    EXPECT_GE(work_stop_cases, 20); // the work limit's stop is reached, and checked above
    EXPECT_GE(work_mixed_cases, 5); // with certified loops before it
  }
  EXPECT_EQ(failures, 0);
}

// ============================================================== persistence pairs

TEST(BruteForce, PersistencePairsMatchSublevelRanks)
{
  std::mt19937 master(4242u);
  int checked_complexes = 0, checked_thresholds = 0, with_finite_pairs = 0;
  for (int i = 0; i < 50; ++i) {
    std::mt19937 rng(master());
    LoopComplex k;
    std::string desc;
    if (i % 10 < 7) {
      const CloudCase cc = randomCloud(rng, i);
      k = buildCloud(cc.points, cc.d);
      desc = cc.kind + "\n" + dumpCloud(cc.points, cc.d);
    } else {
      AbstractCase ac = randomAbstract(rng);
      ac.d = kInf;
      k = buildAbstract(ac);
      desc = dumpAbstract(ac);
    }
    SCOPED_TRACE("persistence complex " + std::to_string(i));
    std::string why;
    if (!checkComplexInvariants(k, &why)) {
      ADD_FAILURE() << "complex invariants: " << why << "\n" << desc;
      continue;
    }
    ShortestBasisResult res;
    computeShortestBasis(k, ShortestBasisOptions{}, res);
    const int g = bruteForceRank(k);
    std::vector<std::string> errors;
    checkPairs(k, res.pairs, g, errors);
    if (!errors.empty()) {
      ADD_FAILURE() << joinErrors(errors) << "\n" << desc;
      continue;
    }
    bool finite = false;
    for (const auto& p : res.pairs)
      finite = finite || !std::isinf(p.death);
    with_finite_pairs += finite;

    // Thresholds: every distinct edge length (strictness), the midpoints, below and above.
    std::vector<double> lens;
    for (const auto& e : k.edges)
      lens.push_back(e.length);
    lens.erase(std::unique(lens.begin(), lens.end()), lens.end());
    std::vector<double> thresholds;
    if (!lens.empty()) {
      thresholds.push_back(lens.front() / 2);
      thresholds.push_back(lens.back() * 1.5);
    }
    for (std::size_t j = 0; j < lens.size(); ++j) {
      thresholds.push_back(lens[j]);
      if (j + 1 < lens.size())
        thresholds.push_back(0.5 * (lens[j] + lens[j + 1]));
    }
    int full_checks = 0;
    for (double dd : thresholds) {
      int alive = 0;
      for (const auto& p : res.pairs)
        alive += (p.birth < dd && p.death >= dd);
      const int below = bruteForceRankBelow(k, dd);
      const LoopComplex r = restrictComplex(k, dd);
      if (!checkComplexInvariants(r, &why)) {
        ADD_FAILURE() << "restrictComplex(" << fmt(dd) << "): " << why;
        break;
      }
      bool short_edges = true;
      for (const auto& e : r.edges)
        short_edges = short_edges && e.length < dd;
      EXPECT_TRUE(short_edges) << "restrictComplex(" << fmt(dd) << ") keeps an edge >= d'";
      if (r.numVertices() != k.numVertices()) {
        ADD_FAILURE() << "restrictComplex(" << fmt(dd) << ") changed the vertices";
        break;
      }
      {
        // Exactly the sub-level set: edges < d', triangles with longest edge < d'.
        std::set<std::pair<int, int>> want_e, got_e;
        std::set<std::array<int, 3>> want_t, got_t;
        auto triVerts = [](const LoopComplex& c, const std::array<int, 3>& t) {
          std::set<int> vs;
          for (int e : t) {
            vs.insert(c.edges[static_cast<std::size_t>(e)].u);
            vs.insert(c.edges[static_cast<std::size_t>(e)].v);
          }
          std::array<int, 3> out{};
          std::copy(vs.begin(), vs.end(), out.begin());
          return out;
        };
        for (const auto& e : k.edges)
          if (e.length < dd)
            want_e.insert({e.u, e.v});
        for (const auto& e : r.edges)
          got_e.insert({e.u, e.v});
        for (std::size_t t = 0; t < k.triangles.size(); ++t)
          if (k.triangleFiltration(t) < dd)
            want_t.insert(triVerts(k, k.triangles[t]));
        for (const auto& t : r.triangles)
          got_t.insert(triVerts(r, t));
        EXPECT_TRUE(want_e == got_e) << "restrictComplex(" << fmt(dd) << ") edges differ";
        EXPECT_TRUE(want_t == got_t) << "restrictComplex(" << fmt(dd) << ") triangles differ";
      }
      const int restricted = bruteForceRank(r);
      EXPECT_EQ(below, restricted) << "restrictComplex(" << fmt(dd) << ") differs from the sub-level set";
      EXPECT_EQ(alive, below) << "pairs alive at d' = " << fmt(dd) << " vs rank of the sub-level set\n"
                              << desc;
      ++checked_thresholds;
      // A few full comparisons of the restricted complex with the reference.
      if (restricted > 0 && full_checks < 3 && coin(rng, 0.1)) {
        ++full_checks;
        const auto errs = compareWithReference(r, &rng);
        EXPECT_TRUE(errs.empty()) << "restricted to " << fmt(dd) << joinErrors(errs) << "\n" << desc;
      }
    }
    ++checked_complexes;
  }
  std::cout << "persistence: " << checked_complexes << " complexes (" << with_finite_pairs
            << " with finite pairs), " << checked_thresholds << " thresholds" << std::endl;
  EXPECT_EQ(checked_complexes, 50);
  EXPECT_GE(with_finite_pairs, 10);
}
