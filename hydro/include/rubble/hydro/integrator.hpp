// SPDX-License-Identifier: GPL-3.0-or-later
// The integrators a run can use, behind one interface: the KDK leapfrog
// (leapfrog.hpp) and SUNDIALS ARKODE's explicit Runge-Kutta (ERKStep) with
// embedded error control.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rubble/hydro/leapfrog.hpp"

namespace rubble::hydro {

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual const char* name() const = 0;
  /// Prepares from the current particle state at time t.
  virtual void start(double t) = 0;
  /// One step that ends at most dt_max later; why_max names that limit.
  virtual StepReport step(double dt_max, Criterion why_max) = 0;
  /// Reorders the particles (space-filling curve), keeping the integrator consistent.
  virtual void reorder(const std::vector<std::uint32_t>& order) = 0;
  virtual std::size_t evaluations() const = 0;
  /// The leapfrog, when this is one (its derivatives go into restart data).
  virtual const Leapfrog* leapfrog() const { return nullptr; }
};

/// The leapfrog behind the interface.
class LeapfrogIntegrator : public Integrator {
 public:
  LeapfrogIntegrator(Sph& sph, Particles& p) : lf_(sph, p) {}
  const char* name() const override { return "leapfrog"; }
  void start(double) override { lf_.start(); }
  StepReport step(double dt_max, Criterion why) override { return lf_.step(dt_max, why); }
  void reorder(const std::vector<std::uint32_t>& order) override { lf_.reorder(order); }
  std::size_t evaluations() const override { return lf_.evaluations(); }
  const Leapfrog* leapfrog() const override { return &lf_; }
  Leapfrog& impl() { return lf_; }

 private:
  Leapfrog lf_;
};

/// Settings of the ARKODE integrator.
struct ArkodeSettings {
  /// Butcher table: heun_euler_2_1, bogacki_shampine_3_2, cash_karp_5_4, dormand_prince_5_4.
  std::string method = "dormand_prince_5_4";
  double rtol = 1e-4;
  double atol_position = 1e-6;          ///< m
  double atol_velocity = 1e-3;          ///< m/s
  double atol_density = 1e-3;           ///< kg/m^3
  double atol_energy = 1.0;             ///< J/kg
  double atol_smoothing_length = 1e-6;  ///< m
  double atol_stress = 1e3;             ///< Pa (deviatoric stress)
  double atol_damage = 1e-4;            ///< cube root of the damage
  double atol_strain = 1e-6;            ///< pseudo-plastic strain (tensor damage)
  double atol_distention = 1e-4;        ///< alpha
  long max_steps_between_outputs = 1000000;
};

/// The method names ArkodeSettings accepts.
const std::vector<std::string>& arkode_methods();

/// ARKODE ERKStep on the particle state (wrapped as an N_Vector without a
/// copy), with per-field absolute tolerances and the step capped by the SPH
/// time-step limit (Courant, acceleration, h change) through ARKODE's
/// stability function.
std::unique_ptr<Integrator> make_arkode(Sph& sph, Particles& p, const ArkodeSettings& s);

}  // namespace rubble::hydro
