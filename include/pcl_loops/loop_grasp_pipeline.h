/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/end_effector.h>
#include <pcl_loops/grasp_frame_estimator.h>
#include <pcl_loops/loop_slice_volume.h>
#include <pcl_loops/pcl_loops_exports.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl_loops {

/** \brief Wall-clock stage times of LoopGraspPipeline::compute(), in milliseconds. */
struct LoopGraspTimings
{
  double delaunay_ms = 0.0; ///< DelaunayRefine (K_d)
  double loops_ms = 0.0;    ///< ShortLoopExtractor
  double volumes_ms = 0.0;  ///< LoopSliceVolume, all hands (with the KdTree build)
  double frames_ms = 0.0;   ///< GraspFrameEstimator, all hands
  double total_ms = 0.0;    ///< the whole compute()
};

/** \brief Volumes and frames of one hand. */
struct HandGrasps
{
  EndEffector hand;
  /** \brief Search radius used for the volumes (metres). */
  double search_radius = 0.0;
  std::vector<LoopVolume> volumes;
  std::vector<GraspFrame> accepted;
  std::vector<GraspFrame> rejected;
};

/** \brief Everything LoopGraspPipeline computes. */
struct LoopGraspResult
{
  LoopComplexPtr complex;
  /** \brief The d used (given, or chosen with auto d; metres). */
  double d = 0.0;
  /** \brief The automatic choice (auto d only). */
  AutoDResult auto_d;
  /** \brief Persistence of the whole filtration (auto d or setComputePersistence). */
  FiltrationPersistenceConstPtr persistence;
  std::vector<Loop> loops;
  /** \brief g = rank H1(K_d; Z2) (before the loop diameter filter). */
  int rank = 0;
  int num_components = 0;
  int num_below_min_diameter = 0;
  /** \brief Loops dropped by the minimum persistence. */
  int num_short_lived = 0;
  /** \brief One entry per hand, in the order of addEndEffector(). */
  std::vector<HandGrasps> hands;
  LoopGraspTimings timings;

  void
  clear()
  {
    *this = LoopGraspResult();
  }
};

/** \brief The common case in one class: cloud -> K_d -> loops -> volumes and grasp
 *  frames for several hands (paper Sec. III).
 *
 * Stages: DelaunayRefine (setMaxEdgeLength d), ShortLoopExtractor
 * (setMinLoopDiameter), then per hand LoopSliceVolume with lambda = hand.height and
 * GraspFrameEstimator with the hand's phi. One KdTree over the input is shared by
 * the hands. The search radius per hand is setMaxExtent() when > 0, otherwise
 * max(2 lambda + the largest loop diameter, 1.25 phi), so that a volume truncated
 * by the ball is known to be wider than phi.
 *
 * Units: metres. Bad input (no cloud, no hand, a hand with non-finite or non-positive
 * height or phi, a bad d, a failing stage) -> PCL_ERROR, empty result, false,
 * getLastError().
 *
 * \code
 * pcl_loops::LoopGraspPipeline<pcl::PointXYZ> p;
 * p.setInputCloud(cloud);
 * p.setMaxEdgeLength(0.06);
 * p.setMinLoopDiameter(0.09);
 * pcl_loops::EndEffector hand;
 * pcl_loops::endEffectorPreset("icub", hand);
 * p.addEndEffector(hand);
 * pcl_loops::LoopGraspResult r;
 * if (p.compute(r)) for (const auto& f : r.hands[0].accepted) ...
 * \endcode
 */
template <typename PointT>
class LoopGraspPipeline : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<LoopGraspPipeline<PointT>>;
  using ConstPtr = std::shared_ptr<const LoopGraspPipeline<PointT>>;

  LoopGraspPipeline() = default;

  /** \brief d, the maximal edge length of K_d (metres, > 0). */
  inline void
  setMaxEdgeLength(double d)
  {
    max_edge_length_ = d;
  }
  inline double
  getMaxEdgeLength() const
  {
    return max_edge_length_;
  }
  /** \brief Choose d from the barcode of the whole Delaunay filtration instead
   *  (DelaunayRefine::setAutoMaxEdgeLength); the d used is LoopGraspResult::d. */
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
  /** \brief Worker threads of the loop search (0 = all hardware threads, default). */
  inline void
  setNumberOfThreads(unsigned int threads)
  {
    threads_ = threads;
  }
  /** \brief Drop loops whose class persists less than \a length (metres; needs auto d
   *  or setComputePersistence(true); default 0). */
  inline void
  setMinPersistence(double length)
  {
    min_persistence_ = length;
  }
  /** \brief Keep the persistence of the whole filtration also with a given d. */
  inline void
  setComputePersistence(bool enable)
  {
    compute_persistence_ = enable;
  }
  /** \brief Loops with a smaller diameter are dropped (metres, default 0). */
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
  /** \brief Adds a hand (several hands: one HandGrasps each). */
  inline void
  addEndEffector(const EndEffector& hand)
  {
    hands_.push_back(hand);
  }
  inline void
  clearEndEffectors()
  {
    hands_.clear();
  }
  inline const std::vector<EndEffector>&
  getEndEffectors() const
  {
    return hands_;
  }
  /** \brief Arc-length step between loop points (metres; 0 = every loop vertex). */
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
  /** \brief Tangent window k (LoopSliceVolume::setTangentWindow, default 2). */
  inline void
  setTangentWindow(int k)
  {
    tangent_window_ = k;
  }
  /** \brief Search radius for the volumes (metres); 0 (default) = automatic per hand. */
  inline void
  setMaxExtent(double radius)
  {
    max_extent_ = radius;
  }

  /** \brief Runs all stages. \return false (empty result) on bad input. */
  bool
  compute(LoopGraspResult& result);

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

  double max_edge_length_ = 0.0;
  bool auto_d_ = false;
  bool compute_persistence_ = false;
  AutoDOptions auto_options_;
  double min_persistence_ = 0.0;
  unsigned int threads_ = 0;
  double min_loop_diameter_ = 0.0;
  double loop_point_step_ = 0.0;
  int tangent_window_ = 2;
  double max_extent_ = 0.0;
  std::vector<EndEffector> hands_;
  std::string last_error_;
  std::string class_name_ = "LoopGraspPipeline";
};

} // namespace pcl_loops

#ifdef PCL_NO_PRECOMPILE
#include <pcl_loops/impl/loop_grasp_pipeline.hpp>
#endif
