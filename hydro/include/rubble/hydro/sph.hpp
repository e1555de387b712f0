// SPDX-License-Identifier: GPL-3.0-or-later
// The SPH derivative evaluation: continuity (or density summation), momentum
// with the stress tensor sigma = -p I (deviatoric stress joins with issue 4),
// energy with the PdV and viscous terms, Monaghan artificial viscosity with an
// optional Balsara switch, XSPH, and dh/dt = (h/3) div v.
//
// Equations (Monaghan 1992, 2005; Springel & Hernquist 2002 without the grad-h
// terms; seed 001 section 2.2). Each particle's pressure term uses its own
// kernel, the viscosity the mean of the two gradients; pair forces are
// antisymmetric, so linear and angular momentum are conserved to round-off and
// energy to the accuracy of the time integration:
//   drho_i/dt = sum_j m_j v_ij . gradW_ij(h_i)
//   dv_i/dt   = -sum_j m_j (p_i/rho_i^2 gradW_ij(h_i) + p_j/rho_j^2 gradW_ij(h_j) + Pi_ij gradW_ij)
//   du_i/dt   = sum_j m_j (p_i/rho_i^2 gradW_ij(h_i) + Pi_ij/2 gradW_ij) . v_ij
//   Pi_ij     = (-alpha c_ij mu_ij + beta mu_ij^2)/rho_ij  if v_ij . x_ij < 0,
//   mu_ij     = h_ij v_ij . x_ij/(r_ij^2 + 0.01 h_ij^2)
//   XSPH:     dx_i/dt = v_i + eps sum_j m_j/rho_ij (v_j - v_i) W_ij
//   artificial conductivity (Price 2008, eq. 28):
//             du_i/dt += sum_j m_j alpha_u v_sig (u_i - u_j)/rho_ij dW_ij/dr,
//             v_sig = sqrt(|p_i - p_j|/rho_ij)
// The effect set (viscosity, Balsara, XSPH, density summation) is derived
// from the settings; the pair loop is a template instantiated for each
// combination, and the arrays an effect needs exist only when it is on.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "rubble/hydro/eos.hpp"
#include "rubble/hydro/kernels.hpp"
#include "rubble/hydro/neighbours.hpp"
#include "rubble/hydro/particles.hpp"

namespace rubble::hydro {

struct SphSettings {
  KernelKind kernel = KernelKind::wendland_c2;
  double alpha = 1.0;  ///< artificial viscosity, linear term (0 with beta = 0: off)
  double beta = 2.0;   ///< artificial viscosity, quadratic term
  bool balsara = false;
  double xsph = 0.0;   ///< XSPH epsilon (0: off)
  double conductivity = 0.0;  ///< artificial conductivity alpha_u (Price 2008; 0: off)
  bool density_summation = false;
  double h_min = 0.0;
  double h_max = std::numeric_limits<double>::infinity();
  double courant = 0.3;             ///< dt <= C h / (c + 0.6 (alpha c + beta mu_max))
  double acceleration_factor = 0.25;  ///< dt <= f sqrt(h / |a|)
  double smoothing_factor = 0.2;    ///< dt <= f h / |dh/dt|
  PeriodicBox box;
};

/// The effects a run computes, derived from its settings.
struct Effects {
  bool viscosity = false;
  bool balsara = false;
  bool xsph = false;
  bool conductivity = false;
  bool density_summation = false;
  std::string describe() const;  ///< "artificial viscosity, XSPH, ..." for the run log
};
Effects effects_of(const SphSettings& s);

enum class Criterion { courant, acceleration, smoothing_length, output_time, end_time, error_control, none };
const char* criterion_name(Criterion c);

struct TimestepLimit {
  double dt = std::numeric_limits<double>::infinity();
  Criterion criterion = Criterion::none;
  std::size_t particle = 0;  ///< index of the limiting particle
};

/// A non-finite value or an impossible state found while evaluating.
struct NumericalFault {
  bool found = false;
  std::size_t particle = 0;
  std::string quantity;
  double value = 0.0;
};

class Sph {
 public:
  Sph(const SphSettings& settings, std::vector<EquationOfState> materials);

  /// Evaluates dy/dt for the state y (NVAR * n layout, particle data from p)
  /// into dydt, and returns the time-step limit of this state. Pressure, sound
  /// speed and the density used are kept for output. A non-finite derivative
  /// or a non-positive density is reported in fault() (dydt is then unusable).
  TimestepLimit derivatives(const Particles& p, const double* y, double* dydt);

  /// Kernel-summed densities rho_i = sum_j m_j W(x_ij, h_i) of the state y
  /// (self term included), whatever the density method of the run.
  std::vector<double> summed_density(const Particles& p, const double* y);

  const NumericalFault& fault() const { return fault_; }
  const SphSettings& settings() const { return settings_; }
  const Effects& effects() const { return effects_; }
  const std::vector<EquationOfState>& materials() const { return materials_; }

  const std::vector<double>& pressure() const { return pressure_; }
  const std::vector<double>& sound_speed() const { return sound_speed_; }
  /// Density used in the last evaluation (summed, or the evolved one).
  const double* density() const { return density_; }
  /// Number of neighbours of each particle in the last evaluation.
  const std::vector<std::uint32_t>& neighbour_count() const { return neighbours_; }
  /// Total pair interactions in the last evaluation (for benchmarks).
  std::size_t pair_count() const { return pairs_; }

 private:
  void resize(std::size_t n);
  template <class K>
  void density_loop(const Particles& p, const double* y, double* rho);
  template <class K>
  TimestepLimit dispatch(const Particles& p, const double* y, double* dydt);
  template <class K>
  void balsara_loop(const Particles& p, const double* y);
  template <class K, bool Visc, bool Balsara, bool Xsph, bool Cond>
  TimestepLimit force_loop(const Particles& p, const double* y, double* dydt);

  SphSettings settings_;
  Effects effects_;
  std::vector<EquationOfState> materials_;
  CellList cells_;
  std::vector<double> support_, hinv_, pressure_, sound_speed_, summed_density_, balsara_;
  std::vector<std::uint32_t> neighbours_;
  const double* density_ = nullptr;
  NumericalFault fault_;
  std::size_t pairs_ = 0;
};

}  // namespace rubble::hydro
