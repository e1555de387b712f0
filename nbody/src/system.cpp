// SPDX-License-Identifier: GPL-3.0-or-later
// The N-body system: forces (tree or direct gravity, soft-sphere contacts and
// cohesive springs), the kick-drift-kick step and the event-driven drift that
// finds and resolves collisions in time order.
#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "rubble/core/error.hpp"
#include "drift_state.hpp"
#include "detail.hpp"

namespace rubble::nbody {

using detail::add;
using detail::get;

System::System(Bodies bodies, Settings settings, double time)
    : b_(std::move(bodies)), s_(settings), time_(time), contacts_(std::make_unique<Contacts>()) {
  if (s_.block_levels < 0 || s_.block_levels > 30)
    throw InputError("integrator.block_levels: expected 0 (one global step) to 30");
  if (s_.block_levels > 0 && soft_sphere())
    throw InputError(
        "integrator.block_levels: block steps are not built for the soft-sphere model (its contact "
        "forces act on both bodies of a pair at once); use 0");
  if (s_.block_levels > 0 && s_.dt > 0)
    throw InputError("integrator.block_levels: a fixed integrator.dt leaves nothing to choose per body; use one");
  if (const SoftSphere* m = soft_sphere()) {
    if (!(m->youngs_modulus > 0))
      throw InputError("collisions.youngs_modulus: the soft-sphere model needs a positive Young's modulus");
    if (m->cohesion) make_springs(*m->cohesion);
  }
  forces(0.0);
}

System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

std::size_t System::springs() const { return contacts_->springs.size(); }

// Forces on every body, or on the `active` ones (block steps; the tree walk
// skips groups without one, so others may be refreshed too).
void System::forces(double contact_dt, const std::vector<char>* active) {
  const std::size_t n = b_.size();
  if (active) {
    for (char c : *active) force_evaluations_ += c != 0;
  } else {
    force_evaluations_ += n;
  }
  // the relative opening criterion compares with the last accelerations; the
  // first evaluation, and the one after bodies merged away, use the angle
  const bool relative = s_.tree.opening == octree::Opening::relative;
  const bool have_old = relative && (active ? a_open_.size() == 3 * n : a_.size() == 3 * n);
  if (active) {
    a_.resize(3 * n, 0.0);  // inactive bodies keep theirs (they are not used before their next evaluation)
    pot_.resize(n, 0.0);
    if (have_old) a_old_ = a_open_;
  } else {
    if (have_old) a_old_.swap(a_);
    a_.assign(3 * n, 0.0);
    pot_.assign(n, 0.0);
  }
  if (soft_sphere()) alpha_.assign(3 * n, 0.0);  // only contacts turn spins
  // softening: each body's radius, or one length for all
  if (s_.softening_length >= 0) soft_.assign(n, s_.softening_length);
  const std::vector<double>& soft = s_.softening_length >= 0 ? soft_ : b_.r;
  if (s_.gravity == GravityMethod::tree) {
    tree_.build(b_.x, b_.m, soft);
    if (relative && !have_old) {
      octree::GravitySettings first = s_.tree;
      first.opening = octree::Opening::angle;
      tree_.gravity(first, a_, pot_);
    } else {
      tree_.gravity(s_.tree, a_, pot_, relative ? std::span<const double>(a_old_) : std::span<const double>(),
                    active ? std::span<const char>(*active) : std::span<const char>());
    }
  } else if (s_.gravity == GravityMethod::direct) {
    octree::direct_gravity(s_.tree, b_.x, b_.m, soft, a_, pot_);
  }
  if (const SoftSphere* m = soft_sphere()) contact_forces(*m, contact_dt);
}

// A body's own step: eta min(1/sqrt(G rho_i), sqrt(l_i/|a_i|)).
double System::body_dt(std::size_t i) const {
  const double rho = b_.m[i] / (4.0 / 3.0 * M_PI * b_.r[i] * b_.r[i] * b_.r[i]);
  double t = 1.0 / std::sqrt(s_.tree.G * rho);
  const double a = get(a_, i).norm();
  const double len = s_.softening_length >= 0 ? std::max(s_.softening_length, b_.r[i]) : b_.r[i];
  if (a > 0) t = std::min(t, std::sqrt(len / a));
  return s_.eta * t;
}

double System::next_dt() const {
  if (s_.dt > 0) return s_.dt;
  const std::size_t n = b_.size();
  double dt = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : dt) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) dt = std::min(dt, body_dt(i));
  dt = std::min(dt, s_.eta_collision * t_collision_);
  if (const SoftSphere* m = soft_sphere(); m && n > 0) dt = std::min(dt, contact_step_limit(*m));
  if (s_.dt_max > 0) dt = std::min(dt, s_.dt_max);
  return dt;
}

void System::kick(double dt) {
  const std::size_t n3 = 3 * b_.size();
  // The dashpots' work in this kick: impulse times the mean relative velocity
  // before and after (exact for a kick), counted as dissipated energy.
  auto& D = contacts_->dampers;
  auto& before = contacts_->before;
  before.clear();
  for (const auto& d : D) before.push_back(get(b_.v, d.j) - get(b_.v, d.i));
#pragma omp parallel for schedule(static) if (n3 > 12288)
  for (std::size_t k = 0; k < n3; ++k) b_.v[k] += dt * a_[k];
  for (std::size_t k = 0; k < D.size(); ++k) {
    const Vec after = get(b_.v, D[k].j) - get(b_.v, D[k].i);
    dissipated_ -= dt * D[k].force.dot(0.5 * (before[k] + after));
  }
  if (!alpha_.empty())
    for (std::size_t k = 0; k < n3; ++k) b_.w[k] += dt * alpha_[k];
}

StepReport System::step(double dt_limit) {
  if (s_.block_levels > 0) return block_step(dt_limit);
  StepReport rep;
  const double dt = std::min(next_dt(), dt_limit);
  if (!(dt > 0) || !std::isfinite(dt))
    throw RunError("nbody: time step " + std::to_string(dt) + " s at t = " + std::to_string(time_) + " s");
  rep.dt = dt;
  kick(0.5 * dt);
  drift(dt, rep);
  time_ += dt;
  const std::size_t broken_before = contacts_->broken;
  forces(dt);  // the contacts' tangential springs advance by this step
  rep.springs_broken = contacts_->broken - broken_before;
  kick(0.5 * dt);
  ++steps_;
  check_finite();
  return rep;
}

void System::check_finite() const {
  const std::size_t n3 = 3 * b_.size();
  std::size_t bad = n3;  // the first non-finite component
#pragma omp parallel for schedule(static) reduction(min : bad) if (n3 > 12288)
  for (std::size_t k = 0; k < n3; ++k)
    if (!std::isfinite(b_.x[k]) || !std::isfinite(b_.v[k])) bad = std::min(bad, k);
  if (bad < n3)
    throw NumericalError("nbody: body id " + std::to_string(b_.id[bad / 3]) + " has a non-finite " +
                         (std::isfinite(b_.x[bad]) ? "velocity" : "position") + " after step " +
                         std::to_string(steps_));
}

// Block time steps (hierarchical kick-drift-kick, as in Gadget-2 or PKDGRAV):
// the step T of the slowest body is split into 2^K drifts of the finest level
// d = T/2^K. Every body drifts every d (so collisions are found as with one
// step), and a body at level k is kicked and has its force computed every
// T/2^k only: a half kick opens its step, and at the end the force at the new
// positions closes it. A step that ends early (the body collided, or merged:
// its mass and acceleration changed) closes with the trapezoid over the time
// it actually lasted, v += (D/2 - h) a_open + D/2 a_new (h the opening half
// kick), and the body reopens at the finest level its position allows. A body
// changes level only where both levels' steps end. All bodies end T together.
StepReport System::block_step(double dt_limit) {
  StepReport rep;
  std::size_t n = b_.size();
  const double inf = std::numeric_limits<double>::infinity();
  if (t_coll_.size() != n) t_coll_.assign(n, inf);
  auto wanted = [&](std::size_t i) {
    double w = std::min(body_dt(i), s_.eta_collision * t_coll_[i]);
    return s_.dt_max > 0 ? std::min(w, s_.dt_max) : w;
  };
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = wanted(i);
  const double w_min = n ? *std::min_element(w.begin(), w.end()) : inf;
  const double w_max = n ? *std::max_element(w.begin(), w.end()) : 0.0;
  // T a power of two (in seconds), so that every level's step is one too and
  // a body's step does not move with the slowest body's orbit phase
  const int L = s_.block_levels;
  double T = std::min(w_max, std::ldexp(w_min, L));
  T = std::ldexp(1.0, static_cast<int>(std::floor(std::log2(T))));
  T = std::min(T, dt_limit);
  if (n == 0) T = dt_limit;
  if (!(T > 0) || !std::isfinite(T))
    throw RunError("nbody: time step " + std::to_string(T) + " s at t = " + std::to_string(time_) + " s");
  // levels: the coarsest whose step is within the body's own
  auto level_for = [&](double w, int finest) {
    int k = 0;
    while (k < finest && std::ldexp(T, -k) > w) ++k;
    return k;
  };
  level_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) level_[i] = level_for(w[i], L);
  {
    const std::vector<int> floor = limiter_floor(T);
    for (std::size_t i = 0; i < n; ++i) level_[i] = std::max(level_[i], floor[i]);
  }
  int K = 0;
  for (std::size_t i = 0; i < n; ++i) K = std::max(K, level_[i]);
  const std::int64_t S = std::int64_t{1} << K;
  const double d = std::ldexp(T, -K);
  // open every body's step
  a_open_ = a_;
  t_open_.assign(n, 0.0);
  h_open_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    h_open_[i] = 0.5 * std::ldexp(T, -level_[i]);
    for (int c = 0; c < 3; ++c) b_.v[3 * i + c] += h_open_[i] * a_[3 * i + c];
  }
  std::vector<char> active;
  const double t_start = time_;
  for (std::int64_t sub = 1; sub <= S; ++sub) {
    drift_start_ = static_cast<double>(sub - 1) * d;
    drift(d, rep);
    time_ = sub == S ? t_start + T : t_start + static_cast<double>(sub) * d;
    const double t_local = static_cast<double>(sub) * d;
    if (!dead_.empty()) {
      // the merged body: mass-weighted opening state, the finer level
      for (const Merger& mg : mergers_) {
        const double fi = mg.mi / (mg.mi + mg.mj), fj = 1 - fi;
        for (int c = 0; c < 3; ++c) a_open_[3 * mg.i + c] = fi * a_open_[3 * mg.i + c] + fj * a_open_[3 * mg.j + c];
        t_open_[mg.i] = fi * t_open_[mg.i] + fj * t_open_[mg.j];
        h_open_[mg.i] = fi * h_open_[mg.i] + fj * h_open_[mg.j];
        level_[mg.i] = std::max(level_[mg.i], level_[mg.j]);
      }
      auto compact = [&](auto& v, std::size_t stride) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < dead_.size(); ++i) {
          if (dead_[i]) continue;
          for (std::size_t c = 0; c < stride; ++c) v[stride * k + c] = v[stride * i + c];
          ++k;
        }
        v.resize(stride * k);
      };
      compact(a_open_, 3), compact(a_, 3), compact(pot_, 1), compact(t_open_, 1), compact(h_open_, 1);
      compact(level_, 1), compact(t_coll_, 1), compact(touched_, 1);
      n = b_.size();
    }
    active.assign(n, 0);
    const bool touched = touched_.size() == n;
    for (std::size_t i = 0; i < n; ++i)
      active[i] = sub % (std::int64_t{1} << (K - level_[i])) == 0 || (touched && touched_[i]);
    forces(d, &active);
    // the limiter: a body more than limiter_gap levels coarser than a body
    // that could reach it within T closes its step now (with its force here)
    // and reopens finer
    std::vector<int> floor;
    if (s_.block_limiter && sub < S) {
      // the coarsest level here: a running body's, or what a reopening one wants
      int coarsest = K;
      for (std::size_t i = 0; i < n; ++i)
        coarsest = std::min(coarsest, active[i] ? level_for(wanted(i), K) : level_[i]);
      floor = limiter_floor(T, &active, coarsest);
      std::vector<char> woken(n, 0);
      bool any = false;
      for (std::size_t i = 0; i < n; ++i)
        if (!active[i] && level_[i] < floor[i]) woken[i] = 1, any = true;
      if (any) {
        forces(d, &woken);
        for (std::size_t i = 0; i < n; ++i) active[i] |= woken[i];
        rep.woken += static_cast<std::size_t>(std::count(woken.begin(), woken.end(), 1));
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const double D = t_local - t_open_[i];
      for (int c = 0; c < 3; ++c)
        b_.v[3 * i + c] += (0.5 * D - h_open_[i]) * a_open_[3 * i + c] + 0.5 * D * a_[3 * i + c];
      if (sub == S) continue;
      // reopen at the coarsest level within the body's step whose step starts here
      int k = level_for(wanted(i), K);
      if (!floor.empty()) k = std::max(k, floor[i]);
      while (sub % (std::int64_t{1} << (K - k)) != 0) ++k;
      level_[i] = k;
      t_open_[i] = t_local;
      h_open_[i] = 0.5 * std::ldexp(T, -k);
      for (int c = 0; c < 3; ++c) {
        a_open_[3 * i + c] = a_[3 * i + c];
        b_.v[3 * i + c] += h_open_[i] * a_[3 * i + c];
      }
    }
  }
  rep.dt = T;
  rep.substeps = static_cast<std::size_t>(S);
  ++steps_;
  check_finite();
  return rep;
}

std::vector<int> System::limiter_floor(double T, const std::vector<char>* from, int coarsest) {
  const std::size_t n = b_.size();
  std::vector<int> floor(n, 0);
  if (!s_.block_limiter || n < 2) return floor;
  auto reach = [&](std::uint32_t i) { return b_.r[i] + get(b_.v, i).norm() * T; };
  // the gravity tree of these positions (the last force evaluation's), or a
  // fresh neighbour tree
  if (s_.gravity == GravityMethod::tree && tree_.size() == n) {
    tree_.set_reach(reach);
  } else {
    std::vector<double> r(n);
    for (std::uint32_t i = 0; i < n; ++i) r[i] = reach(i);
    tree_.build(b_.x, {}, {}, r);
  }
  auto raise = [&](std::uint32_t i, int k) {
    std::atomic_ref<int> f(floor[i]);
    int now = f.load(std::memory_order_relaxed);
    while (now < k && !f.compare_exchange_weak(now, k, std::memory_order_relaxed)) {}
  };
  auto pair = [&](std::uint32_t i, std::uint32_t j) {
    raise(i, level_[j] - Settings::limiter_gap);
    raise(j, level_[i] - Settings::limiter_gap);
  };
  if (!from) {
    tree_.visit_close_pairs(pair);
    return floor;
  }
  // the pairs of the flagged bodies alone: the ones whose step ends here
  // (the finest among them at every drift), and of those only the ones more
  // than the gap finer than the coarsest level (no other raises a floor; a
  // coarser body reopening here learns its floor from its finer neighbours,
  // whose steps end here too)
#pragma omp parallel if (n > 1024)
  {
    std::vector<std::uint32_t> near;
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t jj = 0; jj < static_cast<std::int64_t>(n); ++jj) {
      const auto j = static_cast<std::uint32_t>(jj);
      if (!(*from)[j] || level_[j] - Settings::limiter_gap <= coarsest) continue;
      near.clear();
      const double p[3] = {b_.x[3 * j], b_.x[3 * j + 1], b_.x[3 * j + 2]};
      tree_.query(p, reach(j), near);
      for (const std::uint32_t i : near)
        if (i != j) pair(i, j);
    }
  }
  return floor;
}

// The drift with collisions: every body moves on a straight line
// x(τ) = x0 + v τ over the step; candidate pairs are those whose swept spheres
// (radius + |v| dt) overlap (the collision tree); each pair's contact time is
// predicted and the events are resolved in time order. After a resolution the
// bodies involved get new lines and are predicted again against the tree's
// bodies and against the bodies whose changed lines can reach them (the
// grid of detail::ChangedLines; the tree holds the lines of the start). Stale events
// are recognised by per-body version counters.
void System::drift(double dt, StepReport& rep) {
  const std::size_t n = b_.size();
  const Bounce* bouncing = std::get_if<Bounce>(&s_.collisions);
  const bool block = s_.block_levels > 0;
  mergers_.clear();
  dead_.clear();
  touched_.clear();
  if (block) t_coll_.assign(n, std::numeric_limits<double>::infinity());
  if (!(bouncing || std::holds_alternative<Merge>(s_.collisions)) || n < 2) {
    for (std::size_t k = 0; k < 3 * n; ++k) b_.x[k] += dt * b_.v[k];
    return;
  }
  const std::size_t merges_before = rep.merges;
  const bool merging = !bouncing;
  // contacts count when the pair approaches: overlapping bodies that separate
  // (fragments handed over from the SPH phase, ejecta leaving a remnant) are
  // left alone, and merge or bounce once gravity turns them round
  // b_.x holds each body's line origin x0 (x(τ) = x0 + v τ) during the drift
  std::vector<double>& x0 = b_.x;
  auto reach = [&](std::uint32_t i) { return b_.r[i] + get(b_.v, i).norm() * dt; };
  // the gravity tree of these positions (built by the last force evaluation,
  // given the reach without an array of it here), or a fresh one
  octree::Octree& tree = tree_;
  if (s_.gravity != GravityMethod::tree) {
    std::vector<double> r(n);
    for (std::uint32_t i = 0; i < n; ++i) r[i] = reach(i);
    tree.build(b_.x, {}, {}, r);
  } else {
    tree.set_reach(reach);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  tree.close_pairs(pairs);

  struct Event {
    double t;
    std::uint32_t i, j, vi, vj;
    bool operator>(const Event& o) const { return t > o.t || (t == o.t && (i > o.i || (i == o.i && j > o.j))); }
  };
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue;
  std::vector<std::uint32_t> version(n, 0);
  std::vector<char> dead(n, 0), changed_flag(n, 0);
  // the changed lines' grid, its cells twice the mean reach
  double mean_reach = 0;
  for (std::uint32_t i = 0; i < n; ++i) mean_reach += reach(i);
  mean_reach /= static_cast<double>(n);
  detail::ChangedLines lines(mean_reach > 0 && std::isfinite(mean_reach) ? 2 * mean_reach : 1.0);

  // the time after `now` at which the pair's lines touch (negative: not in this drift)
  auto contact = [&](std::uint32_t i, std::uint32_t j, double now) {
    double d[3], u[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = b_.v[3 * j + k] - b_.v[3 * i + k];
      d[k] = (x0[3 * j + k] + b_.v[3 * j + k] * now) - (x0[3 * i + k] + b_.v[3 * i + k] * now);
    }
    return contact_time(d, u, b_.r[i] + b_.r[j], dt - now, false);
  };
  auto predict = [&](std::uint32_t i, std::uint32_t j, double now) {
    const double tc = contact(i, j, now);
    if (tc >= 0) {
      const std::uint32_t a = std::min(i, j), c = std::max(i, j);
      queue.push(Event{now + tc, a, c, version[a], version[c]});
    }
  };
  {
    // the candidate pairs' first predictions, in parallel (the queue's order
    // is the events' total order, whatever order they are pushed in)
    std::vector<Event> first;
#pragma omp parallel if (pairs.size() > 4096)
    {
      std::vector<Event> mine;
#pragma omp for schedule(static) nowait
      for (std::int64_t p = 0; p < static_cast<std::int64_t>(pairs.size()); ++p) {
        const auto [i, j] = pairs[static_cast<std::size_t>(p)];
        const double tc = contact(i, j, 0.0);
        if (tc >= 0) mine.push_back(Event{tc, std::min(i, j), std::max(i, j), 0, 0});
      }
#pragma omp critical(rubble_nbody_first_events)
      first.insert(first.end(), mine.begin(), mine.end());
    }
    queue = decltype(queue)(std::greater<Event>(), std::move(first));
  }
  // collisional time scale for the next step: the time an approaching
  // candidate pair needs to close the smaller radius, for pairs whose mutual
  // gravity matters (closing slower than ten mutual escape speeds); faster
  // pairs are left to the event-driven detection, their approach is not
  // shaped by gravity
  // (a minimum: the same on any thread count; block steps keep one per body)
  double t_collision = std::numeric_limits<double>::infinity();
  if (s_.gravity != GravityMethod::none) {
#pragma omp parallel for schedule(static) reduction(min : t_collision) if (!block && pairs.size() > 4096)
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const auto [i, j] = pairs[p];
      const Vec u = get(b_.v, j) - get(b_.v, i), d = get(b_.x, j) - get(b_.x, i);
      if (u.dot(d) >= 0) continue;
      const double u2 = u.squaredNorm(), vesc2 = 2 * s_.tree.G * (b_.m[i] + b_.m[j]) / (b_.r[i] + b_.r[j]);
      if (u2 < 100 * vesc2) {
        const double t = std::min(b_.r[i], b_.r[j]) / std::sqrt(u2);
        t_collision = std::min(t_collision, t);
        if (block) t_coll_[i] = std::min(t_coll_[i], t), t_coll_[j] = std::min(t_coll_[j], t);
      }
    }
  }
  t_collision_ = t_collision;

  // A kick-drift-kick drift moves bodies with their half-step velocities; at
  // tau into the drift the orbit's velocity is that plus this shift,
  // a (tau - dt/2) (block steps: the opening acceleration times the time
  // since the step opened less its opening half kick). The kinetic energy a
  // collision removes is counted with the orbit's velocities (with the
  // half-step ones the budget is off at first order in dt).
  const bool opened = block && t_open_.size() == n;
  auto shift = [&](std::uint32_t k, double tau) {
    return opened ? Vec(get(a_open_, k) * (drift_start_ + tau - t_open_[k] - h_open_[k]))
                  : Vec(get(a_, k) * (tau - 0.5 * dt));
  };

  const std::size_t max_events = 100 * n + 100000;
  std::size_t events = 0;
  std::vector<std::uint32_t> candidates;
  // the energy each merger moves out of the bodies' potential is summed over
  // its neighbours after the drift (in parallel), from the records of what
  // the merger saw
  const bool gravity = s_.gravity != GravityMethod::none;
  auto len = [&](std::size_t k) { return s_.softening_length >= 0 ? s_.softening_length : b_.r[k]; };
  detail::LineHistory history(gravity ? n : 0);
  std::vector<MergerRecord> merger_records;
  auto state = [&](std::uint32_t k, bool is_dead) {
    detail::LineHistory::State st{};
    for (int d = 0; d < 3; ++d) st.x0[d] = x0[3 * k + d], st.v[d] = b_.v[3 * k + d];
    st.m = b_.m[k], st.len = len(k), st.dead = is_dead;
    return st;
  };
  while (!queue.empty()) {
    const Event e = queue.top();
    queue.pop();
    if (dead[e.i] || dead[e.j] || version[e.i] != e.vi || version[e.j] != e.vj) continue;
    if (++events > max_events)
      throw RunError("nbody: more than " + std::to_string(max_events) +
                     " collisions in one step at t = " + std::to_string(time_) +
                     " s (an inelastic collapse?): use collisions.model = \"soft\", a "
                     "larger collisions.merge_speed_factor, or a shorter time step");
    const double tau = e.t;
    const auto seq = static_cast<std::uint32_t>(events);
    for (std::uint32_t k : {e.i, e.j}) {
      if (gravity && !history.recorded(k)) history.record(k, 0, state(k, false));  // its line from the start
      for (int d = 0; d < 3; ++d) b_.x[3 * k + d] = x0[3 * k + d] + b_.v[3 * k + d] * tau;
    }
    bool merge_now = merging;
    if (bouncing && bouncing->merge_speed_factor > 0) {
      const double vrel = (get(b_.v, e.j) - get(b_.v, e.i)).norm();
      const double vesc = std::sqrt(2 * s_.tree.G * (b_.m[e.i] + b_.m[e.j]) / (b_.r[e.i] + b_.r[e.j]));
      merge_now = vrel < bouncing->merge_speed_factor * vesc;
    }
    ++rep.collisions;
    if (merge_now) {
      // Energy leaving the bodies' budget: the kinetic energy the merger
      // removes, the pair's mutual potential (both become the merged body's
      // internal and self-gravitational energy) and the change of the
      // potential energy with the neighbours, whose partner mass moved to the
      // centre of mass (summed over the bodies within 10 contact distances;
      // beyond, it falls off as the cube of the distance). The potential
      // terms are recorded here and summed after the drift.
      MergerRecord q{};
      if (gravity) {
        q.seq = seq, q.i = e.i, q.j = e.j, q.lines = lines.size(), q.tau = tau;
        q.radius = 10 * (b_.r[e.i] + b_.r[e.j]);
        for (int d = 0; d < 3; ++d) q.xi[d] = b_.x[3 * e.i + d], q.xj[d] = b_.x[3 * e.j + d];
        q.mi = b_.m[e.i], q.mj = b_.m[e.j], q.li = len(e.i), q.lj = len(e.j);
      }
      if (block) mergers_.push_back({e.i, e.j, b_.m[e.i], b_.m[e.j]});
      // the merger itself with the half-step velocities (so that angular
      // momentum is kept exactly); its loss of relative kinetic energy,
      // mu |u|^2 / 2, taken with the orbit's relative velocity u + ds
      const double mu = b_.m[e.i] * b_.m[e.j] / (b_.m[e.i] + b_.m[e.j]);
      const Vec u = get(b_.v, e.j) - get(b_.v, e.i), ds = shift(e.j, tau) - shift(e.i, tau);
      dissipated_ += merge(b_, e.i, e.j) + 0.5 * mu * ((u + ds).squaredNorm() - u.squaredNorm());
      dead[e.j] = 1;
      if (gravity) {
        for (int d = 0; d < 3; ++d) q.X[d] = b_.x[3 * e.i + d];
        q.M = b_.m[e.i], q.L = len(e.i);
        merger_records.push_back(q);
      }
      ++rep.merges;
    } else {
      // resolved with the half-step velocities (the drift's: the pair must
      // separate on its lines); the impulse J on j changes the orbit's
      // kinetic energy by J . ds more than the half-step one
      const Vec vj = get(b_.v, e.j), ds = shift(e.j, tau) - shift(e.i, tau);
      dissipated_ += bounce(b_, e.i, e.j, bouncing->restitution_normal, bouncing->restitution_tangential);
      dissipated_ -= b_.m[e.j] * (get(b_.v, e.j) - vj).dot(ds);
      ++rep.bounces;
    }
    for (std::uint32_t k : {e.i, e.j}) {
      ++version[k];
      if (dead[k]) {
        if (gravity) history.record(k, seq, state(k, true));
        continue;
      }
      for (int d = 0; d < 3; ++d) x0[3 * k + d] = b_.x[3 * k + d] - b_.v[3 * k + d] * tau;
      changed_flag[k] = 1;
      lines.add(k, &b_.x[3 * k], b_.r[k] + get(b_.v, k).norm() * (dt - tau));
      if (gravity) history.record(k, seq, state(k, false));
    }
    // new predictions for the bodies whose lines changed: against the
    // tree's lines and the changed ones
    for (std::uint32_t k : {e.i, e.j}) {
      if (dead[k]) continue;
      candidates.clear();
      const double here[3] = {x0[3 * k] + b_.v[3 * k] * tau, x0[3 * k + 1] + b_.v[3 * k + 1] * tau,
                              x0[3 * k + 2] + b_.v[3 * k + 2] * tau};
      const double radius = b_.r[k] + get(b_.v, k).norm() * (dt - tau);
      tree.query(here, radius, candidates);
      lines.query(here, radius, candidates);
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      for (std::uint32_t c : candidates)
        if (c != k && !dead[c]) predict(k, c, tau);
    }
  }
  if (!merger_records.empty()) {
    // in the order of the events, whatever thread summed each
    std::vector<double> moved(merger_records.size());
#pragma omp parallel if (merger_records.size() > 8)
    {
      std::vector<std::uint32_t> near;
#pragma omp for schedule(dynamic, 4)
      for (std::int64_t q = 0; q < static_cast<std::int64_t>(moved.size()); ++q)
        moved[static_cast<std::size_t>(q)] =
            merger_potential_change(merger_records[static_cast<std::size_t>(q)], x0, history, lines, near);
    }
    for (const double w : moved) dissipated_ += w;
  }
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) b_.x[3 * i + d] = x0[3 * i + d] + b_.v[3 * i + d] * dt;
  if (block) {
    touched_ = std::move(changed_flag);
    if (!mergers_.empty()) dead_ = dead;
  }
  if (rep.merges > merges_before) b_.remove(dead);
}

// The potential energy a merger moved out of the bodies' budget: that of the
// pair with each other and with its neighbours (the bodies within 10 contact
// distances, as the merger saw them) less that of the merged body with the
// same neighbours.
double System::merger_potential_change(const MergerRecord& q, const std::vector<double>& x0,
                                       const detail::LineHistory& history, const detail::ChangedLines& lines,
                                       std::vector<std::uint32_t>& near) const {
  near.clear();
  tree_.query(q.xi, q.radius, near);
  lines.query(q.xi, q.radius, near, q.lines);
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  const Vec xi(q.xi[0], q.xi[1], q.xi[2]), xj(q.xj[0], q.xj[1], q.xj[2]), X(q.X[0], q.X[1], q.X[2]);
  auto pair_w = [&](double ma, const Vec& xa, double la, double mc, const Vec& xc, double lc) {
    return -s_.tree.G * ma * mc * octree::pair_kernel(s_.tree.softening, (xa - xc).squaredNorm(), std::max(la, lc)).p;
  };
  double before = pair_w(q.mi, xi, q.li, q.mj, xj, q.lj), after = 0;
  for (const std::uint32_t k : near) {
    if (k == q.i || k == q.j) continue;
    Vec xk;
    double mk, lk;
    if (history.recorded(k)) {
      const detail::LineHistory::State& st = history.seen_by(k, q.seq);
      if (st.dead) continue;
      xk = Vec(st.x0[0], st.x0[1], st.x0[2]) + Vec(st.v[0], st.v[1], st.v[2]) * q.tau;
      mk = st.m, lk = st.len;
    } else {
      xk = get(x0, k) + get(b_.v, k) * q.tau;
      mk = b_.m[k], lk = s_.softening_length >= 0 ? s_.softening_length : b_.r[k];
    }
    before += pair_w(q.mi, xi, q.li, mk, xk, lk);
    before += pair_w(q.mj, xj, q.lj, mk, xk, lk);
    after += pair_w(q.M, X, q.L, mk, xk, lk);
  }
  return before - after;
}

Totals System::totals() const {
  Totals t;
  for (std::size_t i = 0; i < b_.size(); ++i) {
    const Vec x = get(b_.x, i), v = get(b_.v, i), w = get(b_.w, i);
    const double I = inertia_factor * b_.m[i] * b_.r[i] * b_.r[i];
    t.mass += b_.m[i];
    t.kinetic += 0.5 * b_.m[i] * v.squaredNorm();
    t.spin += 0.5 * I * w.squaredNorm();
    if (i < pot_.size()) t.potential += 0.5 * b_.m[i] * pot_[i];
    const Vec p = b_.m[i] * v, L = x.cross(p) + I * w;
    for (int d = 0; d < 3; ++d) t.momentum[d] += p[d], t.angular_momentum[d] += L[d];
  }
  t.potential += contacts_->elastic;
  return t;
}

}  // namespace rubble::nbody
