/*
 * pcl_loops — K_d from Delaunay triangulations of slabs of the cloud (bounded memory);
 * see delaunay_blocks.h.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delaunay_blocks.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <pcl_loops/impl/workers.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <numeric>
#include <utility>

namespace pcl_loops {
namespace detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int, Kernel,
                                                     CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point = Kernel::Point_3;

inline double
dist(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/** The indices in a cell of facet j's vertices (all but j). */
inline void
facetOf(int j, int* f)
{
  int m = 0;
  for (int x = 0; x < 4; ++x)
    if (x != j)
      f[m++] = x;
}

/** A kd-tree over all points for ball queries (leaves of up to 16 points). */
class PointTree
{
public:
  /** Over the points \a ids of \a p. */
  PointTree(const std::vector<std::array<double, 3>>& p, std::vector<int> ids)
    : p_(p), idx_(std::move(ids))
  {
    nodes_.reserve(2 * (idx_.size() / kLeaf + 1));
    if (!idx_.empty())
      build(0, static_cast<int>(idx_.size()));
  }

  /** f(id) for every point within distance r of c (and maybe a few more), skipping
   *  nodes whose range on \a axis lies inside [lo, hi). */
  template <typename F>
  void
  ball(const double* c, double r, int axis, double lo, double hi, F&& f) const
  {
    if (nodes_.empty())
      return;
    const double r2 = r * r;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& nd = nodes_[static_cast<std::size_t>(stack[--top])];
      if (nd.lo[axis] >= lo && nd.hi[axis] < hi)
        continue;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double e = c[k] < nd.lo[k] ? nd.lo[k] - c[k] : (c[k] > nd.hi[k] ? c[k] - nd.hi[k] : 0.0);
        d2 += e * e;
      }
      if (d2 > r2)
        continue;
      if (nd.left < 0) {
        for (int i = nd.begin; i < nd.end; ++i) {
          const int q = idx_[static_cast<std::size_t>(i)];
          const auto& pq = p_[static_cast<std::size_t>(q)];
          const double dx = pq[0] - c[0], dy = pq[1] - c[1], dz = pq[2] - c[2];
          if (dx * dx + dy * dy + dz * dz <= r2)
            f(q);
        }
        continue;
      }
      stack[top++] = nd.left;
      stack[top++] = nd.right;
    }
  }

private:
  static constexpr int kLeaf = 16;
  struct Node
  {
    double lo[3], hi[3];
    int begin, end, left, right;
  };

  int
  build(int b, int e)
  {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node());
    Node nd;
    nd.begin = b;
    nd.end = e;
    nd.left = nd.right = -1;
    for (int k = 0; k < 3; ++k) {
      nd.lo[k] = std::numeric_limits<double>::infinity();
      nd.hi[k] = -std::numeric_limits<double>::infinity();
    }
    for (int i = b; i < e; ++i)
      for (int k = 0; k < 3; ++k) {
        const double x = p_[static_cast<std::size_t>(idx_[static_cast<std::size_t>(i)])][static_cast<std::size_t>(k)];
        nd.lo[k] = std::min(nd.lo[k], x);
        nd.hi[k] = std::max(nd.hi[k], x);
      }
    if (e - b > kLeaf) {
      int axis = 0;
      for (int k = 1; k < 3; ++k)
        if (nd.hi[k] - nd.lo[k] > nd.hi[axis] - nd.lo[axis])
          axis = k;
      const int mid = b + (e - b) / 2;
      std::nth_element(idx_.begin() + b, idx_.begin() + mid, idx_.begin() + e, [&](int x, int y) {
        return p_[static_cast<std::size_t>(x)][static_cast<std::size_t>(axis)] <
               p_[static_cast<std::size_t>(y)][static_cast<std::size_t>(axis)];
      });
      nd.left = build(b, mid);
      nd.right = build(mid, e);
    }
    nodes_[static_cast<std::size_t>(id)] = nd;
    return id;
  }

  const std::vector<std::array<double, 3>>& p_;
  std::vector<int> idx_;
  std::vector<Node> nodes_;
};

} // namespace

bool
buildBlockedSimplices(const std::vector<std::array<double, 3>>& pos,
                      double d,
                      std::size_t block_points,
                      unsigned threads,
                      bool keep_tetrahedra,
                      LoopComplex& out,
                      BlockStats* stats)
{
  const std::size_t n = pos.size();
  if (stats)
    *stats = BlockStats();
  if (block_points == 0 || n <= block_points || !(std::isfinite(d) && d > 0))
    return false;
  // The longest axis of the bounding box, and cuts along it at equal counts.
  std::array<double, 3> lo3, hi3;
  lo3.fill(std::numeric_limits<double>::infinity());
  hi3.fill(-std::numeric_limits<double>::infinity());
  for (const auto& p : pos)
    for (int k = 0; k < 3; ++k) {
      lo3[static_cast<std::size_t>(k)] = std::min(lo3[static_cast<std::size_t>(k)], p[static_cast<std::size_t>(k)]);
      hi3[static_cast<std::size_t>(k)] = std::max(hi3[static_cast<std::size_t>(k)], p[static_cast<std::size_t>(k)]);
    }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (hi3[static_cast<std::size_t>(k)] - lo3[static_cast<std::size_t>(k)] >
        hi3[static_cast<std::size_t>(axis)] - lo3[static_cast<std::size_t>(axis)])
      axis = k;
  const std::size_t ax = static_cast<std::size_t>(axis);
  std::vector<double> xs(n);
  for (std::size_t v = 0; v < n; ++v)
    xs[v] = pos[v][ax];
  std::vector<double> cuts;
  {
    std::vector<double> sorted = xs;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t wanted = (n + block_points - 1) / block_points;
    for (std::size_t k = 1; k < wanted; ++k) {
      const double c = sorted[k * n / wanted];
      if (c > sorted.front() && (cuts.empty() || c > cuts.back()))
        cuts.push_back(c);
    }
  }
  if (cuts.empty())
    return false;
  const std::size_t nb = cuts.size() + 1;
  auto slab_of = [&](std::size_t v) {
    return static_cast<std::size_t>(std::upper_bound(cuts.begin(), cuts.end(), xs[v]) - cuts.begin());
  };
  std::vector<std::uint32_t> slab(n);
  for (std::size_t v = 0; v < n; ++v)
    slab[v] = static_cast<std::uint32_t>(slab_of(v));
  // At least d (with room for rounding): every vertex of an own simplex (edges shorter
  // than d) is then within the slab's range, which is what makes none missed. A margin
  // below d does miss edges (0.7 d on the 4k torus at 8 x: 26,915 of 26,945). At d
  // itself the 4k torus's slabs peak lower (778 against 967 B per point at 8 x), the 50k
  // ones no lower, with more points added past the margins; 2 d is kept.
  const double margin = 2.0 * d;
  // The points are searched band by band: the bands lie between the slabs' range ends,
  // so a slab's range is a union of bands and its searches look only at the bands
  // outside it (near its balls' caps past its ends).
  std::vector<double> ends;
  for (const double c : cuts) {
    ends.push_back(c - margin);
    ends.push_back(c + margin);
  }
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  std::vector<PointTree> bands;
  {
    std::vector<std::vector<int>> ids(ends.size() + 1);
    for (std::size_t v = 0; v < n; ++v)
      ids[static_cast<std::size_t>(std::upper_bound(ends.begin(), ends.end(), xs[v]) - ends.begin())]
          .push_back(static_cast<int>(v));
    bands.reserve(ids.size());
    for (auto& b : ids)
      bands.emplace_back(pos, std::move(b));
  }
  std::vector<std::size_t> owners_in(nb, 0);
  for (std::size_t v = 0; v < n; ++v)
    ++owners_in[slab[v]];
  std::size_t owners_done = 0;
  out.edges.clear();
  out.triangles.clear();
  out.tetrahedra.clear();
  out.num_tetrahedra = 0;
  const double inf = std::numeric_limits<double>::infinity();
  // Per worker: its counters and its marks of the points added to its slabs.
  struct alignas(64) Worker
  {
    std::vector<int> added; // slab that added the point past its range
    BlockStats st;
    std::size_t relevant = 0, queries = 0, tested = 0, exact = 0, spheres = 0, spheres_empty = 0;
  };
  const std::size_t workers = std::max<std::size_t>(1, std::min(workerCount(threads), nb));
  std::vector<Worker> work(workers);
  std::mutex out_mutex;
  std::atomic<bool> failed{false};
  std::atomic<std::size_t> next_slab{0};

  runWorkers(workers, [&](std::size_t wi) {
    Worker& me = work[wi];
    me.added.assign(n, -1);
    std::vector<int>& added = me.added;
    LoopComplex mine; // this slab's simplices, appended to out at its end
    for (std::size_t k = next_slab.fetch_add(1); k < nb && !failed.load(); k = next_slab.fetch_add(1)) {
      const double lo = k == 0 ? -inf : cuts[k - 1] - margin;
      const double hi = k + 1 == nb ? inf : cuts[k] + margin;
      auto local = [&](int v) {
        const double x = xs[static_cast<std::size_t>(v)];
        return (x >= lo && x < hi) || added[static_cast<std::size_t>(v)] == static_cast<int>(k);
      };
      const std::uint32_t k32 = static_cast<std::uint32_t>(k);
      auto owned = [&](int a, int b) { return slab[static_cast<std::size_t>(std::min(a, b))] == k32; };
      auto short_edge = [&](int a, int b) {
        return dist(pos[static_cast<std::size_t>(std::min(a, b))], pos[static_cast<std::size_t>(std::max(a, b))]) < d;
      };
      // A cell's vertex ids, and which of its edges are shorter than d.
      auto cell_ids = [&](Delaunay::Cell_handle ch, int* t, bool (*sh)[4]) {
        for (int j = 0; j < 4; ++j)
          t[j] = ch->vertex(j)->info();
        for (int x = 0; x < 4; ++x)
          for (int y = x + 1; y < 4; ++y)
            sh[x][y] = sh[y][x] = short_edge(t[x], t[y]);
      };
      Delaunay dt;
      {
        std::vector<std::pair<Point, int>> pts;
        for (std::size_t v = 0; v < n; ++v)
          if (xs[v] >= lo && xs[v] < hi)
            pts.emplace_back(Point(pos[v][0], pos[v][1], pos[v][2]), static_cast<int>(v));
        dt.insert(pts.begin(), pts.end());
        ++me.st.blocks;
        me.st.points_total += pts.size();
      }
      if (dt.dimension() != 3) {
        failed = true;
        return;
      }
      // Cell status: 0 not looked at, 1 empty ball (shown), 2 ball holds other points
      // (their ids in conflicts), 3 ball reaches past the slab's range, not searched yet.
      std::vector<char> status;
      std::vector<std::pair<int, int>> conflicts; // (cell, point)
      std::vector<char> needed;
      std::vector<int> to_add;
      auto ball_of = [&](Delaunay::Cell_handle ch, double* c, double& r) {
        const Point cc = CGAL::circumcenter(ch->vertex(0)->point(), ch->vertex(1)->point(),
                                            ch->vertex(2)->point(), ch->vertex(3)->point());
        r = std::sqrt(CGAL::to_double(CGAL::squared_distance(cc, ch->vertex(0)->point())));
        c[0] = cc.x();
        c[1] = cc.y();
        c[2] = cc.z();
        // Slack for the inexact centre and radius (the in-sphere tests are exact): the
        // centre solves a 3 x 3 system whose condition grows as L^3 / |det| (L the longest
        // edge); flat cells get slack beyond their radius and are never taken as inside.
        const auto& q0 = ch->vertex(0)->point();
        const Kernel::Vector_3 e1 = ch->vertex(1)->point() - q0, e2 = ch->vertex(2)->point() - q0,
                               e3 = ch->vertex(3)->point() - q0;
        const double det = std::abs(CGAL::to_double(e1 * CGAL::cross_product(e2, e3)));
        double l2 = 0;
        for (int x = 0; x < 4; ++x)
          for (int y = x + 1; y < 4; ++y)
            l2 = std::max(l2, CGAL::to_double(CGAL::squared_distance(ch->vertex(x)->point(), ch->vertex(y)->point())));
        const double l = std::sqrt(l2);
        const double cond = det > 0 ? l2 * l / det : std::numeric_limits<double>::infinity();
        return 1e-12 * cond * (r + l) + 1e-7 * (r + d) +
               1e-9 * (std::abs(c[0]) + std::abs(c[1]) + std::abs(c[2]));
      };
      // Searches the ball of cell ci for points the slab does not have (status 3 -> 1 or 2).
      auto search = [&](Delaunay::Cell_handle ch) {
        const int ci = ch->info();
        double c[3], r;
        const double eps = ball_of(ch, c, r);
        const Point& p0 = ch->vertex(0)->point();
        const Point& p1 = ch->vertex(1)->point();
        const Point& p2 = ch->vertex(2)->point();
        const Point& p3 = ch->vertex(3)->point();
        bool empty = true;
        // Inside or on the sphere, exactly: CGAL's oriented in-sphere test (its kernel's
        // static filter is much faster than the bounded-side test's) with the cell's sign.
        const CGAL::Orientation orient = CGAL::orientation(p0, p1, p2, p3);
        const CGAL::Oriented_side outside =
            orient == CGAL::POSITIVE ? CGAL::ON_NEGATIVE_SIDE : CGAL::ON_POSITIVE_SIDE;
        auto test = [&](int q) {
          if (local(q))
            return;
          const auto& pq = pos[static_cast<std::size_t>(q)];
          const double dx = pq[0] - c[0], dy = pq[1] - c[1], dz = pq[2] - c[2];
          const double dq = std::sqrt(dx * dx + dy * dy + dz * dz);
          // Clearly inside (past the slack of the inexact ball), or inside by the exact test.
          ++me.tested;
          me.exact += !(dq < r - eps);
          if (dq < r - eps ||
              (orient == CGAL::COPLANAR
                   ? CGAL::side_of_bounded_sphere(p0, p1, p2, p3, Point(pq[0], pq[1], pq[2])) !=
                         CGAL::ON_UNBOUNDED_SIDE
                   : CGAL::side_of_oriented_sphere(p0, p1, p2, p3, Point(pq[0], pq[1], pq[2])) !=
                         outside)) {
            conflicts.emplace_back(ci, q);
            empty = false;
          }
        };
        ++me.queries;
        if (std::isfinite(r) && std::isfinite(eps))
          for (std::size_t b = 0; b < bands.size(); ++b) {
            const double b_lo = b == 0 ? -inf : ends[b - 1];
            const double b_hi = b == ends.size() ? inf : ends[b];
            if (b_lo >= lo && b_hi <= hi)
              continue; // inside the slab's range
            if (b_hi < c[axis] - r - eps || b_lo > c[axis] + r + eps)
              continue;
            bands[b].ball(c, r + eps, axis, lo, hi, test);
          }
        else // no usable ball (cannot happen for a finite cell of a 3D triangulation)
          for (std::size_t q = 0; q < n; ++q)
            test(static_cast<int>(q));
        status[static_cast<std::size_t>(ci)] = empty ? 1 : 2;
      };
      // A simplex with cells cs around it: shown Delaunay when one of them has an empty
      // ball (searched in order of radius, smallest first); otherwise those cells' points
      // are to be added.
      std::vector<std::pair<double, Delaunay::Cell_handle>> order;
      // An edge (k = 2) or triangle (k = 3) with vertex ids v is Delaunay for the whole
      // cloud when a sphere through its vertices has no point inside or on it but them
      // (whatever the perturbation). The sphere tried is about its diametral one, made
      // exact as the sphere through the vertices and one or two points built on it (double
      // precision), each point of the cloud near it tested with CGAL's exact in-sphere test.
      auto empty_sphere = [&](const int* v, int k) {
        const auto& pa = pos[static_cast<std::size_t>(v[0])];
        const auto& pb = pos[static_cast<std::size_t>(v[1])];
        const Point a(pa[0], pa[1], pa[2]), b(pb[0], pb[1], pb[2]);
        Point s0[4];
        double c[3], r;
        if (k == 3) {
          const auto& pc = pos[static_cast<std::size_t>(v[2])];
          const Point cp(pc[0], pc[1], pc[2]);
          const Point cs = CGAL::circumcenter(a, b, cp);
          Kernel::Vector_3 nrm = CGAL::cross_product(b - a, cp - a);
          const double nl = std::sqrt(CGAL::to_double(nrm.squared_length()));
          r = std::sqrt(CGAL::to_double(CGAL::squared_distance(cs, a)));
          if (!(nl > 0) || !std::isfinite(nl) || !std::isfinite(r))
            return false;
          s0[0] = a;
          s0[1] = b;
          s0[2] = cp;
          s0[3] = cs + nrm * (r / nl);
          c[0] = cs.x();
          c[1] = cs.y();
          c[2] = cs.z();
        }
        else {
          const Kernel::Vector_3 ab = b - a;
          const Point mid = CGAL::midpoint(a, b);
          r = 0.5 * std::sqrt(CGAL::to_double(ab.squared_length()));
          // two directions square to ab
          Kernel::Vector_3 u = std::abs(ab.x()) <= std::abs(ab.y()) && std::abs(ab.x()) <= std::abs(ab.z())
                                   ? CGAL::cross_product(ab, Kernel::Vector_3(1, 0, 0))
                                   : (std::abs(ab.y()) <= std::abs(ab.z())
                                          ? CGAL::cross_product(ab, Kernel::Vector_3(0, 1, 0))
                                          : CGAL::cross_product(ab, Kernel::Vector_3(0, 0, 1)));
          Kernel::Vector_3 w = CGAL::cross_product(ab, u);
          const double ul = std::sqrt(CGAL::to_double(u.squared_length()));
          const double wl = std::sqrt(CGAL::to_double(w.squared_length()));
          if (!(ul > 0 && wl > 0) || !std::isfinite(r))
            return false;
          s0[0] = a;
          s0[1] = b;
          s0[2] = mid + u * (r / ul);
          s0[3] = mid + w * (r / wl);
          c[0] = mid.x();
          c[1] = mid.y();
          c[2] = mid.z();
        }
        const CGAL::Orientation o = CGAL::orientation(s0[0], s0[1], s0[2], s0[3]);
        if (o == CGAL::COPLANAR)
          return false;
        const CGAL::Oriented_side outside = o == CGAL::POSITIVE ? CGAL::ON_NEGATIVE_SIDE : CGAL::ON_POSITIVE_SIDE;
        const double eps = 1e-6 * (r + d) + 1e-9 * (std::abs(c[0]) + std::abs(c[1]) + std::abs(c[2]));
        bool empty = true;
        ++me.spheres;
        for (std::size_t bi = 0; bi < bands.size() && empty; ++bi) {
          const double b_lo = bi == 0 ? -inf : ends[bi - 1];
          const double b_hi = bi == ends.size() ? inf : ends[bi];
          if (b_hi < c[axis] - r - eps || b_lo > c[axis] + r + eps)
            continue;
          bands[bi].ball(c, r + eps, axis, inf, inf, [&](int q) {
            if (!empty || q == v[0] || q == v[1] || (k == 3 && q == v[2]))
              return;
            const auto& pq = pos[static_cast<std::size_t>(q)];
            if (CGAL::side_of_oriented_sphere(s0[0], s0[1], s0[2], s0[3], Point(pq[0], pq[1], pq[2])) != outside)
              empty = false;
          });
        }
        me.spheres_empty += empty;
        return empty;
      };
      auto settle = [&](const Delaunay::Cell_handle* cs, std::size_t m, const int* v = nullptr, int k = 0) {
        order.clear();
        for (std::size_t i = 0; i < m; ++i) {
          const char s = status[static_cast<std::size_t>(cs[i]->info())];
          if (s == 1)
            return true;
          if (s == 3) {
            double c[3], r;
            ball_of(cs[i], c, r);
            order.emplace_back(r, cs[i]);
          }
        }
        if (k > 0 && empty_sphere(v, k))
          return true;
        std::sort(order.begin(), order.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        for (const auto& o : order) {
          search(o.second);
          if (status[static_cast<std::size_t>(o.second->info())] == 1)
            return true;
        }
        for (std::size_t i = 0; i < m; ++i)
          needed[static_cast<std::size_t>(cs[i]->info())] = 1;
        return false;
      };
      // The slab's own short edges (smallest end in the slab) with the finite cells around
      // each: f(a, b, cells, count).
      std::vector<Delaunay::Edge> incident;
      std::vector<Delaunay::Cell_handle> around;
      auto for_own_edges = [&](auto&& f) {
        for (auto vh = dt.finite_vertices_begin(); vh != dt.finite_vertices_end(); ++vh) {
          const int a = vh->info();
          if (slab[static_cast<std::size_t>(a)] != k32)
            continue;
          incident.clear();
          dt.finite_incident_edges(vh, std::back_inserter(incident));
          for (const auto& e : incident) {
            const int u = e.first->vertex(e.second)->info(), w = e.first->vertex(e.third)->info();
            const int b = u == a ? w : u;
            if (b < a || !short_edge(a, b))
              continue;
            around.clear();
            auto cc = dt.incident_cells(e);
            const auto first = cc;
            do {
              if (!dt.is_infinite(cc))
                around.push_back(cc);
            } while (++cc != first);
            f(a, b, around.data(), around.size());
          }
        }
      };
      // The slab's own tetrahedra of K_d, tet(cell, vertex ids), and own triangles of K_d,
      // each once (from its cell of smaller index, or its only finite one),
      // tri(its finite cells, count, vertex ids); the cells must be numbered (info).
      auto for_own_cells = [&](auto&& tet, auto&& tri) {
        for (auto it = dt.finite_cells_begin(); it != dt.finite_cells_end(); ++it) {
          int t[4];
          bool sh[4][4];
          cell_ids(it, t, sh);
          const int ci = it->info();
          const int tmin = std::min(std::min(t[0], t[1]), std::min(t[2], t[3]));
          if (sh[0][1] && sh[0][2] && sh[0][3] && sh[1][2] && sh[1][3] && sh[2][3] &&
              slab[static_cast<std::size_t>(tmin)] == k32)
            tet(Delaunay::Cell_handle(it), t);
          for (int j = 0; j < 4; ++j) {
            const auto nbh = it->neighbor(j);
            const int nj = nbh->info();
            if (nj >= 0 && nj < ci)
              continue;
            int f[3];
            facetOf(j, f);
            if (!(sh[f[0]][f[1]] && sh[f[0]][f[2]] && sh[f[1]][f[2]]))
              continue;
            const int v[3] = {t[f[0]], t[f[1]], t[f[2]]};
            if (slab[static_cast<std::size_t>(std::min(std::min(v[0], v[1]), v[2]))] != k32)
              continue;
            const Delaunay::Cell_handle cs[2] = {it, nbh};
            tri(cs, nj >= 0 ? std::size_t(2) : std::size_t(1), v);
          }
        }
      };
      for (;;) {
        ++me.st.rounds;
        int cells = 0;
        for (auto it = dt.all_cells_begin(); it != dt.all_cells_end(); ++it)
          it->info() = -1;
        for (auto it = dt.finite_cells_begin(); it != dt.finite_cells_end(); ++it)
          it->info() = cells++;
        status.assign(static_cast<std::size_t>(cells), 0);
        needed.assign(static_cast<std::size_t>(cells), 0);
        conflicts.clear();
        // 1. The tetrahedra around the slab's own short edges whose balls lie inside the
        //    slab's range (empty: the triangulation holds every point there).
        for (auto it = dt.finite_cells_begin(); it != dt.finite_cells_end(); ++it) {
          int t[4];
          for (int j = 0; j < 4; ++j)
            t[j] = it->vertex(j)->info();
          bool relevant = false;
          for (int x = 0; x < 4 && !relevant; ++x)
            for (int y = x + 1; y < 4 && !relevant; ++y)
              relevant = owned(t[x], t[y]) && short_edge(t[x], t[y]);
          if (!relevant)
            continue;
          ++me.relevant;
          double c[3], r;
          const double eps = ball_of(it, c, r);
          status[static_cast<std::size_t>(it->info())] =
              std::isfinite(r) && c[axis] - r - eps > lo && c[axis] + r + eps < hi ? 1 : 3;
        }
        // 2. The slab's simplices of K_d without such a tetrahedron around them.
        bool all_certified = true;
        for_own_cells(
            [&](Delaunay::Cell_handle ch, const int*) {
              if (!settle(&ch, 1))
                all_certified = false;
            },
            [&](const Delaunay::Cell_handle* cs, std::size_t m, const int* v) {
              if (!settle(cs, m, v, 3))
                all_certified = false;
            });
        // The own edges, with every finite cell around each.
        for_own_edges([&](int a, int b, const Delaunay::Cell_handle* cs, std::size_t m) {
          const int v[2] = {a, b};
          if (!settle(cs, m, v, 2))
            all_certified = false;
        });
        if (all_certified)
          break;
        to_add.clear();
        for (const auto& cf : conflicts)
          if (needed[static_cast<std::size_t>(cf.first)] && added[static_cast<std::size_t>(cf.second)] != static_cast<int>(k)) {
            added[static_cast<std::size_t>(cf.second)] = static_cast<int>(k);
            to_add.push_back(cf.second);
          }
        if (to_add.empty()) {
          // Every such simplex's cells have points in their balls that the slab lacks,
          // so some are new. Cannot happen; refuse rather than loop.
          failed = true;
          return;
        }
        std::vector<std::pair<Point, int>> pts;
        pts.reserve(to_add.size());
        for (int q : to_add)
          pts.emplace_back(Point(pos[static_cast<std::size_t>(q)][0], pos[static_cast<std::size_t>(q)][1],
                                 pos[static_cast<std::size_t>(q)][2]),
                           q);
        dt.insert(pts.begin(), pts.end());
        me.st.inserted += to_add.size();
      }
      me.st.largest_block = std::max<std::size_t>(me.st.largest_block, dt.number_of_vertices());
      mine.edges.clear();
      mine.triangles.clear();
      mine.tetrahedra.clear();
      mine.num_tetrahedra = 0;
      // 3. The slab's simplices, all certified now.
      for_own_edges([&](int a, int b, const Delaunay::Cell_handle*, std::size_t) {
        mine.edges.push_back({a, b, dist(pos[static_cast<std::size_t>(a)], pos[static_cast<std::size_t>(b)])});
      });
      for_own_cells(
          [&](Delaunay::Cell_handle, const int* t) {
            ++mine.num_tetrahedra;
            if (keep_tetrahedra) {
              std::array<int, 4> q{t[0], t[1], t[2], t[3]};
              std::sort(q.begin(), q.end());
              mine.tetrahedra.push_back(q);
            }
          },
          [&](const Delaunay::Cell_handle*, std::size_t, const int* v) {
            mine.triangles.push_back({v[0], v[1], v[2]});
          });
      // Into the whole: the arrays grow to their projected size at once (the slabs hold
      // equal counts), not by doubling, which would leave up to half of them unused at the
      // peak. (The order does not matter: the caller sorts them.)
      std::lock_guard<std::mutex> lock(out_mutex);
      owners_done += owners_in[k];
      auto append = [&](auto& v, const auto& part) {
        const double projected = static_cast<double>(v.size() + part.size()) * static_cast<double>(n) /
                                 static_cast<double>(std::max<std::size_t>(1, owners_done));
        if (owners_done < n && projected * 1.02 > static_cast<double>(v.capacity()))
          v.reserve(static_cast<std::size_t>(projected * 1.04) + 16);
        v.insert(v.end(), part.begin(), part.end());
      };
      append(out.edges, mine.edges);
      append(out.triangles, mine.triangles);
      append(out.tetrahedra, mine.tetrahedra);
      out.num_tetrahedra += mine.num_tetrahedra;
    }
  });
  if (failed) {
    out.edges.clear();
    out.triangles.clear();
    out.tetrahedra.clear();
    out.num_tetrahedra = 0;
    return false;
  }
  out.dimension = 3;
  BlockStats total;
  std::size_t relevant = 0, queries = 0, tested = 0, exact = 0, spheres = 0, spheres_empty = 0;
  for (const Worker& w : work) {
    total.blocks += w.st.blocks;
    total.largest_block = std::max(total.largest_block, w.st.largest_block);
    total.points_total += w.st.points_total;
    total.inserted += w.st.inserted;
    total.rounds += w.st.rounds;
    relevant += w.relevant;
    queries += w.queries;
    tested += w.tested;
    exact += w.exact;
    spheres += w.spheres;
    spheres_empty += w.spheres_empty;
  }
  total.workers = workers;
  if (stats)
    *stats = total;
  if (std::getenv("PCL_LOOPS_DEBUG"))
    std::fprintf(stderr, "  blocks: %zu on %zu workers, rounds %zu, cells around own edges %zu, ball searches %zu (%zu points tested, %zu exactly), empty spheres %zu of %zu\n",
                 nb, workers, total.rounds, relevant, queries, tested, exact, spheres_empty, spheres);
  return true;
}

} // namespace detail
} // namespace pcl_loops
