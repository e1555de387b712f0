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
#pragma once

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
  void set_derivatives(std::vector<double> d, const TimestepLimit& limit) {
    d_old_ = std::move(d);
    limit_ = limit;
  }
  /// Reorders the particles (and the kept derivatives with them).
  void reorder(const std::vector<std::uint32_t>& order);
  /// Number of derivative evaluations so far.
  std::size_t evaluations() const { return evaluations_; }

 private:
  void evaluate(const double* y, std::vector<double>& d, TimestepLimit& limit);
  void cap_growth(TimestepLimit& next, double last) const;
  /// One step of length dt from the state in backup_; the fault if its result is impossible.
  NumericalFault attempt(double dt);
  Sph& sph_;
  Particles& p_;
  std::vector<double> d_old_, d_new_, backup_;
  TimestepLimit limit_;
  std::size_t evaluations_ = 0;
};

/// Message for a numerical fault: particle id, quantity, value.
std::string describe_fault(const NumericalFault& f, const Particles& p);

}  // namespace rubble::hydro
