// SPDX-License-Identifier: GPL-3.0-or-later
// The Grady-Kipp scalar damage's rates and projection (Benz & Asphaug 1995;
// Rutz n.d. eqs 12-14): the cube root of the damage grows at c_g / R_s
// while the largest principal stress opens more flaws than the damage has
// used, and never decreases.
#include "rubble/hydro/models/grady_kipp.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "step.hpp"

namespace rubble::hydro::models {

double max_principal(const SymTensor& s) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(to_matrix(s), Eigen::EigenvaluesOnly);
  return es.eigenvalues()(2);  // increasing order
}

namespace {
// The flaws the particle's largest principal stress opens.
std::uint32_t opened_by_stress(const Particles& p, std::size_t i, const SolidModel& s, const SolidState& ls) {
  return opened_flaws(p, i, scalar_strain(max_principal(ls.sigma), ls.damage, s.youngs_modulus()));
}
}  // namespace

void initialise(const GradyKipp& m, const ProjectPoint& at) {
  at.value(Field::damage) = std::cbrt(m.flaws.initial_damage);
}

void rates(const GradyKipp&, const RatePoint& at) {
  const Particles& p = at.p;
  if (!p.has_flaws()) return;
  const SolidModel& s = at.solid;
  const SolidState& ls = at.state;
  const std::size_t i = at.i;
  const double d = at.value(Field::damage);
  const std::uint32_t nf = p.flaw_count(i);
  const std::uint32_t active = std::max(opened_by_stress(p, i, s, ls), static_cast<std::uint32_t>(p.active_flaws[i]));
  if (scalar_damage_grows(d, active, nf))
    at.rate(Field::damage) = crack_rate(s.bulk_modulus, s.shear_modulus, ls.damage, at.rho, at.y[at.at(H)]);
}

bool project(const GradyKipp&, const ProjectPoint& at) {
  double& d = at.value(Field::damage);
  const double old = at.y_old ? at.y_old[at.at(Field::damage)] : 0.0;
  if (!(d < old)) return false;
  d = old;
  return true;
}

bool activate(const GradyKipp&, const ProjectPoint& at, const SolidState& ls) {
  Particles& p = at.p;
  if (!p.has_flaws()) return false;
  const std::size_t i = at.i;
  const std::uint32_t nf = p.flaw_count(i);
  p.active_flaws[i] = std::max(p.active_flaws[i], static_cast<std::int32_t>(opened_by_stress(p, i, at.solid, ls)));
  double& d = at.value(Field::damage);
  const double cap = nf ? std::cbrt(static_cast<double>(p.active_flaws[i]) / nf) : 1.0;
  // Never below the damage before the step (an initial damage may exceed the cap).
  const double floor = at.y_old ? at.y_old[at.at(Field::damage)] : 0.0;
  const double c = std::clamp(d, 0.0, std::max(cap, floor));
  if (c == d) return false;
  d = c;
  return true;
}

}  // namespace rubble::hydro::models
