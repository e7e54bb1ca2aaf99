/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/loop_complex.h>
#include <pcl_loops/persistence.h>
#include <pcl_loops/pcl_loops_exports.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <string>

namespace pcl_loops {

/** \brief Shared pointer to an immutable complex. */
using LoopComplexPtr = std::shared_ptr<LoopComplex>;
using LoopComplexConstPtr = std::shared_ptr<const LoopComplex>;
/** \brief Shared pointer to the persistence of a whole Delaunay filtration (it keeps
 *  the complex it was computed on alive). */
using FiltrationPersistenceConstPtr = std::shared_ptr<const FiltrationPersistence>;

/** \brief Rough peak memory of building a complex of \a num_points points, in bytes:
 *  CGAL's triangulation (about 1.4 KB per point measured on surface samples, 14-17
 *  tetrahedra per vertex) plus the flat arrays of K_d; \a full adds the whole Delaunay
 *  complex kept for persistence (auto d); \a block_points > 0 counts the triangulations
 *  of 1.5 times that many points, \a concurrent_slabs at once, only
 *  (DelaunayRefine::setBlockPoints). An estimate for refusing hopeless inputs before the
 *  work, not a bound. */
PCL_LOOPS_EXPORTS std::size_t
estimateComplexMemory(std::size_t num_points, bool full, std::size_t block_points = 0,
                      std::size_t concurrent_slabs = 1);

/** \brief Builds the refined Delaunay complex K_d of the input cloud (paper Sec. III-C).
 *
 * The 3D Delaunay triangulation (CGAL, exact predicates) of the input points named by
 * the indices is refined by the maximal edge length d: K_d keeps the edges strictly
 * shorter than d, and the triangles and tetrahedra all of whose edges are kept.
 *
 * - Points with a NaN or Inf coordinate are skipped and counted
 *   (LoopComplex::num_invalid); exact duplicates become one vertex
 *   (LoopComplex::num_duplicates, LoopComplex::point_to_vertex keeps the mapping).
 * - Collinear or coplanar input, or fewer than 4 points, give the lower-dimensional
 *   complex (LoopComplex::dimension says which).
 * - d must be finite and > 0; otherwise compute() logs the problem, leaves an empty
 *   complex and returns false. So does an empty input or one without a finite point,
 *   and one with a coordinate beyond +-FLT_MAX / 2 (about 1.7e38), where the float
 *   arithmetic of PCL's search overflows.
 *
 * Units: d in the units of the cloud (metres for sensor data).
 *
 * \code
 * pcl_loops::DelaunayRefine<pcl::PointXYZ> refine;
 * refine.setInputCloud(cloud);
 * refine.setIndices(object_indices);      // optional
 * refine.setMaxEdgeLength(0.01);          // d, metres
 * pcl_loops::LoopComplex complex;
 * if (!refine.compute(complex)) { ... refine.getLastError() ... }
 * \endcode
 */
template <typename PointT>
class DelaunayRefine : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<DelaunayRefine<PointT>>;
  using ConstPtr = std::shared_ptr<const DelaunayRefine<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;

  DelaunayRefine() = default;

  /** \brief Sets the maximal edge length d (> 0, input units). */
  inline void
  setMaxEdgeLength(double d)
  {
    max_edge_length_ = d;
  }
  /** \brief The maximal edge length d. */
  inline double
  getMaxEdgeLength() const
  {
    return max_edge_length_;
  }
  /** \brief Store the tetrahedra of K_d (default true; H1 needs only edges and
   *  triangles, so turning it off saves memory). They are counted either way. */
  inline void
  setKeepTetrahedra(bool keep)
  {
    keep_tetrahedra_ = keep;
  }
  inline bool
  getKeepTetrahedra() const
  {
    return keep_tetrahedra_;
  }

  /** \brief Choose d from the data (see chooseMaxEdgeLength() in persistence.h): the
   *  whole Delaunay complex is built, its H0/H1 barcode computed, d picked where K_d
   *  is connected enough, the long-lived classes are alive and the short-lived ones
   *  have died, and K_d cut from it. setMaxEdgeLength() is then ignored. */
  inline void
  setAutoMaxEdgeLength(bool enable, const AutoDOptions& options = AutoDOptions())
  {
    auto_d_ = enable;
    auto_options_ = options;
  }
  inline bool
  getAutoMaxEdgeLength() const
  {
    return auto_d_;
  }

  /** \brief Also keep the persistence of the whole Delaunay filtration when d is given
   *  (always on with auto d): the barcode beyond d and the death of every loop's class
   *  (ShortLoopExtractor::setFiltrationPersistence). Costs the whole complex. */
  inline void
  setComputePersistence(bool enable)
  {
    compute_persistence_ = enable;
  }
  inline bool
  getComputePersistence() const
  {
    return compute_persistence_;
  }

  /** \brief Refuse (with a clear error, before the triangulation) inputs whose
   *  estimated memory (estimateComplexMemory()) exceeds \a bytes; 0 = no limit. With d
   *  given, clouds that fit only in slabs are triangulated in slabs instead (see
   *  setBlockPoints()). */
  inline void
  setMemoryLimit(std::size_t bytes)
  {
    memory_limit_ = bytes;
  }
  inline std::size_t
  getMemoryLimit() const
  {
    return memory_limit_;
  }

  /** \brief Triangulate clouds of more than \a points points in slabs of about that
   *  many (0, the default: one triangulation of the whole cloud). The complex is exactly
   *  the same (buildDelaunayComplex()); the triangulation's memory, about 0.5-1.4 KB per
   *  point, is then bounded by the largest slab's instead of the whole cloud's, at
   *  several times the stage's time (bench/README.md, "Slabs"). For clouds too large to
   *  triangulate at once; not used with auto d or setComputePersistence(), which need
   *  the whole Delaunay complex. With 0 and a memory limit (setMemoryLimit) that one
   *  triangulation would exceed, slabs are chosen by themselves: the largest of n / 2,
   *  n / 4, ... (at least 20,000 points) whose estimate fits (getUsedBlockPoints()). */
  inline void
  setBlockPoints(std::size_t points)
  {
    block_points_ = points;
  }
  inline std::size_t
  getBlockPoints() const
  {
    return block_points_;
  }
  /** \brief The slab size of the last compute(): the given one, the one chosen for the
   *  memory limit, or 0 (one triangulation; also when the slabs fell back to one). */
  inline std::size_t
  getUsedBlockPoints() const
  {
    return stats_.blocks > 0 ? used_block_points_ : 0;
  }
  /** \brief Slabs triangulated at once (0 = one per core, the default; each holds its
   *  own triangulation, so memory grows with them: the memory limit counts them). Only
   *  slabs use threads; one triangulation of the whole cloud is CGAL's, sequential. */
  inline void
  setNumberOfThreads(unsigned threads)
  {
    threads_ = threads;
  }
  inline unsigned
  getNumberOfThreads() const
  {
    return threads_;
  }

  /** \brief The d of the last compute(): the given one, or the automatic choice. */
  inline double
  getUsedMaxEdgeLength() const
  {
    return used_d_;
  }

  /** \brief The automatic choice of the last compute() (auto d only). */
  inline const AutoDResult&
  getAutoDResult() const
  {
    return auto_result_;
  }

  /** \brief Persistence of the whole Delaunay filtration of the last compute() (auto d
   *  or setComputePersistence), else null. */
  inline FiltrationPersistenceConstPtr
  getFiltrationPersistence() const
  {
    return persistence_;
  }

  /** \brief Builds K_d. \return false (and an empty complex) on bad input. */
  bool
  compute(LoopComplex& complex);

  /** \brief Stage times of the last compute() (CGAL triangulation, K_d extraction). */
  inline const DelaunayStats&
  getStats() const
  {
    return stats_;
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

  double max_edge_length_ = 0.0;
  bool keep_tetrahedra_ = true;
  bool auto_d_ = false;
  bool compute_persistence_ = false;
  AutoDOptions auto_options_;
  std::size_t memory_limit_ = 0;
  std::size_t block_points_ = 0;
  std::size_t used_block_points_ = 0;
  unsigned threads_ = 0;
  double used_d_ = 0.0;
  AutoDResult auto_result_;
  FiltrationPersistenceConstPtr persistence_;
  DelaunayStats stats_;
  std::string last_error_;
  std::string class_name_ = "DelaunayRefine";
};

} // namespace pcl_loops

#ifdef PCL_NO_PRECOMPILE
#include <pcl_loops/impl/delaunay_refine.hpp>
#endif
