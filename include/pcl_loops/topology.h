/*
 * pcl_loops — topology-based grasping of objects with handles.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl_loops/loop_complex.h>
#include <pcl_loops/pcl_loops_exports.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace pcl_loops {

/** \brief One H1 interval of the edge-length filtration of a complex.
 *  \a death is +Inf for a class still alive in the whole complex (an essential class:
 *  one of the g basis classes). Only intervals with death > birth are reported. */
struct PersistencePair
{
  double birth = 0.0;
  double death = std::numeric_limits<double>::infinity();
  /** \brief Edge id whose insertion creates the class. */
  int birth_edge = -1;
  /** \brief Triangle id whose insertion kills it, -1 when essential. */
  int death_triangle = -1;
};

/** \brief Z2 annotation of the edges of a complex (Busaryev et al. 2012).
 *
 * Every edge e gets a vector a(e) in Z2^g (g = rank H1), stored sparsely as the list of
 * its non-zero coordinates, such that for every 1-cycle z the sum of a(e) over the edges
 * of z is the coordinate vector of [z] in a basis of H1(K; Z2). Spanning-forest edges
 * have a(e) = 0. Computed with the persistence reduction of the triangles in filtration
 * order, which also gives the H1 barcode.
 */
struct PCL_LOOPS_EXPORTS Annotation
{
  /** \brief g = rank H1(K; Z2). */
  int rank = 0;
  /** \brief Sparse a(e): coordinates ids[offsets[e] .. offsets[e+1]), increasing. */
  std::vector<int> offsets;
  std::vector<int> ids;
  /** \brief Connected component of every vertex (0 .. num_components-1). */
  std::vector<int> vertex_component;
  int num_components = 0;
  /** \brief Basis class k lives in component class_component[k]; classes of one
   *  component are contiguous. */
  std::vector<int> class_component;
  /** \brief Edge creating basis class k (the essential class's birth edge). */
  std::vector<int> class_birth_edge;
  /** \brief H1 intervals with death > birth, sorted by birth then death. */
  std::vector<PersistencePair> pairs;
};

/** \brief Computes the annotation and the H1 barcode of \a complex. */
PCL_LOOPS_EXPORTS void
computeAnnotation(const LoopComplex& complex, Annotation& out);

/** \brief A loop of a shortest H1 basis: a closed cycle of complex edges. */
struct ShortLoop
{
  /** \brief Complex vertex ids in cycle order (the first is not repeated at the end),
   *  canonical: starting at the smallest id, towards the smaller of its neighbours. */
  std::vector<int> vertices;
  /** \brief Complex edge ids: edges[i] joins vertices[i] and vertices[(i+1) % n]. */
  std::vector<int> edges;
  /** \brief Sum of the edge lengths. */
  double length = 0.0;
  /** \brief Connected component of the complex the loop lies in. */
  int component = -1;
  /** \brief Root of the shortest-path tree the loop was found from. */
  int root = -1;
  /** \brief true: provably a loop of a shortest basis (with the other certified loops
   *  of its component, the shortest ones of such a basis). false only where the result
   *  is not exact: loops the approximate mode or a component stopped at the work limit
   *  chose without certifying them (ShortestBasisOptions::work_limit). With the
   *  others they are still a basis (whose i-th shortest loop is never shorter than a
   *  shortest basis's i-th). */
  bool certified = true;
};

/** \brief Options of computeShortestBasis(). */
struct ShortestBasisOptions
{
  /** \brief Exact (default): provably a shortest basis. false: approximate mode, roots
   *  restricted to \a approximate_roots landmarks per component (reported as such). */
  bool exact = true;
  /** \brief Landmark roots per component in approximate mode. */
  int approximate_roots = 32;
  /** \brief false: the plain exact method (a full shortest-path tree from every root,
   *  no pruning); for comparisons and tests only, it is quadratic. */
  bool pruning = true;
  /** \brief Components whose classes need more than this many 64-bit words run their
   *  first level with sparse class lists, then continue in the quotient by the classes
   *  it certified. Does not change the result, only time and memory (0: always). */
  std::size_t dense_words_max = 4;
  /** \brief Radius of the first, all-roots phase in units of the median edge length
   *  (0: automatic). Does not change the result, only the time. */
  double first_phase_radius = 0.0;
  /** \brief Worker threads for the roots of a level (0: one per hardware thread, at
   *  most 16; 1: the calling thread only). Roots are processed in fixed blocks whose
   *  results are merged in root order, so the basis is the same for every count. */
  int threads = 0;
  /** \brief Components with fewer vertices run on the calling thread only (their
   *  levels are too short to share). Does not change the result. */
  std::size_t parallel_min_vertices = 2048;
  /** \brief Components with at least this many vertices (and workers) trace their loops
   *  on the workers and start the trees with classes while the farthest-point chain
   *  still picks their roots; below, what the workers allocate in their own malloc
   *  arenas costs more peak memory (20-70 B per point at 4k points) than the overlap
   *  saves time. Does not change the result. */
  std::size_t overlap_min_vertices = 32768;
  /** \brief A first sparse level with at least this many roots is probed first from
   *  every 16th of them, and skipped when the probe shows that it would certify few of
   *  the component's classes (the next level, at twice its radius, certifies them).
   *  Does not change the result, only the time (0: always probe; SIZE_MAX: never). */
  std::size_t sparse_probe_min_roots = 1024;
  /** \brief Roots come from cocycle supports (every loop of a class not yet certified
   *  has an edge there); thinner supports mean fewer roots. With n >= 0, the annotation
   *  is first thinned by n passes of a greedy vertex relabelling (0: taken as it is);
   *  the sparse levels then take their roots from it alone, and dense levels with more
   *  than 8 classes add it to the shortest-path trees' cocycles (each class takes the
   *  thinnest). Negative: the trees' cocycles only. Does not change the result, only
   *  the time. */
  int cocycle_passes = 3;
  /** \brief On levels with more than 8 classes left (and on every level of components
   *  under 1024 vertices, which keep one tree), a root's tree stops short of the
   *  level's radius where its classes allow: a loop of a shortest basis is independent
   *  of all lighter cycles, so it pairs with some class j whose unit vector, expanded in
   *  the current greedy basis, needs a basis loop no lighter than itself; a root
   *  standing for classes J grows to the largest half-weight of those loops over J
   *  (when below the radius). Does not change the result, only the time (false: the
   *  full radius). */
  bool class_caps = true;
  /** \brief The search from each root leaves out the roots before it (in their fixed
   *  order) that were searched at least as far: a cycle is found from the first root
   *  on it whose search reaches it. On the sparse levels and on dense levels with more
   *  than 8 classes (or one tree). Does not change the result, only the time (false:
   *  every root searches the whole complex). */
  bool root_exclusion = true;
  /** \brief On levels with at most 8 classes left, first try to show the lightest
   *  candidates shortest by cut certificates: per class, a circle-valued potential
   *  (an integer orientation of a cocycle of the class, and distances with the arc
   *  weights |xy| - T z(x -> y)) proves every loop of the class at least T long, for
   *  one search over the vertices within T of the cocycle's support instead of one
   *  tree per root of the level. Loops within a relative 1e-10 of such a bound count as
   *  ties of it (the bound is shown up to rounding). false: the levels' root searches
   *  only. */
  bool cut_certificates = true;
  /** \brief Components with more vertices than this skip the cut certificates. Where a
   *  class's loops are all about as long (a torus's meridians, a handle's loops), the
   *  certificate's search converges slowly (walks that wrap around several times
   *  improve it a little each time): at 4000 points it halved the loop stage of the
   *  bench's torus at 8 x spacing; at 50k and 300k points it cost more than the levels'
   *  roots on the mug and on the 300k torus (bench/README.md, "Cut certificates"). */
  std::size_t cut_certificate_max_vertices = 16384;
  /** \brief Components with fewer vertices than this skip them too: their levels are
   *  cheap (one tree, few roots), and each certificate reads all of K_d's triangles to
   *  orient its cocycle (the bench's mug at 2 x spacing has hundreds of components). */
  std::size_t cut_certificate_min_vertices = 1024;
  /** \brief A level tries the certificates once (after cut_certificate_trigger_roots
   *  of its roots) when its
   *  searches so far project the rest of its roots to settle more than this many
   *  vertices per vertex of the component; they may then take half that, and shown,
   *  end the level. Negative: before every level's roots (for tests). */
  double cut_certificate_trigger = 16.0;
  /** \brief ... after this many of its roots (the first blocks, spread over the cover,
   *  are not all typical). */
  std::size_t cut_certificate_trigger_roots = 16;
  /** \brief Bounded work (0, the default: none). With w > 0, a component whose
   *  certification levels' root searches have settled more than w vertices per vertex
   *  of the component (counting its first trees) stops certifying at the next block of
   *  roots and takes the greedy basis of the candidates found so far: a basis of H1
   *  still (every loop a closed cycle of the complex, the classes independent), at least
   *  as long as a shortest one, its loops up to the last completed level's bound those
   *  of a shortest basis. The result then reports exact = false
   *  (ShortestBasisStats::work_limit_stops counts such components). Exact mode only. */
  double work_limit = 0.0;
};

/** \brief Work counters of a computeShortestBasis() run (for benchmarks). */
struct ShortestBasisStats
{
  std::size_t components_with_loops = 0;
  std::size_t phase1_roots = 0;
  std::size_t phase2_roots = 0;
  /** \brief Certification levels run (exact mode). */
  std::size_t levels = 0;
  /** \brief Roots skipped by the detour lower bound. */
  std::size_t skipped_roots = 0;
  /** \brief Roots skipped by the far-cut bound (distance to another representative's
   *  support of every class they stand for). */
  std::size_t far_skipped_roots = 0;
  /** \brief Roots skipped on few-class levels by per-class bounds: for each class they
   *  stand for, the far-cut bound or a detour bound from a nearby root's tree (grown a
   *  little past the level's radius) shows its walks to be longer than the level needs. */
  std::size_t class_skipped_roots = 0;
  /** \brief Roots whose trees stopped short of their level's radius by the class caps
   *  (see ShortestBasisOptions::class_caps). */
  std::size_t capped_roots = 0;
  /** \brief Root searches that left out an earlier root (a vertex they would otherwise
   *  have reached; see ShortestBasisOptions::root_exclusion). */
  std::size_t excluding_roots = 0;
  /** \brief First sparse levels probed (see ShortestBasisOptions::sparse_probe_min_roots),
   *  and of those skipped. */
  std::size_t sparse_probes = 0;
  std::size_t sparse_levels_skipped = 0;
  /** \brief Cut certificates (ShortestBasisOptions::cut_certificates): searches run,
   *  vertices they took from their queues, trees grown from the shorter walks they
   *  closed, loops they certified, and levels where they gave up. */
  std::size_t cut_runs = 0;
  std::size_t cut_settled = 0;
  std::size_t cut_trees = 0;
  std::size_t cut_certified = 0;
  std::size_t cut_failures = 0;
  /** \brief Levels that certificates ended before all their roots ran. */
  std::size_t cut_level_ends = 0;
  /** \brief Components that stopped certifying at ShortestBasisOptions::work_limit. */
  std::size_t work_limit_stops = 0;
  std::size_t settled_vertices = 0;
  std::size_t candidates = 0;
  double annotation_ms = 0.0;
  double search_ms = 0.0;
};

/** \brief Result of computeShortestBasis(). */
struct ShortestBasisResult
{
  /** \brief g = rank H1(K; Z2) = number of loops. */
  int rank = 0;
  /** \brief The basis, sorted by length. */
  std::vector<ShortLoop> loops;
  /** \brief The H1 barcode of the edge-length filtration up to d. */
  std::vector<PersistencePair> pairs;
  int num_components = 0;
  /** \brief true when computed in exact mode and no component stopped at the work
   *  limit: then provably a shortest basis. */
  bool exact = true;
  ShortestBasisStats stats;
};

/** \brief An exact shortest basis of H1(K; Z2) of \a complex.
 *
 * Annotations, then candidates from shortest-path trees (a cycle of a shortest basis
 * through vertex x is spanned by tree cycles of root x no longer than itself), the
 * shortest candidate per class, and the matroid greedy with exact Z2 elimination.
 * Exactness is kept under pruning: trees are radius-limited by half the longest loop of
 * a known basis, and the long classes are searched only from roots on the support of
 * cocycles that vanish on the classes already certified. All arithmetic is over Z2.
 */
PCL_LOOPS_EXPORTS void
computeShortestBasis(const LoopComplex& complex,
                     const ShortestBasisOptions& options,
                     ShortestBasisResult& out);

/** \brief Class of a 1-cycle (list of edge ids) under \a annotation, as a dense bit
 *  vector of rank() bits packed in 64-bit words (bit k of word k/64). */
PCL_LOOPS_EXPORTS std::vector<std::uint64_t>
cycleClass(const Annotation& annotation, const std::vector<int>& cycle_edges);

/** \brief Rank over Z2 of a set of bit vectors (rows), by Gaussian elimination. */
PCL_LOOPS_EXPORTS int
rankZ2(std::vector<std::vector<std::uint64_t>> rows);

} // namespace pcl_loops
