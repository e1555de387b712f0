// SPDX-License-Identifier: GPL-3.0-or-later
// The N-body system: gravity (the shared octree or direct sums), the leapfrog with global or block steps, collision
// detection and resolution in time order. Part of the N-body stage (rubble/nbody/nbody.hpp includes every part;
// docs/nbody.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rubble/core/octree.hpp"
#include "rubble/nbody/collisions.hpp"

namespace rubble::nbody {

namespace detail {
class ChangedLines;
class LineHistory;
}  // namespace detail

enum class GravityMethod { none, tree, direct };

struct Settings {
  GravityMethod gravity = GravityMethod::tree;
  octree::GravitySettings tree;    ///< θ, order, opening, softening kind, G
  double softening_length = -1.0;  ///< Plummer ε or spline support [m]; < 0: each body's radius
  double dt = 0.0;                 ///< fixed time step [s]; 0: automatic
  double eta =
      0.03;  ///< automatic step: dt = η min(1/sqrt(G ρ_max), sqrt(ℓ_i/|a_i|)), and the contact time / 20 (soft)
  /// automatic step: at most η_c × (smaller radius / closing speed) of approaching neighbours, and of a
  /// cohesive spring's breaking stretch / stretch rate
  double eta_collision = 0.1;
  double dt_max = 0.0;  ///< cap on the automatic step [s] (0: none)
  /// Block time steps: each body steps at the largest power-of-two fraction
  /// (down to 1/2^block_levels) of the step of the slowest body that its own
  /// criteria allow (0: one global step). Not with the soft-sphere model.
  int block_levels = 0;
  /// Block steps: the time-step limiter of Saitoh & Makino (2009), with the
  /// immediate wake-up of Durier & Dalla Vecchia (2012): a body's level stays
  /// within limiter_gap levels (2: a step at most 4 times longer) of every
  /// body that could reach it within the block step; one coarser is woken (its
  /// step closed and reopened finer) at once.
  bool block_limiter = true;
  static constexpr int limiter_gap = 2;
  Collisions collisions = Merge{};  ///< [collisions]: the model and its parameters
};

struct Totals {
  double mass = 0, kinetic = 0, spin = 0, potential = 0;
  double momentum[3] = {0, 0, 0};
  double angular_momentum[3] = {0, 0, 0};  ///< orbital about the origin plus spins
  double energy() const { return kinetic + spin + potential; }
};

struct StepReport {
  double dt = 0;
  std::size_t collisions = 0, merges = 0, bounces = 0, springs_broken = 0;
  std::size_t substeps = 1;  ///< block steps: drifts of the finest level in this step
  std::size_t woken = 0;     ///< block steps: steps the limiter closed early
};

class System {
 public:
  System(Bodies bodies, Settings settings, double time = 0.0);
  ~System();
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  /// One kick-drift-kick step of at most dt_limit (the automatic or fixed
  /// step otherwise).
  StepReport step(double dt_limit);
  /// The step the next call to step() takes without a limit.
  double next_dt() const;

  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  const Bodies& bodies() const { return b_; }
  const Settings& settings() const { return s_; }
  /// Energies (potential from the last force evaluation), momentum, angular momentum.
  Totals totals() const;
  /// Kinetic energy removed by collisions and contact damping so far [J];
  /// energy() + dissipated() is what the integrator conserves.
  double dissipated() const { return dissipated_; }
  void set_dissipated(double e) { dissipated_ = e; }
  std::size_t springs() const;
  /// Body-force evaluations so far (a body counted each time its force is
  /// computed): the cost block steps save.
  std::uint64_t force_evaluations() const { return force_evaluations_; }

 private:
  void forces(double contact_dt, const std::vector<char>* active = nullptr);
  double body_dt(std::size_t i) const;
  StepReport block_step(double dt_limit);
  /// Block steps' limiter: for each body the coarsest level its neighbours
  /// allow (the finest neighbour's level less Settings::limiter_gap), over the
  /// pairs that could touch within T (all of them without `from`; else those
  /// of the bodies `from` flags that are more than the gap finer than
  /// `coarsest`, the coarsest level any body may take here); all zero with
  /// the limiter off.
  std::vector<int> limiter_floor(double T, const std::vector<char>* from = nullptr, int coarsest = 0);
  void check_finite() const;  ///< NumericalError naming the first body with a non-finite position or velocity
  void kick(double dt);
  void drift(double dt, StepReport& rep);
  /// The soft-sphere model (src/collisions/soft_sphere.cpp): its model when
  /// the run uses it; the contact forces and cohesive springs; cohesive
  /// springs between the bodies touching now; the step its contacts allow.
  const SoftSphere* soft_sphere() const { return std::get_if<SoftSphere>(&s_.collisions); }
  void contact_forces(const SoftSphere& m, double dt);
  void make_springs(const CohesiveSprings& c);
  double contact_step_limit(const SoftSphere& m) const;
  // what a merger saw, for the energy it moves out of the bodies' potential
  // (summed after the drift, drift_state.hpp)
  struct MergerRecord {
    std::uint32_t seq, i, j, lines;       ///< its event, the pair, the changed lines filed before it
    double tau, radius;                   ///< its time in the drift, the neighbours' distance
    double xi[3], xj[3], mi, mj, li, lj;  ///< the pair before (li, lj: softening lengths)
    double X[3], M, L;                    ///< the merged body
  };
  double merger_potential_change(const MergerRecord& q, const std::vector<double>& x0,
                                 const detail::LineHistory& history, const detail::ChangedLines& lines,
                                 std::vector<std::uint32_t>& near) const;

  Bodies b_;
  Settings s_;
  double time_;
  std::int64_t steps_ = 0;
  double dissipated_ = 0;
  double t_collision_ = std::numeric_limits<double>::infinity();  ///< collisional time scale from the last drift
  std::uint64_t force_evaluations_ = 0;
  // Block steps: per body the collisional time scale of the last drift, its
  // level, and when its step opened (time, half step, acceleration); the last
  // drift's removed bodies, mergers (survivor, removed, their masses before)
  // and bodies whose velocity a collision changed.
  std::vector<double> t_coll_, t_open_, h_open_, a_open_;
  double drift_start_ = 0;  ///< block steps: the drift's start, local time within the block step
  std::vector<int> level_;
  struct Merger {
    std::uint32_t i, j;
    double mi, mj;
  };
  std::vector<Merger> mergers_;
  std::vector<char> dead_, touched_;
  std::vector<double> a_, pot_;  ///< accelerations, potentials
  std::vector<double> a_old_;    ///< the previous accelerations (relative opening criterion only)
  std::vector<double> alpha_;    ///< angular accelerations (soft contacts only)
  std::vector<double> soft_;     ///< softening lengths when one length is set (else the radii serve)
  octree::Octree tree_;          ///< gravity, then collision and contact queries at the same positions
  struct Contacts;
  std::unique_ptr<Contacts> contacts_;
};

}  // namespace rubble::nbody
