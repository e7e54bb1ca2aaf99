/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/pcl_loops_exports.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace pcl_loops {

/** \brief The refined Delaunay complex K_d of a point set: plain data, no PCL types.
 *
 * Vertices are the distinct valid input points (NaN/Inf points skipped, exact
 * duplicates merged into one vertex). K_d keeps the finite Delaunay edges strictly
 * shorter than d, and the triangles and tetrahedra all of whose edges are in K_d.
 * The filtration value of a simplex is its longest edge, so the edge order below
 * (by length) is a filtration order of the whole complex.
 *
 * Units: the same as the input coordinates (metres for the apps).
 */
struct PCL_LOOPS_EXPORTS LoopComplex
{
  /** \brief An edge between complex vertices u < v, of Euclidean length \a length. */
  struct Edge
  {
    int u;
    int v;
    double length;
  };

  /** \brief Maximal edge length d the complex was refined with (edges are < d). */
  double max_edge_length = 0.0;
  /** \brief Affine dimension of the Delaunay triangulation of the valid points:
   *  -1 empty, 0 a single point, 1 collinear, 2 coplanar, 3 general. */
  int dimension = -1;

  /** \brief Complex vertex -> input point index (the first of merged duplicates). */
  std::vector<int> vertex_to_point;
  /** \brief Vertex positions (x, y, z), in input units, as doubles. */
  std::vector<std::array<double, 3>> positions;
  /** \brief Input point index -> complex vertex, or -1 when the point was not used
   *  (invalid coordinates, or not in the given indices). Empty for complexes that
   *  were not built from a point set. */
  std::vector<int> point_to_vertex;
  /** \brief Number of input points skipped because a coordinate was NaN or Inf. */
  std::size_t num_invalid = 0;
  /** \brief Number of input points merged into an existing vertex (exact duplicates). */
  std::size_t num_duplicates = 0;

  /** \brief Edges sorted by (length, u, v): the index of an edge is its position in
   *  the filtration. */
  std::vector<Edge> edges;
  /** \brief Triangles as three edge ids in increasing order; the triangle's filtration
   *  value is edges[t[2]].length. Sorted by (t[2], t[1], t[0]). */
  std::vector<std::array<int, 3>> triangles;
  /** \brief Tetrahedra as four vertex ids in increasing order (kept only when asked:
   *  H1 does not need them). */
  std::vector<std::array<int, 4>> tetrahedra;
  /** \brief Number of tetrahedra of K_d (also when they were not kept). */
  std::size_t num_tetrahedra = 0;

  /** \brief CSR vertex -> incident edges: the edges of vertex v are
   *  adjacency_edges[adjacency_offsets[v] .. adjacency_offsets[v+1]), ordered by the
   *  id of the other end point. */
  std::vector<int> adjacency_offsets;
  std::vector<int> adjacency_edges;

  /** \brief Number of vertices. */
  std::size_t
  numVertices() const
  {
    return positions.size();
  }

  /** \brief The end point of edge \a e that is not \a v. */
  int
  otherEnd(int e, int v) const
  {
    const Edge& ed = edges[static_cast<std::size_t>(e)];
    return ed.u == v ? ed.v : ed.u;
  }

  /** \brief Id of the edge {u, v}, or -1 when it is not in the complex. */
  int
  findEdge(int u, int v) const;

  /** \brief Filtration value (longest edge) of triangle \a t. */
  double
  triangleFiltration(std::size_t t) const
  {
    return edges[static_cast<std::size_t>(triangles[t][2])].length;
  }

  /** \brief Memory held by the arrays, in bytes. */
  std::size_t
  memoryBytes() const;

  /** \brief Clears everything (an empty complex). */
  void
  clear();
};

/** \brief Stage times of buildDelaunayComplex(), in milliseconds. */
struct DelaunayStats
{
  double preprocess_ms = 0.0;    ///< validation, NaN skipping, duplicate merging
  double triangulation_ms = 0.0; ///< CGAL's Delaunay triangulation alone
  double extraction_ms = 0.0;    ///< K_d: edges, triangles, tetrahedra, adjacency
  /** \brief Slabs triangulated one after another (0: one triangulation of the whole
   *  cloud; see buildDelaunayComplex's \a block_points). triangulation_ms then covers
   *  the slabs' triangulations and the checks of their simplices. */
  std::size_t blocks = 0;
  std::size_t largest_block = 0;  ///< most points in one slab's triangulation
  std::size_t block_points_total = 0; ///< points over all slabs' triangulations
  std::size_t block_inserted = 0; ///< of those, points added past the slabs' margins
  std::size_t block_workers = 0;  ///< slabs triangulated at once
};

/** \brief Builds K_d from raw coordinates with CGAL's 3D Delaunay triangulation.
 *
 * \param[in] xyz            point coordinates, 3 per point (input units)
 * \param[in] num_points     number of points in \a xyz
 * \param[in] indices        the points to use (nullptr: all); out-of-range ids are an error
 * \param[in] d              maximal edge length, finite and > 0
 * \param[out] out           the complex (cleared on error)
 * \param[out] error         a message naming the problem when false is returned
 * \param[in] keep_tetrahedra store the tetrahedra (they are always counted)
 * \param[out] stats          stage times (optional)
 * \param[in] block_points   0 (the default): one triangulation of the whole cloud.
 *   Otherwise clouds of more points are cut along their longest axis into slabs of about
 *   this many points, triangulated one at a time with their neighbourhood (2 d wide, and
 *   more where a simplex needs it to be shown Delaunay): the same complex, exactly, with
 *   the triangulation's memory bounded by the largest slab's. Falls back to one
 *   triangulation when a slab is flat (coplanar points).
 * \param[in] block_threads  slabs triangulated at once, each holding its own
 *   triangulation (0: one per hardware thread).
 * \return false on bad parameters (d <= 0, NaN, Inf; bad indices), true otherwise.
 * Fewer than 4 affinely independent points give the lower-dimensional complex.
 */
PCL_LOOPS_EXPORTS bool
buildDelaunayComplex(const double* xyz,
                     std::size_t num_points,
                     const std::vector<int>* indices,
                     double d,
                     LoopComplex& out,
                     std::string* error = nullptr,
                     bool keep_tetrahedra = true,
                     DelaunayStats* stats = nullptr,
                     std::size_t block_points = 0,
                     unsigned block_threads = 1);

/** \brief Builds the whole Delaunay complex (every finite edge, triangle and
 *  tetrahedron, d = +Inf): the edge-length filtration of which every K_d is a
 *  prefix. Its edge ids are those of K_d for every d, so restrictComplex() gives K_d
 *  without a second triangulation. Same input handling and errors as
 *  buildDelaunayComplex(). */
PCL_LOOPS_EXPORTS bool
buildFullDelaunayComplex(const double* xyz,
                         std::size_t num_points,
                         const std::vector<int>* indices,
                         LoopComplex& out,
                         std::string* error = nullptr,
                         DelaunayStats* stats = nullptr);

/** \brief Builds a complex from explicit simplices (for tests and other front ends).
 *
 * Edge lengths are Euclidean distances of \a positions; edges not shorter than \a d are
 * dropped, and so are triangles that lose an edge. Duplicated simplices are merged.
 * \param[in] positions vertex positions
 * \param[in] edge_list vertex pairs
 * \param[in] triangle_list vertex triples (their edges are added when missing)
 * \param[in] d maximal edge length (> 0; +Inf keeps every edge)
 */
PCL_LOOPS_EXPORTS LoopComplex
makeComplex(const std::vector<std::array<double, 3>>& positions,
            const std::vector<std::array<int, 2>>& edge_list,
            const std::vector<std::array<int, 3>>& triangle_list,
            double d);

/** \brief \a vertices sorted along a Z-order (Morton) curve of their positions over
 *  their bounding box, ties by id: neighbours in space come out near each other. Returned
 *  unchanged without positions or when they span no extent. */
PCL_LOOPS_EXPORTS std::vector<int>
zOrder(const LoopComplex& complex, std::vector<int> vertices);

/** \brief Restricts a complex to edges shorter than \a d (a sub-level set of the
 *  filtration); vertices are kept. Used to sweep d without a new triangulation. */
PCL_LOOPS_EXPORTS LoopComplex
restrictComplex(const LoopComplex& complex, double d);

} // namespace pcl_loops
