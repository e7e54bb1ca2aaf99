/*
 * pcl_loops — the Z2 persistence reduction shared by the annotations (topology.cpp) and
 * the filtration barcode (persistence.cpp). Internal header: not installed.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/loop_complex.h>
#include <pcl_loops/topology.h>

#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace pcl_loops {
namespace detail {

/** Union-find with path halving; the smaller id becomes the root. */
struct UnionFind
{
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int
  find(int x)
  {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  bool
  unite(int a, int b)
  {
    a = find(a);
    b = find(b);
    if (a == b)
      return false;
    if (a < b)
      std::swap(a, b);
    parent[static_cast<std::size_t>(a)] = b;
    return true;
  }
};

/** Symmetric difference of two increasing lists, into \a out (cleared first). */
void
xorSorted(const int* a, std::size_t na, const int* b, std::size_t nb, std::vector<int>& out);

/** The reduced boundary matrix of the edge-length filtration of a complex over Z2.
 *
 * Edges are processed in filtration order (edge id) with a union-find forest: the edges
 * that join two components are tree edges (H0 deaths), the others are "non-tree" edges
 * and each creates an H1 class. Triangles are reduced in filtration order with columns
 * restricted to the non-tree edges (a triangle boundary is a cycle, and the youngest edge
 * of a cycle is never a tree edge, so every pivot is a non-tree edge; two cycles that
 * agree on the non-tree edges are equal). */
struct BoundaryReduction
{
  /** Edge id -> index among the non-tree edges, -1 for tree edges. */
  std::vector<int> nt_index;
  /** Non-tree index -> edge id (increasing). */
  std::vector<int> nt_edge;
  /** Tree edges (H0 deaths) in filtration order. */
  std::vector<int> tree_edges;
  /** Reduced column with pivot q (its youngest entry): red_data[red_off[q] ..
   *  red_off[q] + red_len[q]), increasing non-tree indices; red_off[q] = -1 if none. */
  std::vector<int> red_data, red_off, red_len;
  /** Non-tree index -> the triangle that kills its class, -1 when never killed. */
  std::vector<int> killer;

  /** Runs the reduction of \a c; \a uf (of c.numVertices() elements) ends as the
   *  component forest. \a positive (optional, one flag per triangle) marks triangles
   *  known to create a 2-cycle: their columns would reduce to zero and are skipped
   *  ("clearing"; see positiveTriangles()). */
  void
  compute(const LoopComplex& c, UnionFind& uf, const std::vector<char>* positive = nullptr);

  /** The H1 bars with death > birth (essential ones with death +Inf), sorted by
   *  birth, death, birth edge. */
  void
  barcode(const LoopComplex& c, std::vector<PersistencePair>& pairs) const;
};

/** Flags the triangles of \a c that create a 2-cycle in its filtration, found without
 *  any reduction from the tetrahedra (Alexander duality in R^3, as in Delfinado and
 *  Edelsbrunner's incremental Betti numbers): sweep the filtration backwards with a
 *  union-find over the tetrahedra and the outside; removing a triangle joins its two
 *  cofaces, and it is positive exactly when they were in different components (adding
 *  it forward splits the complement, closing a void). Needs every tetrahedron of the
 *  complex in c.tetrahedra and a 3-dimensional complex; returns false (flags untouched)
 *  otherwise. On a subcomplex such as K_d, every coface it lacks counts as the outside:
 *  that partition is coarser than the true complement's, so every flagged triangle is
 *  positive (a few positive ones, e.g. one closing a void that K_d never fills, may go
 *  unflagged and are reduced as usual). */
bool
positiveTriangles(const LoopComplex& c, std::vector<char>& positive);

} // namespace detail
} // namespace pcl_loops
