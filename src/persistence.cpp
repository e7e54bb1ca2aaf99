/*
 * pcl_loops — H0/H1 persistence of the edge-length filtration and the choice of d.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl_loops/persistence.h>

#include "boundary_reduction.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace pcl_loops {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

/** The smallest double above x: K_d keeps edges shorter than d, so d = above(l) is the
 *  first d whose complex holds the edges of length l. */
double
above(double x)
{
  return std::nextafter(x, kInf);
}
} // namespace

namespace detail {

bool
positiveTriangles(const LoopComplex& c, std::vector<char>& positive)
{
  const std::size_t nt = c.triangles.size();
  if (c.dimension != 3 || c.tetrahedra.size() != c.num_tetrahedra || c.tetrahedra.empty())
    return false;
  // Triangle id of a vertex triple a < b < x: the triangles grouped by their smallest
  // vertex (counting sort); a lookup scans one group (a handful of triangles), or
  // searches it when it is large (those groups are sorted by (b, x)).
  const std::size_t nv = c.numVertices();
  struct Key
  {
    int b, x, id;
  };
  std::vector<int> start(nv + 1, 0);
  std::vector<std::array<int, 3>> tv(nt);
  // The vertices from the youngest edge (triangles are sorted by it, so these reads
  // run through the edges in order) and the middle one (prefetched a few ahead).
  constexpr std::size_t kAhead = 16;
  for (std::size_t t = 0; t < nt; ++t) {
    if (t + kAhead < nt)
      __builtin_prefetch(&c.edges[static_cast<std::size_t>(c.triangles[t + kAhead][1])]);
    const auto& e2 = c.edges[static_cast<std::size_t>(c.triangles[t][2])];
    const auto& e1 = c.edges[static_cast<std::size_t>(c.triangles[t][1])];
    std::array<int, 3> v{e2.u, e2.v, e1.u == e2.u || e1.u == e2.v ? e1.v : e1.u};
    std::sort(v.begin(), v.end());
    tv[t] = v;
    ++start[static_cast<std::size_t>(v[0]) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v)
    start[v + 1] += start[v];
  std::vector<Key> keys(nt);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      keys[static_cast<std::size_t>(fill[static_cast<std::size_t>(tv[t][0])]++)] = {
          tv[t][1], tv[t][2], static_cast<int>(t)};
  }
  tv.clear();
  tv.shrink_to_fit();
  constexpr int kScan = 32; // groups up to this size are scanned, larger ones searched
  for (std::size_t v = 0; v < nv; ++v)
    if (start[v + 1] - start[v] > kScan)
      std::sort(keys.begin() + start[v], keys.begin() + start[v + 1],
                [](const Key& p, const Key& q) { return p.b != q.b ? p.b < q.b : p.x < q.x; });
  auto triangle_of = [&](int a, int b, int x) -> int {
    const auto lo = keys.begin() + start[static_cast<std::size_t>(a)];
    const auto hi = keys.begin() + start[static_cast<std::size_t>(a) + 1];
    if (hi - lo <= kScan) {
      for (auto it = lo; it != hi; ++it)
        if (it->b == b && it->x == x)
          return it->id;
      return -1;
    }
    const auto it = std::lower_bound(lo, hi, Key{b, x, 0}, [](const Key& p, const Key& q) {
      return p.b != q.b ? p.b < q.b : p.x < q.x;
    });
    return it != hi && it->b == b && it->x == x ? it->id : -1;
  };
  const int outside = static_cast<int>(c.tetrahedra.size());
  std::vector<std::array<int, 2>> coface(nt, {-1, -1});
  // Three of a tetrahedron's four faces have its smallest vertex a = v[0] as theirs, and
  // the tetrahedra are sorted, so those of one a come one after another: a small
  // open-addressing table of a's group (its keys (b, x) -> triangle id), built once per
  // a and kept in cache, answers those three in a probe or two (a scan of the group,
  // tens of entries long around the vertices with many tetrahedra, took two thirds of
  // this function before). The fourth face, (v[1], v[2], v[3]), is looked up in v[1]'s
  // group as before.
  auto pack = [](int b, int x) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(b)) << 32) |
           static_cast<std::uint32_t>(x);
  };
  constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
  std::vector<std::uint64_t> table_key(64, kEmpty);
  std::vector<int> table_id(64, -1);
  std::size_t table_mask = 0;
  int table_group = -1;
  auto slot = [&](std::uint64_t key) {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 40) & table_mask;
  };
  auto fillTable = [&](int a) {
    const std::size_t size =
        static_cast<std::size_t>(start[static_cast<std::size_t>(a) + 1] - start[static_cast<std::size_t>(a)]);
    std::size_t cap = 16;
    while (cap < 2 * size)
      cap <<= 1;
    if (table_key.size() < cap) {
      table_key.resize(cap);
      table_id.resize(cap);
    }
    table_mask = cap - 1;
    std::fill(table_key.begin(), table_key.begin() + static_cast<std::ptrdiff_t>(cap), kEmpty);
    for (const Key* k = keys.data() + start[static_cast<std::size_t>(a)];
         k != keys.data() + start[static_cast<std::size_t>(a) + 1]; ++k) {
      const std::uint64_t key = pack(k->b, k->x);
      std::size_t h = slot(key);
      while (table_key[h] != kEmpty)
        h = (h + 1) & table_mask;
      table_key[h] = key;
      table_id[h] = k->id;
    }
    table_group = a;
  };
  auto inTable = [&](int b, int x) -> int {
    const std::uint64_t key = pack(b, x);
    for (std::size_t h = slot(key);; h = (h + 1) & table_mask) {
      if (table_key[h] == key)
        return table_id[h];
      if (table_key[h] == kEmpty)
        return -1;
    }
  };
  // The tetrahedra in batches: the random reads of the fourth faces' lookups (the
  // group starts, the groups) and the coface slots are prefetched for the whole batch
  // before they are used, so their cache misses overlap instead of queueing one after
  // another. The slots are filled in the same order as one tetrahedron at a time.
  constexpr std::size_t kBatch = 32;
  std::array<int, 4 * kBatch> face_id{};
  const std::size_t ntet = c.tetrahedra.size();
  for (std::size_t k0 = 0; k0 < ntet; k0 += kBatch) {
    const std::size_t k1 = std::min(ntet, k0 + kBatch);
    for (std::size_t k = k0; k < k1; ++k)
      __builtin_prefetch(&start[static_cast<std::size_t>(c.tetrahedra[k][1])]);
    for (std::size_t k = k0; k < k1; ++k) {
      const Key* g1 = keys.data() + start[static_cast<std::size_t>(c.tetrahedra[k][1])];
      __builtin_prefetch(g1);
      __builtin_prefetch(reinterpret_cast<const char*>(g1) + 64);
    }
    for (std::size_t k = k0; k < k1; ++k) {
      const auto& v = c.tetrahedra[k];
      if (v[0] != table_group)
        fillTable(v[0]);
      const int t[4] = {inTable(v[1], v[2]), inTable(v[1], v[3]), inTable(v[2], v[3]),
                        triangle_of(v[1], v[2], v[3])};
      for (std::size_t f = 0; f < 4; ++f) {
        if (t[f] < 0)
          return false;
        face_id[(k - k0) * 4 + f] = t[f];
        __builtin_prefetch(&coface[static_cast<std::size_t>(t[f])], 1);
      }
    }
    for (std::size_t k = k0; k < k1; ++k)
      for (std::size_t f = 0; f < 4; ++f) {
        auto& cf = coface[static_cast<std::size_t>(face_id[(k - k0) * 4 + f])];
        if (cf[0] < 0)
          cf[0] = static_cast<int>(k);
        else if (cf[1] < 0)
          cf[1] = static_cast<int>(k);
        else
          return false; // not a 3-manifold triangulation
      }
  }
  positive.assign(nt, 0);
  UnionFind dual(c.tetrahedra.size() + 1);
  for (std::size_t t = nt; t-- > 0;) {
    const auto& cf = coface[t];
    if (cf[0] < 0)
      continue; // a triangle of no tetrahedron (dimension 3 has none)
    const int other = cf[1] < 0 ? outside : cf[1];
    positive[t] = dual.unite(cf[0], other) ? 1 : 0;
  }
  return true;
}

} // namespace detail

struct FiltrationPersistence::Impl
{
  const LoopComplex* complex = nullptr;
  detail::BoundaryReduction red;
  std::vector<PersistencePair> h1;
  std::vector<double> h0;
  /** Size of the largest component after each tree edge (parallel to h0). */
  std::vector<std::size_t> largest;
  std::size_t num_components = 0;
  double ms = 0.0;
};

FiltrationPersistence::FiltrationPersistence() : impl_(new Impl) {}
FiltrationPersistence::~FiltrationPersistence() = default;
FiltrationPersistence::FiltrationPersistence(FiltrationPersistence&&) noexcept = default;
FiltrationPersistence&
FiltrationPersistence::operator=(FiltrationPersistence&&) noexcept = default;

void
FiltrationPersistence::compute(const LoopComplex& complex)
{
  const auto t0 = std::chrono::steady_clock::now();
  Impl& im = *impl_;
  im = Impl();
  im.complex = &complex;
  const std::size_t n = complex.numVertices();
  detail::UnionFind uf(n);
  std::vector<char> positive;
  const bool cleared = detail::positiveTriangles(complex, positive);
  im.red.compute(complex, uf, cleared ? &positive : nullptr);
  im.red.barcode(complex, im.h1);

  // H0: replay the tree edges with component sizes.
  detail::UnionFind grow(n);
  std::vector<std::size_t> size(n, 1);
  std::size_t largest = n > 0 ? 1 : 0;
  im.h0.reserve(im.red.tree_edges.size());
  im.largest.reserve(im.red.tree_edges.size());
  for (int e : im.red.tree_edges) {
    const auto& ed = complex.edges[static_cast<std::size_t>(e)];
    const int a = grow.find(ed.u), b = grow.find(ed.v);
    grow.unite(a, b);
    const int r = grow.find(a);
    size[static_cast<std::size_t>(r)] =
        size[static_cast<std::size_t>(a)] + size[static_cast<std::size_t>(b)];
    largest = std::max(largest, size[static_cast<std::size_t>(r)]);
    im.h0.push_back(ed.length);
    im.largest.push_back(largest);
  }
  im.num_components = n - im.red.tree_edges.size();
  im.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
              .count();
}

const std::vector<PersistencePair>&
FiltrationPersistence::h1() const
{
  return impl_->h1;
}

const std::vector<double>&
FiltrationPersistence::h0Deaths() const
{
  return impl_->h0;
}

std::size_t
FiltrationPersistence::numVertices() const
{
  return impl_->complex ? impl_->complex->numVertices() : 0;
}

std::size_t
FiltrationPersistence::numComponents() const
{
  return impl_->num_components;
}

double
FiltrationPersistence::computeMs() const
{
  return impl_->ms;
}

double
FiltrationPersistence::connectedLength(double fraction) const
{
  const Impl& im = *impl_;
  const std::size_t n = numVertices();
  if (n == 0 || !(fraction > 0.0) || fraction > 1.0)
    return kInf;
  const double need = fraction * static_cast<double>(n);
  if (1.0 >= need)
    return 0.0;
  for (std::size_t i = 0; i < im.largest.size(); ++i)
    if (static_cast<double>(im.largest[i]) >= need)
      return above(im.h0[i]);
  return kInf;
}

namespace {

/** The cycle on the non-tree edges as a sorted set (an edge used twice cancels); false
 *  when a step is not an edge of the complex. */
bool
cycleColumn(const LoopComplex& c,
            const detail::BoundaryReduction& red,
            const std::vector<int>& vertex_cycle,
            std::vector<int>& col)
{
  col.clear();
  const int nv = static_cast<int>(c.numVertices());
  if (vertex_cycle.size() < 2)
    return false;
  for (std::size_t i = 0; i < vertex_cycle.size(); ++i) {
    const int u = vertex_cycle[i], v = vertex_cycle[(i + 1) % vertex_cycle.size()];
    if (u < 0 || v < 0 || u >= nv || v >= nv)
      return false;
    const int e = c.findEdge(u, v);
    if (e < 0)
      return false;
    const int q = red.nt_index[static_cast<std::size_t>(e)];
    if (q >= 0)
      col.push_back(q);
  }
  std::sort(col.begin(), col.end());
  std::vector<int> odd;
  for (std::size_t i = 0; i < col.size();) {
    std::size_t j = i;
    while (j < col.size() && col[j] == col[i])
      ++j;
    if ((j - i) % 2 == 1)
      odd.push_back(col[i]);
    i = j;
  }
  col.swap(odd);
  return true;
}

} // namespace

double
FiltrationPersistence::cycleDeath(const std::vector<int>& vertex_cycle) const
{
  const Impl& im = *impl_;
  std::vector<int> col, tmp;
  if (!im.complex || !cycleColumn(*im.complex, im.red, vertex_cycle, col))
    return std::numeric_limits<double>::quiet_NaN();
  const LoopComplex& c = *im.complex;
  double death = -kInf;
  while (!col.empty()) {
    const std::size_t low = static_cast<std::size_t>(col.back());
    const int t = im.red.killer[low];
    if (t < 0)
      return kInf;
    death = std::max(death, c.triangleFiltration(static_cast<std::size_t>(t)));
    detail::xorSorted(col.data(), col.size(), im.red.red_data.data() + im.red.red_off[low],
                      static_cast<std::size_t>(im.red.red_len[low]), tmp);
    col.swap(tmp);
  }
  // A cycle that was empty on the non-tree edges is the zero cycle: it never was a class.
  return death == -kInf ? 0.0 : death;
}

double
FiltrationPersistence::cycleBirth(const std::vector<int>& vertex_cycle, double d) const
{
  const Impl& im = *impl_;
  std::vector<int> col, tmp;
  if (!im.complex || !cycleColumn(*im.complex, im.red, vertex_cycle, col))
    return std::numeric_limits<double>::quiet_NaN();
  const LoopComplex& c = *im.complex;
  // Reduce by the boundaries of K_d (killing triangles of value < d); a pivot whose class
  // is alive at d is a basis generator of H1(K_d): the first one met is the youngest.
  while (!col.empty()) {
    const std::size_t low = static_cast<std::size_t>(col.back());
    const int t = im.red.killer[low];
    if (t < 0 || !(c.triangleFiltration(static_cast<std::size_t>(t)) < d))
      return c.edges[static_cast<std::size_t>(im.red.nt_edge[low])].length;
    detail::xorSorted(col.data(), col.size(), im.red.red_data.data() + im.red.red_off[low],
                      static_cast<std::size_t>(im.red.red_len[low]), tmp);
    col.swap(tmp);
  }
  return 0.0;
}

// ====================================================================== choice of d

AutoDResult
chooseMaxEdgeLength(const FiltrationPersistence& ph,
                    double mean_spacing,
                    const AutoDOptions& opt)
{
  AutoDResult r;
  r.mean_spacing = mean_spacing;
  if (ph.numVertices() < 2 || !(mean_spacing > 0.0) || !std::isfinite(mean_spacing)) {
    r.reason = "too few points or no mean spacing: d cannot be chosen";
    return r;
  }
  const double s = mean_spacing;
  const auto& bars = ph.h1();
  r.d_connected = ph.connectedLength(opt.connected_fraction);

  const double n = static_cast<double>(ph.numVertices());
  const double growth =
      opt.reference_points > 1 && n > opt.reference_points
          ? std::sqrt(std::log(n) / std::log(opt.reference_points))
          : 1.0;
  r.min_persistence = opt.min_persistence * s * growth;
  std::vector<char> is_long(bars.size(), 0);
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const auto& b = bars[i];
    is_long[i] = b.death >= opt.min_ratio * b.birth && b.death - b.birth >= r.min_persistence;
  }
  const double floor_d = std::max(opt.min_factor * s, std::isfinite(r.d_connected)
                                                          ? r.d_connected
                                                          : opt.max_factor * s);
  const double ceil_d = std::max(floor_d, opt.max_factor * s);

  // cost(d) = short-lived bars alive at d (they should be dead) + long-lived bars not
  // alive at d (they should be alive). A bar is alive at d when birth < d <= death.
  std::vector<double> sb, sd, lb, ld;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    (is_long[i] ? lb : sb).push_back(bars[i].birth);
    (is_long[i] ? ld : sd).push_back(bars[i].death);
  }
  for (auto* v : {&sb, &sd, &lb, &ld})
    std::sort(v->begin(), v->end());
  auto alive = [](const std::vector<double>& births, const std::vector<double>& deaths,
                  double d) {
    const auto born = std::lower_bound(births.begin(), births.end(), d) - births.begin();
    const auto dead = std::lower_bound(deaths.begin(), deaths.end(), d) - deaths.begin();
    return static_cast<std::size_t>(born - dead);
  };
  auto cost = [&](double d) { return alive(sb, sd, d) + (lb.size() - alive(lb, ld, d)); };
  // The cost only changes just above a birth or a death: evaluate there.
  std::vector<double> cand{floor_d};
  for (const auto* v : {&sb, &sd, &lb, &ld})
    for (double t : *v) {
      const double d = above(t);
      if (d > floor_d && d <= ceil_d)
        cand.push_back(d);
    }
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  std::size_t best = 0, best_cost = cost(cand[0]);
  for (std::size_t k = 1; k < cand.size(); ++k) {
    const std::size_t c = cost(cand[k]);
    if (c < best_cost) {
      best_cost = c;
      best = k;
    }
  }
  // The optimal plateau [cand[best], next event): step in by the margin, but not
  // beyond the geometric middle of the plateau.
  const double plateau_lo = cand[best];
  const double plateau_hi = best + 1 < cand.size() ? cand[best + 1] : ceil_d;
  r.d = std::max(plateau_lo,
                 std::min(plateau_lo * opt.margin, std::sqrt(plateau_lo * plateau_hi)));
  r.short_lived_alive = alive(sb, sd, r.d);
  r.long_lived_alive = alive(lb, ld, r.d);
  for (std::size_t i = 0; i < bars.size(); ++i)
    if (is_long[i])
      r.long_lived.push_back(i);

  std::ostringstream why;
  why.precision(3);
  why << "d = " << r.d / s << " x mean spacing: ";
  if (!std::isfinite(r.d_connected))
    why << "the cloud never becomes " << opt.connected_fraction * 100
        << " % connected, capped at " << opt.max_factor << " x; ";
  else
    why << "K_d is " << opt.connected_fraction * 100 << " % connected from "
        << r.d_connected / s << " x; ";
  if (r.long_lived.empty())
    why << "no long-lived H1 class (death >= " << opt.min_ratio << " x birth and "
        << r.min_persistence / s << " spacings); ";
  else
    why << r.long_lived_alive << " of " << r.long_lived.size()
        << " long-lived H1 class(es) alive; ";
  why << r.short_lived_alive << " short-lived class(es) still alive";
  r.reason = why.str();
  return r;
}

} // namespace pcl_loops
