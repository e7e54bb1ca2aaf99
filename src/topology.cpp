/*
 * pcl_loops — Z2 annotations, H1 persistence and an exact shortest H1 basis.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Everything here is over Z2 and works on plain arrays (no PCL types).
 */
#include <pcl_loops/topology.h>

#include "boundary_reduction.h"
#include "radix_heap.h"
#include <pcl_loops/impl/workers.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <exception>
#include <queue>
#include <thread>
#include <utility>

namespace pcl_loops {

namespace {

using Word = std::uint64_t;
constexpr double kInf = std::numeric_limits<double>::infinity();
/** A worker's own value, on cache lines of its own: values of two workers side by side
 *  share a line, and every write by one then stalls the other's reads of it. (The
 *  searches' objects are aligned the same way: the main thread's, on its stack, had
 *  shared lines with what the other workers read, depending on where the stack began:
 *  the 300k-point torus at 8 x took 11.2-11.8 s instead of 8.4-8.6 s in its loop stage
 *  whenever the bench was given one more argument.) */
template <class T>
struct alignas(64) PerWorker
{
  T v{};
};
/** Roots per block of a certification level (see computeShortestBasis). */
constexpr std::size_t kRootBlock = 64;
/** Shortest-path trees whose cocycle representatives the levels choose from. */
constexpr int kTrees = 6;
/** Classes up to which a level uses several trees (each class then takes the thinnest of
 *  their cocycle representatives: fewer roots; the trees cost kTrees words per vertex per
 *  64 classes). */
constexpr int kTreeClasses = 128;
/** Classes up to which a level computes far-cut bounds (each class costs kTrees - 1
 *  distance runs per level, each over a band around a support). */
constexpr int kFarClasses = 64;
/** Classes up to which a level with corridors keeps per-class bounds for its roots. */
constexpr int kTrackedBits = 8;
/** How far past such a level's radius its roots' trees grow (a fraction of it): 0.03
 *  settled the fewest vertices on the bench's mugs among 0.015, 0.03, 0.05 and 0.1. */
constexpr double kBoundSlack = 0.03;
/** Roots per block on such levels: small, so that the bounds of a block reach the
 *  next soon (the roots go to the workers one by one). */
constexpr std::size_t kClassRootBlock = 8;
/** Sparse levels run at radius rho0, 2 rho0, ... up to this many rho0. */
constexpr double kSparseLevels = 4.5;
/** The first sparse level's probe takes every kSparseSample-th root (see
 *  ShortestBasisOptions::sparse_probe_min_roots). */
constexpr std::size_t kSparseSample = 16;
/** The dense levels add the relabelled annotation (CocycleLabels) to the trees'
 *  cocycle representatives while they have more classes than this (on fewer, the
 *  corridors and far cuts of the trees' own cuts pay more than a thinner support). */
constexpr int kLabelledMinClasses = 8;
/** Classes up to which a level may try cut certificates (CutCertificate), and how many
 *  certificate searches it runs before it gives up on them. */
constexpr int kCutClasses = 8;
constexpr int kCutRounds = 32;
/** Work limits of the cut certificates, in vertices taken from their queues per vertex of
 *  the component: per search, and over one class space's searches (a search that has
 *  not converged by then gives up, and the level's roots run). */
constexpr std::size_t kCutRunPasses = 8;
constexpr std::size_t kCutPasses = 32;
/** A certificate runs at T = (1 - kCutMargin) times the lightest candidate, so that
 *  walks as long as that one weigh a little more than 0 (not 0 up to rounding). */
constexpr double kCutMargin = 1e-12;
/** Loops within this relative length of a certificate's bound count as ties of it: the
 *  bound is shown up to rounding, and is then (1 - 1e-12 - rounding) times the loop. */
constexpr double kCutTol = 1e-10;
/** Loops' trees (distinct roots) from which the tracing runs on the workers. */
constexpr std::size_t kTraceParallelGroups = 32;

double
msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
      .count();
}

using detail::UnionFind;
using detail::xorSorted;

/** Runs f(t, begin, end) for \a threads contiguous slices of [0, n) (slice t on worker t,
 *  slice 0 on the calling thread); see detail::runWorkers. */
template <typename F>
void
runSlices(std::size_t threads, std::size_t n, F&& f)
{
  const std::size_t t_count = std::max<std::size_t>(1, std::min(threads, n));
  detail::runWorkers(t_count, [&](std::size_t t) { f(t, n * t / t_count, n * (t + 1) / t_count); });
}

/** f(t, i) for i in [0, n) on up to \a threads workers, each taking the next i as it
 *  becomes free (for items of very unequal cost; f must not depend on which worker
 *  runs which item beyond per-worker scratch). */
template <typename F>
void
runDynamic(std::size_t threads, std::size_t n, F&& f)
{
  const std::size_t t_count = std::max<std::size_t>(1, std::min(threads, n));
  std::atomic<std::size_t> next{0};
  detail::runWorkers(t_count, [&](std::size_t t) {
    for (std::size_t i = next.fetch_add(1, std::memory_order_relaxed); i < n;
         i = next.fetch_add(1, std::memory_order_relaxed))
      f(t, i);
  });
}

} // namespace

// ============================================================== reduction

namespace detail {

void
xorSorted(const int* a, std::size_t na, const int* b, std::size_t nb, std::vector<int>& out)
{
  out.clear();
  std::size_t i = 0, j = 0;
  while (i < na && j < nb) {
    if (a[i] < b[j])
      out.push_back(a[i++]);
    else if (b[j] < a[i])
      out.push_back(b[j++]);
    else {
      ++i;
      ++j;
    }
  }
  out.insert(out.end(), a + i, a + na);
  out.insert(out.end(), b + j, b + nb);
}

void
BoundaryReduction::compute(const LoopComplex& c, UnionFind& uf, const std::vector<char>* positive)
{
  const std::size_t m = c.edges.size();
  nt_index.assign(m, -1);
  nt_edge.clear();
  tree_edges.clear();
  for (std::size_t e = 0; e < m; ++e) {
    if (uf.unite(c.edges[e].u, c.edges[e].v))
      tree_edges.push_back(static_cast<int>(e));
    else {
      nt_index[e] = static_cast<int>(nt_edge.size());
      nt_edge.push_back(static_cast<int>(e));
    }
  }
  const std::size_t k = nt_edge.size();
  // Reduced columns live in one arena (most are 1-3 entries long).
  red_data.clear();
  red_off.assign(k, -1);
  red_len.assign(k, 0);
  killer.assign(k, -1);
  std::vector<int> col, tmp;
  // A column that stays long through many additions (the few positive triangles the
  // clearing misses reduce to zero through hundreds of additions of long columns)
  // continues in a dense bit vector
  // over the non-tree indices: an addition then flips the added column's bits instead of
  // merging two lists, and the next pivot is the highest set bit below the last one.
  // PCL_LOOPS_DENSE_COLUMN=N (for tests): every column longer than N entries goes dense
  // at its first addition.
  std::size_t kDenseColumn = 256, kDenseAfter = 16;
  if (const char* env = std::getenv("PCL_LOOPS_DENSE_COLUMN")) {
    kDenseColumn = static_cast<std::size_t>(std::strtoul(env, nullptr, 10));
    kDenseAfter = 0;
  }
  std::vector<std::uint64_t> dense;
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    if (positive && (*positive)[t])
      continue;
    col.clear();
    for (int e : c.triangles[t]) {
      const int q = nt_index[static_cast<std::size_t>(e)];
      if (q >= 0)
        col.push_back(q);
    }
    std::sort(col.begin(), col.end());
    std::size_t additions = 0;
    while (!col.empty()) {
      int low = col.back();
      if (killer[static_cast<std::size_t>(low)] < 0)
        break;
      if (col.size() > kDenseColumn && ++additions > kDenseAfter) {
        if (dense.empty())
          dense.assign((k + 63) / 64, 0);
        std::size_t min_word = static_cast<std::size_t>(col.front()) >> 6;
        for (int q : col)
          dense[static_cast<std::size_t>(q) >> 6] ^= std::uint64_t(1) << (q & 63);
        bool zero = false;
        while (killer[static_cast<std::size_t>(low)] >= 0) {
          const int* r = red_data.data() + red_off[static_cast<std::size_t>(low)];
          const int rn = red_len[static_cast<std::size_t>(low)];
          for (int i = 0; i < rn; ++i)
            dense[static_cast<std::size_t>(r[i]) >> 6] ^= std::uint64_t(1) << (r[i] & 63);
          min_word = std::min(min_word, static_cast<std::size_t>(r[0]) >> 6);
          // Bit low is cleared (it is r's pivot) and nothing above it is set.
          std::size_t w = static_cast<std::size_t>(low) >> 6;
          while (dense[w] == 0 && w > min_word)
            --w;
          if (dense[w] == 0) {
            zero = true;
            break;
          }
          low = static_cast<int>(w * 64 + 63 - static_cast<std::size_t>(__builtin_clzll(dense[w])));
        }
        col.clear();
        if (!zero)
          for (std::size_t w = min_word; w <= static_cast<std::size_t>(low) >> 6; ++w) {
            for (std::uint64_t b = dense[w]; b; b &= b - 1)
              col.push_back(static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b))));
            dense[w] = 0;
          }
        break;
      }
      xorSorted(col.data(), col.size(), red_data.data() + red_off[static_cast<std::size_t>(low)],
                static_cast<std::size_t>(red_len[static_cast<std::size_t>(low)]), tmp);
      col.swap(tmp);
    }
    if (col.empty())
      continue; // creates a 2-cycle
    const int low = col.back();
    killer[static_cast<std::size_t>(low)] = static_cast<int>(t);
    red_off[static_cast<std::size_t>(low)] = static_cast<int>(red_data.size());
    red_len[static_cast<std::size_t>(low)] = static_cast<int>(col.size());
    red_data.insert(red_data.end(), col.begin(), col.end());
  }
}

void
BoundaryReduction::barcode(const LoopComplex& c, std::vector<PersistencePair>& pairs) const
{
  pairs.clear();
  for (std::size_t q = 0; q < nt_edge.size(); ++q) {
    PersistencePair p;
    p.birth_edge = nt_edge[q];
    p.birth = c.edges[static_cast<std::size_t>(nt_edge[q])].length;
    if (killer[q] >= 0) {
      p.death_triangle = killer[q];
      p.death = c.triangleFiltration(static_cast<std::size_t>(killer[q]));
      if (!(p.death > p.birth))
        continue;
    }
    pairs.push_back(p);
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
    if (x.birth != y.birth)
      return x.birth < y.birth;
    if (x.death != y.death)
      return x.death < y.death;
    return x.birth_edge < y.birth_edge;
  });
  pairs.shrink_to_fit();
}

} // namespace detail

// ============================================================== annotation + barcode

void
computeAnnotation(const LoopComplex& c, Annotation& out)
{
  out = Annotation();
  const std::size_t n = c.numVertices();
  const std::size_t m = c.edges.size();

  // 1.-2. Spanning forest in filtration order (tree edges get a(e) = 0) and the
  //        persistence reduction of the triangles (see boundary_reduction.h).
  //        With the tetrahedra at hand, positive triangles are found first by the dual
  //        union-find (every tetrahedron of K_d and one "outside" for all the rest, a
  //        coarser partition than the true complement's, so a triangle it calls
  //        positive is positive) and skipped ("clearing"): their columns would reduce
  //        to zero, and they are most of the reduction's work.
  UnionFind uf(n);
  detail::BoundaryReduction red;
  std::vector<char> positive;
  const auto t_pos = std::chrono::steady_clock::now();
  const bool cleared = detail::positiveTriangles(c, positive);
  const auto t_red = std::chrono::steady_clock::now();
  red.compute(c, uf, cleared ? &positive : nullptr);
  if (std::getenv("PCL_LOOPS_DEBUG")) {
    std::size_t flagged = 0, negative = 0;
    for (char p : positive)
      flagged += p != 0;
    for (int kq : red.killer)
      negative += kq >= 0;
    std::fprintf(stderr, "  annotation: %zu triangles, %zu negative, %zu positive flagged, %zu positive unflagged, dual union-find %.1f ms, reduction %.1f ms\n",
                 c.triangles.size(), negative, flagged, c.triangles.size() - negative - flagged,
                 std::chrono::duration<double, std::milli>(t_red - t_pos).count(), msSince(t_red));
  }
  positive = std::vector<char>();
  const std::vector<int>& nt_index = red.nt_index;
  const std::vector<int>& nt_edge = red.nt_edge;
  const std::vector<int>& red_data = red.red_data;
  const std::vector<int>& red_off = red.red_off;
  const std::vector<int>& red_len = red.red_len;
  const std::vector<int>& killer = red.killer;
  const std::size_t k = nt_edge.size();
  std::vector<int> tmp;
  out.vertex_component.assign(n, -1);
  {
    std::vector<int> root_id(n, -1);
    for (std::size_t v = 0; v < n; ++v) {
      const int r = uf.find(static_cast<int>(v));
      if (root_id[static_cast<std::size_t>(r)] < 0)
        root_id[static_cast<std::size_t>(r)] = out.num_components++;
      out.vertex_component[v] = root_id[static_cast<std::size_t>(r)];
    }
  }

  // 3. Essential classes: non-tree edges never killed. Numbered by (component, birth).
  std::vector<int> essential;
  for (std::size_t q = 0; q < k; ++q)
    if (killer[q] < 0)
      essential.push_back(static_cast<int>(q));
  auto comp_of_nt = [&](int q) {
    return out.vertex_component[static_cast<std::size_t>(
        c.edges[static_cast<std::size_t>(nt_edge[static_cast<std::size_t>(q)])].u)];
  };
  std::stable_sort(essential.begin(), essential.end(),
                   [&](int a, int b) { return comp_of_nt(a) < comp_of_nt(b); });
  out.rank = static_cast<int>(essential.size());
  std::vector<int> generator(k, -1);
  for (std::size_t g = 0; g < essential.size(); ++g) {
    generator[static_cast<std::size_t>(essential[g])] = static_cast<int>(g);
    out.class_component.push_back(comp_of_nt(essential[g]));
    out.class_birth_edge.push_back(nt_edge[static_cast<std::size_t>(essential[g])]);
  }

  // 4. Annotations: a(essential) = its unit vector; a(p) of a killed edge p is the sum of
  //    a over the rest of its reduced column (a boundary, so its total is zero). All
  //    entries of that column are older than p, so a single pass in edge order (which
  //    is non-tree order) resolves them, written straight into the CSR.
  out.offsets.assign(m + 1, 0);
  std::vector<int> acc;
  for (std::size_t e = 0; e < m; ++e) {
    const int q = nt_index[e];
    if (q >= 0) {
      if (generator[static_cast<std::size_t>(q)] >= 0)
        out.ids.push_back(generator[static_cast<std::size_t>(q)]);
      else {
        acc.clear();
        const int* col_q = red_data.data() + red_off[static_cast<std::size_t>(q)];
        for (int i = 0; i < red_len[static_cast<std::size_t>(q)]; ++i) {
          const int r = col_q[i];
          if (r == q)
            continue;
          const std::size_t re = static_cast<std::size_t>(nt_edge[static_cast<std::size_t>(r)]);
          const int n_r = out.offsets[re + 1] - out.offsets[re];
          if (n_r == 0)
            continue;
          xorSorted(acc.data(), acc.size(), out.ids.data() + out.offsets[re],
                    static_cast<std::size_t>(n_r), tmp);
          acc.swap(tmp);
        }
        out.ids.insert(out.ids.end(), acc.begin(), acc.end());
      }
    }
    out.offsets[e + 1] = static_cast<int>(out.ids.size());
  }
  out.ids.shrink_to_fit();

  // 5. Barcode.
  red.barcode(c, out.pairs);
}

std::vector<std::uint64_t>
cycleClass(const Annotation& a, const std::vector<int>& cycle_edges)
{
  std::vector<std::uint64_t> bits(static_cast<std::size_t>((a.rank + 63) / 64), 0);
  for (int e : cycle_edges)
    for (int i = a.offsets[static_cast<std::size_t>(e)]; i < a.offsets[static_cast<std::size_t>(e) + 1]; ++i) {
      const int g = a.ids[static_cast<std::size_t>(i)];
      bits[static_cast<std::size_t>(g / 64)] ^= (std::uint64_t(1) << (g % 64));
    }
  return bits;
}

int
rankZ2(std::vector<std::vector<std::uint64_t>> rows)
{
  int rank = 0;
  std::size_t words = 0;
  for (const auto& r : rows)
    words = std::max(words, r.size());
  for (auto& r : rows)
    r.resize(words, 0);
  std::size_t next = 0;
  for (std::size_t bit = 0; bit < words * 64 && next < rows.size(); ++bit) {
    const std::size_t w = bit / 64;
    const std::uint64_t mask = std::uint64_t(1) << (bit % 64);
    std::size_t piv = next;
    while (piv < rows.size() && !(rows[piv][w] & mask))
      ++piv;
    if (piv == rows.size())
      continue;
    std::swap(rows[piv], rows[next]);
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (r != next && (rows[r][w] & mask))
        for (std::size_t x = 0; x < words; ++x)
          rows[r][x] ^= rows[next][x];
    ++next;
    ++rank;
  }
  return rank;
}

// ============================================================== shortest basis

namespace {

/** Incremental Z2 echelon form over W-word vectors (pivot = highest set bit). */
class Echelon
{
public:
  explicit Echelon(std::size_t words, std::size_t bits) : w_(words), pivot_row_(bits, -1) {}

  /** Reduces \a v in place; returns true when the remainder is non-zero. */
  bool
  reduce(Word* v) const
  {
    for (std::size_t wi = w_; wi-- > 0;) {
      while (v[wi]) {
        const int b = 63 - __builtin_clzll(v[wi]);
        const int bit = static_cast<int>(wi * 64) + b;
        const int r = pivot_row_[static_cast<std::size_t>(bit)];
        if (r < 0)
          return true;
        const Word* row = &rows_[static_cast<std::size_t>(r) * w_];
        for (std::size_t x = 0; x <= wi; ++x)
          v[x] ^= row[x];
      }
    }
    return false;
  }

  /** Adds a reduced, non-zero vector. */
  void
  add(const Word* v)
  {
    std::size_t wi = w_;
    while (wi-- > 0 && !v[wi]) {
    }
    const int bit = static_cast<int>(wi * 64) + (63 - __builtin_clzll(v[wi]));
    pivot_row_[static_cast<std::size_t>(bit)] = static_cast<int>(rank_++);
    rows_.insert(rows_.end(), v, v + w_);
  }

  /** True when \a v (not modified) is outside the span. */
  bool
  independent(const Word* v, std::vector<Word>& scratch) const
  {
    scratch.assign(v, v + w_);
    return reduce(scratch.data());
  }

  std::size_t
  rank() const
  {
    return rank_;
  }

  /** The rows as increasing id lists, and pivot id -> row. */
  void
  toSparse(std::vector<std::vector<int>>& rows, std::vector<int>& pivot_row) const
  {
    rows.assign(rank_, {});
    for (std::size_t r = 0; r < rank_; ++r)
      for (std::size_t x = 0; x < w_; ++x)
        for (Word bits = rows_[r * w_ + x]; bits; bits &= bits - 1)
          rows[r].push_back(static_cast<int>(x * 64) + __builtin_ctzll(bits));
    pivot_row = pivot_row_;
  }

private:
  std::size_t w_;
  std::size_t rank_ = 0;
  std::vector<Word> rows_;
  std::vector<int> pivot_row_;
};

struct Candidate
{
  double weight = kInf;
  int root = -1; // local vertex ids
  int u = -1;
  int v = -1;
  int edge = -1; // local edge id of the closing edge
  int context = -1; // the root exclusion its search ran with (see ExclusionContext), or -1
};

/** A level's root exclusion, kept for tracing: its searched roots with their places in
 *  the level's root order and their radii (TreeSearch::exclude). */
struct ExclusionEntry
{
  int vertex;
  int rank;
  double radius;
};
using ExclusionContext = std::vector<ExclusionEntry>;

/** Open-addressing map: class (W words, non-zero) -> shortest candidate. */
class alignas(64) CandidatePool
{
public:
  explicit CandidatePool(std::size_t words) : w_(words) { rehash(64); }

  void
  offer(const Word* key, const Candidate& c)
  {
    if ((size_ + 1) * 2 > cap_)
      rehash(cap_ * 2);
    std::size_t h = hash(key) & (cap_ - 1);
    while (true) {
      Candidate& slot = vals_[h];
      Word* k = &keys_[h * w_];
      if (slot.root < 0) {
        std::memcpy(k, key, w_ * sizeof(Word));
        slot = c;
        ++size_;
        return;
      }
      if (std::memcmp(k, key, w_ * sizeof(Word)) == 0) {
        // The lightest, ties by root and edge: the pool does not depend on the order
        // of the offers (nor on which worker made them).
        if (c.weight < slot.weight ||
            (c.weight == slot.weight && (c.root < slot.root || (c.root == slot.root && c.edge < slot.edge))))
          slot = c;
        return;
      }
      h = (h + 1) & (cap_ - 1);
    }
  }

  template <typename F>
  void
  forEach(F f) const
  {
    for (std::size_t i = 0; i < cap_; ++i)
      if (vals_[i].root >= 0)
        f(&keys_[i * w_], vals_[i]);
  }

  std::size_t
  size() const
  {
    return size_;
  }

private:
  std::size_t
  hash(const Word* key) const
  {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = 0; i < w_; ++i) {
      h ^= key[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 31));
  }

  void
  rehash(std::size_t cap)
  {
    std::vector<Word> old_keys;
    std::vector<Candidate> old_vals;
    old_keys.swap(keys_);
    old_vals.swap(vals_);
    const std::size_t old_cap = cap_;
    cap_ = cap;
    keys_.assign(cap_ * w_, 0);
    vals_.assign(cap_, Candidate());
    size_ = 0;
    for (std::size_t i = 0; i < old_cap; ++i)
      if (old_vals[i].root >= 0)
        offer(&old_keys[i * w_], old_vals[i]);
  }

  std::size_t w_;
  std::size_t cap_ = 0;
  std::size_t size_ = 0;
  std::vector<Word> keys_;
  std::vector<Candidate> vals_;
};

/** One connected component with g > 0, in local numbering. */
struct Component
{
  std::vector<int> vertices;      // local -> global vertex
  std::vector<int> offsets;       // local CSR
  struct Arc
  {
    int to;     // neighbour (local)
    int edge;   // local edge id
    double len; // edge length
  };
  std::vector<Arc> arcs;          // local CSR, one cache line per four arcs
  std::vector<int> edge_global;   // local edge -> global edge (empty: the identity)
  // Local edge -> sparse annotation (local class ids): ann_ids[ann_off[le] ..
  // ann_off[le + 1]). The arrays are the complex's annotation itself when the component
  // has every edge and the classes from 0 (no copy), else ann_offsets / ann_ids here.
  const int* ann_off = nullptr;
  const int* ann_id = nullptr;
  std::size_t num_edges = 0;
  std::vector<int> ann_offsets;
  std::vector<int> ann_ids;
  // One bit per local edge: its annotation is not empty. Most are empty; this array is
  // small enough to stay in cache, the offsets above are not (edges are in filtration
  // order, the searches walk them in space order).
  std::vector<std::uint64_t> ann_nonzero;
  int g = 0;
  std::size_t words = 0;

  // Move-only: ann_off / ann_id may point into this component's own vectors, which a
  // copy would leave them pointing at (a move keeps the vectors' buffers).
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  Component(Component&&) = default;
  Component& operator=(Component&&) = default;

  /** Reads the annotation from ann_offsets / ann_ids (refreshNonzero after). */
  void
  useOwnAnnotation()
  {
    num_edges = ann_offsets.empty() ? 0 : ann_offsets.size() - 1;
    ann_off = ann_offsets.data();
    ann_id = ann_ids.data();
  }
  /** The annotation of local edge \a le: ids [first, first + second). */
  std::pair<const int*, std::size_t>
  annotation(int le) const
  {
    const std::size_t e = static_cast<std::size_t>(le);
    return {ann_id + ann_off[e], static_cast<std::size_t>(ann_off[e + 1] - ann_off[e])};
  }
  void
  refreshNonzero()
  {
    ann_nonzero.assign((num_edges + 63) / 64, 0);
    for (std::size_t le = 0; le < num_edges; ++le)
      if (ann_off[le + 1] > ann_off[le])
        ann_nonzero[le >> 6] |= std::uint64_t(1) << (le & 63);
  }
  int
  globalEdge(int le) const
  {
    return edge_global.empty() ? le : edge_global[static_cast<std::size_t>(le)];
  }
  bool
  hasAnnotation(int le) const
  {
    return (ann_nonzero[static_cast<std::size_t>(le) >> 6] >> (le & 63)) & 1;
  }
};

using detail::RadixHeap;

/** Lower bound h(x) on the rest of a closed walk through the root r and x that a level
 *  needs r for: min over the classes j that r stands for of
 *  max over far representatives t of D_j^t(x) + D_j^t(r), where D_j^t = distance to the
 *  ends of that representative's support of bit j (a walk with bit j meets it). */
struct alignas(64) PrunePotential
{
  // One group per class j: D_j^t for its far representatives t interleaved per vertex
  // (stride values at x * stride, one cache line where separate arrays took one each).
  struct Group
  {
    const float* values;
    std::size_t stride;
    std::size_t at_begin; // D_j^t(r) in at_root[at_begin, at_begin + stride)
  };
  std::vector<Group> groups;
  std::vector<double> at_root; // D_j^t(r)
  void
  prefetch(int x) const
  {
    for (const Group& g : groups)
      __builtin_prefetch(g.values + static_cast<std::size_t>(x) * g.stride);
  }
  double
  operator()(int x) const
  {
    double h = kInf;
    for (const Group& g : groups) {
      const float* v = g.values + static_cast<std::size_t>(x) * g.stride;
      const double* a = at_root.data() + g.at_begin;
      double m = 0;
      for (std::size_t k = 0; k < g.stride; ++k)
        m = std::max(m, static_cast<double>(v[k]) + a[k]);
      h = std::min(h, m);
    }
    return h;
  }
};

/** Radius-limited Dijkstra with accumulated classes, reusable across roots. */
class alignas(64) TreeSearch
{
public:
  /** \a heap: a priority queue shared with the other searches of the same worker
   *  (they run one at a time; nullptr: its own). */
  explicit TreeSearch(const Component& comp, RadixHeap* heap = nullptr)
    : c_(comp)
    , n_(comp.vertices.size())
    , dist_(n_, kInf)
    , parent_edge_(n_, -1)
    , parent_(n_, -1)
    , slot_(n_, -1)
    , heap_(heap ? *heap : own_heap_)
  {}
  TreeSearch(const TreeSearch&) = delete;
  TreeSearch& operator=(const TreeSearch&) = delete;

  /** Grows the tree of \a root up to \a radius (inclusive), offering every non-tree edge
   *  between settled vertices with a non-zero class to \a pool. \a radius may shrink
   *  while running through \a current_radius (nullptr: fixed). Without a pool, \a cap
   *  (optional, per vertex) stops the tree where it is no shorter than cap: the tree then
   *  covers exactly the vertices closer to the root than cap, with their distances (every
   *  vertex on a shortest path to such a vertex is one too when cap is 1-Lipschitz, as a
   *  distance to a vertex set is). Returns settled count. */
  std::size_t
  run(int root, double radius, CandidatePool* pool, const double* current_radius,
      std::size_t* candidates, const PrunePotential* prune = nullptr, const double* cap = nullptr)
  {
    reset();
    best_weight_ = kInf;
    blocked_ = false;
    for (int j = 0; j < track_bits_; ++j)
      best_bit_[static_cast<std::size_t>(j)] = kInf;
    const std::size_t W = c_.words;
    heap_.clear();
    dist_[static_cast<std::size_t>(root)] = 0.0;
    touched_.push_back(root);
    heap_.push(0.0, root);
    key_.assign(W, Word(0));
    std::size_t settled = 0;
    while (!heap_.empty()) {
      const auto top = heap_.pop();
      const int v = top.second;
      const std::size_t vs = static_cast<std::size_t>(v);
      if (top.first > dist_[vs] || slot_[vs] >= 0)
        continue;
      const double lim = current_radius ? std::min(radius, *current_radius) : radius;
      if (top.first > lim)
        break;
      // Settle v: its class is the parent's plus the annotation of the parent edge.
      slot_[vs] = static_cast<int>(order_.size());
      order_.push_back(v);
      ++settled;
      if (stop_left_ > 0 && stop_mark_[vs] && --stop_left_ == 0)
        break; // runUntil: every target settled
      if (!pool) {
        // Tree only (tracing): no classes, no candidates.
        const double dv0 = dist_[vs];
        for (int i = c_.offsets[vs]; i < c_.offsets[vs + 1]; ++i) {
          const int w = c_.arcs[static_cast<std::size_t>(i)].to;
          const std::size_t ws = static_cast<std::size_t>(w);
          if (slot_[ws] >= 0)
            continue;
          const double nd = dv0 + c_.arcs[static_cast<std::size_t>(i)].len;
          if (nd > lim || !(nd < dist_[ws]) || (cap && !(nd < cap[ws])))
            continue;
          if (leftOut(ws))
            continue;
          if (dist_[ws] == kInf)
            touched_.push_back(w);
          dist_[ws] = nd;
          parent_[ws] = v;
          parent_edge_[ws] = c_.arcs[static_cast<std::size_t>(i)].edge;
          heap_.push(nd, w);
        }
        continue;
      }
      if (classes_.size() < order_.size() * W)
        classes_.resize(std::max(order_.size() * W, 2 * classes_.size()));
      Word* pv = &classes_[static_cast<std::size_t>(slot_[vs]) * W];
      if (parent_[vs] >= 0) {
        const Word* pp = &classes_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(parent_[vs])]) * W];
        std::memcpy(pv, pp, W * sizeof(Word));
        xorAnnotation(parent_edge_[vs], pv);
      }
      else
        std::fill(pv, pv + W, Word(0));
      const double dv = dist_[vs];
      // What the loop below reads of the neighbours, asked for first (their loads
      // then overlap instead of waiting one after the other).
      for (int i = c_.offsets[vs]; i < c_.offsets[vs + 1]; ++i) {
        const std::size_t ws = static_cast<std::size_t>(c_.arcs[static_cast<std::size_t>(i)].to);
        __builtin_prefetch(&slot_[ws]);
        __builtin_prefetch(&dist_[ws]);
        if (prune)
          prune->prefetch(static_cast<int>(ws));
      }
      for (int i = c_.offsets[vs]; i < c_.offsets[vs + 1]; ++i) {
        const int w = c_.arcs[static_cast<std::size_t>(i)].to;
        const std::size_t ws = static_cast<std::size_t>(w);
        const int e = c_.arcs[static_cast<std::size_t>(i)].edge;
        if (slot_[ws] >= 0) {
          // Both ends settled: a non-tree edge closes a candidate cycle.
          if (pool && e != parent_edge_[vs]) {
            const Word* pw = &classes_[static_cast<std::size_t>(slot_[ws]) * W];
            Word any = 0;
            if (W == 1) {
              key_[0] = pv[0] ^ pw[0];
              xorAnnotation(e, key_.data());
              any = key_[0];
            }
            else {
              for (std::size_t x = 0; x < W; ++x)
                key_[x] = pv[x] ^ pw[x];
              xorAnnotation(e, key_.data());
              for (std::size_t x = 0; x < W; ++x)
                any |= key_[x];
            }
            if (any) {
              Candidate cand;
              cand.weight = dv + c_.arcs[static_cast<std::size_t>(i)].len + dist_[ws];
              cand.root = root;
              cand.u = w;
              cand.v = v;
              cand.edge = e;
              cand.context = ex_context_;
              pool->offer(key_.data(), cand);
              best_weight_ = std::min(best_weight_, cand.weight);
              for (Word bits = track_bits_ > 0 ? key_[0] : Word(0); bits; bits &= bits - 1) {
                const std::size_t j = static_cast<std::size_t>(__builtin_ctzll(bits));
                best_bit_[j] = std::min(best_bit_[j], cand.weight);
              }
              if (candidates)
                ++*candidates;
            }
          }
          continue;
        }
        const double nd = dv + c_.arcs[static_cast<std::size_t>(i)].len;
        if (nd > lim || !(nd < dist_[ws]))
          continue; // never settled in this run, or not shorter
        if (leftOut(ws))
          continue;
        // Outside the corridor: no walk through w that this root is needed for is
        // within 2 lim (and none of the tree paths to such walks passes w: the bound
        // only grows along shortest paths, h being 1-Lipschitz).
        if (prune && nd + (*prune)(w) > 2 * lim)
          continue;
        if (dist_[ws] == kInf)
          touched_.push_back(w);
        dist_[ws] = nd;
        parent_[ws] = v;
        parent_edge_[ws] = e;
        heap_.push(nd, w);
        // Its arcs are read when it is settled, often soon (it joins the wave front).
        __builtin_prefetch(&c_.arcs[static_cast<std::size_t>(c_.offsets[ws])]);
      }
    }
    return settled;
  }

  /** A plain tree (no classes) of \a root, grown until every vertex of \a targets is
   *  settled or the radius is reached. It is the settled part of the tree of any larger
   *  radius (Dijkstra settles in the same order however far it goes on), so its paths
   *  to the targets are that tree's paths. Returns the settled count. */
  std::size_t
  runUntil(int root, double radius, const std::vector<int>& targets)
  {
    stop_mark_.resize(n_, 0);
    stop_left_ = 0;
    for (int t : targets)
      if (!stop_mark_[static_cast<std::size_t>(t)]) {
        stop_mark_[static_cast<std::size_t>(t)] = 1;
        ++stop_left_;
      }
    const std::size_t settled = run(root, radius, nullptr, nullptr, nullptr);
    for (int t : targets)
      stop_mark_[static_cast<std::size_t>(t)] = 0;
    stop_left_ = 0;
    return settled;
  }

  /** Settled vertices of the last run, in order. */
  const std::vector<int>&
  settledOrder() const
  {
    return order_;
  }
  /** Weight of the lightest candidate (non-zero class) of the last run. By Horton's
   *  argument from the root, it is the length of the shortest closed walk through the
   *  root with a non-zero class when that is at most twice the radius. */
  double
  bestWeight() const
  {
    return best_weight_;
  }
  /** From the next run on, also the lightest candidate with class bit j, for the bits
   *  j < \a bits of a one-word class space (at most kTrackedBits; 0: off). */
  void
  trackBits(int bits)
  {
    track_bits_ = bits;
  }
  /** The lightest candidate of the last run whose class has bit j (trackBits): by
   *  Horton's argument from the root, the shortest closed walk through the root with
   *  bit j when that is at most twice the radius (and, with a corridor, j is one of the
   *  classes the corridor keeps). */
  double
  bestWeightWithBit(int j) const
  {
    return best_bit_[static_cast<std::size_t>(j)];
  }

  const Word*
  classOf(int v) const
  {
    const int s = slot_[static_cast<std::size_t>(v)];
    return s < 0 ? nullptr : &classes_[static_cast<std::size_t>(s) * c_.words];
  }
  double
  dist(int v) const
  {
    return dist_[static_cast<std::size_t>(v)];
  }
  int
  parent(int v) const
  {
    return parent_[static_cast<std::size_t>(v)];
  }
  int
  parentEdge(int v) const
  {
    return parent_edge_[static_cast<std::size_t>(v)];
  }
  bool
  settled(int v) const
  {
    return slot_[static_cast<std::size_t>(v)] >= 0;
  }

  /** The next runs (with a pool) leave out every vertex v with rank[v] < own_rank and
   *  radius[v] >= own_radius: the roots before this one whose searches reached at least
   *  as far (rank nullptr: none left out). */
  void
  exclude(const int* rank, const double* radius, int own_rank, double own_radius, int context = -1)
  {
    ex_rank_ = rank;
    ex_radius_ = radius;
    ex_own_rank_ = own_rank;
    ex_own_radius_ = own_radius;
    ex_context_ = rank ? context : -1;
  }
  /** Whether the last run left out a vertex (else it is the run without exclude()). */
  bool
  blocked() const
  {
    return blocked_;
  }

  void
  xorAnnotation(int local_edge, Word* bits) const
  {
    if (!c_.hasAnnotation(local_edge))
      return;
    for (int i = c_.ann_off[static_cast<std::size_t>(local_edge)];
         i < c_.ann_off[static_cast<std::size_t>(local_edge) + 1]; ++i) {
      const int g = c_.ann_id[static_cast<std::size_t>(i)];
      bits[g >> 6] ^= Word(1) << (g & 63);
    }
  }

private:
  /** Whether exclude() leaves vertex \a ws out of this run (and if so, marks the run). */
  bool
  leftOut(std::size_t ws)
  {
    if (!ex_rank_ || ex_rank_[ws] >= ex_own_rank_ || ex_radius_[ws] < ex_own_radius_)
      return false;
    blocked_ = true;
    return true;
  }

  void
  reset()
  {
    for (int v : touched_) {
      const std::size_t vs = static_cast<std::size_t>(v);
      dist_[vs] = kInf;
      parent_[vs] = -1;
      parent_edge_[vs] = -1;
      slot_[vs] = -1;
    }
    touched_.clear();
    order_.clear();
  }

  const Component& c_;
  std::size_t n_;
  std::vector<double> dist_;
  std::vector<int> parent_edge_;
  std::vector<int> parent_;
  std::vector<int> slot_;
  std::vector<int> touched_;
  std::vector<int> order_;
  std::vector<Word> classes_;
  std::vector<Word> key_; // run(): the class of the current non-tree edge
  RadixHeap own_heap_;
  RadixHeap& heap_;
  std::vector<char> stop_mark_; // runUntil's targets
  std::size_t stop_left_ = 0;   // targets not settled yet (0: no stop)
  double best_weight_ = kInf;
  int track_bits_ = 0;
  std::array<double, kTrackedBits> best_bit_{};
  const int* ex_rank_ = nullptr;      // exclude(): per vertex, its place among the roots
  const double* ex_radius_ = nullptr; // ... and the radius its search ran with (< 0: none)
  int ex_own_rank_ = 0;
  double ex_own_radius_ = 0.0;
  int ex_context_ = -1; // given to the candidates
  bool blocked_ = false;
};

/** Distances from a vertex set, up to a radius (kInf beyond it). */
class alignas(64) MultiSourceSearch
{
public:
  /** \a heap: as for TreeSearch. */
  explicit MultiSourceSearch(const Component& comp, RadixHeap* heap = nullptr)
    : c_(comp), dist_(comp.vertices.size(), kInf), heap_(heap ? *heap : own_heap_)
  {}
  MultiSourceSearch(const MultiSourceSearch&) = delete;
  MultiSourceSearch& operator=(const MultiSourceSearch&) = delete;

  /** Distances from \a sources up to \a radius. With \a targets, the search stops once
   *  they are all settled: then only their distances (and those of the vertices settled
   *  before them) are final; the others may be too large. */
  const std::vector<double>&
  run(const std::vector<int>& sources, double radius, const std::vector<int>* targets = nullptr)
  {
    std::size_t left = 0;
    if (targets) {
      mark_.resize(dist_.size(), 0);
      for (int t : *targets)
        if (!mark_[static_cast<std::size_t>(t)]) {
          mark_[static_cast<std::size_t>(t)] = 1;
          ++left;
        }
    }
    for (int v : touched_)
      dist_[static_cast<std::size_t>(v)] = kInf;
    touched_.clear();
    heap_.clear();
    for (int s : sources)
      if (dist_[static_cast<std::size_t>(s)] != 0.0) {
        dist_[static_cast<std::size_t>(s)] = 0.0;
        touched_.push_back(s);
        heap_.push(0.0, s);
      }
    while (!heap_.empty()) {
      const auto top = heap_.pop();
      const std::size_t vs = static_cast<std::size_t>(top.second);
      if (top.first > dist_[vs])
        continue;
      ++settled_;
      if (left > 0 && mark_[vs] && --left == 0)
        break;
      for (int i = c_.offsets[vs]; i < c_.offsets[vs + 1]; ++i) {
        const std::size_t ws = static_cast<std::size_t>(c_.arcs[static_cast<std::size_t>(i)].to);
        const double nd = top.first + c_.arcs[static_cast<std::size_t>(i)].len;
        if (nd > radius || !(nd < dist_[ws]))
          continue;
        if (dist_[ws] == kInf)
          touched_.push_back(static_cast<int>(ws));
        dist_[ws] = nd;
        heap_.push(nd, static_cast<int>(ws));
        __builtin_prefetch(&c_.arcs[static_cast<std::size_t>(c_.offsets[ws])]);
      }
    }
    if (targets)
      for (int t : *targets)
        mark_[static_cast<std::size_t>(t)] = 0;
    return dist_;
  }
  /** Vertices settled by all runs so far. */
  std::size_t
  settledTotal() const
  {
    return settled_;
  }

private:
  const Component& c_;
  std::vector<double> dist_;
  std::vector<char> mark_; // the targets of the current run
  std::size_t settled_ = 0;
  std::vector<int> touched_;
  RadixHeap own_heap_;
  RadixHeap& heap_;
};

/** The next level's radius after one of radius \a rho whose first uncertified loop
 *  weighs \a w_next (an upper bound), \a L the longest loop's upper bound, with \a left
 *  classes still uncertified. With many left (over 16), at least doubling keeps the
 *  levels few. With a few left, w_next / 2 (which certifies that loop at least) when
 *  that is within 6 rho, else 4 rho: w_next may be a poor upper bound (a long candidate
 *  of a class whose shortest loop is small), and a level's cost grows with its radius,
 *  while a small-radius level is cheap (the far-cut bound skips the long classes'
 *  roots). While more than kTrackedBits are left (the next level then has no corridors
 *  or per-class bounds), at most 2 rho: such a level certifies the classes whose
 *  shorter loops it finds, so that the one after it, at the larger radius, may have
 *  few enough for corridors (300k-point mug at 4 x: 13 classes left, w_next / 2 =
 *  3.1 rho; 26.3 M -> 24.3 M settled vertices; no other bench row changes). */
double
nextLevelRadius(double rho, double w_next, double L, int left)
{
  if (left > 16)
    return std::min(L / 2, std::max(w_next / 2, 2.0 * rho));
  const double r = w_next / 2 <= 6.0 * rho ? w_next / 2 : 4.0 * rho;
  return std::min(L / 2, left > kTrackedBits ? std::min(r, 2.0 * rho) : r);
}

/** Greedy vertex cover of \a edges: repeatedly takes the vertex with most uncovered
 *  edges. \a deg holds the edge count per vertex (destroyed), \a mark is scratch. */
std::vector<int>
vertexCover(const std::vector<std::pair<int, int>>& edges,
            std::vector<int>& deg,
            std::vector<char>& mark)
{
  std::vector<int> cover;
  if (edges.empty())
    return cover;
  // Incidence lists of the support graph (its vertices numbered in order of appearance;
  // the cover does not depend on that order: the heap orders by (degree, -vertex)).
  std::vector<int> verts;
  std::vector<int> pos(deg.size(), -1);
  for (const auto& e : edges)
    for (int v : {e.first, e.second})
      if (pos[static_cast<std::size_t>(v)] < 0) {
        pos[static_cast<std::size_t>(v)] = static_cast<int>(verts.size());
        verts.push_back(v);
      }
  std::vector<int> off(verts.size() + 1, 0);
  auto idx = [&](int v) { return static_cast<std::size_t>(pos[static_cast<std::size_t>(v)]); };
  for (const auto& e : edges) {
    ++off[idx(e.first) + 1];
    ++off[idx(e.second) + 1];
  }
  for (std::size_t i = 0; i < verts.size(); ++i)
    off[i + 1] += off[i];
  std::vector<int> inc(static_cast<std::size_t>(off.back()));
  std::vector<int> fill(off.begin(), off.end() - 1);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    inc[static_cast<std::size_t>(fill[idx(edges[k].first)]++)] = static_cast<int>(k);
    inc[static_cast<std::size_t>(fill[idx(edges[k].second)]++)] = static_cast<int>(k);
  }
  std::vector<char> covered(edges.size(), 0);
  std::priority_queue<std::pair<int, int>> heap; // (uncovered degree, -vertex)
  for (int v : verts)
    heap.push({deg[static_cast<std::size_t>(v)], -v});
  while (!heap.empty()) {
    const auto top = heap.top();
    heap.pop();
    const int v = -top.second;
    if (mark[static_cast<std::size_t>(v)] || top.first != deg[static_cast<std::size_t>(v)])
      continue;
    if (top.first == 0)
      break;
    mark[static_cast<std::size_t>(v)] = 1;
    cover.push_back(v);
    const std::size_t iv = idx(v);
    for (int i = off[iv]; i < off[iv + 1]; ++i) {
      const int k = inc[static_cast<std::size_t>(i)];
      if (covered[static_cast<std::size_t>(k)])
        continue;
      covered[static_cast<std::size_t>(k)] = 1;
      const int w = edges[static_cast<std::size_t>(k)].first == v ? edges[static_cast<std::size_t>(k)].second
                                                                  : edges[static_cast<std::size_t>(k)].first;
      --deg[static_cast<std::size_t>(v)];
      --deg[static_cast<std::size_t>(w)];
      if (!mark[static_cast<std::size_t>(w)])
        heap.push({deg[static_cast<std::size_t>(w)], -w});
    }
  }
  for (int v : cover)
    mark[static_cast<std::size_t>(v)] = 0;
  return cover;
}

/** Greedy over the pool: accepted candidates (sorted by weight) forming a basis. */
std::vector<std::pair<Candidate, std::vector<Word>>>
greedyBasis(const CandidatePool& pool, std::size_t words, int g)
{
  std::vector<std::pair<Candidate, const Word*>> all;
  all.reserve(pool.size());
  pool.forEach([&](const Word* k, const Candidate& c) { all.emplace_back(c, k); });
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    if (a.first.weight != b.first.weight)
      return a.first.weight < b.first.weight;
    if (a.first.root != b.first.root)
      return a.first.root < b.first.root;
    return a.first.edge < b.first.edge;
  });
  Echelon ech(words, static_cast<std::size_t>(g));
  std::vector<std::pair<Candidate, std::vector<Word>>> accepted;
  std::vector<Word> v(words);
  for (const auto& cand : all) {
    std::memcpy(v.data(), cand.second, words * sizeof(Word));
    if (ech.reduce(v.data())) {
      ech.add(v.data());
      accepted.emplace_back(cand.first,
                            std::vector<Word>(cand.second, cand.second + words));
      if (static_cast<int>(accepted.size()) == g)
        break;
    }
  }
  return accepted;
}

/** Per class j: half the weight of the heaviest loop of \a basis (g loops, sorted by
 *  weight, keys of \a words words, independent) in the expansion of the unit vector e_j
 *  in that basis; e_j is in the span of the cycles up to that weight, and of none
 *  lighter. Gauss-Jordan on [key_i | e_i]. Empty if \a basis is not a basis. */
std::vector<double>
expansionCaps(const std::vector<std::pair<Candidate, std::vector<Word>>>& basis, int g, std::size_t words)
{
  const std::size_t n = static_cast<std::size_t>(g);
  if (basis.size() != n)
    return {};
  const std::size_t W2 = 2 * words;
  std::vector<Word> M(n * W2, Word(0));
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(&M[i * W2], basis[i].second.data(), words * sizeof(Word));
    M[i * W2 + words + (i >> 6)] |= Word(1) << (i & 63);
  }
  Word* const m = M.data();
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t cw = c >> 6;
    const Word cb = Word(1) << (c & 63);
    std::size_t p = c;
    while (p < n && !(m[p * W2 + cw] & cb))
      ++p;
    if (p == n)
      return {};
    Word* const pc = m + c * W2;
    if (p != c)
      std::swap_ranges(m + p * W2, m + (p + 1) * W2, pc);
    // Clear bit c in every other row; the pivot row has no bit left of column c (those
    // columns are cleared outside their own pivot rows), so the sums start at word cw.
    Word* row = m + cw;
    for (std::size_t r = 0; r < n; ++r, row += W2)
      if ((*row & cb) && r != c) {
        Word* const rr = row - cw;
        for (std::size_t w = cw; w < W2; ++w)
          rr[w] ^= pc[w];
      }
  }
  // Row c is now [e_c | the loops whose keys sum to e_c]; the last of them is the heaviest.
  std::vector<double> cap(n, 0.0);
  for (std::size_t c = 0; c < n; ++c)
    for (std::size_t w = words; w-- > 0;)
      if (const Word x = M[c * W2 + words + w]) {
        cap[c] = basis[w * 64 + 63 - static_cast<std::size_t>(__builtin_clzll(x))].first.weight / 2;
        break;
      }
  return cap;
}

Component
makeComponent(const LoopComplex& c,
              Annotation& a,
              bool last,
              const std::vector<int>& comp_vertices,
              int class_begin,
              int g,
              std::vector<int>& global_to_local,
              std::vector<int>& edge_to_local,
              std::size_t workers)
{
  Component comp;
  // Local order along a Z-order (Morton) curve of the positions: neighbours in space are
  // near in memory, which the trees below touch in that pattern (an input in random
  // order otherwise makes every relaxation a cache miss). Ties by global id.
  comp.vertices = zOrder(c, comp_vertices);
  const std::vector<int>& ordered = comp.vertices;
  comp.g = g;
  comp.words = static_cast<std::size_t>((g + 63) / 64);
  for (std::size_t i = 0; i < ordered.size(); ++i)
    global_to_local[static_cast<std::size_t>(ordered[i])] = static_cast<int>(i);
  comp.offsets.assign(ordered.size() + 1, 0);
  // Local edge ids in global filtration order for determinism. A component whose
  // degrees add up to twice the complex's edges has them all: 0..E-1 then.
  std::size_t degree_sum = 0;
  for (int v : ordered)
    degree_sum += static_cast<std::size_t>(c.adjacency_offsets[static_cast<std::size_t>(v) + 1] -
                                           c.adjacency_offsets[static_cast<std::size_t>(v)]);
  std::vector<int> edges;
  const bool all_edges = degree_sum == 2 * c.edges.size();
  if (!all_edges) {
    for (int v : ordered)
      for (int i = c.adjacency_offsets[static_cast<std::size_t>(v)];
           i < c.adjacency_offsets[static_cast<std::size_t>(v) + 1]; ++i) {
        const int e = c.adjacency_edges[static_cast<std::size_t>(i)];
        if (c.edges[static_cast<std::size_t>(e)].u == v)
          edges.push_back(e);
      }
    std::sort(edges.begin(), edges.end());
  }
  // Local edge ids: the global ones when the component has every edge (no tables then),
  // else through edge_to_local (allocated on first use, shared by the components).
  const std::size_t m = all_edges ? c.edges.size() : edges.size();
  if (!all_edges) {
    if (edge_to_local.empty())
      edge_to_local.assign(c.edges.size(), -1);
    for (std::size_t le = 0; le < m; ++le)
      edge_to_local[static_cast<std::size_t>(edges[le])] = static_cast<int>(le);
  }
  if (all_edges && class_begin == 0 && a.offsets.size() == m + 1) {
    // The complex's annotation as it is (local edge and class ids are the global ones):
    // moved here when no other component needs it (a projection then frees it).
    if (last) {
      comp.ann_offsets = std::move(a.offsets);
      comp.ann_ids = std::move(a.ids);
      comp.useOwnAnnotation();
    }
    else {
      comp.num_edges = m;
      comp.ann_off = a.offsets.data();
      comp.ann_id = a.ids.data();
    }
  }
  else {
    comp.ann_offsets.assign(m + 1, 0);
    for (std::size_t le = 0; le < m; ++le) {
      const std::size_t e = all_edges ? le : static_cast<std::size_t>(edges[le]);
      for (int i = a.offsets[e]; i < a.offsets[e + 1]; ++i)
        comp.ann_ids.push_back(a.ids[static_cast<std::size_t>(i)] - class_begin);
      comp.ann_offsets[le + 1] = static_cast<int>(comp.ann_ids.size());
    }
    comp.useOwnAnnotation();
  }
  comp.edge_global = std::move(edges); // empty when all_edges: the identity
  // Local CSR (neighbours in the global order, which is by neighbour id).
  for (std::size_t lv = 0; lv < ordered.size(); ++lv) {
    const int v = ordered[lv];
    comp.offsets[lv + 1] = comp.offsets[lv] + (c.adjacency_offsets[static_cast<std::size_t>(v) + 1] -
                                               c.adjacency_offsets[static_cast<std::size_t>(v)]);
  }
  comp.arcs.resize(static_cast<std::size_t>(comp.offsets.back()));
  // Random reads of the global arrays (memory-bound): slices of the vertices on the
  // workers, each writing its own arcs.
  runSlices(ordered.size() >= 65536 ? workers : 1, ordered.size(), [&](std::size_t, std::size_t b, std::size_t e_end) {
    for (std::size_t lv = b; lv < e_end; ++lv) {
      const int v = ordered[lv];
      int k = comp.offsets[lv];
      for (int i = c.adjacency_offsets[static_cast<std::size_t>(v)];
           i < c.adjacency_offsets[static_cast<std::size_t>(v) + 1]; ++i, ++k) {
        const int e = c.adjacency_edges[static_cast<std::size_t>(i)];
        const int w = c.otherEnd(e, v);
        comp.arcs[static_cast<std::size_t>(k)].to = global_to_local[static_cast<std::size_t>(w)];
        comp.arcs[static_cast<std::size_t>(k)].edge = all_edges ? e : edge_to_local[static_cast<std::size_t>(e)];
        comp.arcs[static_cast<std::size_t>(k)].len = c.edges[static_cast<std::size_t>(e)].length;
      }
    }
  });
  comp.refreshNonzero();
  return comp;
}

/** Traces candidate \a cand into a simple cycle (global ids). */
ShortLoop
traceCandidate(const LoopComplex& c, const Component& comp, TreeSearch& ts, const Candidate& cand)
{
  // The tree of cand.root must be grown (TreeSearch::run) at least to cand.weight / 2
  // plus the longest edge (then it holds both ends of the closing edge).
  std::vector<int> pu, pv; // local vertex paths to the root
  std::vector<int> eu, ev; // their edges
  for (int x = cand.u; x >= 0; x = ts.parent(x)) {
    pu.push_back(x);
    if (ts.parent(x) >= 0)
      eu.push_back(ts.parentEdge(x));
  }
  for (int x = cand.v; x >= 0; x = ts.parent(x)) {
    pv.push_back(x);
    if (ts.parent(x) >= 0)
      ev.push_back(ts.parentEdge(x));
  }
  // Drop the common part towards the root (keep the lowest common ancestor once).
  while (pu.size() >= 2 && pv.size() >= 2 && pu[pu.size() - 2] == pv[pv.size() - 2]) {
    pu.pop_back();
    pv.pop_back();
    eu.pop_back();
    ev.pop_back();
  }
  ShortLoop loop;
  loop.root = comp.vertices[static_cast<std::size_t>(cand.root)];
  // Cycle: lca -> ... -> u (reverse of pu), edge u-v, v -> ... -> lca (pv minus lca).
  for (std::size_t i = pu.size(); i-- > 0;)
    loop.vertices.push_back(comp.vertices[static_cast<std::size_t>(pu[i])]);
  for (std::size_t i = 0; i + 1 < pv.size(); ++i)
    loop.vertices.push_back(comp.vertices[static_cast<std::size_t>(pv[i])]);
  for (std::size_t i = eu.size(); i-- > 0;)
    loop.edges.push_back(comp.globalEdge(eu[i]));
  loop.edges.push_back(comp.globalEdge(cand.edge));
  for (std::size_t i = 0; i < ev.size(); ++i)
    loop.edges.push_back(comp.globalEdge(ev[i]));
  // Canonical form, independent of the root the search found the loop from: start at
  // the smallest vertex id, continue towards the smaller of its two neighbours.
  const std::size_t n = loop.vertices.size();
  if (n >= 3) {
    const std::size_t s0 = static_cast<std::size_t>(
        std::min_element(loop.vertices.begin(), loop.vertices.end()) - loop.vertices.begin());
    const bool forward = loop.vertices[(s0 + 1) % n] < loop.vertices[(s0 + n - 1) % n];
    std::vector<int> vs(n), es(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (forward) {
        vs[i] = loop.vertices[(s0 + i) % n];
        es[i] = loop.edges[(s0 + i) % n]; // joins vertices s0+i and s0+i+1
      }
      else {
        vs[i] = loop.vertices[(s0 + n - i) % n];
        es[i] = loop.edges[(s0 + n - i - 1) % n]; // joins s0-i and s0-i-1
      }
    }
    loop.vertices.swap(vs);
    loop.edges.swap(es);
  }
  for (int e : loop.edges)
    loop.length += c.edges[static_cast<std::size_t>(e)].length;
  return loop;
}


/** Sparse pool: class (increasing id list, non-empty) -> shortest candidate. */
class alignas(64) SparsePool
{
public:
  SparsePool() { table_.assign(64, Entry()); }

  void
  offer(const int* ids, std::size_t n, const Candidate& c)
  {
    if ((size_ + 1) * 2 > table_.size())
      grow();
    const std::uint64_t h = hash(ids, n);
    std::size_t i = static_cast<std::size_t>(h) & (table_.size() - 1);
    while (true) {
      Entry& e = table_[i];
      if (e.off < 0) {
        e.hash = h;
        e.off = static_cast<long>(keys_.size());
        e.len = static_cast<int>(n);
        e.cand = c;
        keys_.insert(keys_.end(), ids, ids + n);
        ++size_;
        return;
      }
      if (e.hash == h && e.len == static_cast<int>(n) &&
          std::equal(ids, ids + n, keys_.begin() + e.off)) {
        if (c.weight < e.cand.weight)
          e.cand = c;
        return;
      }
      i = (i + 1) & (table_.size() - 1);
    }
  }

  template <typename F>
  void
  forEach(F f) const
  {
    for (const Entry& e : table_)
      if (e.off >= 0)
        f(keys_.data() + e.off, static_cast<std::size_t>(e.len), e.cand);
  }

private:
  struct Entry
  {
    std::uint64_t hash = 0;
    long off = -1;
    int len = 0;
    Candidate cand;
  };
  static std::uint64_t
  hash(const int* ids, std::size_t n)
  {
    std::uint64_t h = 0x9E3779B97F4A7C15ull ^ n;
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<std::uint64_t>(static_cast<unsigned>(ids[i])) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    return h ^ (h >> 31);
  }
  void
  grow()
  {
    std::vector<Entry> old;
    old.swap(table_);
    table_.assign(old.size() * 2, Entry());
    for (const Entry& e : old) {
      if (e.off < 0)
        continue;
      std::size_t i = static_cast<std::size_t>(e.hash) & (table_.size() - 1);
      while (table_[i].off >= 0)
        i = (i + 1) & (table_.size() - 1);
      table_[i] = e;
    }
  }
  std::vector<Entry> table_;
  std::vector<int> keys_;
  std::size_t size_ = 0;
};

/** Radius-limited Dijkstra whose tree classes are sparse id lists (for wide classes). */
class alignas(64) SparseTreeSearch
{
public:
  explicit SparseTreeSearch(const Component& comp)
    : c_(comp)
    , dist_(comp.vertices.size(), kInf)
    , parent_edge_(comp.vertices.size(), -1)
    , parent_(comp.vertices.size(), -1)
    , slot_(comp.vertices.size(), -1)
  {}

  /** With \a rank (per vertex) set, the search avoids every vertex whose rank is
   *  below \a own_rank (the roots searched before this one, see the sparse level). */
  std::size_t
  run(int root, double radius, SparsePool& pool, std::size_t* candidates,
      const int* rank = nullptr, int own_rank = 0, int context = -1)
  {
    return run(root, radius, &pool, candidates, std::numeric_limits<std::size_t>::max(), rank, own_rank, context);
  }

  /** Without a pool: the tree and its classes only (classOf). Stops and returns
   *  SIZE_MAX when the class lists outgrow \a max_arena ids. */
  std::size_t
  run(int root, double radius, SparsePool* pool, std::size_t* candidates,
      std::size_t max_arena = std::numeric_limits<std::size_t>::max(),
      const int* rank = nullptr, int own_rank = 0, int context = -1)
  {
    for (int v : touched_) {
      const std::size_t vs = static_cast<std::size_t>(v);
      dist_[vs] = kInf;
      parent_[vs] = parent_edge_[vs] = slot_[vs] = -1;
    }
    touched_.clear();
    arena_.clear();
    off_.clear();
    heap_.clear();
    blocked_ = false;
    dist_[static_cast<std::size_t>(root)] = 0.0;
    touched_.push_back(root);
    heap_.push(0.0, root);
    std::size_t settled = 0;
    while (!heap_.empty()) {
      const auto top = heap_.pop();
      const int v = top.second;
      const std::size_t vs = static_cast<std::size_t>(v);
      if (top.first > dist_[vs] || slot_[vs] >= 0)
        continue;
      if (top.first > radius)
        break;
      slot_[vs] = static_cast<int>(off_.size());
      // P(v) = P(parent) + a(parent edge), appended to the arena (or the parent's entry
      // itself when a(parent edge) = 0: entries are never changed).
      if (parent_[vs] >= 0 && !c_.hasAnnotation(parent_edge_[vs])) {
        const auto parent_entry = off_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(parent_[vs])])];
        off_.push_back(parent_entry);
      }
      else {
        if (parent_[vs] >= 0) {
          const int ps = slot_[static_cast<std::size_t>(parent_[vs])];
          const int pe = parent_edge_[vs];
          xorSorted(arena_.data() + off_[static_cast<std::size_t>(ps)].first,
                    static_cast<std::size_t>(off_[static_cast<std::size_t>(ps)].second),
                    c_.annotation(pe).first, c_.annotation(pe).second,
                    tmp_);
        }
        else
          tmp_.clear();
        off_.emplace_back(static_cast<int>(arena_.size()), static_cast<int>(tmp_.size()));
        arena_.insert(arena_.end(), tmp_.begin(), tmp_.end());
        if (arena_.size() > max_arena)
          return std::numeric_limits<std::size_t>::max();
      }
      ++settled;
      const double dv = dist_[vs];
      const auto pv = off_.back();
      for (int i = c_.offsets[vs]; i < c_.offsets[vs + 1]; ++i) {
        const int w = c_.arcs[static_cast<std::size_t>(i)].to;
        const std::size_t ws = static_cast<std::size_t>(w);
        const int e = c_.arcs[static_cast<std::size_t>(i)].edge;
        if (slot_[ws] >= 0) {
          if (e == parent_edge_[vs] || !pool)
            continue;
          const auto pw = off_[static_cast<std::size_t>(slot_[ws])];
          if (!c_.hasAnnotation(e)) {
            if (pv == pw)
              continue; // the same entry: zero class
            xorSorted(arena_.data() + pv.first, static_cast<std::size_t>(pv.second),
                      arena_.data() + pw.first, static_cast<std::size_t>(pw.second), key_);
          }
          else {
            xorSorted(arena_.data() + pv.first, static_cast<std::size_t>(pv.second),
                      arena_.data() + pw.first, static_cast<std::size_t>(pw.second), tmp_);
            xorSorted(tmp_.data(), tmp_.size(),
                      c_.annotation(e).first, c_.annotation(e).second,
                      key_);
          }
          if (!key_.empty()) {
            Candidate cand;
            cand.weight = dv + c_.arcs[static_cast<std::size_t>(i)].len + dist_[ws];
            cand.root = root;
            cand.u = w;
            cand.v = v;
            cand.edge = e;
            cand.context = context;
            pool->offer(key_.data(), key_.size(), cand);
            if (candidates)
              ++*candidates;
          }
          continue;
        }
        const double nd = dv + c_.arcs[static_cast<std::size_t>(i)].len;
        if (nd > radius || !(nd < dist_[ws]))
          continue;
        if (rank && rank[ws] < own_rank) {
          blocked_ = true;
          continue;
        }
        if (dist_[ws] == kInf)
          touched_.push_back(w);
        dist_[ws] = nd;
        parent_[ws] = v;
        parent_edge_[ws] = e;
        heap_.push(nd, w);
        // Its arcs are read when it is settled, often soon (it joins the wave front).
        __builtin_prefetch(&c_.arcs[static_cast<std::size_t>(c_.offsets[ws])]);
      }
    }
    return settled;
  }

  /** Whether the last run left out a vertex (a root before this one). */
  bool
  blocked() const
  {
    return blocked_;
  }

  /** Class list of a settled vertex (nullptr, 0 when not settled). */
  std::pair<const int*, std::size_t>
  classOf(int v) const
  {
    const int s = slot_[static_cast<std::size_t>(v)];
    if (s < 0)
      return {nullptr, 0};
    const auto o = off_[static_cast<std::size_t>(s)];
    return {arena_.data() + o.first, static_cast<std::size_t>(o.second)};
  }

private:
  const Component& c_;
  std::vector<double> dist_;
  std::vector<int> parent_edge_, parent_, slot_, touched_;
  std::vector<int> arena_, tmp_, key_;
  std::vector<std::pair<int, int>> off_;
  RadixHeap heap_;
  bool blocked_ = false;
};

/** Vertex labels f (sparse class lists, most empty) that thin the support of the
 *  annotation: a_f(uv) = a(uv) + f(u) + f(v) is cohomologous to a (f's coboundary sums
 *  to zero over every closed walk), so every closed walk with class bit j still
 *  contains an edge where bit j of a_f is set, whatever f is: any f serves the root
 *  choice and the far cuts, a thinner support only means fewer roots.
 *  relabel() is a greedy local search: a vertex takes f(v) + x for the value x that
 *  most of its edges carry, when more of them carry x than carry nothing (each such
 *  move strictly shrinks the support, so the passes end). The annotation comes from a
 *  spanning forest in filtration order and wraps tightly around each sampling gap; its
 *  support is about half a shortest-path tree's (whose seams run to the far side), and
 *  three passes take another fifth off (50k-point mug at 4 x spacing: 14202, 8625 and
 *  6660 roots). */
class CocycleLabels
{
public:
  void
  relabel(const Component& c, int passes)
  {
    const std::size_t n = c.vertices.size();
    slot_.assign(n, -1);
    lists_.clear();
    std::vector<int> vals, off, tmp, tmp2;
    std::vector<std::size_t> hash;
    // Work lists: first the vertices on the annotation's support, then those next to
    // a vertex that moved (no other vertex's edges changed, so none of them can move).
    std::vector<int> work, next;
    std::vector<int> queued(n, -1); // the pass a vertex is queued for
    for (int x = 0; x < static_cast<int>(n); ++x)
      for (int i = c.offsets[static_cast<std::size_t>(x)]; i < c.offsets[static_cast<std::size_t>(x) + 1]; ++i)
        if (c.hasAnnotation(c.arcs[static_cast<std::size_t>(i)].edge)) {
          work.push_back(x);
          break;
        }
    for (int pass = 0; pass < passes && !work.empty(); ++pass) {
      next.clear();
      for (const int x : work) {
        const std::size_t xs = static_cast<std::size_t>(x);
        vals.clear();
        off.assign(1, 0);
        hash.clear();
        int empty = 0;
        for (int i = c.offsets[xs]; i < c.offsets[xs + 1]; ++i) {
          value(c, x, i, tmp, tmp2);
          if (tmp.empty()) {
            ++empty;
            continue;
          }
          std::size_t h = tmp.size();
          for (int id : tmp)
            h = h * 0x9E3779B97F4A7C15ull + static_cast<std::size_t>(id);
          hash.push_back(h);
          vals.insert(vals.end(), tmp.begin(), tmp.end());
          off.push_back(static_cast<int>(vals.size()));
        }
        // The most frequent non-empty value (the first of equals, in arc order).
        const std::size_t k = hash.size();
        if (static_cast<int>(k) <= empty)
          continue;
        int best = -1, best_count = 0;
        for (std::size_t a = 0; a < k; ++a) {
          int count = 0;
          for (std::size_t b = 0; b < k; ++b)
            if (hash[b] == hash[a] && off[b + 1] - off[b] == off[a + 1] - off[a] &&
                std::equal(vals.begin() + off[a], vals.begin() + off[a + 1], vals.begin() + off[b]))
              ++count;
          if (count > best_count) {
            best_count = count;
            best = static_cast<int>(a);
          }
        }
        if (best_count <= empty)
          continue;
        const auto fx = of(x);
        xorSorted(fx.first, fx.second, vals.data() + off[static_cast<std::size_t>(best)],
                  static_cast<std::size_t>(off[static_cast<std::size_t>(best) + 1] - off[static_cast<std::size_t>(best)]), tmp);
        if (slot_[xs] < 0) {
          slot_[xs] = static_cast<int>(lists_.size());
          lists_.emplace_back();
        }
        lists_[static_cast<std::size_t>(slot_[xs])].swap(tmp);
        auto enqueue = [&](int y) {
          if (queued[static_cast<std::size_t>(y)] != pass + 1) {
            queued[static_cast<std::size_t>(y)] = pass + 1;
            next.push_back(y);
          }
        };
        enqueue(x);
        for (int i = c.offsets[xs]; i < c.offsets[xs + 1]; ++i)
          enqueue(c.arcs[static_cast<std::size_t>(i)].to);
      }
      std::sort(next.begin(), next.end());
      work.swap(next);
    }
  }

  /** f(v): ids [first, first + second). */
  std::pair<const int*, std::size_t>
  of(int v) const
  {
    if (slot_.empty() || slot_[static_cast<std::size_t>(v)] < 0)
      return {nullptr, 0};
    const std::vector<int>& l = lists_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(v)])];
    return {l.data(), l.size()};
  }

  /** a_f of arc \a arc of vertex \a x, into \a out (\a tmp: scratch). */
  void
  value(const Component& c, int x, int arc, std::vector<int>& out, std::vector<int>& tmp) const
  {
    const Component::Arc& a = c.arcs[static_cast<std::size_t>(arc)];
    const auto fx = of(x), fy = of(a.to);
    if (fx.second == 0 && fy.second == 0) {
      if (!c.hasAnnotation(a.edge)) {
        out.clear();
        return;
      }
      const auto ae = c.annotation(a.edge);
      out.assign(ae.first, ae.first + ae.second);
      return;
    }
    const auto ae = c.annotation(a.edge);
    xorSorted(fx.first, fx.second, fy.first, fy.second, tmp);
    xorSorted(tmp.data(), tmp.size(), ae.first, ae.second, out);
  }

private:
  std::vector<int> slot_;                // vertex -> lists_ index, -1: f(v) = 0
  std::vector<std::vector<int>> lists_;  // the non-empty labels
};

/** Z2 echelon form over sparse rows (pivot = largest id of each row). */
class SparseEchelon
{
public:
  explicit SparseEchelon(int g) : pivot_row_(static_cast<std::size_t>(g), -1) {}
  /** Reduces \a v in place; true when the remainder is non-zero. */
  bool
  reduce(std::vector<int>& v)
  {
    while (!v.empty()) {
      const int r = pivot_row_[static_cast<std::size_t>(v.back())];
      if (r < 0)
        return true;
      xorSorted(v.data(), v.size(), rows_[static_cast<std::size_t>(r)].data(),
                rows_[static_cast<std::size_t>(r)].size(), tmp_);
      v.swap(tmp_);
    }
    return false;
  }
  void
  add(const std::vector<int>& v)
  {
    pivot_row_[static_cast<std::size_t>(v.back())] = static_cast<int>(rows_.size());
    rows_.push_back(v);
  }
  const std::vector<std::vector<int>>&
  rows() const
  {
    return rows_;
  }
  const std::vector<int>&
  pivotRow() const
  {
    return pivot_row_;
  }

private:
  std::vector<int> pivot_row_;
  std::vector<std::vector<int>> rows_;
  std::vector<int> tmp_;
};

/** The quotient map Z2^g -> Z2^g / span(rows) from an echelon form whose pivots are the
 *  rows' largest ids: T[id] (wn words each). Since the other ids of a row are smaller
 *  than its pivot p, pi(e_p) = sum of pi(e_q) over them resolves in increasing order;
 *  the free ids map to the unit vectors of the quotient. */
std::vector<Word>
quotientFromEchelon(const std::vector<std::vector<int>>& rows,
                    const std::vector<int>& pivot_row,
                    int g,
                    std::size_t& wn,
                    int& m)
{
  m = 0;
  std::vector<int> free_index(static_cast<std::size_t>(g), -1);
  for (int id = 0; id < g; ++id)
    if (pivot_row[static_cast<std::size_t>(id)] < 0)
      free_index[static_cast<std::size_t>(id)] = m++;
  wn = static_cast<std::size_t>((m + 63) / 64);
  std::vector<Word> T(static_cast<std::size_t>(g) * wn, 0);
  for (int id = 0; id < g; ++id) {
    Word* t = &T[static_cast<std::size_t>(id) * wn];
    const int r = pivot_row[static_cast<std::size_t>(id)];
    if (r < 0) {
      const int j = free_index[static_cast<std::size_t>(id)];
      t[static_cast<std::size_t>(j) / 64] |= Word(1) << (j % 64);
      continue;
    }
    for (int q : rows[static_cast<std::size_t>(r)])
      if (q != id)
        for (std::size_t z = 0; z < wn; ++z)
          t[z] ^= T[static_cast<std::size_t>(q) * wn + z];
  }
  return T;
}

/** Re-expresses the component's annotation through the quotient map T. */
void
projectAnnotation(Component& comp, const std::vector<Word>& T, std::size_t wn, int m)
{
  // The offsets are rewritten in place when the component owns them (one entry per
  // edge: a second array would be the largest allocation at this point of the peak);
  // entry le + 1 is read before it is overwritten. The ids (few: most annotations are
  // empty) go to a new array.
  if (comp.num_edges == 0) {
    comp.ann_offsets.assign(1, 0);
    comp.ann_ids.clear();
    comp.useOwnAnnotation();
    comp.refreshNonzero();
    comp.g = m;
    comp.words = wn;
    return;
  }
  const bool own = comp.ann_off == comp.ann_offsets.data();
  std::vector<int> new_off;
  if (!own)
    new_off.assign(comp.num_edges + 1, 0);
  int* out_off = own ? comp.ann_offsets.data() : new_off.data();
  std::vector<int> new_ids;
  std::vector<Word> y(wn);
  int begin = comp.ann_off[0];
  for (std::size_t le = 0; le < comp.num_edges; ++le) {
    const int end = comp.ann_off[le + 1];
    std::fill(y.begin(), y.end(), Word(0));
    for (int i = begin; i < end; ++i) {
      const std::size_t id = static_cast<std::size_t>(comp.ann_id[static_cast<std::size_t>(i)]);
      for (std::size_t z = 0; z < wn; ++z)
        y[z] ^= T[id * wn + z];
    }
    for (std::size_t z = 0; z < wn; ++z)
      for (Word bits = y[z]; bits; bits &= bits - 1)
        new_ids.push_back(static_cast<int>(z * 64) + __builtin_ctzll(bits));
    out_off[le + 1] = static_cast<int>(new_ids.size());
    begin = end;
  }
  out_off[0] = 0;
  if (!own)
    comp.ann_offsets.swap(new_off);
  comp.ann_ids.swap(new_ids);
  comp.useOwnAnnotation();
  comp.refreshNonzero();
  comp.g = m;
  comp.words = wn;
}

// ------------------------------------------------------------------ cut certificates

/** One class's cocycle representative, oriented: the edges of its support, each with
 *  the end it leaves from along its orientation (so z~(from -> to) = +1, z~(to -> from)
 *  = -1, 0 off the support), sorted by local edge id. */
struct OrientedCut
{
  struct Edge
  {
    int le;     // local edge id
    int from;   // local vertices
    int to;
    int arc;    // index of the arc from -> to in Component::arcs
    double len;
  };
  std::vector<Edge> edges;
  bool ok = false; // oriented: the support, signed, is an integer cocycle
};

/** Orients the supports \a cuts (each a Z2 cocycle of K_d: every triangle holds 0 or 2
 *  of its edges) into integer cocycles z~ = z mod 2: around every triangle with two
 *  support edges, they must be crossed in opposite senses (the triangle's boundary then
 *  adds up to 0). A parity union-find over each support's edges, one pass over the
 *  triangles for all of them; a support whose constraints contradict each other (as
 *  given, it is not the reduction of a +-1 integer cocycle) stays !ok. Each connected
 *  part of a support (through triangles) takes the orientation of its first edge. */
void
orientCuts(const LoopComplex& c, const Component& comp, std::vector<OrientedCut>& cuts)
{
  struct Entry
  {
    int edge;  // global edge
    int cut;   // which support
    int index; // its place in that support
  };
  std::vector<Entry> entries;
  std::vector<std::size_t> first(cuts.size() + 1, 0);
  for (std::size_t j = 0; j < cuts.size(); ++j) {
    first[j] = entries.size();
    for (std::size_t k = 0; k < cuts[j].edges.size(); ++k)
      entries.push_back({comp.globalEdge(cuts[j].edges[k].le), static_cast<int>(j), static_cast<int>(k)});
  }
  first[cuts.size()] = entries.size();
  const std::size_t ne = entries.size();
  // Union-find with parity over the entries (id = first[cut] + index): parity 1 to the
  // parent = opposite signs.
  std::vector<int> parent(ne);
  std::vector<unsigned char> par(ne, 0);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x, int& p) {
    p = 0;
    int r = x;
    while (parent[static_cast<std::size_t>(r)] != r) {
      p ^= par[static_cast<std::size_t>(r)];
      r = parent[static_cast<std::size_t>(r)];
    }
    // Path compression with the parities to the root.
    int q = x, pq = p;
    while (parent[static_cast<std::size_t>(q)] != q) {
      const int next = parent[static_cast<std::size_t>(q)];
      const int pn = pq ^ par[static_cast<std::size_t>(q)];
      parent[static_cast<std::size_t>(q)] = r;
      par[static_cast<std::size_t>(q)] = static_cast<unsigned char>(pq);
      q = next;
      pq = pn;
    }
    return r;
  };
  std::vector<char> bad(cuts.size(), 0);
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.edge != b.edge ? a.edge < b.edge : a.cut < b.cut;
  });
  std::vector<std::uint64_t> in_support((c.edges.size() + 63) / 64, 0);
  for (const Entry& e : entries)
    in_support[static_cast<std::size_t>(e.edge) >> 6] |= std::uint64_t(1) << (e.edge & 63);
  auto member = [&](int e) { return (in_support[static_cast<std::size_t>(e) >> 6] >> (e & 63)) & 1; };
  for (const auto& t : c.triangles) {
    const bool h0 = member(t[0]), h1 = member(t[1]), h2 = member(t[2]);
    if (!(h0 | h1 | h2))
      continue;
    // Vertices a < b < x; the boundary runs along ab and bx, against ax.
    const LoopComplex::Edge& e2 = c.edges[static_cast<std::size_t>(t[2])];
    const LoopComplex::Edge& e1 = c.edges[static_cast<std::size_t>(t[1])];
    std::array<int, 3> v{e2.u, e2.v, e1.u == e2.u || e1.u == e2.v ? e1.v : e1.u};
    std::sort(v.begin(), v.end());
    auto sigma = [&](int e) {
      const LoopComplex::Edge& ed = c.edges[static_cast<std::size_t>(e)];
      return ed.u == v[0] && ed.v == v[2] ? -1 : 1;
    };
    // Entries of each of the three edges (ranges of the sorted entries).
    std::array<std::pair<std::size_t, std::size_t>, 3> range{};
    for (int k = 0; k < 3; ++k) {
      range[static_cast<std::size_t>(k)] = {0, 0};
      if (!member(t[static_cast<std::size_t>(k)]))
        continue;
      const int e = t[static_cast<std::size_t>(k)];
      auto lo = std::lower_bound(entries.begin(), entries.end(), e,
                                 [](const Entry& a, int x) { return a.edge < x; });
      auto hi = lo;
      while (hi != entries.end() && hi->edge == e)
        ++hi;
      range[static_cast<std::size_t>(k)] = {static_cast<std::size_t>(lo - entries.begin()),
                                            static_cast<std::size_t>(hi - entries.begin())};
    }
    // Per support: its edges among the three (0 or 2 for a cocycle).
    for (int k = 0; k < 3; ++k)
      for (std::size_t q = range[static_cast<std::size_t>(k)].first; q < range[static_cast<std::size_t>(k)].second; ++q) {
        const Entry& a = entries[q];
        int count = 1;
        const Entry* other = nullptr;
        int other_k = -1;
        bool seen_before = false;
        for (int k2 = 0; k2 < 3; ++k2) {
          if (k2 == k)
            continue;
          for (std::size_t q2 = range[static_cast<std::size_t>(k2)].first; q2 < range[static_cast<std::size_t>(k2)].second; ++q2)
            if (entries[q2].cut == a.cut) {
              ++count;
              other = &entries[q2];
              other_k = k2;
              seen_before |= k2 < k;
            }
        }
        if (count != 2) {
          bad[static_cast<std::size_t>(a.cut)] = 1;
          continue;
        }
        if (seen_before)
          continue; // (the pair is handled once, from its first edge)
        const int ia = static_cast<int>(first[static_cast<std::size_t>(a.cut)]) + a.index;
        const int ib = static_cast<int>(first[static_cast<std::size_t>(other->cut)]) + other->index;
        // sigma_a s_a + sigma_b s_b = 0: opposite signs when sigma_a = sigma_b.
        const int want = sigma(t[static_cast<std::size_t>(k)]) == sigma(t[static_cast<std::size_t>(other_k)]) ? 1 : 0;
        int pa, pb;
        const int ra = find(ia, pa), rb = find(ib, pb);
        if (ra == rb) {
          if ((pa ^ pb) != want)
            bad[static_cast<std::size_t>(a.cut)] = 1;
        }
        else {
          parent[static_cast<std::size_t>(rb)] = ra;
          par[static_cast<std::size_t>(rb)] = static_cast<unsigned char>(pa ^ pb ^ want);
        }
      }
  }
  for (std::size_t j = 0; j < cuts.size(); ++j) {
    cuts[j].ok = !bad[j];
    if (!cuts[j].ok)
      continue;
    for (std::size_t k = 0; k < cuts[j].edges.size(); ++k) {
      int p;
      find(static_cast<int>(first[j] + k), p);
      OrientedCut::Edge& ed = cuts[j].edges[k];
      // Sign +1: along the global orientation (lower global vertex id first).
      const bool along = comp.vertices[static_cast<std::size_t>(ed.from)] < comp.vertices[static_cast<std::size_t>(ed.to)];
      if (along == (p == 1)) {
        // Reverse: the arc to -> from.
        std::swap(ed.from, ed.to);
        int back = -1;
        for (int i = comp.offsets[static_cast<std::size_t>(ed.from)]; i < comp.offsets[static_cast<std::size_t>(ed.from) + 1]; ++i)
          if (comp.arcs[static_cast<std::size_t>(i)].edge == ed.le) {
            back = i;
            break;
          }
        ed.arc = back;
      }
    }
  }
}

/** A lower bound on every closed walk of one class by a circle-valued potential (a "cut
 *  certificate"). Let z be a Z2 cocycle representing the class (a walk has z odd iff it
 *  is of the class: pairs to 1 with it) and z~ an integer cocycle equal to z mod 2
 *  (orientCuts). A walk with z odd has <z~, walk> odd, so non-zero. If a potential phi
 *  on the vertices has phi(y) - phi(x) <= |xy| - T z~(x -> y) on every arc, summing
 *  around a closed walk C gives |C| >= T <z~, C>, and with C reversed, |C| >= T
 *  |<z~, C>| >= T: every walk of the class is at least T long (phi / T, mod 1, maps K_d
 *  onto a circle of circumference T, 1-Lipschitz, winding once around each such walk).
 *  Such a phi exists iff no closed walk C is shorter than T |<z~, C>|; the shortest
 *  paths from "anywhere" (0 at every vertex) with the arc weights |xy| - T z~(x -> y),
 *  negative along the support's orientation, are one: a label-correcting search (a
 *  Dijkstra that takes vertices again when they improve). When there is no such phi,
 *  the search's parent pointers close a cycle C with |C| < T <z~, C>; with <z~, C> = 1,
 *  a walk of the class shorter than T (returned). With T at the lightest candidate of
 *  the class (a torus's meridian: every loop around the tube is about as long, so a
 *  level's roots all search about as far), the search touches the vertices within T of
 *  the support; where the class's walks are all about as long, walks that wrap around
 *  the cut several times lower phi a little on each pass, so that it may take many
 *  passes (and gives up at its budget). */
class alignas(64) CutCertificate
{
public:
  explicit CutCertificate(const Component& comp)
    : c_(comp)
    , n_(comp.vertices.size())
    , phi_(n_, 0.0)
    , parent_(n_, -1)
    , parent_arc_(n_, -1)
    , mark_(n_, 0)
    , in_cut_((comp.num_edges + 63) / 64, 0)
    , on_cut_((n_ + 63) / 64, 0)
    , debug_(std::getenv("PCL_LOOPS_DEBUG") != nullptr)
  {}

  enum Outcome
  {
    kCertified, // every walk of the class is at least *lower long
    kShorter,   // a closed walk C through *vertex, *length < T <z~, C> long (pairing())
    kFailed     // neither (the orientation's walks with |<z~, C>| > 1, or too much work)
  };

  /** Runs at \a T; \a min_edge, \a max_edge: the complex's shortest and longest edge
   *  (for the rounding bound); kFailed past \a budget vertices taken from the queue
   *  (checked with the parent pointers' cycle check, every max(64, touched) of them). */
  Outcome
  run(const OrientedCut& cut, double T, double min_edge, double max_edge, std::size_t budget, int* vertex,
      double* length, double* lower)
  {
    budget_ = budget;
    for (int v : touched_) {
      phi_[static_cast<std::size_t>(v)] = 0.0;
      parent_[static_cast<std::size_t>(v)] = -1;
    }
    touched_.clear();
    heap_.clear();
    cut_ = &cut;
    for (const OrientedCut::Edge& e : cut.edges) {
      in_cut_[static_cast<std::size_t>(e.le) >> 6] |= std::uint64_t(1) << (e.le & 63);
      for (int v : {e.from, e.to})
        on_cut_[static_cast<std::size_t>(v) >> 6] |= std::uint64_t(1) << (v & 63);
    }
    const Outcome out = search(T, min_edge, max_edge, vertex, length, lower);
    for (const OrientedCut::Edge& e : cut.edges) {
      in_cut_[static_cast<std::size_t>(e.le) >> 6] = 0;
      for (int v : {e.from, e.to})
        on_cut_[static_cast<std::size_t>(v) >> 6] = 0;
    }
    return out;
  }

  std::size_t
  popped() const
  {
    return popped_;
  }

private:
  using Item = std::pair<double, int>;

  /** z~ on the arc \a i, which leaves \a x. */
  int
  zOf(int x, int i) const
  {
    const Component::Arc& a = c_.arcs[static_cast<std::size_t>(i)];
    if (!((in_cut_[static_cast<std::size_t>(a.edge) >> 6] >> (a.edge & 63)) & 1))
      return 0;
    const auto it = std::lower_bound(cut_->edges.begin(), cut_->edges.end(), a.edge,
                                     [](const OrientedCut::Edge& e, int le) { return e.le < le; });
    return it->from == x ? 1 : -1;
  }

  void
  push(double d, int v)
  {
    heap_.emplace_back(d, v);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<Item>());
  }

  /** A cycle of the parent pointers (a vertex on it), or -1. */
  int
  parentCycle()
  {
    int found = -1;
    int walk = 0;
    marked_.clear();
    for (int v : touched_) {
      if (mark_[static_cast<std::size_t>(v)] != 0)
        continue;
      ++walk;
      int x = v;
      while (x >= 0 && mark_[static_cast<std::size_t>(x)] == 0) {
        mark_[static_cast<std::size_t>(x)] = walk;
        marked_.push_back(x); // (a parent may be a vertex never improved: not touched)
        x = parent_[static_cast<std::size_t>(x)];
      }
      if (x >= 0 && mark_[static_cast<std::size_t>(x)] == walk) {
        found = x;
        break;
      }
    }
    for (int v : marked_)
      mark_[static_cast<std::size_t>(v)] = 0;
    return found;
  }

  Outcome
  search(double T, double min_edge, double max_edge, int* vertex, double* length, double* lower)
  {
    auto touch = [&](int v) {
      if (parent_[static_cast<std::size_t>(v)] < 0 && phi_[static_cast<std::size_t>(v)] == 0.0)
        touched_.push_back(v);
    };
    for (const OrientedCut::Edge& e : cut_->edges) {
      const double w = e.len - T;
      if (w < phi_[static_cast<std::size_t>(e.to)]) {
        touch(e.to);
        phi_[static_cast<std::size_t>(e.to)] = w;
        parent_[static_cast<std::size_t>(e.to)] = e.from;
        parent_arc_[static_cast<std::size_t>(e.to)] = e.arc;
        push(w, e.to);
      }
    }
    const std::size_t max_pops = budget_;
    std::size_t pops = 0, next_check = 64;
    double most = 0; // max |phi|
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<Item>());
      const Item top = heap_.back();
      heap_.pop_back();
      const int x = top.second;
      const std::size_t xs = static_cast<std::size_t>(x);
      if (top.first > phi_[xs])
        continue;
      ++pops;
      ++popped_;
      most = std::max(most, -top.first);
      if (pops >= next_check) {
        const int on_cycle = parentCycle();
        if (on_cycle >= 0)
          return closeCycle(on_cycle, T, vertex, length);
        if (pops > max_pops)
          return kFailed;
        next_check = pops + std::max<std::size_t>(64, touched_.size());
      }
      const double dx = top.first;
      const bool x_on_cut = (on_cut_[xs >> 6] >> (xs & 63)) & 1;
      for (int i = c_.offsets[xs]; i < c_.offsets[xs + 1]; ++i) {
        const Component::Arc& a = c_.arcs[static_cast<std::size_t>(i)];
        const int z = x_on_cut ? zOf(x, i) : 0;
        const double nd = dx + (z == 0 ? a.len : a.len - T * z);
        const std::size_t ys = static_cast<std::size_t>(a.to);
        if (nd < phi_[ys]) {
          // A closed walk shorter than T <z~, C> crosses the support along its
          // orientation: when such an arc improves y and y is an ancestor of x, the
          // parent pointers close one (Dijkstra's order takes the shortest wrap first).
          bool closes = false;
          if (z == 1) {
            std::size_t steps = 0;
            for (int q = x; q >= 0 && steps <= n_; q = parent_[static_cast<std::size_t>(q)], ++steps)
              if (q == a.to) {
                closes = true;
                break;
              }
          }
          touch(a.to);
          phi_[ys] = nd;
          parent_[ys] = x;
          parent_arc_[ys] = i;
          if (closes)
            return closeCycle(a.to, T, vertex, length);
          push(nd, a.to);
        }
      }
    }
    const int on_cycle = parentCycle(); // (a cycle of exactly zero weight stays)
    if (on_cycle >= 0)
      return closeCycle(on_cycle, T, vertex, length);
    // Rounding: each arc's inequality holds up to the error of one subtraction and one
    // addition, at most 2^-52 (|phi| + T + longest edge); a closed walk shorter than T
    // has fewer than T / min_edge + 1 edges (and a shortest one is simple: at most n).
    const double per_arc = std::ldexp(most + T + std::max(max_edge, T), -52);
    const double edges = std::min(static_cast<double>(n_), min_edge > 0 ? T / min_edge + 1 : static_cast<double>(n_));
    *lower = T - edges * per_arc;
    return kCertified;
  }

  Outcome
  closeCycle(int x0, double T, int* vertex, double* length)
  {
    double len = 0;
    int pairing = 0;
    int y = x0;
    std::size_t steps = 0;
    do {
      const int p = parent_[static_cast<std::size_t>(y)];
      const int i = parent_arc_[static_cast<std::size_t>(y)];
      len += c_.arcs[static_cast<std::size_t>(i)].len;
      pairing += zOf(p, i);
      y = p;
    } while (y != x0 && ++steps <= n_);
    if (debug_)
      std::fprintf(stderr, "      parent cycle: %zu arcs, length %.9g, pairing %d, T %.9g\n", steps + 1, len, pairing, T);
    if (y != x0 || pairing < 1 || !(len < T * pairing))
      return kFailed;
    // The heads of its crossings along the orientation (where it enters the support's
    // positive side), up to kHeads spread along it: with pairing k > 1 (k wraps, on
    // average shorter than T: the walks of the class are then all about as long, like
    // a torus's meridians) the caller looks for a shorter walk of the class through
    // them.
    heads_.clear();
    y = x0;
    do {
      const int p = parent_[static_cast<std::size_t>(y)];
      if (zOf(p, parent_arc_[static_cast<std::size_t>(y)]) == 1)
        heads_.push_back(y);
      y = p;
    } while (y != x0);
    if (heads_.size() > kHeads) {
      std::vector<int> spread;
      for (std::size_t q = 0; q < kHeads; ++q)
        spread.push_back(heads_[q * heads_.size() / kHeads]);
      heads_.swap(spread);
    }
    pairing_ = pairing;
    *vertex = x0;
    *length = len;
    return kShorter;
  }

public:
  /** After kShorter: the closed walk's pairing <z~, C> (1: a walk of the class shorter
   *  than T) and the heads of its crossings. */
  int
  pairing() const
  {
    return pairing_;
  }
  const std::vector<int>&
  heads() const
  {
    return heads_;
  }

private:
  static constexpr std::size_t kHeads = 4;
  std::vector<int> heads_;
  int pairing_ = 0;

  const Component& c_;
  std::size_t n_;
  std::vector<double> phi_;
  std::vector<int> parent_;
  std::vector<int> parent_arc_;
  std::vector<int> mark_;
  std::vector<std::uint64_t> in_cut_;
  std::vector<std::uint64_t> on_cut_; // vertices with a support edge (few: tested first)
  std::vector<int> touched_;
  std::vector<int> marked_;
  std::vector<Item> heap_;
  const OrientedCut* cut_ = nullptr;
  std::size_t popped_ = 0;
  std::size_t budget_ = 0;
  bool debug_ = false;
};

} // namespace

void
computeShortestBasis(const LoopComplex& c,
                     const ShortestBasisOptions& options,
                     ShortestBasisResult& out)
{
  out = ShortestBasisResult();
  out.exact = options.exact;
  const auto t0 = std::chrono::steady_clock::now();
  Annotation ann;
  computeAnnotation(c, ann);
  out.stats.annotation_ms = msSince(t0);
  out.rank = ann.rank;
  out.pairs = std::move(ann.pairs); // not needed below
  out.num_components = ann.num_components;
  const auto t1 = std::chrono::steady_clock::now();
  if (ann.rank == 0)
    return;

  // Vertices per component (only those with classes).
  std::vector<int> class_begin(static_cast<std::size_t>(ann.num_components) + 1, 0);
  for (int comp : ann.class_component)
    ++class_begin[static_cast<std::size_t>(comp) + 1];
  for (std::size_t i = 0; i < static_cast<std::size_t>(ann.num_components); ++i)
    class_begin[i + 1] += class_begin[i];
  std::vector<std::vector<int>> comp_vertices(static_cast<std::size_t>(ann.num_components));
  for (std::size_t v = 0; v < c.numVertices(); ++v) {
    const int k = ann.vertex_component[v];
    if (class_begin[static_cast<std::size_t>(k) + 1] > class_begin[static_cast<std::size_t>(k)])
      comp_vertices[static_cast<std::size_t>(k)].push_back(static_cast<int>(v));
  }
  // Median edge length: the unit of the first phase's radius.
  double median_edge = 0.0;
  if (!c.edges.empty())
    median_edge = c.edges[c.edges.size() / 2].length;
  const double phase1_radius =
      (options.first_phase_radius > 0 ? options.first_phase_radius : 2.5) * median_edge;

  const bool debug = std::getenv("PCL_LOOPS_DEBUG") != nullptr;
  const int workers = static_cast<int>(detail::workerCount(static_cast<unsigned>(std::max(options.threads, 0))));
  std::vector<int> global_to_local(c.numVertices(), -1);
  std::vector<int> edge_to_local; // entries of the current component (see makeComponent)
  int last_with_classes = -1; // the annotation's arrays are not needed past its component
  for (int k = 0; k < ann.num_components; ++k)
    if (class_begin[static_cast<std::size_t>(k) + 1] > class_begin[static_cast<std::size_t>(k)])
      last_with_classes = k;
  for (int k = 0; k < ann.num_components; ++k) {
    int g = class_begin[static_cast<std::size_t>(k) + 1] - class_begin[static_cast<std::size_t>(k)];
    if (g == 0)
      continue;
    ++out.stats.components_with_loops;
    const std::size_t comp_settled0 = out.stats.settled_vertices; // (for options.work_limit)
    Component comp = makeComponent(c, ann, k == last_with_classes, comp_vertices[static_cast<std::size_t>(k)],
                                   class_begin[static_cast<std::size_t>(k)], g, global_to_local,
                                   edge_to_local, static_cast<std::size_t>(workers));
    if (k == last_with_classes) {
      // Copied or moved into the component (98 KB on the 4k mug, beside the component's
      // projected annotation at the search's peak before).
      std::vector<int>().swap(ann.offsets);
      std::vector<int>().swap(ann.ids);
    }
    if (debug && comp.vertices.size() >= 100000)
      std::fprintf(stderr, "  component of %zu vertices ready, search so far %.1f ms\n", comp.vertices.size(), msSince(t1));
    std::size_t W = comp.words;
    const int nc = static_cast<int>(comp.vertices.size());
    // One priority queue per worker, shared by its searches (they run one at a time):
    // a queue keeps the capacity of its largest search (five of 34-180 KB, one per
    // search, on the 4k mug at 8 x before).
    RadixHeap main_heap;
    std::vector<RadixHeap> worker_heaps(static_cast<std::size_t>(std::max(workers - 1, 0)));
    auto heapOf = [&](std::size_t t) { return t == 0 ? &main_heap : &worker_heaps[t - 1]; };
    TreeSearch ts(comp, &main_heap);
    CandidatePool pool(W);
    // Workers only pay off on large components; the result does not depend on them.
    const bool parallel = workers > 1 && static_cast<std::size_t>(nc) >= options.parallel_min_vertices;
    std::vector<std::pair<Candidate, std::vector<Word>>> basis;
    // The basis's first n_certified loops (pre_accepted first) are provably the first
    // loops of a shortest basis (ShortLoop::certified); all of them unless the
    // approximate mode or the work limit chose the rest.
    std::size_t n_certified = std::numeric_limits<std::size_t>::max();

    // Wide classes (many loops in one component, typically sampling gaps): a first
    // level from every root with radius rho0 and sparse class lists certifies the basis
    // loops up to 2 rho0 (the same argument as the levels below); the rest of the
    // search then runs in the quotient H1 / span(certified), usually one word wide.
    std::vector<Candidate> pre_accepted;
    bool sparse_done = false;
    double sparse_certified = 0; // the sparse levels certified every loop up to this
    std::vector<int> sparse_roots;   // the sparse level's roots (kept while no class is certified)
    std::vector<int> root_rank;      // per vertex: its place in sparse_roots (INT_MAX if none)
    std::vector<ExclusionContext> ex_contexts; // the root exclusions of the levels (Candidate::context)
    bool sparse_roots_valid = false;
    // At most three sparse levels (rho0, 2 rho0, 4 rho0), while the classes are wide:
    // past that, balls get large and the dense levels below (with far-cut bounds and
    // corridors once the classes fit four words) are cheaper.
    for (double rho_s = phase1_radius;
         options.pruning && W > options.dense_words_max && !sparse_done && rho_s <= kSparseLevels * phase1_radius;
         rho_s *= 2) {
      // Every root with the same radius: independent runs, split over the workers and
      // merged in root order (a class keeps its first lightest candidate, as in one run).
      const int nthreads = parallel ? workers : 1;
      // Roots: one end of every edge of the support of cocycle representatives of all
      // classes (every loop whose class is not yet spanned has an edge there, see the
      // dense levels below): the relabelled annotation a_f (CocycleLabels), or with
      // cocycle_passes < 0 the representatives a'(e) = P(u) + P(v) + a(e) of one full
      // tree's classes (sparse lists), and every vertex when those lists grow too long.
      // (Taking for each class the thinner of the two saved 0.3 % of a_f's roots on the
      // 50k-point mug at 4 x spacing, for a full tree's time.)
      std::vector<int>& sroots = sparse_roots;
      if (!sparse_roots_valid) {
        sparse_roots_valid = true;
        std::vector<std::pair<int, int>> sup;
        std::vector<int> va, vb;
        auto collect = [&](auto&& valueOf) {
          for (int x = 0; x < nc; ++x)
            for (int i = comp.offsets[static_cast<std::size_t>(x)];
                 i < comp.offsets[static_cast<std::size_t>(x) + 1]; ++i) {
              const int y = comp.arcs[static_cast<std::size_t>(i)].to;
              if (y < x)
                continue;
              valueOf(x, i, vb);
              if (!vb.empty())
                sup.emplace_back(x, y);
            }
        };
        bool have_support = true;
        if (options.cocycle_passes >= 0) {
          CocycleLabels fl;
          fl.relabel(comp, options.cocycle_passes);
          collect([&](int x, int i, std::vector<int>& out) { fl.value(comp, x, i, out, va); });
        }
        else {
          SparseTreeSearch full(comp);
          const std::size_t cap = 48 * static_cast<std::size_t>(nc);
          have_support = full.run(0, kInf, nullptr, nullptr, cap) == static_cast<std::size_t>(nc);
          if (have_support)
            collect([&](int x, int i, std::vector<int>& out) {
              const Component::Arc& a = comp.arcs[static_cast<std::size_t>(i)];
              const auto px = full.classOf(x), py = full.classOf(a.to);
              xorSorted(px.first, px.second, py.first, py.second, va);
              xorSorted(va.data(), va.size(), comp.annotation(a.edge).first, comp.annotation(a.edge).second, out);
            });
        }
        if (have_support) {
          std::vector<int> deg(static_cast<std::size_t>(nc), 0);
          std::vector<char> mark(static_cast<std::size_t>(nc), 0);
          for (const auto& xy : sup) {
            ++deg[static_cast<std::size_t>(xy.first)];
            ++deg[static_cast<std::size_t>(xy.second)];
          }
          sroots = vertexCover(sup, deg, mark);
          std::sort(sroots.begin(), sroots.end());
        }
        else {
          sroots.resize(static_cast<std::size_t>(nc));
          std::iota(sroots.begin(), sroots.end(), 0);
        }
        if (debug)
          std::fprintf(stderr, "  sparse level roots: %zu of %d (%s, %zu support edges), %.1f ms\n", sroots.size(), nc,
                       !have_support ? "class lists too long" : options.cocycle_passes >= 0 ? "relabelled annotation" : "tree cocycles",
                       sup.size(), msSince(t1));
      }
      if (rho_s == phase1_radius && options.sparse_probe_min_roots != std::numeric_limits<std::size_t>::max() &&
          sroots.size() >= options.sparse_probe_min_roots) {
        // Whether the first level pays: it costs a quarter to two fifths of the next
        // (half the radius) and saves that level little unless it certifies most
        // classes (on sampling gaps at 4 x spacing it certified 1-26 % and saved the
        // next level 0.3-10 % of its roots). Every kSparseSample-th root
        // (the roots are sorted, and local ids follow space) estimates how many: the
        // rank of their candidates up to 2 rho0, times kSparseSample (each loop passes
        // through at least one root, often several, so this tends to overestimate).
        // Skipping a level is exact: each level certifies every loop up to its own
        // 2 rho from its own roots, whatever the levels before it certified.
        std::vector<SparsePool> ppools(static_cast<std::size_t>(nthreads));
        const std::size_t ns = sroots.size() / kSparseSample;
        std::vector<std::size_t> pset(static_cast<std::size_t>(nthreads), 0);
        std::vector<PerWorker<std::size_t>> pcand(static_cast<std::size_t>(nthreads));
        runSlices(static_cast<std::size_t>(nthreads), ns, [&](std::size_t t, std::size_t b, std::size_t e) {
          SparseTreeSearch sts(comp);
          for (std::size_t i = b; i < e; ++i)
            pset[t] += sts.run(sroots[i * kSparseSample], rho_s, ppools[t], &pcand[t].v);
        });
        std::vector<std::vector<int>> keys;
        for (const SparsePool& pp : ppools)
          pp.forEach([&](const int* ids, std::size_t n, const Candidate& cd) {
            if (cd.weight <= 2 * rho_s)
              keys.emplace_back(ids, ids + n);
          });
        SparseEchelon pech(g);
        std::size_t prank = 0;
        for (std::vector<int>& key : keys)
          if (pech.reduce(key)) {
            pech.add(key);
            ++prank;
          }
        for (std::size_t t = 0; t < pset.size(); ++t) {
          out.stats.settled_vertices += pset[t];
          out.stats.candidates += pcand[t].v;
        }
        const bool skip = prank * kSparseSample < static_cast<std::size_t>(g);
        if (debug)
          std::fprintf(stderr, "  sparse level probe: %zu of %zu roots, rank %zu of %d: %s, %.1f ms\n", ns,
                       sroots.size(), prank, g, skip ? "level skipped" : "level runs", msSince(t1));
        ++out.stats.sparse_probes;
        if (skip) {
          ++out.stats.sparse_levels_skipped;
          continue;
        }
      }
      // Root i's search leaves out roots 0 .. i-1. Exact: a cycle C of nonzero class
      // has a root on it (it crosses the support); let x be its first. Every vertex
      // of C is within |C| / 2 <= rho of x along C, which avoids the earlier roots,
      // so x's tree (in the graph without them) settles all of C, and C is the Z2 sum
      // of the candidates T(u) + uv + T(v) of its non-tree edges uv, each of weight at
      // most |C| (d(x, u) and d(x, v) are at most the two arcs of C around uv). So
      // the candidates up to any t <= 2 rho span every cycle up to t, as before.
      // (The candidates keep the exclusion for tracing: their trees are those of the
      // graph without the earlier roots.)
      int sparse_context = -1;
      if (options.root_exclusion) {
        root_rank.assign(static_cast<std::size_t>(nc), std::numeric_limits<int>::max());
        sparse_context = static_cast<int>(ex_contexts.size());
        ex_contexts.emplace_back();
        for (std::size_t i = 0; i < sroots.size(); ++i) {
          root_rank[static_cast<std::size_t>(sroots[i])] = static_cast<int>(i);
          ex_contexts.back().push_back({sroots[i], static_cast<int>(i), rho_s});
        }
      }
      const int* rank_of = options.root_exclusion ? root_rank.data() : nullptr;
      std::vector<SparsePool> spools(static_cast<std::size_t>(nthreads));
      std::vector<std::size_t> settled_t(static_cast<std::size_t>(nthreads), 0);
      std::vector<PerWorker<std::size_t>> cand_t(static_cast<std::size_t>(nthreads));
      std::vector<std::size_t> blocked_t(static_cast<std::size_t>(nthreads), 0);
      runSlices(static_cast<std::size_t>(nthreads), sroots.size(), [&](std::size_t t, std::size_t b, std::size_t e) {
        SparseTreeSearch sts(comp);
        for (std::size_t i = b; i < e; ++i) {
          settled_t[t] += sts.run(sroots[i], rho_s, spools[t], &cand_t[t].v, rank_of, static_cast<int>(i), sparse_context);
          blocked_t[t] += sts.blocked();
        }
      });
      for (std::size_t bt : blocked_t)
        out.stats.excluding_roots += bt;
      SparsePool spool = std::move(spools[0]);
      for (std::size_t t = 1; t < spools.size(); ++t)
        spools[t].forEach([&](const int* ids, std::size_t n, const Candidate& cd) { spool.offer(ids, n, cd); });
      for (std::size_t t = 0; t < settled_t.size(); ++t) {
        out.stats.settled_vertices += settled_t[t];
        out.stats.candidates += cand_t[t].v;
      }
      out.stats.phase1_roots += sroots.size();
      struct Entry
      {
        Candidate cand;
        const int* ids;
        std::size_t n;
      };
      std::vector<Entry> all;
      spool.forEach([&](const int* ids, std::size_t n, const Candidate& cd) {
        all.push_back({cd, ids, n});
      });
      std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) {
        if (a.cand.weight != b.cand.weight)
          return a.cand.weight < b.cand.weight;
        if (a.cand.root != b.cand.root)
          return a.cand.root < b.cand.root;
        return a.cand.edge < b.cand.edge;
      });
      SparseEchelon sech(g);
      std::vector<int> vec;
      std::size_t certified_here = 0;
      for (const Entry& e : all) {
        if (e.cand.weight > 2 * rho_s)
          break;
        vec.assign(e.ids, e.ids + e.n);
        if (sech.reduce(vec)) {
          sech.add(vec);
          pre_accepted.push_back(e.cand);
          ++certified_here;
        }
      }
      sparse_certified = 2 * rho_s;
      if (debug)
        std::fprintf(stderr, "  sparse level: rho %.4g, certified %zu of %d, pool %zu, %.1f ms\n", rho_s,
                     certified_here, g, all.size(), msSince(t1));
      if (static_cast<int>(certified_here) == g) {
        sparse_done = true;
        break;
      }
      if (certified_here == 0)
        continue;
      sparse_roots_valid = false;
      std::size_t wn = 0;
      int m = 0;
      const std::vector<Word> T = quotientFromEchelon(sech.rows(), sech.pivotRow(), g, wn, m);
      projectAnnotation(comp, T, wn, m);
      CandidatePool npool(wn);
      std::vector<Word> y(wn);
      for (const Entry& e : all) {
        std::fill(y.begin(), y.end(), Word(0));
        for (std::size_t i = 0; i < e.n; ++i)
          for (std::size_t z = 0; z < wn; ++z)
            y[z] ^= T[static_cast<std::size_t>(e.ids[i]) * wn + z];
        bool nonzero = false;
        for (Word x : y)
          nonzero |= x != 0;
        if (nonzero)
          npool.offer(y.data(), e.cand);
      }
      pool = std::move(npool);
      g = m;
      W = wn;
    }
    if (sparse_done) {
      // Everything certified by the sparse level.
    }
    else
    if (options.exact && !options.pruning) {
      // The plain exact method: every root, full trees.
      for (int r = 0; r < nc; ++r)
        out.stats.settled_vertices += ts.run(r, kInf, &pool, nullptr, &out.stats.candidates);
      out.stats.phase1_roots += static_cast<std::size_t>(nc);
      basis = greedyBasis(pool, W, g);
    }
    else if (!options.exact) {
      // Approximate: full trees from landmark roots (farthest-point order).
      n_certified = pre_accepted.size();
      std::vector<double> best(static_cast<std::size_t>(nc), kInf);
      int root = 0;
      const int count = std::max(1, options.approximate_roots);
      for (int r = 0; r < count && r < nc; ++r) {
        out.stats.settled_vertices += ts.run(root, kInf, &pool, nullptr, &out.stats.candidates);
        ++out.stats.phase1_roots;
        int far = -1;
        double fd = -1;
        for (int v = 0; v < nc; ++v) {
          best[static_cast<std::size_t>(v)] = std::min(best[static_cast<std::size_t>(v)], ts.dist(v));
          if (best[static_cast<std::size_t>(v)] > fd) {
            fd = best[static_cast<std::size_t>(v)];
            far = v;
          }
        }
        if (fd <= 0)
          break;
        root = far;
      }
      basis = greedyBasis(pool, W, g);
    }
    else {
      // 1. A full tree from one root: its candidates span H1, so the greedy gives a
      //    basis whose longest loop L bounds the longest loop of a shortest basis.
      //    Its classes P_r0 also give cocycle representatives for step 2.
      //    Trees from a few roots spread out by farthest-point order (the first is
      //    local vertex 0): each gives cohomologous cocycle representatives
      //    a'_t(e) = P_t(u) + P_t(v) + a(e), and each class may take its thinnest one.
      std::size_t Wq = W; // words of the current class space (H1 modulo certified)
      int gq = g;
      std::vector<std::vector<Word>> P;
      // Up to kTrees trees while the classes are narrow (their P_t cost Wq words per
      // vertex each): the first now, the others as soon as Wq <= 4 (after a level's
      // projection, in the quotient coordinates of that moment). Roots: local vertex 0,
      // then farthest-point order in the graph metric (plain trees, cheap); the trees
      // with classes then run on the workers.
      std::vector<double> mind(static_cast<std::size_t>(nc), kInf);
      std::vector<int> tree_roots;
      int next_root = 0;
      std::size_t folded = 0; // roots whose plain trees are in mind
      // The farthest-point chain (each root needs the plain trees of those before it)
      // runs on this thread and hands each root on as soon as it is chosen; the trees
      // with classes run on the workers meanwhile, this one joining them when the
      // chain is done (before, the chain ran first: 125 of the 480 ms the six trees
      // took on the 300k-point mug at 4 x). Each tree writes only its own slots, merged
      // in root order, so nothing depends on the workers.
      auto addTrees = [&](int upto) {
        if (static_cast<int>(tree_roots.size()) >= upto)
          return;
        const std::size_t want = static_cast<std::size_t>(upto) - tree_roots.size();
        const std::size_t base = P.size();
        std::vector<int> fresh(want, -1);
        std::vector<CandidatePool> tpools(want, CandidatePool(Wq));
        std::vector<std::size_t> st(want, 0), cn(want, 0);
        // (Allocated here, as the calling thread's: a worker's allocations stay in its
        // own malloc arena, whose freed blocks the later projections on this thread
        // would not reuse: +60-70 B per point at 4k-50k.)
        P.resize(base + want, std::vector<Word>(static_cast<std::size_t>(nc) * Wq));
        std::mutex mu;
        std::condition_variable cv;
        std::size_t published = 0, taken = 0;
        bool chain_done = false;
        auto chain = [&] {
          struct Done // (also when the chain throws: no worker waits for ever)
          {
            std::mutex& mu;
            std::condition_variable& cv;
            bool& done;
            ~Done()
            {
              {
                std::lock_guard<std::mutex> lock(mu);
                done = true;
              }
              cv.notify_all();
            }
          } done{mu, cv, chain_done};
          while (static_cast<int>(tree_roots.size()) < upto) {
            if (!tree_roots.empty()) {
              // The farthest vertex from the roots so far (their plain trees folded in
              // only now, when another root is wanted). Each root's tree only grows over
              // the vertices it brings closer (its Voronoi cell), so the k-th costs about
              // 1/k of a full tree; mind is the same as with full trees.
              for (std::size_t i = folded; i < tree_roots.size(); ++i) {
                ts.run(tree_roots[i], kInf, nullptr, nullptr, nullptr, nullptr, i == 0 ? nullptr : mind.data());
                for (int x : ts.settledOrder())
                  mind[static_cast<std::size_t>(x)] = std::min(mind[static_cast<std::size_t>(x)], ts.dist(x));
              }
              folded = tree_roots.size();
              next_root = -1;
              double fd = 0;
              for (int x = 0; x < nc; ++x)
                if (mind[static_cast<std::size_t>(x)] > fd) {
                  fd = mind[static_cast<std::size_t>(x)];
                  next_root = x;
                }
              if (next_root < 0)
                break;
            }
            tree_roots.push_back(next_root);
            {
              std::lock_guard<std::mutex> lock(mu);
              fresh[published++] = next_root;
            }
            cv.notify_one();
          }
          if (debug)
            std::fprintf(stderr, "  farthest-point roots chosen, search so far %.1f ms\n", msSince(t1));
        };
        auto consume = [&](TreeSearch& tt) {
          while (true) {
            std::size_t i;
            {
              std::unique_lock<std::mutex> lock(mu);
              cv.wait(lock, [&] { return taken < published || chain_done; });
              if (taken >= published)
                return;
              i = taken++;
            }
            st[i] = tt.run(fresh[i], kInf, &tpools[i], nullptr, &cn[i]);
            for (int x = 0; x < nc; ++x)
              std::memcpy(&P[base + i][static_cast<std::size_t>(x) * Wq], tt.classOf(x), Wq * sizeof(Word));
          }
        };
        const std::size_t tw = parallel ? std::min(static_cast<std::size_t>(workers), want) : 1;
        const bool overlap = tw > 1 && static_cast<std::size_t>(nc) >= options.overlap_min_vertices;
        if (!overlap)
          chain(); // (then the workers take the trees in turns)
        detail::runWorkers(tw, [&](std::size_t t) {
          if (t == 0) {
            if (overlap)
              chain();
            consume(ts);
          }
          else {
            TreeSearch own(comp, heapOf(t));
            consume(own);
          }
        });
        const std::size_t made = published;
        P.resize(base + made);
        for (std::size_t i = 0; i < made; ++i) {
          tpools[i].forEach([&](const Word* key, const Candidate& cd) { pool.offer(key, cd); });
          out.stats.settled_vertices += st[i];
          out.stats.candidates += cn[i];
        }
      };
      // Small components (thousands of them at 2 x spacing) keep one tree: there the
      // extra trees and far cuts cost more than the few roots they would save.
      const bool many_trees = nc >= 1024;
      addTrees(many_trees && gq <= kTreeClasses ? kTrees : 1);
      // While the classes are many, the relabelled annotation is one more representative
      // (last in P, not a tree): its support is often the thinnest (CocycleLabels).
      const bool labelled_rep = many_trees && options.cocycle_passes >= 0;
      bool labelled_in_P = false;
      if (debug)
        std::fprintf(stderr, "  trees: %zu, search so far %.1f ms\n", P.size(), msSince(t1));
      int K = static_cast<int>(P.size());
      basis = greedyBasis(pool, Wq, gq);
      double L = basis.back().first.weight;
      std::vector<Candidate> accepted; // certified loops, shortest first

      // 2. Certification levels with growing radius rho. Invariant: the greedy prefix of
      //    weight <= 2 rho is the prefix of a shortest basis (A, "certified"). A cycle C
      //    of a shortest basis is spanned by tree cycles of any of its vertices x no
      //    longer than C, all within |C|/2 of x. If [C] is outside span(A), C pairs to 1
      //    with a cocycle vanishing on A, so it contains an edge of that cocycle's
      //    support. With the cohomologous annotation a'(e) = P(u)+P(v)+a(e) of the r0
      //    tree, those supports lie in S = {e : a'(e) not in span(A)}; one end of every
      //    edge of S as a root, with radius rho, certifies everything up to 2 rho.
      //    After each level, classes are projected onto H1 / span(A) (a basis of the
      //    cocycles vanishing on A): the rest of the search works in that quotient, where
      //    the greedy continues exactly, with far fewer bits.
      // (The sparse level, when it ran, certified up to 2 rho0 already.)
      double rho = std::min(sparse_certified > 0 ? sparse_certified : phase1_radius, L / 2);
      std::vector<int> sdeg(static_cast<std::size_t>(nc), 0);
      std::vector<char> chosen(static_cast<std::size_t>(nc), 0);
      std::vector<std::pair<int, int>> support;
      std::vector<int> roots;
      std::vector<double> lower(static_cast<std::size_t>(nc), 0.0);
      // Root exclusion on levels without corridors (see the blocks below): per vertex,
      // its place among the level's roots and the radius its search ran with.
      std::vector<int> ex_rank(static_cast<std::size_t>(nc), std::numeric_limits<int>::max());
      std::vector<double> ex_radius(static_cast<std::size_t>(nc), -1.0);
      std::vector<int> ex_set; // the vertices whose entries are set
      // Per-worker trees and bound arrays (worker 0 is this thread, with ts).
      std::vector<std::unique_ptr<TreeSearch>> helpers;
      std::vector<std::vector<double>> helper_lower;
      if (parallel)
        for (int t = 1; t < workers; ++t) {
          helpers.push_back(std::make_unique<TreeSearch>(comp, heapOf(static_cast<std::size_t>(t))));
          helper_lower.emplace_back(static_cast<std::size_t>(nc), 0.0);
        }
      std::vector<double> lower_next(static_cast<std::size_t>(nc), 0.0);
      std::vector<double> skip_bound(static_cast<std::size_t>(nc), 0.0);
      // Per-class bounds of the roots on few-class levels (slot = index in roots).
      std::vector<int> root_slot(static_cast<std::size_t>(nc), -1);
      std::vector<int> slotted; // the vertices with a slot
      std::vector<double> far_cls, low_cls;
      std::vector<Word> J;                          // classes each root stands for
      // Corridor potentials per class j: D_j^t(x) of its far representatives t,
      // interleaved (far_dist[j][x * far_stride[j] + k]).
      std::vector<std::vector<float>> far_dist;
      std::vector<std::size_t> far_stride;
      MultiSourceSearch ms(comp, &main_heap);
      std::vector<std::unique_ptr<MultiSourceSearch>> far_searches; // workers 1.. (lazily)
      std::vector<int> block;
      std::vector<PerWorker<std::vector<int>>> raised; // per worker: bounds raised in this block
      std::vector<PrunePotential> pots;     // per worker: the corridor of its root
      std::vector<PerWorker<std::vector<std::pair<std::size_t, double>>>> cls_raised; // per worker: (root slot, class), bound
      struct SupportEdge
      {
        int x, y;
        std::size_t bits; // offset of Wq words in tree_bits[t]
      };
      std::vector<std::vector<SupportEdge>> tree_support; // per tree: (x, y, a'_t(x y)) != 0
      std::vector<std::vector<Word>> tree_bits;
      std::vector<int> pick;                           // per class: its thinnest tree
      std::vector<Word> support_mask;                  // per support edge k: its classes (words k Wq ..)
      std::vector<int> root_order;      // the roots when root_classes was filled
      std::vector<Word> root_classes;   // per root (row root_class_row[r]): its classes
      std::vector<int> root_class_row(static_cast<std::size_t>(nc), -1);
      std::vector<double> class_cap;    // per class: its cap c_j (see the root blocks)
      std::vector<double> block_cap;    // per root of a block: its tree's radius cap
      const bool class_caps_on = options.class_caps;
      int supports_valid_for_K = -1;                   // -1: to be computed
      bool far_cache_valid = false;   // the far cuts (and per-class bounds) of the last level serve again
      double far_cache_radius = 0.0;  // their radius
      // A linear map of the class space (T[id]: the image of e_id, Wn words; m classes)
      // applied to the annotation, the trees' potentials and the pool (candidates that
      // vanish are dropped: in the quotient by span(A) they are in span(A)).
      // The lightest candidate's weight when cut certificates last failed in this class
      // space (-1: none); they are not tried again there unless it drops.
      double cut_failed_at = -1;
      std::size_t cut_budget = 0; // queue pops the next certificates may take in all
      auto transformClasses = [&](const std::vector<Word>& T, std::size_t Wn, int m) {
        projectAnnotation(comp, T, Wn, m);
        supports_valid_for_K = -1;
        cut_failed_at = -1;
        auto project = [&](const Word* x, Word* y) {
          std::fill(y, y + Wn, Word(0));
          for (std::size_t w = 0; w < Wq; ++w)
            for (Word bits = x[w]; bits; bits &= bits - 1) {
              const std::size_t id = w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits));
              for (std::size_t z = 0; z < Wn; ++z)
                y[z] ^= T[id * Wn + z];
            }
        };
        std::vector<Word> yout(Wn);
        for (auto& Pt : P) {
          std::vector<Word> pn(static_cast<std::size_t>(nc) * Wn);
          for (int x = 0; x < nc; ++x)
            project(&Pt[static_cast<std::size_t>(x) * Wq], &pn[static_cast<std::size_t>(x) * Wn]);
          Pt.swap(pn);
        }
        CandidatePool npool(Wn);
        pool.forEach([&](const Word* key, const Candidate& cand) {
          project(key, yout.data());
          for (std::size_t z = 0; z < Wn; ++z)
            if (yout[z]) {
              npool.offer(yout.data(), cand);
              break;
            }
        });
        pool = std::move(npool);
        gq = m;
        Wq = Wn;
        basis = greedyBasis(pool, Wq, gq);
        L = basis.back().first.weight;
      };
      // Accepts the first \a next loops of the greedy basis (certified) and projects the
      // classes onto the quotient by them (their echelon form, whose pivots are the
      // largest ids, resolves the quotient map).
      auto acceptPrefix = [&](std::size_t next) {
        for (std::size_t i = 0; i < next; ++i)
          accepted.push_back(basis[i].first);
        Echelon ech(Wq, static_cast<std::size_t>(gq));
        std::vector<Word> row(Wq);
        for (std::size_t i = 0; i < next; ++i) {
          row = basis[i].second;
          if (ech.reduce(row.data()))
            ech.add(row.data());
        }
        std::vector<std::vector<int>> sparse_rows;
        std::vector<int> pivot_row;
        ech.toSparse(sparse_rows, pivot_row);
        std::size_t Wn = 0;
        int m = 0;
        const std::vector<Word> T = quotientFromEchelon(sparse_rows, pivot_row, gq, Wn, m);
        transformClasses(T, Wn, m);
      };
      // Cut certificates (CutCertificate) for every class left: how many loops of the
      // greedy basis they certify (0: not shown for every class). Class j's cocycle is
      // bit j of its chosen representative a'_t (t = pick[j], one word: at most
      // kCutClasses classes). A walk whose class is not in span(A) has some bit j, so
      // if every walk with bit j is at least lb_j long, every such walk is at least
      // min_j lb_j, and the greedy loops up to that are loops of a shortest basis (as a
      // level's). Each certificate runs at the lightest candidate's weight w0; when its
      // search closes a shorter walk of the class, a tree from a vertex on it (radius
      // half its length: the walk is the sum of tree cycles no heavier than it, one of
      // them with bit j) gives lighter candidates, and the certificates go on from the
      // new w0 (those shown for a higher T stay).
      const double min_edge = c.edges.empty() ? 0.0 : c.edges.front().length;
      const double max_edge = c.edges.empty() ? 0.0 : c.edges.back().length;
      auto certifyAttempt = [&]() -> std::size_t {
        std::vector<OrientedCut> cuts(static_cast<std::size_t>(gq));
        for (int t = 0; t < K; ++t) {
          Word mask = 0;
          for (int j = 0; j < gq; ++j)
            if (pick[static_cast<std::size_t>(j)] == t)
              mask |= Word(1) << j;
          if (!mask)
            continue;
          const Word* Pt = P[static_cast<std::size_t>(t)].data();
          for (int x = 0; x < nc; ++x)
            for (int i = comp.offsets[static_cast<std::size_t>(x)]; i < comp.offsets[static_cast<std::size_t>(x) + 1]; ++i) {
              const Component::Arc& a = comp.arcs[static_cast<std::size_t>(i)];
              if (a.to < x)
                continue;
              Word ae = 0;
              ts.xorAnnotation(a.edge, &ae);
              for (Word bits = (Pt[static_cast<std::size_t>(x)] ^ Pt[static_cast<std::size_t>(a.to)] ^ ae) & mask; bits;
                   bits &= bits - 1)
                cuts[static_cast<std::size_t>(__builtin_ctzll(bits))].edges.push_back({a.edge, x, a.to, i, a.len});
            }
        }
        for (OrientedCut& cut : cuts)
          std::sort(cut.edges.begin(), cut.edges.end(),
                    [](const OrientedCut::Edge& p, const OrientedCut::Edge& q) { return p.le < q.le; });
        orientCuts(c, comp, cuts);
        for (const OrientedCut& cut : cuts)
          if (!cut.ok || cut.edges.empty()) {
            if (debug)
              std::fprintf(stderr, "    cut certificates: a support of %zu edges not oriented\n", cut.edges.size());
            ++out.stats.cut_failures;
            return 0;
          }
        CutCertificate cert(comp);
        std::vector<double> lb(static_cast<std::size_t>(gq), -kInf);
        bool done = false;
        for (int round = 0; round < kCutRounds && !done; ++round) {
          const double w0 = basis.front().first.weight;
          const double want = w0 / (1 + kCutTol);
          int j = -1;
          for (int q = 0; q < gq && j < 0; ++q)
            if (!(lb[static_cast<std::size_t>(q)] >= want))
              j = q;
          if (j < 0) {
            done = true;
            break;
          }
          int x0 = -1;
          double len0 = 0, lower = 0;
          ++out.stats.cut_runs;
          // Per search at most kCutRunPasses n vertices from the queue, and kCutPasses n
          // over the class space's certificates.
          const std::size_t spent = cert.popped();
          const std::size_t total = std::min(kCutPasses * static_cast<std::size_t>(nc) + 1024, cut_budget);
          if (spent >= total)
            break;
          const std::size_t budget = std::min(kCutRunPasses * static_cast<std::size_t>(nc) + 1024, total - spent);
          const auto outcome = cert.run(cuts[static_cast<std::size_t>(j)], w0 * (1 - kCutMargin), min_edge, max_edge,
                                        budget, &x0, &len0, &lower);
          if (debug)
            std::fprintf(stderr, "    cut certificate: class %d at %.9g: %s (length %.9g, bound %.12g), %zu taken so far\n", j, w0,
                         outcome == CutCertificate::kCertified ? "shown" : outcome == CutCertificate::kShorter ? "shorter walk" : "failed",
                         len0, lower, cert.popped());
          if (outcome == CutCertificate::kCertified) {
            lb[static_cast<std::size_t>(j)] = lower;
            if (!(lower >= want))
              break; // (rounding too large to show it)
          }
          else if (outcome == CutCertificate::kShorter) {
            if (cert.pairing() == 1) {
              out.stats.settled_vertices += ts.run(x0, len0 / 2 * (1 + 1e-9), &pool, nullptr, &out.stats.candidates);
              ++out.stats.cut_trees;
            }
            else
              // Several wraps shorter than T each on average: trees from the heads of
              // its crossings (radius T / 2: they find any walk of the class through
              // them shorter than T).
              for (int h : cert.heads()) {
                out.stats.settled_vertices += ts.run(h, w0 / 2, &pool, nullptr, &out.stats.candidates);
                ++out.stats.cut_trees;
              }
            basis = greedyBasis(pool, Wq, gq);
            L = basis.back().first.weight;
            if (!(basis.front().first.weight < w0))
              break;
          }
          else
            break;
        }
        out.stats.cut_settled += cert.popped();
        if (!done) {
          ++out.stats.cut_failures;
          return 0;
        }
        double lambda = kInf;
        for (double v : lb)
          lambda = std::min(lambda, v);
        std::size_t next = 0;
        while (next < basis.size() && basis[next].first.weight <= lambda * (1 + kCutTol))
          ++next;
        if (debug)
          std::fprintf(stderr, "    cut certificates: %zu of %d loops certified up to %.6g, %.1f ms\n", next, gq, lambda,
                       msSince(t1));
        return next;
      };
      auto certifyByCuts = [&]() -> std::size_t {
        if (Wq != 1 || gq > kCutClasses || basis.empty() || static_cast<std::size_t>(nc) > options.cut_certificate_max_vertices ||
            static_cast<std::size_t>(nc) < options.cut_certificate_min_vertices)
          return 0;
        if (cut_failed_at >= 0 && !(basis.front().first.weight < cut_failed_at))
          return 0;
        const std::size_t next = certifyAttempt();
        if (next == 0)
          cut_failed_at = basis.front().first.weight;
        return next;
      };
      while (true) {
        std::fill(lower_next.begin(), lower_next.end(), 0.0);
        for (auto& hl : helper_lower)
          std::fill(hl.begin(), hl.end(), 0.0);
        if (labelled_in_P != (labelled_rep && gq > kLabelledMinClasses)) {
          if (labelled_in_P)
            P.pop_back();
          else {
            CocycleLabels fl;
            fl.relabel(comp, options.cocycle_passes);
            std::vector<Word> pf(static_cast<std::size_t>(nc) * Wq, Word(0));
            for (int x = 0; x < nc; ++x) {
              const auto f = fl.of(x);
              for (std::size_t q = 0; q < f.second; ++q)
                pf[static_cast<std::size_t>(x) * Wq + (static_cast<std::size_t>(f.first[q]) >> 6)] |=
                    Word(1) << (f.first[q] & 63);
            }
            P.push_back(std::move(pf));
          }
          labelled_in_P = !labelled_in_P;
          K = static_cast<int>(P.size());
          supports_valid_for_K = -1;
        }
        if (many_trees && gq <= kTreeClasses && static_cast<int>(tree_roots.size()) < kTrees) {
          // (The labelled representative stays last.)
          std::vector<Word> labelled;
          if (labelled_in_P) {
            labelled.swap(P.back());
            P.pop_back();
          }
          addTrees(kTrees);
          if (labelled_in_P)
            P.push_back(std::move(labelled));
          K = static_cast<int>(P.size());
          basis = greedyBasis(pool, Wq, gq);
          L = basis.back().first.weight;
          rho = std::min(rho, L / 2);
        }
        // The supports, their cover (the roots) and the classes' choices depend only on
        // the trees and the class space: a level that certified nothing (no projection)
        // and added no tree reuses them; only the far-cut bounds (radius rho) are new.
        if (supports_valid_for_K != K) {
          supports_valid_for_K = K;
          far_cache_valid = false;
          support.clear();
          std::fill(sdeg.begin(), sdeg.end(), 0);
          // Supports of every tree's representatives: (x, y, a'_t(x y)) for a'_t != 0.
          tree_support.assign(static_cast<std::size_t>(K), {});
          tree_bits.assign(static_cast<std::size_t>(K), {});
          std::vector<std::size_t> count(static_cast<std::size_t>(K * gq), 0);
          // One pass over the edges (each annotation read once), every tree inside; slices
          // of the vertices on the workers, concatenated in vertex order.
          struct SupportPart
          {
            std::vector<std::size_t> count;
            std::vector<std::pair<int, int>> support; // K == 1
            std::vector<Word> support_bits;           // K == 1: their classes (for the caps)
            std::vector<std::vector<SupportEdge>> tree_support;
            std::vector<std::vector<Word>> tree_bits;
          };
          // The class caps serve the levels without per-class bounds (one tree, or more
          // than kTrackedBits classes); they need each root's classes.
          const bool caps_here = class_caps_on && (K == 1 || gq > kTrackedBits);
          const std::size_t support_workers = parallel ? static_cast<std::size_t>(workers) : 1;
          std::vector<SupportPart> parts(std::max<std::size_t>(1, std::min<std::size_t>(support_workers, static_cast<std::size_t>(nc))));
          runSlices(parts.size(), static_cast<std::size_t>(nc), [&](std::size_t w, std::size_t xb, std::size_t xe) {
            SupportPart& part = parts[w];
            part.count.assign(static_cast<std::size_t>(K * gq), 0);
            part.tree_support.assign(static_cast<std::size_t>(K), {});
            part.tree_bits.assign(static_cast<std::size_t>(K), {});
            std::vector<Word> ae(Wq), vv(Wq);
            for (int x = static_cast<int>(xb); x < static_cast<int>(xe); ++x)
              for (int i = comp.offsets[static_cast<std::size_t>(x)];
                   i < comp.offsets[static_cast<std::size_t>(x) + 1]; ++i) {
                const int y = comp.arcs[static_cast<std::size_t>(i)].to;
                if (y < x)
                  continue;
                std::fill(ae.begin(), ae.end(), Word(0));
                ts.xorAnnotation(comp.arcs[static_cast<std::size_t>(i)].edge, ae.data());
                for (int t = 0; t < K; ++t) {
                  const Word* Pt = P[static_cast<std::size_t>(t)].data();
                  Word any = 0;
                  if (Wq == 1) {
                    // (Most levels after the first projection: one word, and most edges
                    // outside every support, so the test comes first.)
                    vv[0] = Pt[static_cast<std::size_t>(x)] ^ Pt[static_cast<std::size_t>(y)] ^ ae[0];
                    any = vv[0];
                  }
                  else
                    for (std::size_t w2 = 0; w2 < Wq; ++w2) {
                      vv[w2] = Pt[static_cast<std::size_t>(x) * Wq + w2] ^ Pt[static_cast<std::size_t>(y) * Wq + w2] ^ ae[w2];
                      any |= vv[w2];
                    }
                  if (!any)
                    continue;
                  for (std::size_t w2 = 0; w2 < Wq; ++w2)
                    for (Word bits = vv[w2]; bits; bits &= bits - 1)
                      ++part.count[static_cast<std::size_t>(t * gq) + w2 * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))];
                  if (K == 1) {
                    // One tree: its representatives are the cocycles; no masks needed.
                    part.support.emplace_back(x, y);
                    if (caps_here)
                      part.support_bits.insert(part.support_bits.end(), vv.begin(), vv.end());
                  }
                  else {
                    auto& tb = part.tree_bits[static_cast<std::size_t>(t)];
                    part.tree_support[static_cast<std::size_t>(t)].push_back({x, y, tb.size()});
                    tb.insert(tb.end(), vv.begin(), vv.end());
                  }
                }
              }
          });
          support_mask.clear();
          // The trees' supports at their exact sizes (grown by push_back, their capacity
          // was up to twice that: 50-100 KB at the peak of the 4k mug at 8 x).
          for (int t = 0; t < K; ++t) {
            std::size_t n_support = 0, n_bits = 0;
            for (const SupportPart& part : parts) {
              n_support += part.tree_support[static_cast<std::size_t>(t)].size();
              n_bits += part.tree_bits[static_cast<std::size_t>(t)].size();
            }
            tree_support[static_cast<std::size_t>(t)].reserve(n_support);
            tree_bits[static_cast<std::size_t>(t)].reserve(n_bits);
          }
          for (SupportPart& part : parts) {
            for (std::size_t q = 0; q < count.size(); ++q)
              count[q] += part.count[q];
            for (std::size_t k = 0; k < part.support.size(); ++k) {
              const auto& e = part.support[k];
              if (caps_here)
                support_mask.insert(support_mask.end(), part.support_bits.begin() + static_cast<std::ptrdiff_t>(k * Wq),
                                    part.support_bits.begin() + static_cast<std::ptrdiff_t>((k + 1) * Wq));
              support.push_back(e);
              ++sdeg[static_cast<std::size_t>(e.first)];
              ++sdeg[static_cast<std::size_t>(e.second)];
            }
            for (int t = 0; t < K; ++t) {
              auto& tb = tree_bits[static_cast<std::size_t>(t)];
              const std::size_t base_bits = tb.size();
              for (SupportEdge se : part.tree_support[static_cast<std::size_t>(t)]) {
                se.bits += base_bits;
                tree_support[static_cast<std::size_t>(t)].push_back(se);
              }
              tb.insert(tb.end(), part.tree_bits[static_cast<std::size_t>(t)].begin(),
                        part.tree_bits[static_cast<std::size_t>(t)].end());
            }
          }
          parts.clear();
          // Each class j takes the tree whose support of bit j has the fewest edges; the
          // chosen cocycles (one per class, each cohomologous to bit j of a) are a basis of
          // the cocycles vanishing on A, so S = the union of their supports serves as above.
          pick.assign(static_cast<std::size_t>(gq), 0);
          std::vector<std::vector<Word>> take(static_cast<std::size_t>(K), std::vector<Word>(Wq, 0));
          for (int j = 0; j < gq; ++j) {
            for (int t = 1; t < K; ++t)
              if (count[static_cast<std::size_t>(t * gq + j)] <
                  count[static_cast<std::size_t>(pick[static_cast<std::size_t>(j)] * gq + j)])
                pick[static_cast<std::size_t>(j)] = t;
            take[static_cast<std::size_t>(pick[static_cast<std::size_t>(j)])][static_cast<std::size_t>(j) >> 6] |=
                Word(1) << (j & 63);
          }
          // The chosen classes of each tree's support edges (x, y, their words in
          // chosen_bits), merged per edge in (x, y) order; flat, no allocation per edge.
          std::vector<SupportEdge> chosen_edges;
          std::vector<Word> chosen_bits;
          for (int t = 0; t < K && K > 1; ++t)
            for (const SupportEdge& se : tree_support[static_cast<std::size_t>(t)]) {
              const std::size_t at = chosen_bits.size();
              bool any = false;
              for (std::size_t w = 0; w < Wq; ++w) {
                const Word m = tree_bits[static_cast<std::size_t>(t)][se.bits + w] & take[static_cast<std::size_t>(t)][w];
                chosen_bits.push_back(m);
                any |= m != 0;
              }
              if (any)
                chosen_edges.push_back({se.x, se.y, at});
              else
                chosen_bits.resize(at);
            }
          std::sort(chosen_edges.begin(), chosen_edges.end(), [](const SupportEdge& p, const SupportEdge& q) {
            return p.x < q.x || (p.x == q.x && p.y < q.y);
          });
          for (const SupportEdge& ce : chosen_edges) {
            const std::pair<int, int> e(ce.x, ce.y);
            if (support.empty() || support.back() != e) {
              support.push_back(e);
              support_mask.resize(support_mask.size() + Wq, Word(0));
              ++sdeg[static_cast<std::size_t>(e.first)];
              ++sdeg[static_cast<std::size_t>(e.second)];
            }
            Word* row = &support_mask[support_mask.size() - Wq];
            for (std::size_t w = 0; w < Wq; ++w)
              row[w] |= chosen_bits[ce.bits + w];
          }
          // One end per support edge: a greedy vertex cover (repeatedly the vertex that
          // covers most uncovered support edges). Both ends of an edge lie on every cycle
          // through it, so either end serves as its root.
          roots = vertexCover(support, sdeg, chosen);
          // The classes each root stands for (those of the support edges at it).
          for (int r : root_order)
            root_class_row[static_cast<std::size_t>(r)] = -1;
          root_order.clear();
          root_classes.clear();
          if (caps_here) {
            root_order = roots;
            for (std::size_t i = 0; i < roots.size(); ++i)
              root_class_row[static_cast<std::size_t>(roots[i])] = static_cast<int>(i);
            root_classes.assign(roots.size() * Wq, Word(0));
          }
          for (std::size_t k = 0; k < support.size() && caps_here; ++k)
            for (int end : {support[k].first, support[k].second}) {
              const int ri = root_class_row[static_cast<std::size_t>(end)];
              if (ri >= 0)
                for (std::size_t w = 0; w < Wq; ++w)
                  root_classes[static_cast<std::size_t>(ri) * Wq + w] |= support_mask[k * Wq + w];
            }
          if (debug)
            std::fprintf(stderr, "    supports: search so far %.1f ms\n", msSince(t1));
          if (debug && gq <= 8)
            for (int j = 0; j < gq; ++j) {
              std::fprintf(stderr, "      class %d: support of each representative", j);
              for (int t = 0; t < K; ++t)
                std::fprintf(stderr, " %zu%s", count[static_cast<std::size_t>(t * gq + j)], t == pick[static_cast<std::size_t>(j)] ? "*" : "");
              std::fprintf(stderr, "\n");
            }
        }
        if (options.cut_certificates && options.cut_certificate_trigger < 0) {
          // (Before the level's roots: ShortestBasisOptions::cut_certificate_trigger.)
          cut_budget = kCutPasses * static_cast<std::size_t>(nc) + 1024;
          const std::size_t next = certifyByCuts();
          if (next > 0) {
            out.stats.cut_certified += next;
            if (next >= basis.size()) {
              for (const auto& b : basis)
                accepted.push_back(b.first);
              break;
            }
            rho = nextLevelRadius(rho, basis[next].first.weight, L, gq - static_cast<int>(next));
            acceptPrefix(next);
            continue;
          }
        }
        // Far-cut bounds. A closed walk with bit j contains an edge of the support of
        // bit j of every tree's representative, so through root r it is at least
        // 2 d(r, ends of that support). J(r) = classes of the support edges r covers;
        // sb(r) = min over j in J(r) of the best such bound: if sb(r) > 2 radius, every
        // walk through r that this level needs r for is longer than 2 radius.
        const bool corridors = K > 1 && gq <= 8;
        const bool per_class = corridors && gq <= kTrackedBits && Wq == 1;
        // With per-class bounds each root's tree grows a little past the level's radius:
        // a root whose walks of some class are all longer than 2 (1 + slack) rho then
        // shows those of every root within slack rho of it to be longer than 2 rho.
        const double slack = per_class ? kBoundSlack : 0.0;
        // On few-class levels whose lightest uncertified candidate is longer than they
        // can certify (so that, unless a shorter loop turns up, they certify nothing),
        // the far cuts look ahead to the radius the next level will then have: that
        // level has the same supports and takes them (and the per-class bounds) over.
        const double far_needed = rho * (1 + slack);
        const bool far_reuse = per_class && far_cache_valid && far_cache_radius >= far_needed;
        double far_radius = far_needed;
        if (far_reuse)
          far_radius = far_cache_radius;
        else if (per_class && !basis.empty() && basis.front().first.weight > 2 * far_needed) {
          const double next_rho = nextLevelRadius(rho, basis.front().first.weight, L, gq);
          far_radius = std::max(far_needed, next_rho * (1 + slack));
        }
        if (!far_reuse) {
          std::fill(skip_bound.begin(), skip_bound.end(), 0.0);
          J.assign(K > 1 ? static_cast<std::size_t>(nc) * Wq : 0, 0);
          far_dist.assign(static_cast<std::size_t>(gq), {});
          far_stride.assign(static_cast<std::size_t>(gq), 0);
          // (The roots may be new since the slots were given: the slotted list.)
          for (int r : slotted)
            root_slot[static_cast<std::size_t>(r)] = -1;
          slotted.clear();
        }
        if (per_class && !far_reuse) {
          // Spread the roots: sorted (local ids follow space), then in bit-reversed
          // index order, so that the first blocks sample the whole cover and the bounds
          // they leave can skip the roots between them.
          std::sort(roots.begin(), roots.end());
          std::vector<int> spread;
          spread.reserve(roots.size());
          std::size_t bits = 0;
          while ((std::size_t(1) << bits) < roots.size())
            ++bits;
          for (std::size_t i = 0; i < (std::size_t(1) << bits); ++i) {
            std::size_t rev = 0;
            for (std::size_t b = 0; b < bits; ++b)
              rev |= ((i >> b) & 1) << (bits - 1 - b);
            if (rev < roots.size())
              spread.push_back(roots[rev]);
          }
          roots.swap(spread);
          for (std::size_t i = 0; i < roots.size(); ++i)
            root_slot[static_cast<std::size_t>(roots[i])] = static_cast<int>(i);
          slotted = roots;
          far_cls.assign(roots.size() * static_cast<std::size_t>(gq), kInf);
          low_cls.assign(roots.size() * static_cast<std::size_t>(gq), 0.0);
        }
        far_cache_valid = far_reuse; // reused ones stay valid; new ones below
        // Without corridors (more than 8 classes) the far cuts only skip roots: one
        // search per (class, other tree), each over a radius-wide band around a support,
        // against one tree per root. They are left out where they outnumber a quarter of
        // the roots while the lightest uncertified loop is within 4 radii (short loops:
        // most roots have one through them, so few would be skipped). Exact either way:
        // a root without a bound is searched.
        const bool far_pays =
            corridors || 4 * static_cast<std::size_t>(gq) * static_cast<std::size_t>(K - 1) <= roots.size() ||
            (!basis.empty() && basis.front().first.weight > 4 * rho);
        if (K > 1 && gq <= kFarClasses && !far_reuse && far_pays) {
          far_cache_valid = per_class;
          far_cache_radius = far_radius;
          for (int r : roots)
            chosen[static_cast<std::size_t>(r)] = 1;
          for (std::size_t k = 0; k < support.size(); ++k)
            for (int end : {support[k].first, support[k].second})
              if (chosen[static_cast<std::size_t>(end)])
                for (std::size_t w = 0; w < Wq; ++w)
                  J[static_cast<std::size_t>(end) * Wq + w] |= support_mask[k * Wq + w];
          // Roots per class.
          std::vector<std::vector<int>> roots_of(static_cast<std::size_t>(gq));
          for (int r : roots) {
            chosen[static_cast<std::size_t>(r)] = 0;
            skip_bound[static_cast<std::size_t>(r)] = kInf;
            for (std::size_t w = 0; w < Wq; ++w)
              for (Word bits = J[static_cast<std::size_t>(r) * Wq + w]; bits; bits &= bits - 1)
                roots_of[w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))].push_back(r);
          }
          // One multi-source search per (class j, other tree t), on the workers; the
          // results are combined in (j, t) order, so they do not depend on the workers.
          struct FarTask
          {
            int j, t;
            std::size_t k;          // D_j^t's place in far_dist[j] (its k-th task)
            std::vector<double> lb; // 2 d(r, support) per root r of class j
          };
          std::vector<FarTask> tasks;
          for (int j = 0; j < gq; ++j)
            if (!roots_of[static_cast<std::size_t>(j)].empty()) {
              std::size_t cnt = 0;
              for (int t = 0; t < K; ++t)
                if (t != pick[static_cast<std::size_t>(j)])
                  tasks.push_back({j, t, cnt++, {}});
              if (corridors) {
                // Each task writes its column of the interleaved array itself (before:
                // a column per task, all alive until they were interleaved: 160 KB at
                // the peak of the 4k mug at 8 x).
                far_stride[static_cast<std::size_t>(j)] = cnt;
                far_dist[static_cast<std::size_t>(j)].resize(static_cast<std::size_t>(nc) * cnt);
              }
            }
          // One lock per class: tasks of the same class on two workers write the same
          // cache lines (adjacent floats), so they take turns rather than share them.
          std::unique_ptr<std::mutex[]> far_locks(corridors ? new std::mutex[static_cast<std::size_t>(gq)] : nullptr);
          const std::size_t far_workers = parallel && tasks.size() > 1 ? static_cast<std::size_t>(workers) : 1;
          while (far_searches.size() + 1 < far_workers)
            far_searches.push_back(std::make_unique<MultiSourceSearch>(comp, heapOf(far_searches.size() + 1)));
          const std::size_t far_count = std::max<std::size_t>(1, std::min(far_workers, tasks.size()));
          detail::runWorkers(far_count, [&](std::size_t w) {
            MultiSourceSearch& m = w == 0 ? ms : *far_searches[w - 1];
            std::vector<int> sources;
            for (std::size_t q = w; q < tasks.size(); q += far_count) { // interleaved
              FarTask& task = tasks[q];
              const int j = task.j, t = task.t;
              sources.clear();
              for (const SupportEdge& se : tree_support[static_cast<std::size_t>(t)])
                if ((tree_bits[static_cast<std::size_t>(t)][se.bits + (static_cast<std::size_t>(j) >> 6)] >> (j & 63)) & 1) {
                  sources.push_back(se.x);
                  sources.push_back(se.y);
                }
              const auto& rj = roots_of[static_cast<std::size_t>(j)];
              // Without corridors only the roots' distances are read: the search stops
              // once they are all settled (when they are all within the radius).
              const std::vector<double>& dj = m.run(sources, far_radius, corridors ? nullptr : &rj);
              task.lb.resize(rj.size());
              for (std::size_t i = 0; i < rj.size(); ++i)
                task.lb[i] = 2 * dj[static_cast<std::size_t>(rj[i])];
              if (corridors) {
                // Kept as floats rounded down (beyond far_radius only "> far_radius" is
                // known).
                const std::size_t cnt = far_stride[static_cast<std::size_t>(j)];
                float* fj = far_dist[static_cast<std::size_t>(j)].data() + task.k;
                std::lock_guard<std::mutex> lock(far_locks[static_cast<std::size_t>(j)]);
                for (std::size_t x = 0; x < static_cast<std::size_t>(nc); ++x) {
                  const double dx = std::min(dj[x], far_radius);
                  float fx = static_cast<float>(dx);
                  if (static_cast<double>(fx) > dx)
                    fx = std::nextafter(fx, 0.0f);
                  fj[x * cnt] = fx;
                }
              }
            }
          });
          // sb(r) = min over the classes j of r of (max over the other trees t).
          std::vector<double> lbj(static_cast<std::size_t>(nc), 0.0);
          for (std::size_t q = 0; q < tasks.size();) {
            const int j = tasks[q].j;
            const auto& rj = roots_of[static_cast<std::size_t>(j)];
            for (int r : rj)
              lbj[static_cast<std::size_t>(r)] = 0.0;
            for (; q < tasks.size() && tasks[q].j == j; ++q)
              for (std::size_t i = 0; i < rj.size(); ++i)
                lbj[static_cast<std::size_t>(rj[i])] = std::max(lbj[static_cast<std::size_t>(rj[i])], tasks[q].lb[i]);
            for (int r : rj) {
              skip_bound[static_cast<std::size_t>(r)] =
                  std::min(skip_bound[static_cast<std::size_t>(r)], lbj[static_cast<std::size_t>(r)]);
              if (per_class)
                far_cls[static_cast<std::size_t>(root_slot[static_cast<std::size_t>(r)]) * static_cast<std::size_t>(gq) +
                        static_cast<std::size_t>(j)] = lbj[static_cast<std::size_t>(r)];
            }
          }
        }
        if (debug) {
          std::size_t far_settled = ms.settledTotal();
          for (const auto& f : far_searches)
            far_settled += f->settledTotal();
          std::fprintf(stderr, "    supports and far cuts (far cuts' settled vertices so far %zu): search so far %.1f ms\n",
                       far_settled, msSince(t1));
        }
        double radius = rho;
        // Lower bounds on the shortest closed walk with a non-zero class through each
        // vertex: a walk through q of length s, with a detour to root r and back, is one
        // through r, so s_q >= s_r - 2 d(r, q). A root whose bound exceeds 2 radius lies on
        // no loop this level must certify, and is skipped.
        // Roots run in fixed blocks: within a block every root sees the radius and the
        // bounds of the blocks before it, so the blocks' results (merged in root order)
        // do not depend on how many workers share them.
        std::fill(lower.begin(), lower.end(), 0.0);
        const int nthreads = parallel ? workers : 1;
        std::size_t root_block = per_class ? kClassRootBlock : kRootBlock;
        // The slack pays where many roots have no walk of their classes up to the
        // grown radius (their bounds skip their neighbours); where the roots' walks are
        // all about 2 rho long (a torus's meridians), it only widens their trees: it is
        // dropped for the rest of the level once half of 16 or more searched roots did
        // not reach past 2 (1 + slack / 4) rho.
        bool slack_on = slack > 0;
        std::size_t pc_searched = 0, pc_useful = 0;
        // Root exclusion (levels without corridors, so every search is a plain tree up
        // to its radius): the search from root x leaves out the roots y before it (in
        // root order) that were searched with a radius at least x's. Exact: of the
        // roots whose search (without exclusion) would settle all of a needed cycle C
        // (the arguments above give one), let x be the first. An earlier root y on C
        // searched that far would be one too, so none is left out of x's search, whose
        // tree then settles all of C (every vertex within |C| / 2 along C) and spans C
        // by candidates no heavier than C. A search that left a vertex out gives no
        // lower bounds (its lightest candidate is not the shortest walk through x).
        const bool exclusion = options.root_exclusion && !corridors;
        for (int v : ex_set) {
          ex_rank[static_cast<std::size_t>(v)] = std::numeric_limits<int>::max();
          ex_radius[static_cast<std::size_t>(v)] = -1.0;
        }
        ex_set.clear();
        int level_context = -1;
        if (exclusion) {
          ex_set = roots;
          for (std::size_t i = 0; i < roots.size(); ++i)
            ex_rank[static_cast<std::size_t>(roots[i])] = static_cast<int>(i);
          level_context = static_cast<int>(ex_contexts.size());
          ex_contexts.emplace_back();
        }
        std::size_t level_settled = 0, level_searched = 0; // (for the cut certificates)
        bool cut_tried_here = false;
        std::size_t cut_next = 0;
        bool work_stopped = false;
        for (std::size_t b0 = 0, b1 = 0; b0 < roots.size(); b0 = b1) {
          // Cut certificates, once per level, when its searches so far (of
          // cut_certificate_trigger_roots roots at least) project the rest of its roots
          // to settle more than cut_certificate_trigger vertices per vertex of the
          // component (a torus's meridian level: every root grows a long corridor);
          // they may take half that. Shown, they end the level (its roots' candidates
          // are in the pool: lighter loops only help); else the level goes on.
          if (options.cut_certificates && options.cut_certificate_trigger >= 0 && !cut_tried_here &&
              level_searched >= options.cut_certificate_trigger_roots) {
            const double projected = level_searched == 0 ? kInf
                                                         : static_cast<double>(level_settled) /
                                                               static_cast<double>(level_searched) *
                                                               static_cast<double>(roots.size() - b0);
            if (projected > options.cut_certificate_trigger * static_cast<double>(nc)) {
              cut_tried_here = true;
              cut_budget = std::isinf(projected) ? kCutPasses * static_cast<std::size_t>(nc) + 1024
                                                 : static_cast<std::size_t>(projected / 2);
              cut_next = certifyByCuts();
              if (cut_next > 0)
                break;
            }
          }
          // ShortestBasisOptions::work_limit: checked before each block of roots (a
          // block may take the work past it).
          if (options.work_limit > 0 &&
              static_cast<double>(out.stats.settled_vertices - comp_settled0) >
                  options.work_limit * static_cast<double>(nc)) {
            work_stopped = true;
            break;
          }
          b1 = std::min(roots.size(), b0 + root_block);
          block.clear();
          // The class caps of this block, c_j capped at the radius (see below): before
          // the roots are chosen on levels with per-class bounds (which need them for
          // that), else only for a block with roots.
          auto setClassCaps = [&] {
            class_cap.assign(static_cast<std::size_t>(gq), radius);
            if (class_caps_on) {
              const std::vector<double> ec = expansionCaps(basis, gq, Wq);
              for (std::size_t j = 0; j < ec.size(); ++j)
                class_cap[j] = std::min(radius, ec[j]);
            }
          };
          if (per_class)
            setClassCaps();
          for (std::size_t i = b0; i < b1; ++i) {
            const int r = roots[i];
            if (lower[static_cast<std::size_t>(r)] > 2 * radius)
              ++out.stats.skipped_roots;
            else if (skip_bound[static_cast<std::size_t>(r)] > 2 * radius)
              ++out.stats.far_skipped_roots;
            else if (per_class) {
              // Needed only if some class j of r may still have a walk through r of
              // length <= 2 min(radius, c_j): neither its far-cut bound nor its lower
              // bound rules that out. (By the class caps' argument below, a loop this
              // level must certify has a class j with |C| <= 2 min(radius, c_j) and
              // bit j, and crosses the support of j at a root standing for j.)
              const std::size_t s0 = static_cast<std::size_t>(root_slot[static_cast<std::size_t>(r)]) * static_cast<std::size_t>(gq);
              bool needed = false;
              for (Word bits = J[static_cast<std::size_t>(r)]; bits && !needed; bits &= bits - 1) {
                const std::size_t j = static_cast<std::size_t>(__builtin_ctzll(bits));
                needed = std::max(far_cls[s0 + j], low_cls[s0 + j]) <= 2 * class_cap[j];
              }
              if (needed)
                block.push_back(r);
              else
                ++out.stats.class_skipped_roots;
            }
            else
              block.push_back(r);
          }
          if (block.empty())
            continue;
          if (!per_class)
            setClassCaps();
          // Class caps. A loop C of a shortest basis
          // is independent of every cycle lighter than it (else swapping it for one
          // of them would give a lighter basis). Expand each unit vector e_j in the
          // current greedy basis B and let c_j be half the weight of the heaviest loop
          // in its expansion: the classes j with c_j < |C| / 2 span only classes of
          // cycles lighter than C, so C pairs to 1 with some class j whose c_j is at
          // least |C| / 2, and C crosses the support of j at a root standing for j. A
          // root standing for the classes J needs a radius of max over J of
          // min(radius, c_j) only. (With per-class bounds, J is J(r) of the corridors;
          // the corridor of a capped root narrows with its radius. On the 300k-point
          // mug at 4 x, once the last level's search found a loop of one class at 0.110
          // against its radius 0.0637, the roots standing only for that class needed
          // 0.055: their corridors, about 0.113-0.12 long loops, all but vanished.)
          block_cap.assign(block.size(), kInf);
          if (class_caps_on) {
            for (std::size_t i = 0; i < block.size(); ++i) {
              const Word* classes = nullptr;
              if (per_class)
                classes = &J[static_cast<std::size_t>(block[i]) * Wq];
              else {
                const int row = root_class_row[static_cast<std::size_t>(block[i])];
                if (row >= 0)
                  classes = &root_classes[static_cast<std::size_t>(row) * Wq];
              }
              if (!classes)
                continue;
              double cap = 0.0;
              bool any = false;
              for (std::size_t w = 0; w < Wq; ++w)
                for (Word bits = classes[w]; bits; bits &= bits - 1) {
                  cap = std::max(cap, class_cap[w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))]);
                  any = true;
                }
              // (With the slack, a capped tree grows as far past its cap as the
              // others past the radius: its walks then bound its neighbours'.)
              if (any && cap < radius) {
                block_cap[i] = per_class && slack_on ? cap * (1 + slack) : cap;
                ++out.stats.capped_roots;
              }
            }
          }
          const double block_radius = radius;
          const double search_radius = radius * (1 + (slack_on ? slack : 0.0));
          if (exclusion)
            for (std::size_t i = 0; i < block.size(); ++i)
              ex_radius[static_cast<std::size_t>(block[i])] = std::min(block_cap[i], search_radius);
          std::vector<CandidatePool> lpools(static_cast<std::size_t>(nthreads), CandidatePool(Wq));
          raised.resize(static_cast<std::size_t>(nthreads));
          cls_raised.resize(static_cast<std::size_t>(nthreads));
          std::vector<std::size_t> useful_t(static_cast<std::size_t>(nthreads), 0);
          std::vector<std::size_t> blocked_t(static_cast<std::size_t>(nthreads), 0);
          pots.resize(static_cast<std::size_t>(nthreads));
          std::vector<std::size_t> settled_t(static_cast<std::size_t>(nthreads), 0);
          std::vector<PerWorker<std::size_t>> cand_t(static_cast<std::size_t>(nthreads));
          // Roots to the workers as they become free (their trees differ in size by
          // orders of magnitude); the pools keep the lightest candidate per class with
          // a fixed tie order and the bounds merge by maximum, so nothing depends on
          // which worker ran which root.
          for (int t = 0; t < nthreads; ++t)
            (t == 0 ? ts : *helpers[static_cast<std::size_t>(t) - 1]).trackBits(per_class ? gq : 0);
          runDynamic(static_cast<std::size_t>(nthreads), block.size(), [&](std::size_t t, std::size_t i) {
            TreeSearch& tt = t == 0 ? ts : *helpers[t - 1];
            std::vector<double>& low = t == 0 ? lower_next : helper_lower[t - 1];
            PrunePotential& pot = pots[t];
            const int r = block[i];
            // The corridor of r: classes J(r), each with its far representatives.
            pot.groups.clear();
            pot.at_root.clear();
            bool all_classes = true;
            bool empty_group = false;
            for (int j = 0; j < gq && corridors; ++j) {
              const bool in = (J[static_cast<std::size_t>(r) * Wq + (static_cast<std::size_t>(j) >> 6)] >> (j & 63)) & 1;
              all_classes &= in;
              if (!in)
                continue;
              const std::size_t cnt = far_stride[static_cast<std::size_t>(j)];
              const float* fj = far_dist[static_cast<std::size_t>(j)].data();
              empty_group |= cnt == 0;
              pot.groups.push_back({fj, cnt, pot.at_root.size()});
              for (std::size_t k = 0; k < cnt; ++k)
                pot.at_root.push_back(static_cast<double>(fj[static_cast<std::size_t>(r) * cnt + k]));
            }
            const bool use_pot = !pot.groups.empty() && !empty_group;
            const double root_cap = block_cap[i];
            if (exclusion)
              tt.exclude(ex_rank.data(), ex_radius.data(), ex_rank[static_cast<std::size_t>(r)],
                         ex_radius[static_cast<std::size_t>(r)], level_context);
            settled_t[t] += tt.run(r, root_cap, &lpools[t], &search_radius, &cand_t[t].v, use_pot ? &pot : nullptr);
            tt.exclude(nullptr, nullptr, 0, 0.0);
            blocked_t[t] += tt.blocked();
            if (per_class) {
              // Per class j of r: s_j = the shortest walk through r with bit j, or
              // "> 2 reached" when there is none that short (reached: the radius the
              // tree grew to, search_radius or the root's cap). A walk through q
              // with bit j and a detour to r and back is one through r, so q's are at
              // least s_j - 2 d(r, q) long: > 2 c_j (capped at block_radius) for the
              // roots q closer than (s_j - 2 c_j) / 2 (settled in that order). (A
              // capped root's tree reached its cap, at least c_j for each class j of r.)
              const double reached = std::min(search_radius, root_cap);
              bool useful = false;
              for (Word bits = J[static_cast<std::size_t>(r)]; bits; bits &= bits - 1) {
                const int j = __builtin_ctzll(bits);
                double sj = tt.bestWeightWithBit(j);
                if (!(sj <= 2 * reached))
                  sj = 2 * reached;
                useful |= (sj - 2 * block_radius) / 2 > block_radius * slack / 4;
                const double reach = (sj - 2 * class_cap[static_cast<std::size_t>(j)]) / 2;
                if (!(reach > 0))
                  continue;
                for (int q : tt.settledOrder()) {
                  const double dq = tt.dist(q);
                  if (!(dq < reach))
                    break;
                  const int sq = root_slot[static_cast<std::size_t>(q)];
                  if (sq < 0)
                    continue;
                  const std::size_t at = static_cast<std::size_t>(sq) * static_cast<std::size_t>(gq) + static_cast<std::size_t>(j);
                  const double lb = sj - 2 * dq;
                  if (lb > low_cls[at])
                    cls_raised[t].v.emplace_back(at, lb);
                }
              }
              useful_t[t] += useful;
            }
            // With a corridor, the lightest candidate is the shortest walk through r
            // only when r stands for every class.
            const double sr = (use_pot && !all_classes) || tt.blocked() ? kInf : tt.bestWeight();
            if (sr <= 2 * std::min(search_radius, root_cap))
              for (int q : tt.settledOrder()) {
                const double lb = sr - 2 * tt.dist(q);
                if (lb > low[static_cast<std::size_t>(q)]) {
                  low[static_cast<std::size_t>(q)] = lb;
                  raised[t].v.push_back(q);
                }
              }
          });
          for (std::size_t t = 0; t < lpools.size(); ++t) {
            lpools[t].forEach([&](const Word* key, const Candidate& cd) { pool.offer(key, cd); });
            out.stats.settled_vertices += settled_t[t];
            out.stats.candidates += cand_t[t].v;
            out.stats.excluding_roots += blocked_t[t];
          }
          for (std::size_t t = 0; t < raised.size(); ++t) {
            const std::vector<double>& low = t == 0 ? lower_next : helper_lower[t - 1];
            for (int q : raised[t].v)
              lower[static_cast<std::size_t>(q)] = std::max(lower[static_cast<std::size_t>(q)], low[static_cast<std::size_t>(q)]);
            raised[t].v.clear();
            for (const auto& up : cls_raised[t].v)
              low_cls[up.first] = std::max(low_cls[up.first], up.second);
            cls_raised[t].v.clear();
            pc_useful += useful_t[t];
          }
          out.stats.phase2_roots += block.size();
          pc_searched += block.size();
          if (slack_on && pc_searched >= 16 && 2 * pc_useful < pc_searched) {
            // Without the slack no detour bound reaches past a root: large blocks again
            // (fewer waits for a block's slowest root).
            slack_on = false;
            root_block = kRootBlock;
            // The rest in space order (local ids follow space): neighbouring roots'
            // trees overlap, so what one brings into the caches the next reads.
            std::sort(roots.begin() + static_cast<std::ptrdiff_t>(b1), roots.end());
          }
          basis = greedyBasis(pool, Wq, gq);
          L = basis.back().first.weight;
          radius = std::min(rho, L / 2);
          // Cut certificates, once per level, when its searches so far (of
          // cut_certificate_trigger_roots roots at least) project the rest of its roots to settle more than
          // cut_certificate_trigger vertices per vertex of the component (a torus's meridian level: every root grows a long corridor);
          // they may take half that. Shown, they end the level (its roots' candidates
          // are in the pool: lighter loops only help); else the level goes on.
          for (std::size_t t = 0; t < settled_t.size(); ++t)
            level_settled += settled_t[t];
          level_searched += block.size();
        }
        if (level_context >= 0)
          for (int v : ex_set)
            if (ex_radius[static_cast<std::size_t>(v)] >= 0)
              ex_contexts[static_cast<std::size_t>(level_context)].push_back(
                  {v, ex_rank[static_cast<std::size_t>(v)], ex_radius[static_cast<std::size_t>(v)]});
        ++out.stats.levels;
        if (work_stopped && cut_next == 0) {
          // ShortestBasisOptions::work_limit: the greedy basis of the candidates so far
          // (the loops accepted before are certified, these are not).
          basis = greedyBasis(pool, Wq, gq);
          n_certified = pre_accepted.size() + accepted.size();
          for (const auto& b : basis)
            accepted.push_back(b.first);
          out.exact = false;
          ++out.stats.work_limit_stops;
          if (debug)
            std::fprintf(stderr, "  work limit: stopped at level %zu with %d classes uncertified, %.1f ms\n",
                         out.stats.levels, gq, msSince(t1));
          break;
        }
        if (cut_next > 0) {
          // The level ended by cut certificates: their loops are accepted, not those up
          // to 2 rho (the level did not run through).
          out.stats.cut_certified += cut_next;
          ++out.stats.cut_level_ends;
          if (cut_next >= basis.size()) {
            for (const auto& b : basis)
              accepted.push_back(b.first);
            break;
          }
          rho = nextLevelRadius(rho, basis[cut_next].first.weight, L, gq - static_cast<int>(cut_next));
          acceptPrefix(cut_next);
          continue;
        }
        basis = greedyBasis(pool, Wq, gq);
        L = basis.back().first.weight;
        rho = std::min(rho, L / 2);
        const double certified_length = 2 * rho;
        if (debug)
          std::fprintf(stderr, "  level %zu: rho %.4g, g %d, support %zu, roots %zu (skipped so far %zu, far %zu, per class %zu, capped %zu), settled so far %zu, candidates %zu, L %.4g, %.1f ms\n",
                       out.stats.levels, rho, gq, support.size(), roots.size(),
                       out.stats.skipped_roots, out.stats.far_skipped_roots, out.stats.class_skipped_roots,
                       out.stats.capped_roots, out.stats.settled_vertices, out.stats.candidates, L, msSince(t1));
        if (certified_length >= L) {
          for (const auto& b : basis)
            accepted.push_back(b.first);
          break;
        }
        // Certified prefix, and the next radius: at least the half weight of the first
        // uncertified loop (an upper bound of the next loop of a shortest basis).
        std::size_t next = 0;
        while (next < basis.size() && basis[next].first.weight <= certified_length)
          ++next;
        const double w_next = next < basis.size() ? basis[next].first.weight : L;
        rho = nextLevelRadius(rho, w_next, L, gq - static_cast<int>(next));
        if (next == 0)
          continue;
        acceptPrefix(next);
      }
      basis.clear();
      for (const auto& a : accepted)
        basis.emplace_back(a, std::vector<Word>());
    }
    if (!pre_accepted.empty()) {
      std::vector<std::pair<Candidate, std::vector<Word>>> merged;
      for (const auto& a : pre_accepted)
        merged.emplace_back(a, std::vector<Word>());
      for (auto& b : basis)
        merged.push_back(std::move(b));
      basis.swap(merged);
    }
    // Trace the loops: one tree per distinct root, as far as its loops' ends reach. A
    // candidate closes at an edge (u, v) of length l <= the longest edge, with
    // d(u) + l + d(v) = its weight w and |d(u) - d(v)| <= l: both ends lie within
    // w / 2 + l / 2 of the root, and the tree up to there is the tree of any larger
    // radius restricted to it.
    const double longest_edge = c.edges.empty() ? 0.0 : c.edges.back().length;
    std::size_t trace_settled = 0;
    if (debug)
      std::fprintf(stderr, "  before tracing: search so far %.1f ms\n", msSince(t1));
    std::vector<std::size_t> by_root(basis.size());
    std::iota(by_root.begin(), by_root.end(), std::size_t(0));
    // A candidate found with a root exclusion is traced in the same graph (without
    // the roots its search left out), whose tree it closes: the loops go by context,
    // then by root.
    std::stable_sort(by_root.begin(), by_root.end(), [&](std::size_t a, std::size_t b) {
      const Candidate& ca = basis[a].first;
      const Candidate& cb = basis[b].first;
      return ca.context != cb.context ? ca.context < cb.context : ca.root < cb.root;
    });
    std::vector<int> tr_rank(ex_contexts.empty() ? 0 : static_cast<std::size_t>(nc), std::numeric_limits<int>::max());
    std::vector<double> tr_radius(ex_contexts.empty() ? 0 : static_cast<std::size_t>(nc), -1.0);
    int tr_context = -1; // the context tr_rank and tr_radius hold
    auto setContext = [&](int context) {
      if (context == tr_context)
        return;
      for (int pass = 0; pass < 2; ++pass) {
        const int ctx = pass == 0 ? tr_context : context;
        if (ctx < 0)
          continue;
        for (const ExclusionEntry& en : ex_contexts[static_cast<std::size_t>(ctx)]) {
          tr_rank[static_cast<std::size_t>(en.vertex)] = pass == 0 ? std::numeric_limits<int>::max() : en.rank;
          tr_radius[static_cast<std::size_t>(en.vertex)] = pass == 0 ? -1.0 : en.radius;
        }
      }
      tr_context = context;
    };
    // The loops' groups (one per root and context), traced on the workers: within a
    // context the groups share only read-only state (the exclusion arrays); the loops
    // keep their places, so the output does not depend on the workers.
    struct TraceGroup
    {
      std::size_t begin, end; // range of by_root
      double reach;
    };
    std::vector<TraceGroup> groups;
    for (std::size_t i = 0; i < by_root.size();) {
      std::size_t j = i;
      double reach = 0;
      const Candidate& ci = basis[by_root[i]].first;
      while (j < by_root.size() && basis[by_root[j]].first.root == ci.root &&
             basis[by_root[j]].first.context == ci.context)
        reach = std::max(reach, basis[by_root[j++]].first.weight);
      groups.push_back({i, j, reach});
      i = j;
    }
    const std::size_t trace_workers =
        parallel && groups.size() >= kTraceParallelGroups && static_cast<std::size_t>(nc) >= options.overlap_min_vertices
            ? static_cast<std::size_t>(workers)
            : 1;
    std::vector<std::unique_ptr<TreeSearch>> tracers;
    for (std::size_t t = 1; t < trace_workers; ++t)
      tracers.push_back(std::make_unique<TreeSearch>(comp, heapOf(t)));
    std::vector<ShortLoop> traced(by_root.size());
    std::vector<std::size_t> trace_settled_t(trace_workers, 0);
    std::vector<std::vector<int>> ends_t(trace_workers);
    for (std::size_t g0 = 0, g1 = 0; g0 < groups.size(); g0 = g1) {
      const int context = basis[by_root[groups[g0].begin]].first.context;
      g1 = g0;
      while (g1 < groups.size() && basis[by_root[groups[g1].begin]].first.context == context)
        ++g1;
      setContext(context);
      runDynamic(trace_workers, g1 - g0, [&](std::size_t t, std::size_t q) {
        TreeSearch& tt = t == 0 ? ts : *tracers[t - 1];
        const TraceGroup& gr = groups[g0 + q];
        const int root = basis[by_root[gr.begin]].first.root;
        std::vector<int>& ends = ends_t[t];
        ends.clear();
        for (std::size_t i = gr.begin; i < gr.end; ++i) {
          ends.push_back(basis[by_root[i]].first.u);
          ends.push_back(basis[by_root[i]].first.v);
        }
        if (context >= 0)
          tt.exclude(tr_rank.data(), tr_radius.data(), tr_rank[static_cast<std::size_t>(root)],
                     tr_radius[static_cast<std::size_t>(root)]);
        // (Only until the loops' ends are settled: most trees stop well inside that reach.)
        trace_settled_t[t] += tt.runUntil(root, gr.reach / 2 + longest_edge, ends);
        tt.exclude(nullptr, nullptr, 0, 0.0);
        for (std::size_t i = gr.begin; i < gr.end; ++i) {
          traced[i] = traceCandidate(c, comp, tt, basis[by_root[i]].first);
          traced[i].component = k;
          traced[i].certified = by_root[i] < n_certified;
        }
      });
    }
    tracers.clear();
    for (std::size_t s : trace_settled_t)
      trace_settled += s;
    for (ShortLoop& loop : traced)
      out.loops.push_back(std::move(loop));
    if (debug)
      std::fprintf(stderr, "  loops traced (%zu settled): search so far %.1f ms\n", trace_settled, msSince(t1));
    for (int v : comp.vertices)
      global_to_local[static_cast<std::size_t>(v)] = -1;
  }
  std::stable_sort(out.loops.begin(), out.loops.end(),
                   [](const ShortLoop& a, const ShortLoop& b) { return a.length < b.length; });
  out.stats.search_ms = msSince(t1);
}

} // namespace pcl_loops
