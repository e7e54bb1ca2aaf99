/*
 * pcl_loops — K_d from Delaunay triangulations of slabs of the cloud (bounded memory).
 * Internal header: not installed.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/loop_complex.h>

#include <array>
#include <cstddef>
#include <vector>

namespace pcl_loops {
namespace detail {

/** What buildBlockedSimplices() did. */
struct BlockStats
{
  std::size_t blocks = 0;         ///< slabs triangulated
  std::size_t largest_block = 0;  ///< most points in one slab's triangulation
  std::size_t points_total = 0;   ///< points over all slabs' triangulations
  std::size_t inserted = 0;       ///< points added to slabs past their margins
  std::size_t rounds = 0;         ///< insertion rounds over all slabs
  std::size_t workers = 0;        ///< slabs triangulated at once
};

/** The simplices of K_d (every edge of the Delaunay triangulation of \a positions
 *  shorter than \a d, and the triangles and tetrahedra all of whose edges are), found
 *  from triangulations of slabs of at most about \a block_points points each instead of
 *  one of the whole cloud.
 *
 *  The cloud is cut along its longest axis into slabs of equal counts; a simplex belongs
 *  to the slab of its smallest vertex id. Each slab is triangulated with every point
 *  within 2 d of it (so every vertex of its simplices is there: a Delaunay simplex of
 *  the whole cloud is one of any subset holding its vertices, CGAL's symbolic
 *  perturbation being decided by the points alone). A simplex of the slab's
 *  triangulation is one of the whole cloud when it has an empty sphere through it: the
 *  circumball of a tetrahedron around it when that ball lies inside the slab's range
 *  (which holds every point there); for an edge or triangle, a sphere about its
 *  diametral one with no other point inside or on it; or a tetrahedron's circumball
 *  searched for other points (kd-trees over bands of the cloud). Every in-sphere
 *  decision is CGAL's exact predicate. Points in the balls of every tetrahedron around a
 *  simplex not shown to be Delaunay are added to the slab, and the slab is looked at
 *  again, until each of its simplices is shown to be Delaunay or is gone: the result is
 *  exactly that of one triangulation.
 *
 *  On success fills out.edges (u < v, lengths), out.triangles (as vertex triples,
 *  unsorted), out.tetrahedra (sorted vertex quadruples, when \a keep_tetrahedra),
 *  out.num_tetrahedra and out.dimension = 3. Returns false, leaving those empty, when
 *  the cloud gives fewer than two slabs or a slab is not full-dimensional (the caller
 *  then triangulates the whole cloud). Up to \a threads slabs (0: one per hardware
 *  thread) are triangulated at once, each with its own triangulation. */
bool
buildBlockedSimplices(const std::vector<std::array<double, 3>>& positions,
                      double d,
                      std::size_t block_points,
                      unsigned threads,
                      bool keep_tetrahedra,
                      LoopComplex& out,
                      BlockStats* stats);

} // namespace detail
} // namespace pcl_loops
