/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <array>

#include <pcl_loops/impl/workers.hpp>
#include <pcl_loops/loop_slice_volume.h>

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace pcl_loops {
namespace detail {

/** A sampled loop point: on edge i (vertices i, i+1 mod n) at parameter t in [0, 1);
 *  vertex >= 0 when t == 0 (P is loop vertex i). */
struct LoopSample
{
  int edge = 0;
  double t = 0.0;
  int vertex = -1;
  double arc = 0.0;
};

inline Eigen::Vector3d
vertexPosition(const LoopComplex& c, int v)
{
  const auto& p = c.positions[static_cast<std::size_t>(v)];
  return {p[0], p[1], p[2]};
}

/** A copy of the complex's adjacency in Z-order (Morton) of the positions, each vertex's
 *  neighbours in their original order (so a breadth-first search visits the same
 *  vertices in the same order as on the complex): neighbours in space are near in memory. */
struct LocalGraph
{
  std::vector<int> to_local, to_global, offsets, nbr;
  std::vector<Eigen::Vector3d> pos;

  explicit LocalGraph(const LoopComplex& c)
  {
    const std::size_t n = c.numVertices();
    std::vector<int> all(n);
    for (std::size_t v = 0; v < n; ++v)
      all[v] = static_cast<int>(v);
    to_global = zOrder(c, all);
    to_local.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i)
      to_local[static_cast<std::size_t>(to_global[i])] = static_cast<int>(i);
    offsets.assign(n + 1, 0);
    pos.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t v = static_cast<std::size_t>(to_global[i]);
      offsets[i + 1] = offsets[i] + (c.adjacency_offsets[v + 1] - c.adjacency_offsets[v]);
      pos[i] = vertexPosition(c, static_cast<int>(v));
    }
    nbr.resize(static_cast<std::size_t>(offsets[n]));
    for (std::size_t i = 0; i < n; ++i) {
      const int v = to_global[i];
      int k = offsets[i];
      for (int j = c.adjacency_offsets[static_cast<std::size_t>(v)];
           j < c.adjacency_offsets[static_cast<std::size_t>(v) + 1]; ++j)
        nbr[static_cast<std::size_t>(k++)] =
            to_local[static_cast<std::size_t>(c.otherEnd(c.adjacency_edges[static_cast<std::size_t>(j)], v))];
    }
  }
};

} // namespace detail
} // namespace pcl_loops

template <typename PointT>
double
pcl_loops::LoopSliceVolume<PointT>::getSearchRadius() const
{
  if (max_extent_ > 0)
    return max_extent_;
  double dmax = 0.0;
  for (const Loop& l : loops_)
    dmax = std::max(dmax, l.diameter);
  return 2 * slice_width_ + dmax;
}

template <typename PointT>
bool
pcl_loops::LoopSliceVolume<PointT>::compute(std::vector<LoopVolume>& volumes)
{
  volumes.clear();
  last_error_.clear();
  num_skipped_ = 0;
  bool initialised = false;
  auto fail = [&](const std::string& msg) {
    last_error_ = msg;
    PCL_ERROR("[pcl_loops::%s::compute] %s\n", getClassName().c_str(), msg.c_str());
    volumes.clear();
    if (initialised)
      deinitCompute();
    return false;
  };
  if (!complex_)
    return fail("no complex given (setInputComplex with the result of DelaunayRefine)");
  if (!loops_set_)
    return fail("no loops given (setInputLoops with the result of ShortLoopExtractor)");
  if (!std::isfinite(slice_width_) || slice_width_ <= 0)
    return fail("slice width lambda must be finite and > 0 (got " +
                std::to_string(slice_width_) + ")");
  if (!std::isfinite(loop_point_step_) || loop_point_step_ < 0)
    return fail("loop point step must be finite and >= 0 (got " +
                std::to_string(loop_point_step_) + ")");
  if (tangent_window_ < 1)
    return fail("tangent window must be >= 1 (got " + std::to_string(tangent_window_) +
                ")");
  if (!(extent_limit_ >= 0)) // 0 and +Inf: no limit; NaN or < 0 is a caller's mistake
    return fail("extent limit (phi) must be >= 0 (0: no limit), got " +
                std::to_string(extent_limit_));
  if (!std::isfinite(max_extent_) || max_extent_ < 0)
    return fail("max extent (search radius) must be finite and >= 0 (got " +
                std::to_string(max_extent_) + ")");
  if (!input_)
    return fail("no input cloud given (setInputCloud)");
  if (!initCompute())
    return fail("initialisation failed (bad indices?)");
  initialised = true;

  const LoopComplex& cx = *complex_;
  if (cx.point_to_vertex.size() != input_->size())
    return fail("the complex was built from a cloud of " +
                std::to_string(cx.point_to_vertex.size()) +
                " points, the input cloud has " + std::to_string(input_->size()));
  const int nv = static_cast<int>(cx.numVertices());
  if (cx.adjacency_offsets.size() != static_cast<std::size_t>(nv) + 1)
    return fail("the complex has no vertex adjacency (CSR arrays)");
  for (std::size_t li = 0; li < loops_.size(); ++li) {
    const Loop& l = loops_[li];
    if (l.vertices.size() < 3)
      return fail("loop " + std::to_string(li) + " has fewer than 3 vertices");
    for (int v : l.vertices)
      if (v < 0 || v >= nv)
        return fail("loop " + std::to_string(li) + " references vertex " +
                    std::to_string(v) + ", not in the complex (" + std::to_string(nv) +
                    " vertices)");
  }
  if (loops_.empty()) {
    deinitCompute();
    return true;
  }

  // The search structure is only needed to seed interpolated loop points whose edge
  // ends both lie outside the slab: built on first use.
  SearchPtr search;
  std::mutex search_mutex; // the tree is built on first use, by whichever worker needs it
  auto searcher = [&]() {
    std::lock_guard<std::mutex> lock(search_mutex);
    if (!search) {
      search = search_;
      if (!search)
        search.reset(new pcl::search::KdTree<PointT>(false));
      if (!search_ || search->getInputCloud() != input_)
        search->setInputCloud(input_, indices_);
    }
    return search;
  };
  // Vertex -> input points (merged duplicates included), once per compute.
  std::vector<int> vp_off(static_cast<std::size_t>(nv) + 1, 0), vp_idx;
  for (std::size_t i = 0; i < cx.point_to_vertex.size(); ++i) {
    const int v = cx.point_to_vertex[i];
    if (v >= 0 && v < nv)
      ++vp_off[static_cast<std::size_t>(v) + 1];
  }
  for (int v = 0; v < nv; ++v)
    vp_off[static_cast<std::size_t>(v) + 1] += vp_off[static_cast<std::size_t>(v)];
  vp_idx.resize(static_cast<std::size_t>(vp_off.back()));
  {
    std::vector<int> fill(vp_off.begin(), vp_off.end() - 1);
    for (std::size_t i = 0; i < cx.point_to_vertex.size(); ++i) {
      const int v = cx.point_to_vertex[i];
      if (v >= 0 && v < nv)
        vp_idx[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(i);
    }
  }

  const double radius = getSearchRadius();
  const double half = slice_width_ / 2;
  // Upper bound of the slice indices (exclusive).
  std::size_t index_bound = cx.point_to_vertex.size();
  if (cx.point_to_vertex.empty()) {
    index_bound = static_cast<std::size_t>(nv);
    for (int p : cx.vertex_to_point)
      index_bound = std::max(index_bound, static_cast<std::size_t>(std::max(p, 0)) + 1);
  }

  // Every loop's sample points first (cheap), then one task per point.
  struct Task
  {
    int loop;
    int k; // tangent half-window
    detail::LoopSample smp;
  };
  std::vector<Task> tasks;
  for (std::size_t li = 0; li < loops_.size(); ++li) {
    const Loop& loop = loops_[li];
    const int n = static_cast<int>(loop.vertices.size());
    auto pos = [&](int i) {
      return detail::vertexPosition(cx, loop.vertices[static_cast<std::size_t>(((i % n) + n) % n)]);
    };
    std::vector<double> cum(static_cast<std::size_t>(n) + 1, 0.0);
    for (int i = 0; i < n; ++i)
      cum[static_cast<std::size_t>(i) + 1] =
          cum[static_cast<std::size_t>(i)] + (pos(i + 1) - pos(i)).norm();
    const int k = std::max(1, std::min(tangent_window_, (n - 1) / 2));
    if (loop_point_step_ <= 0) {
      for (int i = 0; i < n; ++i)
        tasks.push_back({static_cast<int>(li), k, {i, 0.0, i, cum[static_cast<std::size_t>(i)]}});
    }
    else {
      const double total = cum.back();
      int e = 0;
      for (long q = 0;; ++q) {
        const double s = static_cast<double>(q) * loop_point_step_;
        if (s >= total)
          break;
        while (e + 1 < n && cum[static_cast<std::size_t>(e) + 1] <= s)
          ++e;
        const double len = cum[static_cast<std::size_t>(e) + 1] - cum[static_cast<std::size_t>(e)];
        double t = len > 0 ? (s - cum[static_cast<std::size_t>(e)]) / len : 0.0;
        if (t <= 1e-12 * std::max(1.0, len))
          t = 0.0;
        tasks.push_back({static_cast<int>(li), k, {e, t, t == 0.0 ? e : -1, s}});
      }
    }
  }

  // Per-worker scratch: per-vertex stamps (touch only what a query visits, never reset
  // the whole arrays) and buffers.
  struct Scratch
  {
    // One stamp per vertex: seen by the current query (in the component, outside the
    // slab, or in the slab beyond the ball: each is only ever tested for "seen").
    std::vector<int> seen_stamp;
    int stamp = 0;
    pcl::Indices nn_indices;
    std::vector<float> nn_sqr;
    std::vector<int> queue, escapes;
    std::vector<Eigen::Vector3d> comp_positions;
    std::vector<std::uint64_t> index_bits; // sorting large slices: one bit per input index
    std::vector<int> sorted_indices;
  };
  std::vector<LoopVolume> results(tasks.size());
  const detail::LocalGraph lg(cx);
  std::vector<char> made(tasks.size(), 0);

  auto run_task = [&](const Task& task, Scratch& sc, LoopVolume& vol) -> bool {
    const Loop& loop = loops_[static_cast<std::size_t>(task.loop)];
    const int n = static_cast<int>(loop.vertices.size());
    auto pos = [&](int i) {
      return detail::vertexPosition(cx, loop.vertices[static_cast<std::size_t>(((i % n) + n) % n)]);
    };
    const detail::LoopSample& smp = task.smp;
    const int k = task.k;
    std::vector<int>& seen_stamp = sc.seen_stamp;
    int& stamp = sc.stamp;
    pcl::Indices& nn_indices = sc.nn_indices;
    std::vector<float>& nn_sqr = sc.nn_sqr;
    std::vector<int>& queue = sc.queue;
    std::vector<int>& escapes = sc.escapes;
    std::vector<Eigen::Vector3d>& comp_positions = sc.comp_positions;
    vol.loop = task.loop;
    vol.loop_vertex = smp.vertex;
    vol.arc_length = smp.arc;
    vol.search_radius = radius;
    vol.point = smp.vertex >= 0 ? pos(smp.edge)
                                : Eigen::Vector3d((1 - smp.t) * pos(smp.edge) +
                                                  smp.t * pos(smp.edge + 1));
    // Tangent: chord from k before to k after (centred on the vertex, or the edge).
    Eigen::Vector3d T = smp.vertex >= 0 ? Eigen::Vector3d(pos(smp.edge + k) - pos(smp.edge - k))
                                        : Eigen::Vector3d(pos(smp.edge + k) - pos(smp.edge + 1 - k));
    if (!(T.norm() > 0))
      T = pos(smp.edge + 1) - pos(smp.edge);
    vol.tangent = T.normalized();
    const Eigen::Vector3d& P = vol.point;
    const Eigen::Vector3d& TP = vol.tangent;

    // G_P is grown from P over K_d edges, keeping the vertices within lambda/2 of the
    // plane and within the search radius of P: only the component itself is touched.
    // A slab vertex beyond the radius that the component reaches is an escape (the
    // volume is then truncated).
    ++stamp;
    auto in_slab = [&](int v) {
      return std::abs((detail::vertexPosition(cx, v) - P).dot(TP)) <= half;
    };
    auto in_ball = [&](int v) { return (detail::vertexPosition(cx, v) - P).norm() <= radius; };
    // Seed: P's vertex, or for an interpolated P the nearer end of its edge in the slab,
    // else (both ends outside the slab) the slab point nearest to P in the ball.
    int seed = -1;
    if (smp.vertex >= 0)
      seed = loop.vertices[static_cast<std::size_t>(smp.vertex)];
    else {
      const int a0 = loop.vertices[static_cast<std::size_t>(smp.edge)];
      const int a1 = loop.vertices[static_cast<std::size_t>((smp.edge + 1) % n)];
      for (int c : smp.t <= 0.5 ? std::array<int, 2>{a0, a1} : std::array<int, 2>{a1, a0})
        if (seed < 0 && in_slab(c) && in_ball(c))
          seed = c;
      if (seed < 0) {
        PointT q;
        q.x = static_cast<float>(P.x());
        q.y = static_cast<float>(P.y());
        q.z = static_cast<float>(P.z());
        nn_indices.clear();
        nn_sqr.clear();
        searcher()->radiusSearch(q, radius, nn_indices, nn_sqr);
        double best = std::numeric_limits<double>::infinity();
        for (const auto idx : nn_indices) {
          if (idx < 0 || static_cast<std::size_t>(idx) >= cx.point_to_vertex.size())
            continue;
          const int v = cx.point_to_vertex[static_cast<std::size_t>(idx)];
          if (v < 0 || v >= nv || !in_slab(v))
            continue;
          const double d2 = (detail::vertexPosition(cx, v) - P).squaredNorm();
          if (d2 < best) {
            best = d2;
            seed = v;
          }
        }
      }
    }
    if (seed < 0)
      return false; // counted as skipped
    queue.clear();
    escapes.clear();
    comp_positions.clear();
    // With an extent limit, lower bounds of the component's diameter are kept while it
    // grows: the largest distance from the seed, and the largest distance between its
    // points extreme along 21 fixed directions (13 axes and diagonals of a cube, 8 in the
    // slab plane), within a fraction of a percent of the diameter for the rings and
    // plates that slabs cut from walls. Once one exceeds the limit the volume will be
    // rejected whatever the rest holds: the growth stops there (stopped_early) and the
    // hull is skipped. A component that completes below the limit is the same as without it.
    const bool limited = extent_limit_ > 0 && std::isfinite(extent_limit_);
    const Eigen::Vector3d ps = detail::vertexPosition(cx, seed);
    std::array<Eigen::Vector3d, 21> dirs;
    std::array<double, 21> lo, hi;
    std::array<int, 21> ilo{}, ihi{};
    int nd = 0;
    if (limited) {
      const Eigen::Vector3d u = vol.tangent.unitOrthogonal();
      const Eigen::Vector3d w2 = vol.tangent.cross(u);
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            // one of each pair +-(a, b, c): the first non-zero component positive
            const int first = a != 0 ? a : b != 0 ? b : c;
            if (first > 0)
              dirs[static_cast<std::size_t>(nd++)] = Eigen::Vector3d(a, b, c).normalized();
          }
      for (int q = 0; q < 8; ++q) {
        const double t = 3.14159265358979323846 * q / 8.0;
        dirs[static_cast<std::size_t>(nd++)] = std::cos(t) * u + std::sin(t) * w2;
      }
      lo.fill(std::numeric_limits<double>::infinity());
      hi.fill(-std::numeric_limits<double>::infinity());
    }
    double seed_bound = 0; // max |x - seed| over the component so far
    auto extremes_bound = [&]() {
      double lb = 0;
      std::array<int, 42> ext;
      for (int q = 0; q < nd; ++q) {
        ext[static_cast<std::size_t>(2 * q)] = ilo[static_cast<std::size_t>(q)];
        ext[static_cast<std::size_t>(2 * q + 1)] = ihi[static_cast<std::size_t>(q)];
      }
      for (int a = 0; a < 2 * nd; ++a)
        for (int b = a + 1; b < 2 * nd; ++b)
          lb = std::max(lb, (comp_positions[static_cast<std::size_t>(ext[static_cast<std::size_t>(a)])] -
                             comp_positions[static_cast<std::size_t>(ext[static_cast<std::size_t>(b)])]).norm());
      return lb;
    };
    std::size_t next_check = 64;
    bool stopped = false;
    // Breadth-first over the local copy (local ids; stamps are per local id).
    const int ls = lg.to_local[static_cast<std::size_t>(seed)];
    queue.push_back(ls);
    seen_stamp[static_cast<std::size_t>(ls)] = stamp;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int v = queue[head];
      const Eigen::Vector3d& xv = lg.pos[static_cast<std::size_t>(v)];
      comp_positions.push_back(xv);
      if (limited) {
        seed_bound = std::max(seed_bound, (xv - ps).norm());
        const int i = static_cast<int>(comp_positions.size()) - 1;
        for (int q = 0; q < nd; ++q) {
          const double d = dirs[static_cast<std::size_t>(q)].dot(xv);
          if (d < lo[static_cast<std::size_t>(q)]) {
            lo[static_cast<std::size_t>(q)] = d;
            ilo[static_cast<std::size_t>(q)] = i;
          }
          if (d > hi[static_cast<std::size_t>(q)]) {
            hi[static_cast<std::size_t>(q)] = d;
            ihi[static_cast<std::size_t>(q)] = i;
          }
        }
        if (seed_bound > extent_limit_ ||
            (comp_positions.size() >= next_check && extremes_bound() > extent_limit_)) {
          stopped = true;
          break;
        }
        if (comp_positions.size() >= next_check)
          next_check = comp_positions.size() + std::max<std::size_t>(64, comp_positions.size() / 8);
      }
      const int b = lg.offsets[static_cast<std::size_t>(v)];
      const int e = lg.offsets[static_cast<std::size_t>(v) + 1];
      for (int j = b; j < e; ++j) {
        const int w = lg.nbr[static_cast<std::size_t>(j)];
        const std::size_t ws = static_cast<std::size_t>(w);
        if (seen_stamp[ws] == stamp)
          continue;
        seen_stamp[ws] = stamp;
        const Eigen::Vector3d dw = lg.pos[ws] - P;
        if (!(std::abs(dw.dot(TP)) <= half))
          continue; // outside the slab
        if (!(dw.norm() <= radius)) {
          escapes.push_back(lg.to_global[ws]); // in the slab, but outside the ball
          continue;
        }
        queue.push_back(w);
      }
    }
    // The component (or, stopped early, the part grown: the vertices taken so far).
    queue.resize(comp_positions.size());
    for (int& v : queue)
      v = lg.to_global[static_cast<std::size_t>(v)];
    for (int v : queue) {
      const std::size_t vs = static_cast<std::size_t>(v);
      if (vp_off[vs + 1] > vp_off[vs])
        vol.slice_indices.insert(vol.slice_indices.end(), vp_idx.begin() + vp_off[vs],
                                 vp_idx.begin() + vp_off[vs + 1]);
      else if (cx.point_to_vertex.empty())
        vol.slice_indices.push_back(cx.vertex_to_point.empty()
                                        ? v
                                        : cx.vertex_to_point[vs]);
    }
    // Sorted (the indices are distinct: each input point belongs to one vertex). Large
    // slices through one bit per input index, read back in order; small ones sorted.
    std::vector<int>& si = vol.slice_indices;
    bool by_bits = si.size() * 8 > index_bound / 64;
    if (by_bits) {
      std::vector<std::uint64_t>& bits = sc.index_bits;
      bits.assign((index_bound + 63) / 64, 0);
      for (int idx : si) {
        if (idx < 0 || static_cast<std::size_t>(idx) >= index_bound) {
          by_bits = false;
          break;
        }
        bits[static_cast<std::size_t>(idx) >> 6] |= std::uint64_t(1) << (idx & 63);
      }
      std::vector<int>& sorted = sc.sorted_indices;
      sorted.clear();
      for (std::size_t w = 0; w < bits.size() && by_bits; ++w)
        for (std::uint64_t b = bits[w]; b; b &= b - 1)
          sorted.push_back(static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b))));
      by_bits = by_bits && sorted.size() == si.size();
      if (by_bits)
        si.swap(sorted);
    }
    if (!by_bits)
      std::sort(si.begin(), si.end());

    if (limited) {
      double lb = seed_bound;
      if (!stopped && !(lb > extent_limit_) && comp_positions.size() > 8)
        lb = std::max(lb, extremes_bound());
      else if (stopped)
        lb = std::max(lb, extremes_bound());
      if (lb > extent_limit_) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& x : comp_positions)
          mean += x;
        vol.hull_skipped = true;
        vol.stopped_early = stopped;
        vol.hull_dimension = -1;
        vol.center = mean / static_cast<double>(comp_positions.size());
        vol.extent = lb;
        vol.truncated = !stopped && !escapes.empty();
        vol.extent_lower_bound = lb;
        return true;
      }
    }
    HullGeometry hull = computeHullGeometry(comp_positions);
    vol.hull_vertices = std::move(hull.vertices);
    vol.hull_faces = std::move(hull.faces);
    vol.hull_dimension = hull.dimension;
    vol.center = hull.center;
    vol.extent = hull.extent;
    vol.volume = hull.volume;
    vol.truncated = !escapes.empty();
    vol.extent_lower_bound = vol.extent;
    for (int w : escapes) {
      const Eigen::Vector3d pw = detail::vertexPosition(cx, w);
      for (const Eigen::Vector3d& h : vol.hull_vertices)
        vol.extent_lower_bound = std::max(vol.extent_lower_bound, (pw - h).norm());
    }
    return true;
  };

  const std::size_t workers = std::min(detail::workerCount(threads_), tasks.size() / 4 + 1);
  auto run_range = [&](std::size_t w) {
    Scratch sc;
    sc.seen_stamp.assign(static_cast<std::size_t>(nv), -1);
    for (std::size_t i = w; i < tasks.size(); i += workers) // interleaved: neighbours cost alike
      made[i] = run_task(tasks[i], sc, results[i]) ? 1 : 0;
  };
  // Independent points (the search tree is only read); results keep the task order.
  detail::runWorkers(workers, run_range);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (made[i])
      volumes.push_back(std::move(results[i]));
    else
      ++num_skipped_;
  }
  deinitCompute();
  return true;
}

#define PCL_INSTANTIATE_LoopSliceVolume(T)                                           \
  template class PCL_LOOPS_EXPORTS pcl_loops::LoopSliceVolume<T>;
