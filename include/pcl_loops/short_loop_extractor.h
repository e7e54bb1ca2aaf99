/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <algorithm>
#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/pcl_loops_exports.h>
#include <pcl_loops/topology.h>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace pcl_loops {

/** \brief A loop of a shortest H1 basis of K_d, in terms of the input cloud. */
struct Loop
{
  /** \brief Input cloud indices of the loop's vertices, in cycle order (closed: the
   *  last joins the first). */
  std::vector<int> point_indices;
  /** \brief The same vertices as LoopComplex vertex ids. */
  std::vector<int> vertices;
  /** \brief LoopComplex edge ids: edges[i] joins vertices[i] and vertices[i+1 mod n]. */
  std::vector<int> edges;
  /** \brief Length of the closed polygon (input units, metres). */
  double length = 0.0;
  /** \brief Largest vertex-to-vertex distance (the paper's loop size; metres). */
  double diameter = 0.0;
  /** \brief M_l: centroid of the loop's vertices (input frame). */
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /** \brief Connected component of K_d holding the loop. */
  int component = -1;
  /** \brief Persistence of the loop's class in the whole Delaunay filtration (when the
   *  extractor was given it, else NaN), metres: \a birth is the smallest t at which the
   *  class is in the image of H1(K_t) -> H1(K_d) (it may be born by a shorter cycle
   *  than this loop), \a death the smallest t at which the loop bounds in K_t (+Inf if
   *  never). */
  double birth = std::numeric_limits<double>::quiet_NaN();
  double death = std::numeric_limits<double>::quiet_NaN();
  /** \brief true: provably a loop of a shortest basis (ShortLoop::certified); false for
   *  the loops that the approximate mode or a work-limit stop chose without proof. */
  bool certified = true;

  /** \brief The loop's points as pcl::PointIndices (cycle order). */
  pcl::PointIndices
  toPointIndices() const
  {
    pcl::PointIndices pi;
    pi.indices = point_indices;
    return pi;
  }
};

/** \brief Shortest non-contractible loops: an exact shortest basis of H1(K_d; Z2)
 *  (paper Sec. III-A; it used the ShortLoop program, which approximates the same).
 *
 * Needs the input cloud (and indices) the complex was built from, and the complex
 * (setInputComplex). The basis is computed exactly over Z2 (see topology.h); then loops
 * whose diameter is below the minimum loop diameter are dropped from the output (the
 * paper uses 0.09 m; the default 0 keeps all). getRank() is always g = rank H1(K_d).
 *
 * \code
 * pcl_loops::ShortLoopExtractor<pcl::PointXYZ> loops;
 * loops.setInputCloud(cloud);
 * loops.setInputComplex(complex_ptr);
 * loops.setMinLoopDiameter(0.05);           // metres
 * std::vector<pcl_loops::Loop> result;
 * loops.compute(result);
 * \endcode
 */
template <typename PointT>
class ShortLoopExtractor : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<ShortLoopExtractor<PointT>>;
  using ConstPtr = std::shared_ptr<const ShortLoopExtractor<PointT>>;

  ShortLoopExtractor() = default;

  /** \brief The complex K_d of the input cloud (from DelaunayRefine). */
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
  /** \brief Loops with a smaller diameter (max vertex distance, metres) are dropped
   *  from the output; >= 0, default 0 (keep all). */
  inline void
  setMinLoopDiameter(double diameter)
  {
    min_loop_diameter_ = diameter;
  }
  inline double
  getMinLoopDiameter() const
  {
    return min_loop_diameter_;
  }
  /** \brief Exact mode (default true). false: approximate mode with landmark roots;
   *  isExact() then reports false and the basis may be longer than the shortest. */
  inline void
  setExact(bool exact)
  {
    options_.exact = exact;
  }
  /** \brief Exact mode, and (after compute()) no component stopped at the work limit:
   *  the loops are then provably a shortest basis. */
  inline bool
  isExact() const
  {
    return options_.exact && result_.exact;
  }
  /** \brief Bounded work (ShortestBasisOptions::work_limit): a component whose root
   *  searches settle more than \a w vertices per vertex stops certifying and keeps the
   *  shortest candidates found (a basis, isExact() false). 0 (default): no limit;
   *  negative or NaN is taken as 0. */
  inline void
  setWorkLimit(double w)
  {
    options_.work_limit = w > 0 ? w : 0.0;
  }
  inline double
  getWorkLimit() const
  {
    return options_.work_limit;
  }
  /** \brief Worker threads of the exact search (PCL's setNumberOfThreads convention:
   *  0 = one per hardware thread, the default; 1 = the calling thread only). The loops
   *  are the same for every count. The helper threads are the library's own, kept
   *  asleep between calls (see README, --threads). */
  inline void
  setNumberOfThreads(unsigned int threads)
  {
    options_.threads = static_cast<int>(std::min(threads, 1024u));
  }
  inline unsigned int
  getNumberOfThreads() const
  {
    return static_cast<unsigned int>(options_.threads);
  }
  /** \brief Landmark roots per component in approximate mode (default 32). */
  inline void
  setApproximateRoots(int roots)
  {
    options_.approximate_roots = roots;
  }

  /** \brief The persistence of the whole Delaunay filtration the complex was cut from
   *  (DelaunayRefine::getFiltrationPersistence(), with auto d or
   *  setComputePersistence): each loop then gets the birth and death of its class. */
  inline void
  setFiltrationPersistence(const FiltrationPersistenceConstPtr& persistence)
  {
    persistence_ = persistence;
  }
  /** \brief Loops whose class persists less than \a length (death - birth, metres)
   *  are dropped (needs setFiltrationPersistence; default 0 keeps all). Sampling gaps and
   *  scan-noise tunnels die soon after they are born; a real hole lives until d reaches
   *  its size. */
  inline void
  setMinPersistence(double length)
  {
    min_persistence_ = length;
  }
  inline double
  getMinPersistence() const
  {
    return min_persistence_;
  }
  /** \brief Number of loops dropped by the minimum persistence in the last compute(). */
  inline int
  getNumShortLived() const
  {
    return num_short_lived_;
  }

  /** \brief Computes the loops. \return false (empty output) on bad input. */
  bool
  compute(std::vector<Loop>& loops);

  /** \brief g = rank H1(K_d; Z2) of the last compute() (before the diameter filter). */
  inline int
  getRank() const
  {
    return result_.rank;
  }
  /** \brief Number of loops dropped by the minimum diameter in the last compute(). */
  inline int
  getNumBelowMinDiameter() const
  {
    return num_small_;
  }
  /** \brief Connected components of K_d. */
  inline int
  getNumComponents() const
  {
    return result_.num_components;
  }
  /** \brief H1 barcode of the edge-length filtration up to d (death = +Inf: alive). */
  inline const std::vector<PersistencePair>&
  getPersistencePairs() const
  {
    return result_.pairs;
  }
  /** \brief Work counters and stage times of the last compute(). */
  inline const ShortestBasisStats&
  getStats() const
  {
    return result_.stats;
  }
  inline const std::string&
  getLastError() const
  {
    return last_error_;
  }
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
  FiltrationPersistenceConstPtr persistence_;
  double min_persistence_ = 0.0;
  int num_short_lived_ = 0;
  double min_loop_diameter_ = 0.0;
  ShortestBasisOptions options_;
  ShortestBasisResult result_;
  int num_small_ = 0;
  std::string last_error_;
  std::string class_name_ = "ShortLoopExtractor";
};

/** \brief Geometry of a loop given as complex vertices: length, diameter, centre. */
PCL_LOOPS_EXPORTS void
loopGeometry(const LoopComplex& complex, const ShortLoop& in, Loop& out);

} // namespace pcl_loops

#ifdef PCL_NO_PRECOMPILE
#include <pcl_loops/impl/short_loop_extractor.hpp>
#endif
