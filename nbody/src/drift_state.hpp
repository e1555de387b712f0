// SPDX-License-Identifier: GPL-3.0-or-later
// What the event-driven drift (System::drift) keeps about the bodies whose
// lines changed during it (a bounce or a merger gave them a new velocity, a
// merger a new mass, or removed them).
//
// ChangedLines: those bodies for the drift's proximity queries. The
// drift's tree holds every body's line from the start of the drift; a body
// whose line changed at tau is filed here by the sphere its new line sweeps
// to the end of the drift (centre its position at tau, radius its own
// radius plus |v| (dt - tau)), in a uniform grid of cubic cells. A query
// returns the bodies one of whose spheres meets the query ball, as
// Octree::query does for the tree's lines: every body that can come within
// the ball's radius of its centre before the drift ends is among them.
// Before this, every changed body was a candidate of every query, which made
// a drift with many collisions quadratic in their number.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace rubble::nbody::detail {

class ChangedLines {
 public:
  /// `cell`: the grid's cell size (a positive length).
  explicit ChangedLines(double cell) : inv_(1.0 / cell) {}

  void add(std::uint32_t id, const double c[3], double reach) {
    const auto e = static_cast<std::uint32_t>(entries_.size());
    entries_.push_back({{c[0], c[1], c[2]}, reach, id});
    std::int64_t lo[3], hi[3];
    const std::int64_t cells = span(c, reach, lo, hi);
    if (cells > wide_cells) {
      wide_.push_back(e);
      return;
    }
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) cells_[key(x, y, z)].push_back(e);
  }

  /// The number of lines filed so far (a query may look at the first ones only).
  std::uint32_t size() const { return static_cast<std::uint32_t>(entries_.size()); }

  /// Appends to `out` the ids of the bodies with a sphere within `radius` of
  /// p among the first `limit` filed (ids may repeat: a body that changed
  /// twice, or one filed in several of the cells looked at).
  void query(const double p[3], double radius, std::vector<std::uint32_t>& out,
             std::uint32_t limit = std::numeric_limits<std::uint32_t>::max()) const {
    limit = std::min(limit, size());
    if (limit == 0) return;
    auto test = [&](std::uint32_t e) {
      if (e >= limit) return;
      const Entry& s = entries_[e];
      const double dx = s.c[0] - p[0], dy = s.c[1] - p[1], dz = s.c[2] - p[2], l = radius + s.reach;
      if (dx * dx + dy * dy + dz * dz <= l * l) out.push_back(s.id);
    };
    std::int64_t lo[3], hi[3];
    const std::int64_t cells = span(p, radius, lo, hi);
    if (cells > static_cast<std::int64_t>(limit)) {
      // a ball over more cells than there are entries: test them all
      for (std::uint32_t e = 0; e < limit; ++e) test(e);
      return;
    }
    for (const std::uint32_t e : wide_) test(e);
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
          const auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (const std::uint32_t e : it->second) test(e);
        }
  }

 private:
  struct Entry {
    double c[3];
    double reach;
    std::uint32_t id;
  };
  static constexpr std::int64_t wide_cells = 64;  ///< spheres over more cells are tested by every query

  // the cells the ball's bounding box covers; their count
  std::int64_t span(const double c[3], double r, std::int64_t lo[3], std::int64_t hi[3]) const {
    std::int64_t count = 1;
    for (int d = 0; d < 3; ++d) {
      const double a = std::floor((c[d] - r) * inv_), b = std::floor((c[d] + r) * inv_);
      // a ball of more than 2^20 cells across counts as wider than any limit
      if (!(b - a < 1048576.0)) return std::int64_t{1} << 62;
      lo[d] = static_cast<std::int64_t>(a);
      hi[d] = static_cast<std::int64_t>(b);
      count *= hi[d] - lo[d] + 1;
    }
    return count;
  }
  // 21 bits per axis; cells far apart may share a key (more candidates, none lost)
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::uint64_t m = (std::uint64_t{1} << 21) - 1;
    return (static_cast<std::uint64_t>(x) & m) | ((static_cast<std::uint64_t>(y) & m) << 21) |
           ((static_cast<std::uint64_t>(z) & m) << 42);
  }

  double inv_;
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> wide_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// LineHistory: each changed body's line (x = x0 + v tau), mass and radius
// as they were for every event of the drift, so that what an event saw can
// be evaluated after the drift (the energy a merger moves out of the bodies'
// potential, summed over its neighbours in parallel once all events are
// resolved). An event `seq` (counted from 1 in the order of resolution)
// sees each body as the events before it left it.
class LineHistory {
 public:
  struct State {
    double x0[3], v[3], m, len;
    bool dead;
  };
  explicit LineHistory(std::size_t n) : head_(n, none) {}

  bool recorded(std::uint32_t k) const { return head_[k] != none; }
  /// The body's state from event `seq` on (0: the drift's start).
  void record(std::uint32_t k, std::uint32_t seq, const State& s) {
    records_.push_back({s, seq, head_[k]});
    head_[k] = static_cast<std::uint32_t>(records_.size() - 1);
  }
  /// The state event `seq` saw of a recorded body.
  const State& seen_by(std::uint32_t k, std::uint32_t seq) const {
    std::uint32_t r = head_[k];
    while (records_[r].since >= seq && records_[r].prev != none) r = records_[r].prev;
    return records_[r].state;
  }

 private:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  struct Record {
    State state;
    std::uint32_t since, prev;
  };
  std::vector<std::uint32_t> head_;
  std::vector<Record> records_;
};

}  // namespace rubble::nbody::detail
