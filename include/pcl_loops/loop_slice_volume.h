/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/loop_complex.h>
#include <pcl_loops/pcl_loops_exports.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/pcl_macros.h>
#include <pcl/point_cloud.h>
#include <pcl/search/search.h>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pcl_loops {

/** \brief The local volume V_P of one loop point P (paper Sec. III-C, Fig. 2c-d).
 *
 * All coordinates are in the frame of the input cloud, in its units (metres).
 * The slab of P is the set of points within lambda / 2 of the plane O_P through P with
 * normal T_P; G_P is the graph of the K_d edges with both ends in the slab (restricted
 * to the search ball around P); V_P is the convex hull of the component of G_P that
 * contains P's vertex (or, for an interpolated P, the slab vertex nearest to P).
 */
struct LoopVolume
{
  /** \brief Index of the loop in the input loops. */
  int loop = -1;
  /** \brief Index of P in the loop's vertices, or -1 when P was interpolated on an edge
   *  (arc-length sampling, LoopSliceVolume::setLoopPointStep). */
  int loop_vertex = -1;
  /** \brief Arc length of P along the loop from its vertex 0 (metres). */
  double arc_length = 0.0;
  /** \brief P, the loop point. */
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /** \brief T_P, the unit loop tangent at P (the normal of the slab plane O_P). */
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();
  /** \brief Input cloud indices of the slab component (duplicates of a vertex
   *  included), sorted. */
  std::vector<int> slice_indices;
  /** \brief Vertices of the convex hull of the component. */
  std::vector<Eigen::Vector3d> hull_vertices;
  /** \brief Triangles of the hull (indices into hull_vertices, outward-oriented when
   *  the hull is a solid; a fan of the polygon when it is flat; none for a segment
   *  or a point). */
  std::vector<std::array<int, 3>> hull_faces;
  /** \brief Affine dimension of the component: 0 point, 1 segment, 2 flat, 3 solid. */
  int hull_dimension = -1;
  /** \brief Centre of V_P: centroid of the hull solid; the mean of the hull vertices
   *  when the hull is flat (dimension < 3 or no measurable volume). */
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /** \brief Maximal extent of V_P: the hull diameter, the largest distance between two
   *  hull vertices (metres). */
  double extent = 0.0;
  /** \brief Volume of the hull (cubic metres; 0 when flat). */
  double volume = 0.0;
  /** \brief The component reached the boundary of the search ball: a K_d edge leaves
   *  it towards a slab point outside the ball, so the real component is larger. */
  bool truncated = false;
  /** \brief The hull was not computed: the component is already known to be wider than
   *  the extent limit (setExtentLimit); extent is then a lower bound (the largest distance
   *  from P's vertex to a point of the component, or between two of its points extreme
   *  along 21 fixed directions) and center the points' mean. */
  bool hull_skipped = false;
  /** \brief With hull_skipped: the component was not grown to its end, because the part
   *  grown from P's vertex already exceeded the extent limit. slice_indices and center
   *  then describe that part (a subset of the component, containing P's vertex), extent
   *  is a lower bound from it, and truncated is false (not known). */
  bool stopped_early = false;
  /** \brief A lower bound of the real (untruncated) extent: extent when not truncated;
   *  otherwise the largest distance from a slab point just outside the ball (joined
   *  to the component by an edge) to a hull vertex, which exceeds
   *  search_radius - |P - seed| (search_radius for a loop vertex P). */
  double extent_lower_bound = 0.0;
  /** \brief Radius of the search ball around P that was used (metres). */
  double search_radius = 0.0;

  /** \brief slice_indices as pcl::PointIndices. */
  pcl::PointIndices
  toPointIndices() const
  {
    pcl::PointIndices pi;
    pi.indices = slice_indices;
    return pi;
  }
};

/** \brief Convex hull of a point set, its centre and extent, for any dimension.
 *
 * Non-finite points are ignored. The affine dimension is decided with exact
 * predicates (CGAL): 3 gives CGAL::convex_hull_3 (triangulated, outward faces; centre =
 * centroid of the solid); 2 gives the planar convex polygon (CGAL::convex_hull_2 in
 * the plane, fan-triangulated; centre = mean of its vertices); 1 the two extreme
 * points; 0 the single point. The extent is the largest distance between two hull
 * vertices in every case.
 */
struct PCL_LOOPS_EXPORTS HullGeometry
{
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double extent = 0.0;
  double volume = 0.0;
  /** \brief -1 for no (finite) point, else 0..3. */
  int dimension = -1;
};

/** \brief Computes HullGeometry of \a points (see there). CGAL stays in the library. */
PCL_LOOPS_EXPORTS HullGeometry
computeHullGeometry(const std::vector<Eigen::Vector3d>& points);

/** \brief Local hand-sized volumes along loops (paper Sec. III-C): for each sampled loop
 *  point P, the convex hull of the slab component of K_d around P.
 *
 * Inputs: the cloud and indices K_d was built from (setInputCloud / setIndices), the
 * complex (setInputComplex), the loops (setInputLoops, from ShortLoopExtractor) and
 * the slice width lambda (setSliceWidth: the hand's height, EndEffector::height).
 *
 * Per loop point P (every loop vertex, or one every setLoopPointStep() metres of arc):
 *  1. T_P = normalised chord between the loop vertices k before and k after P
 *     (setTangentWindow, default k = 2; for a P inside an edge, the chord is centred
 *     on that edge);
 *  2. a radius search (KdTree by default) gives the points within the search radius
 *     of P; those within lambda / 2 of the plane through P with normal T_P form the
 *     slab (all work is local to the ball; the cloud is never scanned per point);
 *  3. G_P = the K_d edges with both ends in the slab; breadth-first search from P's
 *     vertex (a loop vertex P) or from the slab vertex nearest to P (interpolated P);
 *  4. V_P = convex hull of that component (computeHullGeometry), its centre and
 *     extent. When the component reaches the ball's boundary it is marked truncated.
 *
 * Search radius (setMaxExtent): default 0 = automatic, 2 lambda + the largest
 * diameter of the input loops (metres). A component whose true extent is below the
 * radius is found whole; set the radius above the largest phi you will test (the
 * pipeline uses max(auto, 1.25 phi) per hand), so that a truncated component is
 * known to be wider than phi.
 *
 * Bad input (no cloud, complex or loops; lambda <= 0, NaN or Inf; a complex of a
 * cloud of another size; loops with vertices outside the complex) -> PCL_ERROR, empty
 * output, compute() returns false and getLastError() says why.
 *
 * \code
 * pcl_loops::LoopSliceVolume<pcl::PointXYZ> slicer;
 * slicer.setInputCloud(cloud);
 * slicer.setInputComplex(complex);   // K_d of cloud
 * slicer.setInputLoops(loops);
 * slicer.setSliceWidth(hand.height); // lambda, metres
 * std::vector<pcl_loops::LoopVolume> volumes;
 * slicer.compute(volumes);
 * \endcode
 */
template <typename PointT>
class LoopSliceVolume : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<LoopSliceVolume<PointT>>;
  using ConstPtr = std::shared_ptr<const LoopSliceVolume<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using SearchPtr = typename pcl::search::Search<PointT>::Ptr;

  LoopSliceVolume() = default;

  /** \brief K_d of the input cloud (DelaunayRefine on the same cloud and indices). */
  inline void
  setInputComplex(const LoopComplexConstPtr& complex)
  {
    complex_ = complex;
  }
  inline LoopComplexConstPtr
  getInputComplex() const
  {
    return complex_;
  }
  /** \brief The loops (ShortLoopExtractor::compute on the same complex); copied. */
  inline void
  setInputLoops(const std::vector<Loop>& loops)
  {
    loops_ = loops;
    loops_set_ = true;
  }
  inline const std::vector<Loop>&
  getInputLoops() const
  {
    return loops_;
  }
  /** \brief lambda: slab width in metres (> 0); the slab is within lambda/2 of O_P. */
  inline void
  setSliceWidth(double lambda)
  {
    slice_width_ = lambda;
  }
  inline double
  getSliceWidth() const
  {
    return slice_width_;
  }
  /** \brief Arc-length step between loop points (metres, >= 0); 0 (default) takes
   *  every loop vertex. With a step, points start at loop vertex 0. */
  inline void
  setLoopPointStep(double step)
  {
    loop_point_step_ = step;
  }
  inline double
  getLoopPointStep() const
  {
    return loop_point_step_;
  }
  /** \brief Tangent window k >= 1 (default 2): T_P from the loop vertices k before and
   *  k after P (clamped for short loops). */
  inline void
  setTangentWindow(int k)
  {
    tangent_window_ = k;
  }
  inline int
  getTangentWindow() const
  {
    return tangent_window_;
  }
  /** \brief Radius of the search ball around P (metres, >= 0); 0 (default) = automatic,
   *  2 lambda + the largest input loop diameter. */
  inline void
  setMaxExtent(double radius)
  {
    max_extent_ = radius;
  }
  inline double
  getMaxExtent() const
  {
    return max_extent_;
  }
  /** \brief Volumes whose component is known to be wider than \a limit (the hand's phi)
   *  skip the convex hull (LoopVolume::hull_skipped), and their component stops growing
   *  as soon as the part grown exceeds the limit (LoopVolume::stopped_early): they will
   *  be rejected anyway, and the large components of slabs through an object's body are
   *  most of the stage's time. Volumes within the limit are the same as without one.
   *  0 (default) or +Inf: no limit; a negative or NaN limit makes compute() fail. */
  inline void
  setExtentLimit(double limit)
  {
    extent_limit_ = limit;
  }
  inline double
  getExtentLimit() const
  {
    return extent_limit_;
  }
  /** \brief The search radius compute() uses with the current parameters and loops. */
  double
  getSearchRadius() const;
  /** \brief Worker threads over the loop points (0 = one per hardware thread, the
   *  default; 1 = the calling thread). The volumes are the same, in the same order. */
  inline void
  setNumberOfThreads(unsigned int threads)
  {
    threads_ = threads;
  }
  inline unsigned int
  getNumberOfThreads() const
  {
    return threads_;
  }
  /** \brief A search method for the radius queries, which only seed interpolated loop
   *  points (setLoopPointStep) whose edge ends both lie outside the slab. Built on first
   *  use: a search object whose input cloud is not this input gets
   *  setInputCloud(input, indices) then (share one unbuilt object between slicers of
   *  the same cloud to build it at most once); default: a pcl::search::KdTree built on
   *  first use in each compute(). */
  inline void
  setSearchMethod(const SearchPtr& search)
  {
    search_ = search;
  }
  inline SearchPtr
  getSearchMethod() const
  {
    return search_;
  }

  /** \brief Computes one LoopVolume per sampled loop point, loop by loop.
   *  \return false (empty output) on bad input. */
  bool
  compute(std::vector<LoopVolume>& volumes);

  /** \brief Loop points of the last compute() without a slab vertex (possible only
   *  with an injected search method over other data); they give no volume. */
  inline int
  getNumSkipped() const
  {
    return num_skipped_;
  }
  /** \brief The message of the last failed compute(), empty after a success. */
  inline const std::string&
  getLastError() const
  {
    return last_error_;
  }
  /** \brief Class name for messages. */
  inline const std::string&
  getClassName() const
  {
    return class_name_;
  }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

  LoopComplexConstPtr complex_;
  std::vector<Loop> loops_;
  bool loops_set_ = false;
  double slice_width_ = 0.0;     ///< lambda, metres
  double loop_point_step_ = 0.0; ///< metres, 0 = every vertex
  int tangent_window_ = 2;       ///< k
  unsigned int threads_ = 0;     ///< workers (0: hardware threads)
  double max_extent_ = 0.0;      ///< search radius, metres, 0 = auto
  double extent_limit_ = 0.0;    ///< skip hulls known to be wider, metres, 0 = never
  SearchPtr search_;
  int num_skipped_ = 0;
  std::string last_error_;
  std::string class_name_ = "LoopSliceVolume";
};

} // namespace pcl_loops

#ifdef PCL_NO_PRECOMPILE
#include <pcl_loops/impl/loop_slice_volume.hpp>
#endif
