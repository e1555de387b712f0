// SPDX-License-Identifier: GPL-3.0-or-later
// The Barnes-Hut octree that the N-body stage and the hydro stage's
// self-gravity share (docs/gravity.md).
//
// Build: particles are sorted along the Morton curve of their bounding cube,
// and each cell is a contiguous range of that order (O(N log N)); cells are
// stored depth first with a skip index, so a walk needs no stack. Moments:
// mass, centre of mass, the traceless quadrupole about it (the dipole
// vanishes there) and the trace of the second moment, which the Taylor
// expansion of the Plummer-softened kernel needs.
//
// Walk: grouped, as in Barnes (1990) and GADGET-4: for every group of at most
// `group_size` particles the tree is walked once against the group's bounding
// box, the accepted cells and the particles of the opened leaves go into two
// packed interaction lists, and every particle of the group sums both lists in
// vectorised loops. A particle's sum is formed by one thread in a fixed order,
// so results do not depend on the thread count.
//
// Opening: a cell whose particles span s (the longest side of their box) is
// accepted when the distance d from its centre of mass to the nearest point
// of the group's box exceeds s/θ (Barnes-Hut, measured from the whole group,
// so every member sees the cell at least that far); optionally the relative
// criterion of GADGET-2 (accept when G M s² / d⁴ ≤ α |a_old|, with d > s + δ
// as a safety net, δ the offset of the centre of mass from the box centre). Softening: Plummer (ε) or the cubic spline
// of GADGET-2 (Newtonian beyond the support h); a pair uses the larger of its two softening lengths, and a cell's
// monopole uses its largest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "rubble/core/constants.hpp"

namespace rubble::octree {

enum class Softening { plummer, spline };
enum class Opening { angle, relative };

struct GravitySettings {
  double theta = 0.5;  ///< opening angle (Opening::angle)
  int order = 2;       ///< 0: monopole, 2: monopole + quadrupole
  Opening opening = Opening::angle;
  double relative_tolerance = 0.0025;  ///< α of the relative criterion (needs old accelerations)
  Softening softening = Softening::plummer;
  double G = constants::G;
};

/// Softened pair interaction at separation r² for a pair softening length e:
/// the acceleration is -G m g r⃗ and the potential -G m p (both per unit G m).
struct PairKernel {
  double g;  ///< 1/r³ in the Newtonian limit
  double p;  ///< 1/r in the Newtonian limit
};
PairKernel pair_kernel(Softening s, double r2, double e);

struct WalkStats {
  double cells_per_particle = 0;      ///< multipole interactions per particle
  double particles_per_particle = 0;  ///< direct interactions per particle
};

class Octree {
 public:
  /// leaf_size: most particles in a leaf; group_size: most particles sharing
  /// one walk.
  explicit Octree(std::size_t leaf_size = 8, std::size_t group_size = 64);
  ~Octree();
  Octree(Octree&&) noexcept;
  Octree& operator=(Octree&&) noexcept;
  Octree(const Octree&) = delete;
  Octree& operator=(const Octree&) = delete;

  /// Builds the tree over N points (positions N×3). masses and softening
  /// (N values, Plummer ε or spline support h) are needed for gravity only and
  /// may be empty for a pure neighbour tree; reach (N values) is what
  /// close_pairs() uses.
  void build(std::span<const double> positions, std::span<const double> masses, std::span<const double> softening = {},
             std::span<const double> reach = {});

  /// Gravitational accelerations (N×3) and potentials (N, may be empty) at
  /// the points the tree was built on, in their original order. acc_old (N×3)
  /// is required by Opening::relative.
  /// `active` (N flags, original order; empty: all) limits the walk to the
  /// groups holding an active point: the others' acc and potential are left
  /// as they were (block time steps).
  WalkStats gravity(const GravitySettings& s, std::span<double> acc, std::span<double> potential,
                    std::span<const double> acc_old = {}, std::span<const char> active = {}) const;

  /// Replaces the search reach of the points (N values, original order)
  /// without rebuilding: O(N), for a tree built for gravity that is then
  /// used for neighbour queries at the same positions.
  void set_reach(std::span<const double> reach);
  /// The same with the reach of point i (original index) from a function, so
  /// that the caller needs no array of its own (called from several threads
  /// at once: it must not write shared state).
  void set_reach(const std::function<double(std::uint32_t)>& reach_of);

  /// All pairs (i < j, original indices) with |x_i - x_j| ≤ reach_i + reach_j,
  /// sorted; the tree must have been built with reach.
  void close_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) const;
  /// The same pairs handed to `visit` one by one (original indices, in no
  /// particular order) without storing them; `visit` is called from several
  /// threads at once and must be safe for that.
  void visit_close_pairs(const std::function<void(std::uint32_t, std::uint32_t)>& visit) const;

  /// Connected components of the close-pair graph (pairs within
  /// reach_i + reach_j, joined transitively, with a lock-free union-find fed
  /// by the parallel walk): for each point the smallest original index of its
  /// component, the same on any thread count.
  std::vector<std::uint32_t> close_pair_components() const;

  /// Appends to `out` the original indices j with |x_j - p| ≤ radius + reach_j
  /// (unsorted); the tree must have been built with reach.
  void query(const double p[3], double radius, std::vector<std::uint32_t>& out) const;

  std::size_t size() const { return n_; }
  std::size_t node_count() const { return nodes_.size(); }
  /// Bytes held by the tree (arrays, including per-thread scratch).
  std::size_t bytes() const;

 private:
  struct Scratch;
  /// A node's double-precision moments, handed up the recursion to its parent.
  struct Built {
    std::uint32_t node;
    double mass, trace, quad[6];
  };
  /// The number of nodes build_node makes for [first, last) (the same splits).
  std::size_t count_nodes(int level, std::uint32_t first, std::uint32_t last) const;
  /// Calls child(begin, end) for each non-empty octant of [first, last) at level.
  template <class F>
  void for_each_child(int level, std::uint32_t first, std::uint32_t last, F&& child) const;

  /// Squared distance from p to a node's box (0 inside).
  double box_distance2(std::uint32_t node, const double p[3]) const;
  /// found(k, j) for the close pairs with k in leaf `leaf` and j > k (tree order).
  template <class F>
  void partners_of(std::uint32_t leaf, F&& found) const;

  std::size_t leaf_size_, group_size_;
  std::size_t n_ = 0;
  bool has_mass_ = false, has_reach_ = false;
  // Where the reach equals the softening (an N-body tree: both are the
  // radii) the softening arrays serve as the reach too (8 B per point and per
  // node fewer).
  bool reach_is_eps_ = false;
  const double* reach_of_points() const { return reach_is_eps_ ? peps_.data() : preach_.data(); }
  double reach_of_node(std::uint32_t i) const { return reach_is_eps_ ? nodes_[i].eps : node_reach_[i]; }
  // particles in tree order
  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> keys_;
  std::vector<double> px_, py_, pz_, pm_, peps_, preach_;
  // The units of the single-precision sums: lengths in L_ (the root's size,
  // or its largest softening if larger), masses in M_ (the total mass), so
  // that every packed value is of order one.
  double L_ = 1.0, M_ = 1.0;
  // Nodes, depth first. What the gravity walk reads for every node it visits
  // is one cache line (Node; the box only for an opened leaf under spline
  // softening); the moments it copies for an accepted cell are half of one
  // (Moments, single precision in the units above). The neighbour walks read
  // the Node and the box (and the reach where it is not the softening).
  struct alignas(64) Node {
    double com[3];               ///< centre of mass (the box centre if massless)
    double size;                 ///< longest side of the tight box
    double spread;               ///< size + |com - box centre|: every member is closer than this to com
    double eps;                  ///< largest softening
    std::uint32_t first, count;  ///< particle range in tree order
    std::uint32_t next;          ///< the next node not below this one (depth-first skip)
    std::uint32_t leaf;          ///< 1 for a leaf
  };
  struct Moments {
    float mass;     ///< / M_
    float trace;    ///< Σ m |x - com|² / (M_ L_²) (the softened quadrupole needs it)
    float quad[6];  ///< xx yy zz xy xz yz of Σ m (3 x x - r² I) / (M_ L_²) (traceless)
  };
  std::vector<Node> nodes_;
  std::vector<Moments> moments_;  ///< gravity trees only
  std::vector<double> node_box_;  ///< tight box, 6 per node: lo xyz, hi xyz
  std::vector<double> node_reach_;
  struct Group {
    std::uint32_t first, last;  ///< particle range in tree order
    double lo[3], hi[3], eps;
  };
  std::vector<Group> groups_;
  mutable std::vector<Scratch> scratch_;

  // The build writes the nodes depth first; on several threads the subtrees
  // of at most `top_count` points are built first, each into its own range
  // of the node arrays, and the nodes above them after (the same layout,
  // moments and groups as one thread makes).
  struct Subtree {
    int level;
    std::uint32_t first, last, parent_count;
    std::uint32_t top_before;  ///< nodes above the subtrees that precede it depth first
    std::uint32_t offset, size;
    Built built;
    std::vector<Group> groups;
  };
  struct BuildCursor {
    std::uint32_t next;              ///< the index the next node takes
    std::vector<Group>* groups;      ///< where its groups go
    std::vector<Subtree>* subtrees;  ///< built beforehand, taken depth first (null: none)
    std::size_t next_subtree;
    std::uint32_t top_count;
  };
  Built build_node(int level, std::uint32_t first, std::uint32_t last, std::uint32_t parent_count, BuildCursor& c);
  void collect_subtrees(int level, std::uint32_t first, std::uint32_t last, std::uint32_t parent_count,
                        std::uint32_t top_count, std::vector<Subtree>& out, std::uint32_t& top_nodes) const;
  void add_group(std::uint32_t first_node, std::uint32_t last_node, std::vector<Group>& groups) const;
};

/// Numbers groups (label[i]: any group key below N, e.g. from
/// close_pair_components) by decreasing total mass, ties by the smallest id
/// they hold, so the numbers depend only on the sets and not on the order of
/// the points. Returns each point's group number (0: the most massive).
std::vector<std::int64_t> rank_by_mass(const std::vector<std::uint32_t>& label, std::span<const double> mass,
                                       std::span<const std::int64_t> ids, std::size_t& count);

/// O(N²) reference: the same pair kernel summed over every pair (OpenMP over
/// targets, fixed order per target).
void direct_gravity(const GravitySettings& s, std::span<const double> positions, std::span<const double> masses,
                    std::span<const double> softening, std::span<double> acc, std::span<double> potential);

}  // namespace rubble::octree
