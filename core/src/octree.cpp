// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/octree.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <omp.h>
#if defined(__GLIBCXX__) && defined(_OPENMP)
#include <parallel/algorithm>
#endif

#include "rubble/core/sfc.hpp"

namespace rubble::octree {

namespace {
constexpr int max_level = 21;  // Morton keys carry 21 bits per axis
// Below this many points a walk runs on one thread: a parallel region costs
// more than it saves, and with other processes on the cores its barrier can
// cost far more.
constexpr std::size_t parallel_threshold = 1024;

// GADGET-2's cubic-spline softening (Springel 2005, forcetree.c), support h;
// Newtonian beyond h. Written branch-free enough for the compiler to
// vectorise the callers' loops.
inline void spline(double r2, double h, double& g, double& p) {
  const double r = std::sqrt(r2);
  if (r >= h) {
    const double inv = 1.0 / r;
    g = inv * inv * inv;
    p = inv;
    return;
  }
  const double hinv = 1.0 / h, u = r * hinv, u2 = u * u;
  if (u < 0.5) {
    g = hinv * hinv * hinv * (10.666666666667 + u2 * (32.0 * u - 38.4));
    p = -hinv * (-2.8 + u2 * (5.333333333333 + u2 * (6.4 * u - 9.6)));
  } else {
    g = hinv * hinv * hinv *
        (21.333333333333 - 48.0 * u + 38.4 * u2 - 10.666666666667 * u2 * u - 0.066666666667 / (u2 * u));
    p = -hinv * (-3.2 + 0.066666666667 / u + u2 * (10.666666666667 + u * (-16.0 + u * (9.6 - 2.133333333333 * u))));
  }
}

inline void plummer(double r2, double e, double& g, double& p) {
  const double inv = 1.0 / std::sqrt(r2 + e * e);
  p = inv;
  g = inv * inv * inv;
}

// The interaction lists are summed in single precision (twice the vector
// width), in a frame centred on the group and scaled by the root cell's size
// and the total mass, so that every value is of order one whatever the units:
// rounding stays near 1e-7 relative, far below the tree's own error.
using real = float;

// The spline written without early exits, for vector loops (r2 > 0, h >= 0):
// one square root and two divisions (1/u = h/r and 1/u³ follow from 1/r),
// and single-level selects, which the vectoriser turns into blends.
[[gnu::always_inline]] inline void spline_vec(real r2, real h, real& g, real& p) {
  const real inv = real(1) / std::sqrt(r2), r = r2 * inv, hinv = real(1) / h, u = r * hinv, u2 = u * u;
  const real h3 = hinv * hinv * hinv, uinv = h * inv, uinv3 = uinv * uinv * uinv;
  const real g_in = h3 * (real(10.666666666667) + u2 * (real(32) * u - real(38.4)));
  const real p_in = -hinv * (real(-2.8) + u2 * (real(5.333333333333) + u2 * (real(6.4) * u - real(9.6))));
  const real g_mid = h3 * (real(21.333333333333) - real(48) * u + real(38.4) * u2 - real(10.666666666667) * u2 * u -
                           real(0.066666666667) * uinv3);
  const real p_mid =
      -hinv * (real(-3.2) + real(0.066666666667) * uinv +
               u2 * (real(10.666666666667) + u * (real(-16) + u * (real(9.6) - real(2.133333333333) * u))));
  const bool inner = u < real(0.5), outside = u >= real(1);
  const real g_soft = inner ? g_in : g_mid, p_soft = inner ? p_in : p_mid;
  g = outside ? inv * inv * inv : g_soft;
  p = outside ? inv : p_soft;
}

// Packed interaction lists and the sums over them. The loops are templates
// over the choices so that each compiles to one branch-free vector loop.
struct Cells {
  const real *x, *y, *z, *m, *e, *t;
  const real* q[6];
  std::size_t n;
};
struct Points {
  const real *x, *y, *z, *m, *e;
  std::size_t n;
  std::size_t newtonian;  ///< the first `newtonian` points lie beyond every pair's spline support
};
struct Target {
  real x, y, z, e;
};
struct Sum {
  real ax, ay, az, phi;
};

// Multipoles (r from the cell's centre of mass to the target). With Plummer
// softening the Taylor expansion of the softened kernel is used: R² = r² + e²,
// and the trace of the second moment enters with e² (it vanishes for e = 0).
template <bool Quad, bool Soft>
[[gnu::always_inline]] inline void sum_cells(const Cells& c, const Target& t, Sum& s) {
  real ax = 0, ay = 0, az = 0, phi = 0;
  const real *cx = c.x, *cy = c.y, *cz = c.z, *cm = c.m, *ce = c.e, *ct = c.t;
  const real *q0 = c.q[0], *q1 = c.q[1], *q2 = c.q[2], *q3 = c.q[3], *q4 = c.q[4], *q5 = c.q[5];
#pragma omp simd reduction(+ : ax, ay, az, phi)
  for (std::size_t j = 0; j < c.n; ++j) {
    const real dx = t.x - cx[j], dy = t.y - cy[j], dz = t.z - cz[j];
    const real e = Soft ? std::max(t.e, ce[j]) : real(0);
    const real r2 = dx * dx + dy * dy + dz * dz + e * e;
    const real is = real(1) / std::sqrt(r2);
    real fr = -cm[j] * is * is * is, ph = -cm[j] * is;
    if constexpr (Quad) {
      const real inv2 = is * is, inv5 = inv2 * inv2 * is;
      const real qrx = q0[j] * dx + q3[j] * dy + q4[j] * dz;
      const real qry = q3[j] * dx + q1[j] * dy + q5[j] * dz;
      const real qrz = q4[j] * dx + q5[j] * dy + q2[j] * dz;
      const real rqr = dx * qrx + dy * qry + dz * qrz - (Soft ? ct[j] * e * e : real(0));
      ax += qrx * inv5;
      ay += qry * inv5;
      az += qrz * inv5;
      fr -= real(2.5) * rqr * inv5 * inv2;
      ph -= real(0.5) * rqr * inv5;
    }
    ax += fr * dx;
    ay += fr * dy;
    az += fr * dz;
    phi += ph;
  }
  s.ax += ax, s.ay += ay, s.az += az, s.phi += phi;
}

// Particles of opened leaves. With spline softening the leaves that lie
// beyond both supports from the whole group, and at least 1e-6 of the root's
// size away (so that no pair rounds to one single-precision point), come
// first and take the Newtonian kernel alone (one square root and one division
// instead of the spline's branches); in the rest the target itself and
// coincident points are excluded by r² > 0.
template <bool Spline>
[[gnu::always_inline]] inline void sum_points(const Points& p, const Target& t, Sum& s) {
  real ax = 0, ay = 0, az = 0, phi = 0;
  const real *qx = p.x, *qy = p.y, *qz = p.z, *qm = p.m, *qe = p.e;
  std::size_t j0 = 0;
  if constexpr (Spline) {
#pragma omp simd reduction(+ : ax, ay, az, phi)
    for (std::size_t j = 0; j < p.newtonian; ++j) {
      const real dx = t.x - qx[j], dy = t.y - qy[j], dz = t.z - qz[j];
      const real is = real(1) / std::sqrt(dx * dx + dy * dy + dz * dz);
      const real mis = qm[j] * is, mis3 = mis * is * is;
      ax -= mis3 * dx;
      ay -= mis3 * dy;
      az -= mis3 * dz;
      phi -= mis;
    }
    j0 = p.newtonian;
  }
#pragma omp simd reduction(+ : ax, ay, az, phi)
  for (std::size_t j = j0; j < p.n; ++j) {
    const real dx = t.x - qx[j], dy = t.y - qy[j], dz = t.z - qz[j];
    const real r2 = dx * dx + dy * dy + dz * dz;
    const real w = r2 > 0 ? qm[j] : real(0);
    const real e = std::max(t.e, qe[j]);
    real g, pk;
    if constexpr (Spline) {
      spline_vec(r2 > 0 ? r2 : real(1), e, g, pk);
    } else {
      const real is = real(1) / std::sqrt((r2 > 0 ? r2 : real(1)) + e * e);
      pk = is;
      g = is * is * is;
    }
    ax -= w * g * dx;
    ay -= w * g * dy;
    az -= w * g * dz;
    phi -= w * pk;
  }
  s.ax += ax, s.ay += ay, s.az += az, s.phi += phi;
}

struct Targets {
  const real *x, *y, *z, *e;
  std::size_t n;
};

// One group's sums, compiled for several instruction sets and chosen at run
// time (GCC function multiversioning), so a generic build still uses the
// vector width of the machine it runs on.
#if defined(__x86_64__) && defined(__GNUC__) && __GNUC__ >= 12 && !defined(__clang__) && !defined(RUBBLE_NO_CLONES)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void sum_group(const Cells& cells, const Points& points, const Targets& t, bool quad, bool spline_soft,
               std::vector<Sum>& out) {
  out.assign(t.n, Sum{});
  for (std::size_t k = 0; k < t.n; ++k) {
    const Target tk{t.x[k], t.y[k], t.z[k], t.e[k]};
    Sum& sum = out[k];
    if (quad) {
      if (spline_soft) sum_cells<true, false>(cells, tk, sum);
      else sum_cells<true, true>(cells, tk, sum);
    } else {
      if (spline_soft) sum_cells<false, false>(cells, tk, sum);
      else sum_cells<false, true>(cells, tk, sum);
    }
    if (spline_soft) sum_points<true>(points, tk, sum);
    else sum_points<false>(points, tk, sum);
  }
}
}  // namespace

PairKernel pair_kernel(Softening s, double r2, double e) {
  PairKernel k{};
  if (s == Softening::plummer) plummer(r2, e, k.g, k.p);
  else spline(r2, e, k.g, k.p);
  return k;
}

// Per-thread interaction lists, packed for unit-stride loops.
struct Octree::Scratch {
  std::vector<real> cx, cy, cz, cm, ce, ct, q0, q1, q2, q3, q4, q5;  // accepted cells
  std::vector<real> px, py, pz, pm, pe;                              // particles of opened leaves
  std::vector<real> tx, ty, tz, te;                                  // the group's own points
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<Sum> sums;  // one group's results
  // what the walk accepted, and the leaves it opened: beyond both spline
  // supports from the whole group (far), or not (near; all of them with
  // Plummer softening, which has no such distance)
  std::vector<std::uint32_t> cell_nodes, far_leaves, near_leaves;
  std::vector<std::uint32_t> target;  // the group's targets (tree order)

  // Lengths of the packed lists, each a multiple of the widest vector
  // (`lane` floats): the padding entries are massless and far away, so the
  // loops run without a scalar remainder and the sums do not change.
  static constexpr std::size_t lane = 16;
  static std::size_t padded(std::size_t n) { return (n + lane - 1) / lane * lane; }
  std::size_t ncells = 0, nfar = 0, npoints = 0;

  // Copies the accepted cells' moments, the opened leaves' particles (the np
  // of them, far ones first: np_far) and the group's targets (its points
  // [first, last), or those of them that `active` flags, original order:
  // block steps) into the packed lists, in the frame centred on c and scaled
  // by linv (lengths) and minv (masses). The lists grow and never shrink, so
  // a warm walk allocates nothing.
  void pack(const Octree& t, std::size_t np, std::size_t np_far, std::uint32_t first, std::uint32_t last,
            const double c[3], double linv, double minv, const char* active) {
    target.clear();
    if (active)
      for (std::uint32_t j = first; j < last; ++j)
        if (active[t.order_[j]]) target.push_back(j);
    const std::size_t nc = cell_nodes.size(), nt = active ? target.size() : last - first;
    ncells = padded(nc);
    nfar = padded(np_far);
    npoints = nfar + padded(np - np_far);
    if (cx.size() < ncells)
      for (auto* v : {&cx, &cy, &cz, &cm, &ce, &ct, &q0, &q1, &q2, &q3, &q4, &q5}) v->resize(2 * ncells);
    if (px.size() < npoints)
      for (auto* v : {&px, &py, &pz, &pm, &pe}) v->resize(2 * npoints);
    if (tx.size() < nt)
      for (auto* v : {&tx, &ty, &tz, &te}) v->resize(nt);
    for (std::size_t j = 0; j < nc; ++j) {
      const std::uint32_t i = cell_nodes[j];
      const Node& nd = t.nodes_[i];
      const Moments& mo = t.moments_[i];
      cx[j] = static_cast<real>((nd.com[0] - c[0]) * linv);
      cy[j] = static_cast<real>((nd.com[1] - c[1]) * linv);
      cz[j] = static_cast<real>((nd.com[2] - c[2]) * linv);
      ce[j] = static_cast<real>(nd.eps * linv);
      cm[j] = mo.mass, ct[j] = mo.trace;
      q0[j] = mo.quad[0], q1[j] = mo.quad[1], q2[j] = mo.quad[2];
      q3[j] = mo.quad[3], q4[j] = mo.quad[4], q5[j] = mo.quad[5];
    }
    // the frame's lengths are of order one: 1e4 is far from every target
    constexpr real far_away = 1e4f;
    for (std::size_t j = nc; j < ncells; ++j) {
      cx[j] = cy[j] = cz[j] = far_away;
      cm[j] = ce[j] = ct[j] = q0[j] = q1[j] = q2[j] = q3[j] = q4[j] = q5[j] = 0;
    }
    std::size_t k = 0;
    auto pad_points = [&](std::size_t end) {
      for (; k < end; ++k) {
        px[k] = py[k] = pz[k] = far_away;
        pm[k] = pe[k] = 0;
      }
    };
    for (const auto* leaves : {&far_leaves, &near_leaves}) {
      for (const std::uint32_t i : *leaves) {
        const std::uint32_t f = t.nodes_[i].first, cnt = t.nodes_[i].count;
        for (std::uint32_t j = f; j < f + cnt; ++j, ++k) {
          px[k] = static_cast<real>((t.px_[j] - c[0]) * linv);
          py[k] = static_cast<real>((t.py_[j] - c[1]) * linv);
          pz[k] = static_cast<real>((t.pz_[j] - c[2]) * linv);
          pm[k] = static_cast<real>(t.pm_[j] * minv);
          pe[k] = static_cast<real>(t.peps_[j] * linv);
        }
      }
      pad_points(leaves == &far_leaves ? nfar : npoints);
    }
    for (std::size_t k2 = 0; k2 < nt; ++k2) {
      const std::uint32_t j = active ? target[k2] : first + static_cast<std::uint32_t>(k2);
      tx[k2] = static_cast<real>((t.px_[j] - c[0]) * linv);
      ty[k2] = static_cast<real>((t.py_[j] - c[1]) * linv);
      tz[k2] = static_cast<real>((t.pz_[j] - c[2]) * linv);
      te[k2] = static_cast<real>(t.peps_[j] * linv);
    }
  }
};

Octree::Octree(std::size_t leaf_size, std::size_t group_size)
    : leaf_size_(std::max<std::size_t>(1, leaf_size)), group_size_(std::max<std::size_t>(1, group_size)) {}
Octree::~Octree() = default;
Octree::Octree(Octree&&) noexcept = default;
Octree& Octree::operator=(Octree&&) noexcept = default;

void Octree::build(std::span<const double> x, std::span<const double> m, std::span<const double> eps,
                   std::span<const double> reach) {
  n_ = x.size() / 3;
  if (n_ > std::numeric_limits<std::uint32_t>::max() / 2) throw std::invalid_argument("octree: too many points");
  has_mass_ = !m.empty() || n_ == 0;
  has_reach_ = !reach.empty() || n_ == 0;
  if (has_mass_ && m.size() != n_) throw std::invalid_argument("octree: masses and positions differ in count");
  if (!eps.empty() && eps.size() != n_) throw std::invalid_argument("octree: softening and positions differ in count");
  if (has_reach_ && reach.size() != n_) throw std::invalid_argument("octree: reach and positions differ in count");

  // Morton order in the bounding cube (sfc::morton_keys uses the same cube).
  keys_ = {};  // the last build's keys go before the new ones are made
  keys_ = sfc::morton_keys(x);
  order_.resize(n_);
  std::iota(order_.begin(), order_.end(), 0u);
  // a total order (ties by index), so the parallel sort of libstdc++'s
  // parallel mode (OpenMP) gives the same result on any thread count
  const auto before = [&](std::uint32_t a, std::uint32_t b) {
    return keys_[a] < keys_[b] || (keys_[a] == keys_[b] && a < b);
  };
#if defined(__GLIBCXX__) && defined(_OPENMP)
  if (n_ > 65536) __gnu_parallel::sort(order_.begin(), order_.end(), before, __gnu_parallel::balanced_quicksort_tag());
  else
#endif
    std::sort(order_.begin(), order_.end(), before);
  sfc::morton_keys(x, order_, keys_);  // the keys in tree order, recomputed in place

  // Masses and softenings only exist for gravity trees (a clustering tree
  // of 1e7 particles saves 160 MB of arrays, and their first touch).
  const bool keep_eps = has_mass_ || !eps.empty();
  // The reach is held apart only where it differs from the softening.
  reach_is_eps_ =
      has_reach_ && keep_eps && !eps.empty() && n_ > 0 && std::equal(reach.begin(), reach.end(), eps.begin());
  for (auto* v : {&px_, &py_, &pz_}) v->resize(n_);
  if (has_reach_ && !reach_is_eps_) preach_.resize(n_);
  else preach_ = {};
  pm_.resize(has_mass_ ? n_ : 0);
  peps_.resize(keep_eps ? n_ : 0);
#pragma omp parallel for schedule(static) if (n_ > parallel_threshold)
  for (std::size_t k = 0; k < n_; ++k) {
    const std::size_t i = order_[k];
    px_[k] = x[3 * i];
    py_[k] = x[3 * i + 1];
    pz_[k] = x[3 * i + 2];
    if (has_mass_) pm_[k] = m[i];
    if (keep_eps) peps_[k] = eps.empty() ? 0.0 : eps[i];
    if (!preach_.empty()) preach_[k] = reach[i];
  }

  nodes_.clear();
  moments_.clear();
  node_box_.clear();
  node_reach_.clear();
  groups_.clear();
  if (n_ == 0) return;
  // the units of the single-precision sums: the root's size (its tight box,
  // or the largest softening if larger) and the total mass
  double lo[3], hi[3], eps_max = 0, mass = 0;
  for (int d = 0; d < 3; ++d) lo[d] = hi[d] = x[d];
  for (std::size_t k = 0; k < n_; ++k) {
    const double p[3] = {px_[k], py_[k], pz_[k]};
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], p[d]), hi[d] = std::max(hi[d], p[d]);
    if (has_mass_) mass += pm_[k];
    if (keep_eps) eps_max = std::max(eps_max, peps_[k]);
  }
  L_ = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], eps_max});
  if (!(L_ > 0)) L_ = 1.0;  // all points coincident and unsoftened
  M_ = mass > 0 ? mass : 1.0;
  // The node arrays at their exact size (grown by doubling they would hold up
  // to twice the nodes, the largest part of the tree's memory).
  const auto n32 = static_cast<std::uint32_t>(n_), root_parent = std::numeric_limits<std::uint32_t>::max();
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  std::vector<Subtree> subtrees;
  std::uint32_t top_count = n32, top_nodes = 0;
  std::size_t nodes = 0;
  if (threads > 1 && n_ > parallel_threshold) {
    top_count = static_cast<std::uint32_t>(std::max(leaf_size_, n_ / (8 * threads)));
    collect_subtrees(0, 0, n32, root_parent, top_count, subtrees, top_nodes);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t t = 0; t < subtrees.size(); ++t) {
      Subtree& st = subtrees[t];
      st.size = static_cast<std::uint32_t>(count_nodes(st.level, st.first, st.last));
    }
    nodes = top_nodes;
    for (Subtree& st : subtrees) {
      st.offset = static_cast<std::uint32_t>(nodes - top_nodes + st.top_before);
      nodes += st.size;
    }
  } else {
    nodes = count_nodes(0, 0, n32);
  }
  nodes_.resize(nodes);
  if (has_mass_) moments_.resize(nodes);
  node_box_.resize(6 * nodes);
  if (!reach_is_eps_) node_reach_.resize(nodes);
  if (!subtrees.empty()) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t t = 0; t < subtrees.size(); ++t) {
      Subtree& st = subtrees[t];
      BuildCursor own{st.offset, &st.groups, nullptr, 0, 0};
      st.built = build_node(st.level, st.first, st.last, st.parent_count, own);
    }
  }
  BuildCursor top{0, &groups_, subtrees.empty() ? nullptr : &subtrees, 0, top_count};
  build_node(0, 0, n32, root_parent, top);
}

// The subtrees of at most top_count points (or leaves) depth first, and how
// many nodes above them precede each.
void Octree::collect_subtrees(int level, std::uint32_t first, std::uint32_t last, std::uint32_t parent_count,
                              std::uint32_t top_count, std::vector<Subtree>& out, std::uint32_t& top_nodes) const {
  const std::uint32_t count = last - first;
  if (count <= leaf_size_ || level == max_level || count <= top_count) {
    out.push_back(Subtree{level, first, last, parent_count, top_nodes, 0, 0, {}, {}});
    return;
  }
  ++top_nodes;
  for_each_child(level, first, last, [&](std::uint32_t b, std::uint32_t e) {
    collect_subtrees(level + 1, b, e, count, top_count, out, top_nodes);
  });
}

template <class F>
void Octree::for_each_child(int level, std::uint32_t first, std::uint32_t last, F&& child) const {
  const int shift = 3 * (max_level - 1 - level);
  std::uint32_t begin = first;
  for (std::uint64_t octant = 0; octant < 8 && begin < last; ++octant) {
    const auto it = std::partition_point(keys_.begin() + begin, keys_.begin() + last,
                                         [&](std::uint64_t k) { return ((k >> shift) & 7u) <= octant; });
    const auto end = static_cast<std::uint32_t>(it - keys_.begin());
    if (end > begin) child(begin, end);
    begin = end;
  }
}

std::size_t Octree::count_nodes(int level, std::uint32_t first, std::uint32_t last) const {
  if (last - first <= leaf_size_ || level == max_level) return 1;
  std::size_t total = 1;
  for_each_child(level, first, last, [&](std::uint32_t b, std::uint32_t e) { total += count_nodes(level + 1, b, e); });
  return total;
}

Octree::Built Octree::build_node(int level, std::uint32_t first, std::uint32_t last, std::uint32_t parent_count,
                                 BuildCursor& cur) {
  const std::uint32_t count = last - first;
  const bool leaf = count <= leaf_size_ || level == max_level;
  if (cur.subtrees && (leaf || count <= cur.top_count)) {
    // built beforehand: its nodes and groups are in place
    const Subtree& st = (*cur.subtrees)[cur.next_subtree++];
    cur.next += st.size;
    cur.groups->insert(cur.groups->end(), st.groups.begin(), st.groups.end());
    return st.built;
  }
  const std::uint32_t node = cur.next++;
  nodes_[node] = Node{{0, 0, 0}, 0, 0, 0, first, count, 0, leaf ? 1u : 0u};

  Built children[8];
  int nchildren = 0;
  if (!leaf)
    for_each_child(level, first, last, [&](std::uint32_t b, std::uint32_t e) {
      children[nchildren++] = build_node(level + 1, b, e, count, cur);
    });
  nodes_[node].next = cur.next;

  // Moments: leaves from their particles, cells from their children (parallel-axis theorem).
  Built out{node, 0.0, 0.0, {0, 0, 0, 0, 0, 0}};
  double lo[3], hi[3], com[3] = {0, 0, 0}, eps = 0, reach = 0;
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -lo[d];
  }
  auto add_box = [&](const double* l, const double* h) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], l[d]);
      hi[d] = std::max(hi[d], h[d]);
    }
  };
  auto add_quad = [&](double dm, const double* c, const double* qc, double tc) {
    // Q += Q_c + m (3 d d - d² I) and T += T_c + m d², d = c - com
    const double dx = c[0] - com[0], dy = c[1] - com[1], dz = c[2] - com[2], r2 = dx * dx + dy * dy + dz * dz;
    double* q = out.quad;
    out.trace += dm * r2 + tc;
    q[0] += dm * (3 * dx * dx - r2) + (qc ? qc[0] : 0);
    q[1] += dm * (3 * dy * dy - r2) + (qc ? qc[1] : 0);
    q[2] += dm * (3 * dz * dz - r2) + (qc ? qc[2] : 0);
    q[3] += dm * 3 * dx * dy + (qc ? qc[3] : 0);
    q[4] += dm * 3 * dx * dz + (qc ? qc[4] : 0);
    q[5] += dm * 3 * dy * dz + (qc ? qc[5] : 0);
  };
  if (leaf) {
    for (std::uint32_t k = first; k < last; ++k) {
      const double p[3] = {px_[k], py_[k], pz_[k]};
      add_box(p, p);
      if (has_mass_) {
        out.mass += pm_[k];
        for (int d = 0; d < 3; ++d) com[d] += pm_[k] * p[d];
      }
      if (!peps_.empty()) eps = std::max(eps, peps_[k]);
      if (!preach_.empty()) reach = std::max(reach, preach_[k]);
    }
  } else {
    for (int c = 0; c < nchildren; ++c) {
      const Built& ch = children[c];
      const double* box = &node_box_[6 * ch.node];
      add_box(box, box + 3);
      out.mass += ch.mass;
      for (int d = 0; d < 3; ++d) com[d] += ch.mass * nodes_[ch.node].com[d];
      eps = std::max(eps, nodes_[ch.node].eps);
      if (!reach_is_eps_) reach = std::max(reach, node_reach_[ch.node]);
    }
  }
  for (int d = 0; d < 3; ++d) com[d] = out.mass > 0 ? com[d] / out.mass : 0.5 * (lo[d] + hi[d]);
  if (has_mass_) {
    if (leaf) {
      for (std::uint32_t k = first; k < last; ++k) {
        const double p[3] = {px_[k], py_[k], pz_[k]};
        add_quad(pm_[k], p, nullptr, 0.0);
      }
    } else {
      for (int c = 0; c < nchildren; ++c)
        add_quad(children[c].mass, nodes_[children[c].node].com, children[c].quad, children[c].trace);
    }
  }
  double size = 0, off2 = 0;
  for (int d = 0; d < 3; ++d) {
    size = std::max(size, hi[d] - lo[d]);
    const double o = com[d] - 0.5 * (lo[d] + hi[d]);
    off2 += o * o;
  }
  Node& nd = nodes_[node];
  for (int d = 0; d < 3; ++d) {
    node_box_[6 * node + d] = lo[d];
    node_box_[6 * node + 3 + d] = hi[d];
    nd.com[d] = com[d];
  }
  nd.size = size;
  nd.spread = size + std::sqrt(off2);
  nd.eps = eps;
  if (!reach_is_eps_) node_reach_[node] = reach;
  if (has_mass_) {
    Moments& mo = moments_[node];
    const double qs = 1.0 / (M_ * L_ * L_);
    mo.mass = static_cast<float>(out.mass / M_);
    mo.trace = static_cast<float>(out.trace * qs);
    for (int k = 0; k < 6; ++k) mo.quad[k] = static_cast<float>(out.quad[k] * qs);
  }

  // Walk groups: the root if it is small; a big leaf (coincident points) on
  // its own; otherwise runs of consecutive small children of a big node,
  // merged while they hold at most group_size points together (siblings, so
  // the group's box stays compact).
  if (parent_count == std::numeric_limits<std::uint32_t>::max() && count <= group_size_)
    add_group(node, node + 1, *cur.groups);
  if (count > group_size_) {
    if (leaf) {
      add_group(node, node + 1, *cur.groups);
    } else {
      int run = 0;
      std::uint32_t run_count = 0;
      for (int c = 0; c <= nchildren; ++c) {
        const bool small = c < nchildren && nodes_[children[c].node].count <= group_size_;
        if (run > 0 && (!small || run_count + nodes_[children[c].node].count > group_size_)) {
          add_group(children[c - run].node, children[c - 1].node + 1, *cur.groups);
          run = 0;
          run_count = 0;
        }
        if (small) ++run, run_count += nodes_[children[c].node].count;
      }
    }
  }
  return out;
}

// A group of the nodes [a, b) whose particle ranges follow each other
// (siblings in order, or one node): their box and largest softening.
void Octree::add_group(std::uint32_t a, std::uint32_t last_node, std::vector<Group>& groups) const {
  const std::uint32_t b = last_node - 1;
  Group g{nodes_[a].first, nodes_[b].first + nodes_[b].count, {}, {}, 0.0};
  for (int d = 0; d < 3; ++d) {
    g.lo[d] = std::numeric_limits<double>::infinity();
    g.hi[d] = -g.lo[d];
  }
  for (std::uint32_t i = a; i <= b; i = nodes_[i].next) {
    for (int d = 0; d < 3; ++d) {
      g.lo[d] = std::min(g.lo[d], node_box_[6 * i + d]);
      g.hi[d] = std::max(g.hi[d], node_box_[6 * i + 3 + d]);
    }
    g.eps = std::max(g.eps, nodes_[i].eps);
  }
  groups.push_back(g);
}

WalkStats Octree::gravity(const GravitySettings& s, std::span<double> acc, std::span<double> pot,
                          std::span<const double> acc_old, std::span<const char> active) const {
  if (!has_mass_) throw std::logic_error("octree: built without masses");
  if (acc.size() != 3 * n_) throw std::invalid_argument("octree: acceleration array has the wrong size");
  const bool want_pot = !pot.empty();
  if (want_pot && pot.size() != n_) throw std::invalid_argument("octree: potential array has the wrong size");
  const bool relative = s.opening == Opening::relative;
  if (relative && acc_old.size() != 3 * n_)
    throw std::invalid_argument("octree: the relative opening criterion needs the previous accelerations");
  if (!(s.theta > 0)) throw std::invalid_argument("octree: theta must be positive");
  if (!active.empty() && active.size() != n_) throw std::invalid_argument("octree: active flags have the wrong size");
  const bool quad = s.order >= 2, spline_soft = s.softening == Softening::spline;
  const double inv_theta = 1.0 / s.theta, G = s.G, alpha = s.relative_tolerance, far_floor = 1e-6 * L_;
  // the frame of the single-precision sums (L_, M_ from the build)
  const double linv = 1.0 / L_, minv = 1.0 / M_, acc_scale = G * M_ * linv * linv, pot_scale = G * M_ * linv;

  scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  double cells_total = 0, parts_total = 0;
  const auto ngroups = static_cast<std::int64_t>(groups_.size());
  const auto nnodes = static_cast<std::uint32_t>(nodes_.size());

#pragma omp parallel reduction(+ : cells_total, parts_total) if (n_ > parallel_threshold)
  {
    Scratch& S = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 4)
    for (std::int64_t gi = 0; gi < ngroups; ++gi) {
      const Group& grp = groups_[static_cast<std::size_t>(gi)];
      const double* glo = grp.lo;
      const double* ghi = grp.hi;
      const std::uint32_t gfirst = grp.first, glast = grp.last;
      const double geps = grp.eps;
      if (!active.empty()) {
        bool any = false;
        for (std::uint32_t k = gfirst; k < glast && !any; ++k) any = active[order_[k]] != 0;
        if (!any) continue;
      }
      double amin = std::numeric_limits<double>::infinity();
      if (relative)
        for (std::uint32_t k = gfirst; k < glast; ++k) {
          const double* a = &acc_old[3 * order_[k]];
          amin = std::min(amin, std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]));
        }

      S.cell_nodes.clear();
      S.far_leaves.clear();
      S.near_leaves.clear();
      std::size_t np_total = 0, np_far = 0;
      std::uint32_t i = 0;
      while (i < nnodes) {
        const Node& nd = nodes_[i];
        // the walk goes on at i + 1 (the next line) or at the skip, far ahead
        __builtin_prefetch(nodes_.data() + nd.next);
        const std::uint32_t cnt = nd.count;
        double d2 = 0;
        for (int d = 0; d < 3; ++d) {
          const double t = std::max({glo[d] - nd.com[d], 0.0, nd.com[d] - ghi[d]});
          d2 += t * t;
        }
        bool accept = false;
        if (cnt > 1 && d2 > 0) {
          const double sz = nd.size, dmin = relative ? nd.spread : sz * inv_theta;
          accept = d2 > dmin * dmin;
          // spline softening: every pair of an accepted cell must lie beyond
          // both supports (every member is closer than the spread to the
          // centre of mass), so the multipole is the exact Newtonian sum
          if (accept && spline_soft) {
            const double dsoft = std::max(nd.eps, geps) + nd.spread;
            accept = d2 > dsoft * dsoft;
          }
          if (accept && relative) accept = G * M_ * moments_[i].mass * sz * sz <= alpha * amin * d2 * d2;
        }
        if (accept) {
          S.cell_nodes.push_back(i);
          i = nd.next;
        } else if (nd.leaf) {
          bool far = false;
          if (spline_soft) {  // the leaf's box beyond both supports (and 1e-6 L_) from the group's box
            const double* box = &node_box_[6 * i];
            double b2 = 0;
            for (int d = 0; d < 3; ++d) {
              const double t = std::max({glo[d] - box[3 + d], 0.0, box[d] - ghi[d]});
              b2 += t * t;
            }
            const double e = std::max({nd.eps, geps, far_floor});
            far = b2 > e * e;
          }
          (far ? S.far_leaves : S.near_leaves).push_back(i);
          np_total += cnt;
          if (far) np_far += cnt;
          i = nd.next;
        } else {
          ++i;
        }
      }
      const double centre[3] = {0.5 * (glo[0] + ghi[0]), 0.5 * (glo[1] + ghi[1]), 0.5 * (glo[2] + ghi[2])};
      S.pack(*this, np_total, np_far, gfirst, glast, centre, linv, minv, active.empty() ? nullptr : active.data());

      const bool masked = !active.empty();
      const std::size_t nc = S.cell_nodes.size(), np = np_total, nt = masked ? S.target.size() : glast - gfirst;
      cells_total += static_cast<double>(nc * nt);
      parts_total += static_cast<double>(np * nt);
      const Cells cells{S.cx.data(),
                        S.cy.data(),
                        S.cz.data(),
                        S.cm.data(),
                        S.ce.data(),
                        S.ct.data(),
                        {S.q0.data(), S.q1.data(), S.q2.data(), S.q3.data(), S.q4.data(), S.q5.data()},
                        S.ncells};
      const Points points{S.px.data(), S.py.data(), S.pz.data(), S.pm.data(), S.pe.data(), S.npoints, S.nfar};
      const Targets targets{S.tx.data(), S.ty.data(), S.tz.data(), S.te.data(), nt};
      sum_group(cells, points, targets, quad, spline_soft, S.sums);
      for (std::size_t k = 0; k < nt; ++k) {
        const std::size_t o = order_[masked ? S.target[k] : gfirst + k];
        const Sum& sum = S.sums[k];
        acc[3 * o] = acc_scale * sum.ax;
        acc[3 * o + 1] = acc_scale * sum.ay;
        acc[3 * o + 2] = acc_scale * sum.az;
        if (want_pot) pot[o] = pot_scale * sum.phi;
      }
    }
  }
  WalkStats st;
  if (n_ > 0) {
    st.cells_per_particle = cells_total / static_cast<double>(n_);
    st.particles_per_particle = parts_total / static_cast<double>(n_);
  }
  return st;
}

void Octree::set_reach(std::span<const double> reach) {
  if (reach.size() != n_) throw std::invalid_argument("octree: reach and points differ in count");
  has_reach_ = true;
  bool same = !peps_.empty();
  for (std::size_t k = 0; k < n_ && same; ++k) same = reach[order_[k]] == peps_[k];
  reach_is_eps_ = same;
  if (same) {
    preach_ = {};
    node_reach_ = {};
    return;
  }
  set_reach([&](std::uint32_t i) { return reach[i]; });
}

void Octree::set_reach(const std::function<double(std::uint32_t)>& reach_of) {
  has_reach_ = true;
  reach_is_eps_ = false;
  preach_.resize(n_);
  node_reach_.resize(nodes_.size());
#pragma omp parallel for schedule(static) if (n_ > parallel_threshold)
  for (std::size_t k = 0; k < n_; ++k) preach_[k] = reach_of(order_[k]);
  // children follow their parent in depth-first order: bottom-up is backwards
  for (std::size_t ii = nodes_.size(); ii-- > 0;) {
    const auto i = static_cast<std::uint32_t>(ii);
    const Node& nd = nodes_[i];
    double r = 0;
    if (nd.leaf) {
      for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) r = std::max(r, preach_[k]);
    } else {
      for (std::uint32_t c = i + 1; c < nd.next; c = nodes_[c].next) r = std::max(r, node_reach_[c]);
    }
    node_reach_[i] = r;
  }
}

double Octree::box_distance2(std::uint32_t node, const double p[3]) const {
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double t = std::max({node_box_[6 * node + d] - p[d], 0.0, p[d] - node_box_[6 * node + 3 + d]});
    d2 += t * t;
  }
  return d2;
}

// The pairs (k, j) of tree-order points, k in leaf `leaf` and j > k, with
// |x_k - x_j| <= reach_k + reach_j: one walk per leaf, against the leaf's
// box grown by its largest reach.
template <class F>
void Octree::partners_of(std::uint32_t leaf, F&& found) const {
  const auto nnodes = static_cast<std::uint32_t>(nodes_.size());
  const double* preach = reach_of_points();
  const Node& own = nodes_[leaf];
  const std::uint32_t kf = own.first, kl = own.first + own.count;
  const double *lo = &node_box_[6 * leaf], *hi = lo + 3, rl = reach_of_node(leaf);
  std::uint32_t i = 0;
  while (i < nnodes) {
    const Node& nd = nodes_[i];
    const std::uint32_t f = nd.first, cnt = nd.count;
    if (f + cnt <= kf + 1) {  // only partners later in tree order
      i = nd.next;
      continue;
    }
    const double* box = &node_box_[6 * i];
    double d2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double t = std::max({box[d] - hi[d], 0.0, lo[d] - box[3 + d]});
      d2 += t * t;
    }
    const double lim = rl + reach_of_node(i);
    if (d2 > lim * lim) {
      i = nd.next;
    } else if (nd.leaf) {
      for (std::uint32_t k = kf; k < kl; ++k) {
        const double x = px_[k], y = py_[k], z = pz_[k], rk = preach[k];
        for (std::uint32_t j = std::max(f, k + 1); j < f + cnt; ++j) {
          const double dx = px_[j] - x, dy = py_[j] - y, dz = pz_[j] - z, l = rk + preach[j];
          if (dx * dx + dy * dy + dz * dz <= l * l) found(k, j);
        }
      }
      i = nd.next;
    } else {
      ++i;
    }
  }
}

void Octree::close_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) const {
  if (!has_reach_) throw std::logic_error("octree: built without reach");
  out.clear();
  scratch_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  // every thread's list is cleared here, not inside the region: a small set
  // runs on one thread, and the others' lists must not carry older pairs in
  for (auto& sc : scratch_) sc.pairs.clear();
  const auto nnodes = static_cast<std::int64_t>(nodes_.size());
#pragma omp parallel if (n_ > parallel_threshold)
  {
    auto& pairs = scratch_[static_cast<std::size_t>(omp_get_thread_num())].pairs;
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t ii = 0; ii < nnodes; ++ii) {
      const auto i = static_cast<std::uint32_t>(ii);
      if (!nodes_[i].leaf) continue;
      partners_of(i, [&](std::uint32_t k, std::uint32_t j) {
        const std::uint32_t a = order_[k], b = order_[j];
        pairs.emplace_back(std::min(a, b), std::max(a, b));
      });
    }
  }
  for (const auto& s : scratch_) out.insert(out.end(), s.pairs.begin(), s.pairs.end());
    // each pair is found once: any sort gives the same list
#if defined(__GLIBCXX__) && defined(_OPENMP)
  if (out.size() > 65536) __gnu_parallel::sort(out.begin(), out.end(), __gnu_parallel::balanced_quicksort_tag());
  else
#endif
    std::sort(out.begin(), out.end());
}

void Octree::visit_close_pairs(const std::function<void(std::uint32_t, std::uint32_t)>& visit) const {
  if (!has_reach_) throw std::logic_error("octree: built without reach");
  const auto nnodes = static_cast<std::int64_t>(nodes_.size());
#pragma omp parallel for schedule(dynamic, 64) if (n_ > parallel_threshold)
  for (std::int64_t ii = 0; ii < nnodes; ++ii) {
    const auto i = static_cast<std::uint32_t>(ii);
    if (nodes_[i].leaf) partners_of(i, [&](std::uint32_t k, std::uint32_t j) { visit(order_[k], order_[j]); });
  }
}

namespace {
// Union-find that several threads may join into at once (links by CAS, the
// larger root under the smaller, path halving); the partition it ends with
// does not depend on the order of the joins, and each root is the smallest
// index of its set.
struct UnionFind {
  std::vector<std::atomic<std::uint32_t>> parent;
  explicit UnionFind(std::size_t n) : parent(n) {
    for (std::size_t i = 0; i < n; ++i) parent[i].store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
  }
  std::uint32_t find(std::uint32_t i) {
    while (true) {
      std::uint32_t p = parent[i].load(std::memory_order_relaxed);
      if (p == i) return i;
      const std::uint32_t g = parent[p].load(std::memory_order_relaxed);
      if (g != p) parent[i].compare_exchange_weak(p, g, std::memory_order_relaxed);  // halve the path
      i = g;
    }
  }
  void join(std::uint32_t a, std::uint32_t b) {
    while (true) {
      a = find(a), b = find(b);
      if (a == b) return;
      if (a > b) std::swap(a, b);
      std::uint32_t expected = b;  // b must still be a root
      if (parent[b].compare_exchange_strong(expected, a, std::memory_order_relaxed)) return;
    }
  }
};
}  // namespace

std::vector<std::uint32_t> Octree::close_pair_components() const {
  UnionFind uf(n_);
  visit_close_pairs([&](std::uint32_t a, std::uint32_t b) { uf.join(a, b); });
  std::vector<std::uint32_t> label(n_);
  for (std::uint32_t i = 0; i < n_; ++i) label[i] = uf.find(i);
  return label;
}

std::vector<std::int64_t> rank_by_mass(const std::vector<std::uint32_t>& label, std::span<const double> mass,
                                       std::span<const std::int64_t> ids, std::size_t& count) {
  const std::size_t n = label.size();
  std::vector<double> total(n, 0.0);
  std::vector<std::int64_t> min_id(n, std::numeric_limits<std::int64_t>::max());
  for (std::size_t i = 0; i < n; ++i) {
    total[label[i]] += mass[i];
    min_id[label[i]] = std::min(min_id[label[i]], ids[i]);
  }
  std::vector<std::uint32_t> roots;
  for (std::uint32_t i = 0; i < n; ++i)
    if (min_id[i] != std::numeric_limits<std::int64_t>::max()) roots.push_back(i);
  std::sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) {
    return total[a] > total[b] || (total[a] == total[b] && min_id[a] < min_id[b]);
  });
  // min_id is not needed after the sort: it holds the roots' ranks now (every
  // label is a root, so no other entry is read).
  std::vector<std::int64_t>& rank = min_id;
  for (std::size_t k = 0; k < roots.size(); ++k) rank[roots[k]] = static_cast<std::int64_t>(k);
  std::vector<std::int64_t> out(n);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) out[i] = rank[label[i]];
  count = roots.size();
  return out;
}

void Octree::query(const double p[3], double radius, std::vector<std::uint32_t>& out) const {
  if (!has_reach_) throw std::logic_error("octree: built without reach");
  const auto nnodes = static_cast<std::uint32_t>(nodes_.size());
  const double* preach = reach_of_points();
  std::uint32_t i = 0;
  while (i < nnodes) {
    const Node& nd = nodes_[i];
    const double d2 = box_distance2(i, p), lim = radius + reach_of_node(i);
    if (d2 > lim * lim) {
      i = nd.next;
    } else if (nd.leaf) {
      const std::uint32_t f = nd.first, cnt = nd.count;
      for (std::uint32_t j = f; j < f + cnt; ++j) {
        const double dx = px_[j] - p[0], dy = py_[j] - p[1], dz = pz_[j] - p[2], l = radius + preach[j];
        if (dx * dx + dy * dy + dz * dz <= l * l) out.push_back(order_[j]);
      }
      i = nd.next;
    } else {
      ++i;
    }
  }
}

std::size_t Octree::bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t t = b(order_) + b(keys_) + b(px_) + b(py_) + b(pz_) + b(pm_) + b(peps_) + b(preach_) + b(nodes_) +
                  b(moments_) + b(node_box_) + b(node_reach_) + b(groups_);
  for (const auto& s : scratch_) {
    for (const auto* v : {&s.cx, &s.cy, &s.cz, &s.cm, &s.ce, &s.ct, &s.q0, &s.q1, &s.q2, &s.q3, &s.q4,
                          &s.q5, &s.px, &s.py, &s.pz, &s.pm, &s.pe, &s.tx, &s.ty, &s.tz, &s.te})
      t += b(*v);
    for (const auto* v : {&s.cell_nodes, &s.far_leaves, &s.near_leaves, &s.target}) t += b(*v);
    t += b(s.sums) + b(s.pairs);
  }
  return t;
}

void direct_gravity(const GravitySettings& s, std::span<const double> x, std::span<const double> m,
                    std::span<const double> eps, std::span<double> acc, std::span<double> pot) {
  const std::size_t n = m.size();
  if (x.size() != 3 * n || acc.size() != 3 * n || (!eps.empty() && eps.size() != n) ||
      (!pot.empty() && pot.size() != n))
    throw std::invalid_argument("direct_gravity: array sizes differ");
#pragma omp parallel for schedule(dynamic, 16) if (n > parallel_threshold)
  for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(n); ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double ax = 0, ay = 0, az = 0, phi = 0;
    const double ei = eps.empty() ? 0.0 : eps[i];
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1], dz = x[3 * i + 2] - x[3 * j + 2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (!(r2 > 0)) continue;
      const PairKernel k = pair_kernel(s.softening, r2, std::max(ei, eps.empty() ? 0.0 : eps[j]));
      ax -= m[j] * k.g * dx;
      ay -= m[j] * k.g * dy;
      az -= m[j] * k.g * dz;
      phi -= m[j] * k.p;
    }
    acc[3 * i] = s.G * ax;
    acc[3 * i + 1] = s.G * ay;
    acc[3 * i + 2] = s.G * az;
    if (!pot.empty()) pot[i] = s.G * phi;
  }
}

}  // namespace rubble::octree
