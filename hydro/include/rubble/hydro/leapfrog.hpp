// SPDX-License-Identifier: GPL-3.0-or-later
// Kick-drift-kick leapfrog with a global, CFL-limited time step (the cheaper
// everyday integrator). One derivative evaluation per step:
//   x_{n+1} = x_n + (v_n + dv_xsph_n) dt + a_n dt^2/2
//   q_pred  = q_n + dq/dt_n dt               (q = v, rho, u, h)
//   q_{n+1} = q_n + (dq/dt_n + dq/dt(x_{n+1}, q_pred)) dt/2
// followed by the constraints of the solid models (Sph::project)
// which is the KDK scheme with the usual prediction of the velocity-dependent
// quantities (Springel 2005). The next step starts from the derivatives of
// the last evaluation, so a restart that restores them (set_derivatives)
// continues bit for bit.
//
// Individual time steps (SphSettings::time_bins = L > 0): each step is a
// block of length T, the shortest particle limit times the largest power of
// two (at most 2^(L-1)) within the longest, and each particle steps at
// T / 2^k with the coarsest k its own limit allows (Sph::particle_steps; the growth cap per particle). Every
// substep of the finest bin drifts and predicts every particle from the
// start of its own step with its own derivatives; the particles whose step
// ends there get new derivatives (the others enter their sums as
// predicted) and the correction over their step, and reopen. The limiter
// (Saitoh & Makino 2009) keeps every particle within time_bin_gap bins of
// its neighbours at the block's start, and wakes a running particle whose
// neighbour fell to a finer bin than that allows: its step ends early, at
// this substep, with derivatives and correction over the part it ran
// (Durier & Dalla Vecchia 2012). A particle whose new limit falls below the
// finest step splits the substeps (down to T / 2^L); below half of that, it
// ends the block there for everyone. Every particle ends at the
// block's end, so outputs, sources and restarts see a synchronised state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rubble/core/error.hpp"
#include "rubble/hydro/sph.hpp"

namespace rubble::hydro {

/// A step produced a non-finite or impossible state; the state was restored
/// to the last good one.
class NumericalError : public RunError {
 public:
  NumericalError(const std::string& what, std::size_t particle) : RunError(what), particle_(particle) {}
  std::size_t particle() const { return particle_; }

 private:
  std::size_t particle_;
};

struct StepReport {
  double dt = 0.0;
  TimestepLimit limit;  ///< the limit that set dt (or output/end time)
};

class Leapfrog {
 public:
  Leapfrog(Sph& sph, Particles& particles);
  /// Evaluates the derivatives of the current state; call before the first
  /// step and whenever the state was changed from outside.
  void start();
  /// One step of length min(limit, dt_max) (the report's dt: shorter, with
  /// criterion `retry`, where an impossible result, h <= 0 or a non-finite
  /// value, made it halve the step). When ten halvings do not help the state
  /// is restored and NumericalError names the particle and the quantity.
  StepReport step(double dt_max, Criterion why_max = Criterion::output_time);
  /// The time-step limit of the current state.
  const TimestepLimit& limit() const { return limit_; }
  /// Derivatives of the last evaluation; the X..Z blocks hold only the XSPH
  /// velocity correction (dx/dt minus the velocity).
  const std::vector<double>& derivatives() const { return d_old_; }
  /// Restores derivatives saved with a state (restart) instead of evaluating.
  void set_derivatives(std::vector<double> d, const TimestepLimit& limit, std::vector<double> own = {},
                       std::vector<double> last = {}) {
    d_old_ = std::move(d);
    limit_ = limit;
    own_ = std::move(own);
    last_ = std::move(last);
  }
  /// Individual steps: each particle's own limit at the last evaluation and
  /// its last step (saved with a restartable state; empty otherwise).
  const std::vector<double>& particle_limits() const { return own_; }
  const std::vector<double>& particle_last_steps() const { return last_; }
  /// Particle updates (derivative evaluations of one particle) so far.
  std::uint64_t updates() const { return updates_; }
  /// Individual steps: the levels of the last block (a particle's step is
  /// the block's T / 2^level) and how many running steps the limiter ended.
  const std::vector<int>& levels() const { return level_; }
  std::uint64_t woken() const { return woken_; }
  /// Individual steps: the largest ratio of a particle's step to its own
  /// limit at the step's end so far (one global step keeps it near 1; a
  /// particle that slept through a shock's arrival shows here).
  double overshoot() const { return overshoot_; }
  /// Reorders the particles (and the kept derivatives with them).
  void reorder(const std::vector<std::uint32_t>& order);
  /// Number of derivative evaluations so far.
  std::size_t evaluations() const { return evaluations_; }

 private:
  void evaluate(const double* y, std::vector<double>& d, TimestepLimit& limit, const char* active = nullptr);
  void cap_growth(TimestepLimit& next, double last) const;
  /// One step of length dt from the state in backup_; the fault if its result is impossible.
  NumericalFault attempt(double dt);
  /// Individual steps: one block of length T from the state in backup_.
  StepReport block_step(double dt_max, Criterion why_max);
  /// `end`: where the block ended (T, or earlier when a limit fell below the finest step).
  NumericalFault block_attempt(double T, TimestepLimit& next, double& end);
  Sph& sph_;
  Particles& p_;
  std::vector<double> d_old_, d_new_, backup_;
  TimestepLimit limit_;
  std::size_t evaluations_ = 0;
  std::uint64_t updates_ = 0, woken_ = 0;
  double overshoot_ = 0.0;
  // individual steps: own limits, last steps, levels, each particle's step start (time, state, derivatives)
  std::vector<double> own_, last_, t0_, y0_, d0_, d_wake_;
  std::vector<int> level_;
};

/// Message for a numerical fault: particle id, quantity, value.
std::string describe_fault(const NumericalFault& f, const Particles& p);

}  // namespace rubble::hydro
