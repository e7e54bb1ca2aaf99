/*
 * pcl_loops — K_d from CGAL's 3D Delaunay triangulation.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl_loops/loop_complex.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include "delaunay_blocks.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <sstream>
#include <utility>

namespace pcl_loops {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

inline double
distance(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/** Sorts edges into filtration order and builds the CSR adjacency. */
void
finalizeEdges(LoopComplex& c)
{
  std::sort(c.edges.begin(), c.edges.end(), [](const auto& a, const auto& b) {
    if (a.length != b.length)
      return a.length < b.length;
    if (a.u != b.u)
      return a.u < b.u;
    return a.v < b.v;
  });
  const std::size_t n = c.positions.size();
  c.adjacency_offsets.assign(n + 1, 0);
  for (const auto& e : c.edges) {
    ++c.adjacency_offsets[static_cast<std::size_t>(e.u) + 1];
    ++c.adjacency_offsets[static_cast<std::size_t>(e.v) + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
    c.adjacency_offsets[i + 1] += c.adjacency_offsets[i];
  c.adjacency_edges.assign(c.edges.size() * 2, -1);
  std::vector<int> fill(c.adjacency_offsets.begin(), c.adjacency_offsets.end() - 1);
  for (std::size_t e = 0; e < c.edges.size(); ++e) {
    c.adjacency_edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(c.edges[e].u)]++)] =
        static_cast<int>(e);
    c.adjacency_edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(c.edges[e].v)]++)] =
        static_cast<int>(e);
  }
  for (std::size_t v = 0; v < n; ++v) {
    auto b = c.adjacency_edges.begin() + c.adjacency_offsets[v];
    auto en = c.adjacency_edges.begin() + c.adjacency_offsets[v + 1];
    const int vi = static_cast<int>(v);
    std::sort(b, en, [&](int a, int bb) { return c.otherEnd(a, vi) < c.otherEnd(bb, vi); });
  }
}

/** The final edge, adjacency and triangle arrays of a complex (K_d, or makeComplex()'s)
 *  from its edges (any order, lengths set) and its triangles as vertex triples (in range,
 *  three distinct vertices; those with a side not among the edges are dropped). The same
 *  arrays as finalizeEdges() and an edge lookup per triangle side, without their random
 *  reads: the triangles' sides are looked up in the edges sorted by (u, v), where a
 *  vertex's edges to larger ends are contiguous, and the ids then renumbered by length;
 *  the adjacency is filled in the (u, v) order, in which every vertex receives its
 *  neighbours in increasing order (the smaller ones as the v of earlier edges first),
 *  so needs no sorting. (At 300k points on the bench's torus at 8 x spacing: 1.3 s for
 *  finalizeEdges() and the lookups before.) */
void
finalizeFromTriples(LoopComplex& c)
{
  using Edge = LoopComplex::Edge;
  const std::size_t n = c.positions.size();
  auto& edges = c.edges;
  for (auto& e : edges)
    if (e.u > e.v)
      std::swap(e.u, e.v);
  auto lex = [](const Edge& a, const Edge& b) { return a.u != b.u ? a.u < b.u : a.v < b.v; };
  if (!std::is_sorted(edges.begin(), edges.end(), lex))
    std::sort(edges.begin(), edges.end(), lex);
  const std::size_t m = edges.size();
  std::vector<int> first(n + 1, 0);
  for (const auto& e : edges)
    ++first[static_cast<std::size_t>(e.u) + 1];
  for (std::size_t v = 0; v < n; ++v)
    first[v + 1] += first[v];
  auto find = [&](int a, int b) { // a < b
    const auto lo = edges.begin() + first[static_cast<std::size_t>(a)];
    const auto hi = edges.begin() + first[static_cast<std::size_t>(a) + 1];
    const auto it = std::lower_bound(lo, hi, b, [](const Edge& e, int x) { return e.v < x; });
    return it != hi && it->v == b ? static_cast<int>(it - edges.begin()) : -1;
  };
  std::size_t kept = 0;
  for (std::size_t i = 0; i < c.triangles.size(); ++i) {
    auto t = c.triangles[i];
    std::sort(t.begin(), t.end());
    const int e0 = find(t[0], t[1]), e1 = find(t[1], t[2]), e2 = find(t[0], t[2]);
    if (e0 < 0 || e1 < 0 || e2 < 0)
      continue; // cannot happen (the edges were taken with the same test)
    c.triangles[kept++] = {e0, e1, e2};
  }
  c.triangles.resize(kept);
  std::vector<int>().swap(first);
  // Final ids: by length, ties in the (u, v) order (that of finalizeEdges()).
  std::vector<int> rank(m);
  {
    std::vector<std::pair<double, int>> key(m);
    for (std::size_t i = 0; i < m; ++i)
      key[i] = {edges[i].length, static_cast<int>(i)};
    std::sort(key.begin(), key.end());
    for (std::size_t j = 0; j < m; ++j)
      rank[static_cast<std::size_t>(key[j].second)] = static_cast<int>(j);
  }
  for (auto& t : c.triangles)
    for (int& e : t)
      e = rank[static_cast<std::size_t>(e)];
  c.adjacency_offsets.assign(n + 1, 0);
  for (const auto& e : edges) {
    ++c.adjacency_offsets[static_cast<std::size_t>(e.u) + 1];
    ++c.adjacency_offsets[static_cast<std::size_t>(e.v) + 1];
  }
  for (std::size_t v = 0; v < n; ++v)
    c.adjacency_offsets[v + 1] += c.adjacency_offsets[v];
  c.adjacency_edges.assign(m * 2, -1);
  {
    std::vector<int> fill(c.adjacency_offsets.begin(), c.adjacency_offsets.end() - 1);
    for (std::size_t i = 0; i < m; ++i) {
      const int id = rank[i];
      c.adjacency_edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(edges[i].u)]++)] = id;
      c.adjacency_edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(edges[i].v)]++)] = id;
    }
  }
  // The edges into their final places, in place (rank consumed: rank[i] is where the
  // edge now at i goes).
  for (std::size_t i = 0; i < m; ++i)
    while (rank[i] != static_cast<int>(i)) {
      const std::size_t j = static_cast<std::size_t>(rank[i]);
      std::swap(edges[i], edges[j]);
      std::swap(rank[i], rank[j]);
    }
}

/** Sorts \a items by key(item) in [0, buckets), then within a key by \a less: a counting
 *  sort into buckets (each holding one or a few), each bucket sorted on its own (for the
 *  2.8 M triangles of the 300k torus at 8 x, std::sort of all took 0.3 s). Into a second
 *  array and back: the second, allocated last, is the one freed (sorting in place, each
 *  item's move waits for the one before: 6-10 x slower; keeping the second array instead
 *  left the first's place free below it, and the loop stage's peak 42 B per point higher
 *  on the 50k torus at 8 x in slabs). */
template <class Item, class Key, class Less>
void
bucketSort(std::vector<Item>& items, std::size_t buckets, Key key, Less less)
{
  std::vector<int> start(buckets + 2, 0);
  for (const auto& x : items)
    ++start[static_cast<std::size_t>(key(x)) + 2];
  for (std::size_t k = 0; k + 2 < start.size(); ++k)
    start[k + 2] += start[k + 1];
  // start[k + 1] is now where bucket k begins; it moves to its end as it fills, and
  // start[k] then (the end of bucket k - 1) is where bucket k begins.
  {
    std::vector<Item> sorted(items.size());
    for (const auto& x : items)
      sorted[static_cast<std::size_t>(start[static_cast<std::size_t>(key(x)) + 1]++)] = x;
    std::copy(sorted.begin(), sorted.end(), items.begin());
  }
  for (std::size_t k = 0; k < buckets; ++k)
    if (start[k + 1] - start[k] > 1)
      std::sort(items.begin() + start[k], items.begin() + start[k + 1], less);
}

void
sortTriangles(LoopComplex& c)
{
  // Each triple ascending, then the triangles by (t[2], t[1], t[0]): by their longest
  // edge t[2] first.
  auto& tri = c.triangles;
  for (auto& t : tri)
    std::sort(t.begin(), t.end());
  bucketSort(tri, c.edges.size(), [](const std::array<int, 3>& t) { return t[2]; },
             [](const std::array<int, 3>& x, const std::array<int, 3>& y) {
               return x[1] != y[1] ? x[1] < y[1] : x[0] < y[0];
             });
  tri.erase(std::unique(tri.begin(), tri.end()), tri.end());
}

/** Tetrahedra (each ascending) in lexicographic order, by their first vertex first. */
void
sortTetrahedra(std::vector<std::array<int, 4>>& tets, std::size_t n)
{
  bucketSort(tets, n, [](const std::array<int, 4>& t) { return t[0]; },
             [](const std::array<int, 4>& x, const std::array<int, 4>& y) { return x < y; });
}

bool
fail(std::string* error, const std::string& msg, LoopComplex& out)
{
  out.clear();
  if (error)
    *error = msg;
  return false;
}

} // namespace

int
LoopComplex::findEdge(int u, int v) const
{
  if (u < 0 || v < 0 || static_cast<std::size_t>(u) >= positions.size() ||
      static_cast<std::size_t>(v) >= positions.size() || u == v)
    return -1;
  const auto b = adjacency_edges.begin() + adjacency_offsets[static_cast<std::size_t>(u)];
  const auto e = adjacency_edges.begin() + adjacency_offsets[static_cast<std::size_t>(u) + 1];
  auto it = std::lower_bound(b, e, v, [&](int edge, int target) {
    return otherEnd(edge, u) < target;
  });
  if (it != e && otherEnd(*it, u) == v)
    return *it;
  return -1;
}

std::size_t
LoopComplex::memoryBytes() const
{
  return vertex_to_point.capacity() * sizeof(int) +
         positions.capacity() * sizeof(positions[0]) +
         point_to_vertex.capacity() * sizeof(int) + edges.capacity() * sizeof(Edge) +
         triangles.capacity() * sizeof(triangles[0]) +
         tetrahedra.capacity() * sizeof(tetrahedra[0]) +
         adjacency_offsets.capacity() * sizeof(int) +
         adjacency_edges.capacity() * sizeof(int);
}

void
LoopComplex::clear()
{
  *this = LoopComplex();
}

namespace {

/** Shared by buildDelaunayComplex (d finite) and buildFullDelaunayComplex (d = +Inf). */
bool
buildComplex(const double* xyz,
             std::size_t num_points,
             const std::vector<int>* indices,
             double d,
             bool allow_infinite_d,
             LoopComplex& out,
             std::string* error,
             bool keep_tetrahedra,
             DelaunayStats* stats,
             std::size_t block_points,
             unsigned block_threads)
{
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const auto t0 = Clock::now();
  if (stats)
    *stats = DelaunayStats();
  out.clear();
  const bool d_ok = std::isfinite(d) ? d > 0.0 : (allow_infinite_d && d > 0.0);
  if (!d_ok) {
    std::ostringstream s;
    s << "maximal edge length d must be finite and > 0 (got " << d << ")";
    return fail(error, s.str(), out);
  }
  if (num_points > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return fail(error, "too many points for 32-bit indices", out);
  if (num_points > 0 && xyz == nullptr)
    return fail(error, "null coordinate array", out);

  // Candidate ids: the given indices (checked) or all points.
  std::vector<int> ids;
  if (indices) {
    ids.reserve(indices->size());
    for (int i : *indices) {
      if (i < 0 || static_cast<std::size_t>(i) >= num_points) {
        std::ostringstream s;
        s << "index " << i << " out of range [0, " << num_points << ")";
        return fail(error, s.str(), out);
      }
      ids.push_back(i);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  }
  else {
    ids.resize(num_points);
    std::iota(ids.begin(), ids.end(), 0);
  }

  out.max_edge_length = d;
  out.point_to_vertex.assign(num_points, -1);
  std::vector<int> valid;
  valid.reserve(ids.size());
  for (int i : ids) {
    const double* p = xyz + 3 * static_cast<std::size_t>(i);
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))
      valid.push_back(i);
    else
      ++out.num_invalid;
  }
  // Exact duplicates: sort by coordinates (then id), the smallest id represents.
  std::vector<int> order = valid;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double* pa = xyz + 3 * static_cast<std::size_t>(a);
    const double* pb = xyz + 3 * static_cast<std::size_t>(b);
    for (int k = 0; k < 3; ++k)
      if (pa[k] != pb[k])
        return pa[k] < pb[k];
    return a < b;
  });
  std::vector<int> representative(num_points, -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int i = order[k];
    if (k > 0) {
      const double* pa = xyz + 3 * static_cast<std::size_t>(order[k - 1]);
      const double* pb = xyz + 3 * static_cast<std::size_t>(i);
      if (pa[0] == pb[0] && pa[1] == pb[1] && pa[2] == pb[2]) {
        representative[static_cast<std::size_t>(i)] =
            representative[static_cast<std::size_t>(order[k - 1])];
        ++out.num_duplicates;
        continue;
      }
    }
    representative[static_cast<std::size_t>(i)] = i;
  }
  // Vertices numbered by representative input index (at most one per valid point).
  out.vertex_to_point.reserve(valid.size() - static_cast<std::size_t>(out.num_duplicates));
  out.positions.reserve(valid.size() - static_cast<std::size_t>(out.num_duplicates));
  for (int i : valid) {
    if (representative[static_cast<std::size_t>(i)] == i) {
      out.point_to_vertex[static_cast<std::size_t>(i)] =
          static_cast<int>(out.vertex_to_point.size());
      out.vertex_to_point.push_back(i);
      const double* p = xyz + 3 * static_cast<std::size_t>(i);
      out.positions.push_back({p[0], p[1], p[2]});
    }
  }
  for (int i : valid)
    out.point_to_vertex[static_cast<std::size_t>(i)] =
        out.point_to_vertex[static_cast<std::size_t>(representative[static_cast<std::size_t>(i)])];
  representative.clear();
  representative.shrink_to_fit();

  const std::size_t n = out.positions.size();
  if (n == 0) {
    out.dimension = -1;
    out.adjacency_offsets.assign(1, 0);
    return true;
  }

  Clock::time_point t2;
  // PCL_LOOPS_DEBUG: the extraction's steps, in ms since the triangulation (t2).
  const bool debug = std::getenv("PCL_LOOPS_DEBUG") != nullptr;
  auto mark = [&](const char* what) {
    if (debug)
      std::fprintf(stderr, "  extraction: %s at %.1f ms\n", what, ms(t2, Clock::now()));
  };
  bool blocked = false;
  if (block_points > 0 && std::isfinite(d) && n > block_points) {
    const auto t1 = Clock::now();
    detail::BlockStats bs;
    blocked = detail::buildBlockedSimplices(out.positions, d, block_points, block_threads,
                                            keep_tetrahedra, out, &bs);
    if (blocked) {
      // The arrays were grown to projected sizes (a few per cent over): exact now, while
      // no triangulation holds memory (each copy is transient).
      out.tetrahedra.shrink_to_fit();
      out.triangles.shrink_to_fit();
      out.edges.shrink_to_fit();
    }
    t2 = Clock::now();
    if (stats) {
      stats->preprocess_ms = ms(t0, t1);
      stats->triangulation_ms = ms(t1, t2);
      stats->blocks = blocked ? bs.blocks : 0;
      stats->largest_block = blocked ? bs.largest_block : 0;
      stats->block_points_total = blocked ? bs.points_total : 0;
      stats->block_inserted = blocked ? bs.inserted : 0;
      stats->block_workers = blocked ? bs.workers : 0;
    }
  }
  if (!blocked) {
    Delaunay dt;
    std::vector<std::pair<Delaunay::Point, int>> pts;
    pts.reserve(n);
    for (std::size_t v = 0; v < n; ++v)
      pts.emplace_back(Delaunay::Point(out.positions[v][0], out.positions[v][1],
                                       out.positions[v][2]),
                       static_cast<int>(v));
    const auto t1 = Clock::now();
    dt.insert(pts.begin(), pts.end());
    t2 = Clock::now();
    if (stats) {
      stats->preprocess_ms = ms(t0, t1);
      stats->triangulation_ms = ms(t1, t2);
    }
    pts.clear();
    pts.shrink_to_fit();
    out.dimension = dt.dimension();

    if (dt.dimension() == 3) {
      // Three passes over all cells (finite and infinite, in the container's order).
      // The first measures each finite cell's six edges once and keeps a byte per cell:
      // bits 0-5 its edges shorter than d (pair bit of (x, y) below), bit 6 on an
      // infinite cell whose finite facet is a K_d triangle that it lists. It counts the
      // edge ends per smaller vertex, the K_d triangles and the tetrahedra, so that every
      // array is allocated once at its exact size while the triangulation holds its
      // memory. The second lists the edge ends, the third (once the edges are built and
      // the ends gone) the triangles and tetrahedra, both from the bytes alone, skipping
      // the cells without (before: five passes over the finite cells, each measuring
      // edges again: 1.4-1.6 x the time). Each facet is listed by the one of its two
      // cells with the smaller address, an infinite one for a hull facet when it is that.
      // Every finite edge lies in a finite cell; a facet is a K_d triangle when its three
      // edges are shorter than d (every facet edge is a Delaunay edge, and K_d holds
      // exactly those, measured by the same distance); a tetrahedron when its six are.
      static constexpr int kPairX[6] = {0, 0, 0, 1, 1, 2};
      static constexpr int kPairY[6] = {1, 2, 3, 2, 3, 3};
      // Facet j (opposite vertex j): the pairs without j.
      static constexpr std::uint8_t kFacetPairs[4] = {0x38, 0x26, 0x15, 0x0B};
      std::vector<std::uint8_t> cell_bits;
      cell_bits.reserve(dt.tds().number_of_cells());
      std::vector<int> count(n + 1, 0);
      std::size_t tets = 0, kd_triangles = 0;
      const auto inf_v = dt.infinite_vertex();
      // (The coordinates are read from the cell's vertices, which lie in the order of
      // insertion, spatially sorted, not from positions, in input order: the same
      // doubles, so the same distances, with fewer cache misses.)
      for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
        int t[4];
        std::array<double, 3> q[4];
        int inf = -1;
        for (int j = 0; j < 4; ++j) {
          const auto vh = c->vertex(j);
          if (vh == inf_v)
            inf = j;
          else {
            t[j] = vh->info();
            const auto& pt = vh->point();
            q[j] = {pt.x(), pt.y(), pt.z()};
          }
        }
        std::uint8_t bits = 0;
        if (inf < 0) {
          for (int p = 0; p < 6; ++p) {
            const int a = t[kPairX[p]], b = t[kPairY[p]];
            if (distance(q[kPairX[p]], q[kPairY[p]]) < d) {
              bits |= static_cast<std::uint8_t>(1u << p);
              ++count[static_cast<std::size_t>(std::min(a, b)) + 1];
            }
          }
          tets += bits == 0x3F;
          for (int j = 0; j < 4; ++j)
            kd_triangles += (bits & kFacetPairs[j]) == kFacetPairs[j] && &*c < &*c->neighbor(j);
        }
        else if (&*c < &*c->neighbor(inf)) {
          bool all = true;
          for (int p = 0; p < 6 && all; ++p) {
            if ((kFacetPairs[inf] >> p & 1) == 0)
              continue;
            all = distance(q[kPairX[p]], q[kPairY[p]]) < d;
          }
          if (all) {
            bits = 0x40;
            ++kd_triangles;
          }
        }
        cell_bits.push_back(bits);
      }
      mark("cells measured");
      for (std::size_t v = 0; v < n; ++v)
        count[v + 1] += count[v];
      std::vector<int> nb(static_cast<std::size_t>(count[n]));
      std::vector<int> fill(count.begin(), count.end() - 1);
      std::size_t k = 0;
      for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c, ++k) {
        const std::uint8_t bits = cell_bits[k];
        if (bits == 0 || bits == 0x40)
          continue;
        int t[4];
        for (int j = 0; j < 4; ++j)
          t[j] = c->vertex(j)->info();
        for (int p = 0; p < 6; ++p)
          if (bits >> p & 1) {
            const int a = t[kPairX[p]], b = t[kPairY[p]];
            nb[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] = std::max(a, b);
          }
      }
      mark("edge ends listed");
      // Deduplicated per vertex in place (the unique ends moved to the front of nb), so
      // that the edge array is allocated once at its exact size: no growth or shrinking
      // copies while the triangulation still holds its memory.
      // (A vertex's ends repeat once per cell around the edge, about five times: the
      // repeats are dropped by a stamp per end vertex before the few unique ones are
      // sorted.)
      std::size_t unique_pairs = 0;
      {
        std::vector<int> stamp = std::move(fill); // (n entries, no longer needed as such)
        std::fill(stamp.begin(), stamp.end(), -1);
        for (std::size_t v = 0; v < n; ++v) {
          const auto out0 = nb.begin() + static_cast<std::ptrdiff_t>(unique_pairs);
          auto out1 = out0;
          for (int i = count[v]; i < count[v + 1]; ++i) {
            const int w = nb[static_cast<std::size_t>(i)];
            if (stamp[static_cast<std::size_t>(w)] != static_cast<int>(v)) {
              stamp[static_cast<std::size_t>(w)] = static_cast<int>(v);
              *out1++ = w;
            }
          }
          std::sort(out0, out1);
          count[v] = static_cast<int>(unique_pairs); // start of v's unique ends
          unique_pairs += static_cast<std::size_t>(out1 - out0);
        }
      }
      count[n] = static_cast<int>(unique_pairs);
      out.edges.reserve(unique_pairs);
      for (std::size_t v = 0; v < n; ++v)
        for (int i = count[v]; i < count[v + 1]; ++i) {
          const int w = nb[static_cast<std::size_t>(i)];
          out.edges.push_back({static_cast<int>(v), w,
                               distance(out.positions[v], out.positions[static_cast<std::size_t>(w)])});
        }
      std::vector<int>().swap(nb);
      std::vector<int>().swap(count);
      mark("edges built");
      // Triangles (as vertex triples) and tetrahedra once the edge ends are gone, so
      // that the peak holds the edges with them, not the ends too.
      out.triangles.reserve(kd_triangles);
      if (keep_tetrahedra)
        out.tetrahedra.reserve(tets);
      k = 0;
      for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c, ++k) {
        const std::uint8_t bits = cell_bits[k];
        if (bits == 0x40) {
          int vtx[3], q = 0;
          for (int j = 0; j < 4; ++j)
            if (c->vertex(j) != inf_v)
              vtx[q++] = c->vertex(j)->info();
          out.triangles.push_back({vtx[0], vtx[1], vtx[2]});
          continue;
        }
        bool any = false;
        for (int j = 0; j < 4 && !any; ++j)
          any = (bits & kFacetPairs[j]) == kFacetPairs[j];
        if (!any)
          continue;
        int t[4];
        for (int j = 0; j < 4; ++j)
          t[j] = c->vertex(j)->info();
        for (int j = 0; j < 4; ++j)
          if ((bits & kFacetPairs[j]) == kFacetPairs[j] && &*c < &*c->neighbor(j)) {
            int vtx[3], q = 0;
            for (int i = 0; i < 4; ++i)
              if (i != j)
                vtx[q++] = t[i];
            out.triangles.push_back({vtx[0], vtx[1], vtx[2]});
          }
        if (bits == 0x3F && keep_tetrahedra) {
          std::array<int, 4> s4 = {t[0], t[1], t[2], t[3]};
          std::sort(s4.begin(), s4.end());
          out.tetrahedra.push_back(s4);
        }
      }
      std::vector<std::uint8_t>().swap(cell_bits);
      out.num_tetrahedra = tets;
      mark("triangles and tetrahedra listed");
    }
    else if (dt.dimension() >= 1) {
      for (auto it = dt.finite_edges_begin(); it != dt.finite_edges_end(); ++it) {
        int a = it->first->vertex(it->second)->info();
        int b = it->first->vertex(it->third)->info();
        if (a > b)
          std::swap(a, b);
        const double len = distance(out.positions[static_cast<std::size_t>(a)],
                                    out.positions[static_cast<std::size_t>(b)]);
        if (len < d)
          out.edges.push_back({a, b, len});
      }
    }
    out.edges.shrink_to_fit();

    if (dt.dimension() == 2) {
      // A facet is a K_d triangle when its three edges are shorter than d (every facet
      // edge is a Delaunay edge, and K_d holds exactly those shorter than d, measured by
      // the same distance). Counted first, so that the triangle array is allocated once
      // at its exact size. Kept as vertex triples while the triangulation holds its
      // memory; the edge ids are looked up once it is gone (below), so that the
      // adjacency (CSR) is built after it and the stage's peak holds only one of them.
      auto facet_vertices = [&](const auto& f, int* vtx) {
        int k = 0;
        for (int j = 0; j < 4 && k < 3; ++j)
          if (j != f.second)
            vtx[k++] = f.first->vertex(j)->info();
      };
      auto short_facet = [&](const int* vtx) {
        auto len = [&](int a, int b) {
          return distance(out.positions[static_cast<std::size_t>(std::min(a, b))],
                          out.positions[static_cast<std::size_t>(std::max(a, b))]);
        };
        return len(vtx[0], vtx[1]) < d && len(vtx[1], vtx[2]) < d && len(vtx[0], vtx[2]) < d;
      };
      std::size_t kd_triangles = 0;
      for (auto it = dt.finite_facets_begin(); it != dt.finite_facets_end(); ++it) {
        int vtx[3];
        facet_vertices(*it, vtx);
        kd_triangles += short_facet(vtx);
      }
      out.triangles.reserve(kd_triangles);
      for (auto it = dt.finite_facets_begin(); it != dt.finite_facets_end(); ++it) {
        int vtx[3];
        facet_vertices(*it, vtx);
        if (short_facet(vtx))
          out.triangles.push_back({vtx[0], vtx[1], vtx[2]});
      }
    }
  } // the triangulation's memory is released here
  mark("triangulation freed");
  finalizeFromTriples(out);
  mark("edges sorted, adjacency, triangle edges");
  sortTriangles(out);
  mark("triangles sorted");
  sortTetrahedra(out.tetrahedra, n);
  mark("tetrahedra sorted");
  if (stats)
    stats->extraction_ms = ms(t2, Clock::now());
  return true;
}

} // namespace

bool
buildDelaunayComplex(const double* xyz,
                     std::size_t num_points,
                     const std::vector<int>* indices,
                     double d,
                     LoopComplex& out,
                     std::string* error,
                     bool keep_tetrahedra,
                     DelaunayStats* stats,
                     std::size_t block_points,
                     unsigned block_threads)
{
  return buildComplex(xyz, num_points, indices, d, false, out, error, keep_tetrahedra, stats,
                      block_points, block_threads);
}

bool
buildFullDelaunayComplex(const double* xyz,
                         std::size_t num_points,
                         const std::vector<int>* indices,
                         LoopComplex& out,
                         std::string* error,
                         DelaunayStats* stats)
{
  return buildComplex(xyz, num_points, indices, std::numeric_limits<double>::infinity(),
                      true, out, error, true, stats, 0, 1);
}

LoopComplex
makeComplex(const std::vector<std::array<double, 3>>& positions,
            const std::vector<std::array<int, 2>>& edge_list,
            const std::vector<std::array<int, 3>>& triangle_list,
            double d)
{
  LoopComplex c;
  c.max_edge_length = d;
  c.positions = positions;
  const int n = static_cast<int>(positions.size());
  c.vertex_to_point.resize(positions.size());
  std::iota(c.vertex_to_point.begin(), c.vertex_to_point.end(), 0);
  std::vector<std::pair<int, int>> pairs;
  auto add = [&](int a, int b) {
    if (a == b || a < 0 || b < 0 || a >= n || b >= n)
      return;
    pairs.emplace_back(std::min(a, b), std::max(a, b));
  };
  for (const auto& e : edge_list)
    add(e[0], e[1]);
  for (const auto& t : triangle_list) {
    add(t[0], t[1]);
    add(t[1], t[2]);
    add(t[0], t[2]);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& p : pairs) {
    const double len = distance(positions[static_cast<std::size_t>(p.first)],
                                positions[static_cast<std::size_t>(p.second)]);
    if (len < d || std::isinf(d))
      c.edges.push_back({p.first, p.second, len});
  }
  // The triangles as vertex triples (those with a vertex out of range or repeated
  // left out; those with an edge not kept are left out by the lookup), as for K_d.
  for (const auto& t : triangle_list) {
    bool ok = t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
    for (int v : t)
      ok = ok && v >= 0 && v < n;
    if (ok)
      c.triangles.push_back(t);
  }
  finalizeFromTriples(c);
  sortTriangles(c);
  c.dimension = !c.triangles.empty() ? 2 : !c.edges.empty() ? 1 : n > 0 ? 0 : -1;
  return c;
}

LoopComplex
restrictComplex(const LoopComplex& complex, double d)
{
  LoopComplex c;
  c.max_edge_length = d;
  c.dimension = complex.dimension;
  c.vertex_to_point = complex.vertex_to_point;
  c.positions = complex.positions;
  c.point_to_vertex = complex.point_to_vertex;
  c.num_invalid = complex.num_invalid;
  c.num_duplicates = complex.num_duplicates;
  // Edges are sorted by length: K_d' is a prefix, so edge ids are kept.
  std::size_t m = 0;
  while (m < complex.edges.size() && complex.edges[m].length < d)
    ++m;
  c.edges.assign(complex.edges.begin(), complex.edges.begin() + static_cast<long>(m));
  finalizeEdges(c);
  for (const auto& t : complex.triangles)
    if (static_cast<std::size_t>(t[2]) < m)
      c.triangles.push_back(t);
  for (const auto& t : complex.tetrahedra) {
    bool all = true;
    for (int a = 0; a < 4 && all; ++a)
      for (int b = a + 1; b < 4 && all; ++b)
        all = distance(c.positions[static_cast<std::size_t>(t[a])],
                       c.positions[static_cast<std::size_t>(t[b])]) < d;
    if (all)
      c.tetrahedra.push_back(t);
  }
  c.num_tetrahedra = c.tetrahedra.size();
  return c;
}

std::vector<int>
zOrder(const LoopComplex& c, std::vector<int> vertices)
{
  if (c.positions.size() != c.numVertices() || vertices.size() < 2)
    return vertices;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 3> lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (int v : vertices)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c.positions[static_cast<std::size_t>(v)][k]);
      hi[k] = std::max(hi[k], c.positions[static_cast<std::size_t>(v)][k]);
    }
  double ext = 0;
  for (int k = 0; k < 3; ++k)
    ext = std::max(ext, hi[k] - lo[k]);
  if (!(ext > 0 && std::isfinite(ext)))
    return vertices;
  auto spread = [](std::uint64_t x) { // 21 bits -> every third bit
    x &= 0x1fffffull;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
  };
  std::vector<std::pair<std::uint64_t, int>> keyed;
  keyed.reserve(vertices.size());
  for (int v : vertices) {
    std::uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = (c.positions[static_cast<std::size_t>(v)][k] - lo[k]) / ext;
      code |= spread(static_cast<std::uint64_t>(std::min(std::max(t, 0.0), 1.0) * 2097151.0)) << k;
    }
    keyed.emplace_back(code, v);
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 0; i < keyed.size(); ++i)
    vertices[i] = keyed[i].second;
  return vertices;
}

} // namespace pcl_loops
