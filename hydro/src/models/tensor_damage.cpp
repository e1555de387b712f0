// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/tensor_damage.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>

#include "step.hpp"

namespace rubble::hydro {

Eigen::Matrix3d models::to_matrix(const SymTensor& s) {
  Eigen::Matrix3d m;
  m << s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2];
  return m;
}

namespace {

using models::to_matrix;

SymTensor to_sym(const Eigen::Matrix3d& m) { return {m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(0, 2), m(1, 2)}; }

Eigen::Matrix3d cube(const Eigen::Matrix3d& T) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(T);
  Eigen::Vector3d d = es.eigenvalues().cwiseMax(0.0).cwiseMin(1.0);
  return es.eigenvectors() * d.cwiseProduct(d).cwiseProduct(d).asDiagonal() * es.eigenvectors().transpose();
}

// The principal directions e of the activating strain that are in tension
// and not yet broken (e.D.e < 1), with their strains. Returns how many.
struct TensileDirection {
  Eigen::Vector3d e;
  double strain;
};
int tensile_directions(const ActivatingStrain& a, const Eigen::Matrix3d& D, TensileDirection out[3]) {
  const double xx = a.plastic[0], yy = a.plastic[1], vol = -a.pressure / (3.0 * a.bulk_modulus);
  const SymTensor eps = {0.5 * xx + vol,     0.5 * yy + vol,     -0.5 * (xx + yy) + vol,
                         0.5 * a.plastic[2], 0.5 * a.plastic[3], 0.5 * a.plastic[4]};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(to_matrix(eps));
  int m = 0;
  for (int k = 0; k < 3; ++k) {
    const double strain = es.eigenvalues()(k);
    const Eigen::Vector3d e = es.eigenvectors().col(k);
    if (strain <= 0.0 || e.dot(D * e) >= 1.0) continue;
    out[m++] = {e, strain};
  }
  return m;
}

}  // namespace

TensorDamageState tensor_damage_state(const SymTensor& T) {
  const Eigen::Matrix3d Dm = cube(to_matrix(T));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(Dm, Eigen::EigenvaluesOnly);
  TensorDamageState out{to_sym(Dm), std::clamp(es.eigenvalues()(2), 0.0, 1.0), {}};
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.full.data()) = Dm;
  return out;
}

double largest_tensor_damage(const SymTensor& T) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(to_matrix(T), Eigen::EigenvaluesOnly);
  const double d = std::clamp(es.eigenvalues()(2), 0.0, 1.0);
  return d * d * d;
}

SymTensor tensor_damaged_stress(const SymTensor& S, double P, const TensorDamageState& damage) {
  SymTensor su = S;
  for (int k = 0; k < 3; ++k) su[static_cast<std::size_t>(k)] -= P;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(to_matrix(su));
  Eigen::Vector3d plus = es.eigenvalues().cwiseMax(0.0);
  Eigen::Matrix3d sp = es.eigenvectors() * plus.asDiagonal() * es.eigenvectors().transpose();
  const Eigen::Matrix3d Dm = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(damage.full.data());
  Eigen::Matrix3d sd = to_matrix(su) - 0.5 * (Dm * sp + sp * Dm);
  return {sd(0, 0), sd(1, 1), sd(2, 2), sd(0, 1), sd(0, 2), sd(1, 2)};
}

SymTensor tensor_damage_rate(const SymTensor& T, const SymTensor& D, const ActivatingStrain& strain, double rate,
                             const Particles& p, std::size_t i) {
  const Eigen::Matrix3d Tm = to_matrix(T);
  const double nf = p.flaw_count(i);
  TensileDirection dirs[3];
  const int m = tensile_directions(strain, to_matrix(D), dirs);
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  for (int k = 0; k < m; ++k) {
    const auto& [e, s] = dirs[k];
    const std::uint32_t active = opened_flaws(p, i, s);
    if (active > 0 && e.dot(Tm * e) < std::cbrt(active / nf)) r += rate * e * e.transpose();
  }
  return to_sym(r);
}

std::uint32_t tensor_opened_flaws(const SymTensor& D, const ActivatingStrain& strain, const Particles& p,
                                  std::size_t i) {
  TensileDirection dirs[3];
  const int m = tensile_directions(strain, to_matrix(D), dirs);
  std::uint32_t most = 0;
  for (int k = 0; k < m; ++k) most = std::max(most, opened_flaws(p, i, dirs[k].strain));
  return most;
}

bool tensor_damage_project(SymTensor& Ts, const SymTensor* T_old_s) {
  Eigen::Matrix3d T = to_matrix(Ts);
  bool fix = false;
  auto top = [](const Eigen::Matrix3d& M) {
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M, Eigen::EigenvaluesOnly).eigenvalues()(2);
  };
  if (T_old_s) {
    const Eigen::Matrix3d T_old = to_matrix(*T_old_s);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T - T_old);  // iterative: accurate near zero
    Eigen::Matrix3d inc = T - T_old;
    if (es.eigenvalues()(0) < 0.0) {
      inc = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
      fix = true;
    }
    if (top(T_old + inc) > 1.0) {
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 40; ++it) {
        double mid = 0.5 * (lo + hi);
        (top(T_old + mid * inc) > 1.0 ? hi : lo) = mid;
      }
      inc *= lo;
      fix = true;
    }
    if (fix) T = T_old + inc;
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T);
    if (es.eigenvalues()(0) < 0.0 || es.eigenvalues()(2) > 1.0) {
      T = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseMin(1.0).asDiagonal() * es.eigenvectors().transpose();
      fix = true;
    }
  }
  if (fix) Ts = to_sym(T);
  return fix;
}

namespace models {

SymTensor cube_root_damage(const Particles& p, const double* y, std::size_t i) {
  const std::size_t n = p.n, b = static_cast<std::size_t>(p.layout[Field::damage_tensor]);
  SymTensor t;
  for (std::size_t c = 0; c < 6; ++c) t[c] = y[(b + c) * n + i];
  return t;
}

void store(const SymTensor& T, const Particles& p, double* y, std::size_t i) {
  const std::size_t n = p.n, b = static_cast<std::size_t>(p.layout[Field::damage_tensor]);
  for (std::size_t c = 0; c < 6; ++c) y[(b + c) * n + i] = T[c];
}

ActivatingStrain activating_strain(const Particles& p, const double* y, std::size_t i, double pressure, double K) {
  const std::size_t n = p.n, b = static_cast<std::size_t>(p.layout[Field::plastic_strain]);
  return {{y[b * n + i], y[(b + 1) * n + i], y[(b + 2) * n + i], y[(b + 3) * n + i], y[(b + 4) * n + i]}, pressure, K};
}

// An isotropic initial damage: T = D0^(1/3) I.
void initialise(const TensorDamage& m, const ProjectPoint& at) {
  for (int k = 0; k < 3; ++k) at.value(Field::damage_tensor, k) = std::cbrt(m.flaws.initial_damage);
}

// The Grady-Kipp growth along each tensile principal direction e of the
// undamaged stress, dT/dt = sum (c_g/R_s) e e, while that direction has an
// active flaw and e.T.e < (n_active/n_flaws)^(1/3); and Spheral's
// pseudo-plastic strain (ADRC n.d. eq. 4), whose Jaumann rate is (1/G) dS/dt
// of Hooke's law before the yield limiter, twice the deviatoric strain rate,
// so it grows on where the yield caps S.
void rates(const TensorDamage&, const RatePoint& at) {
  const Particles& p = at.p;
  const SolidModel& s = at.solid;
  const SolidState& ls = at.state;
  const std::size_t i = at.i;
  if (p.has_flaws()) {
    const double rate = crack_rate(s.bulk_modulus, s.shear_modulus, ls.damage, at.rho, at.y[at.at(H)]);
    const SymTensor r = tensor_damage_rate(cube_root_damage(p, at.y, i), ls.damage_tensor,
                                           activating_strain(p, at.y, i, ls.eos.pressure, s.bulk_modulus), rate, p, i);
    for (int c = 0; c < 6; ++c) at.rate(Field::damage_tensor, c) = r[static_cast<std::size_t>(c)];
  }
  if (s.has_strength()) {
    const double* E = at.y + at.at(Field::plastic_strain);
    const std::size_t n = p.n;
    jaumann_rate(at.gradv, 2.0, E[0], E[n], E[2 * n], E[3 * n], E[4 * n], &at.rate(Field::plastic_strain), n);
  }
}

bool project(const TensorDamage&, const ProjectPoint& at) {  // never decreasing, at most I
  SymTensor T = cube_root_damage(at.p, at.y, at.i);
  const SymTensor T_old = at.y_old ? cube_root_damage(at.p, at.y_old, at.i) : SymTensor{};
  if (!tensor_damage_project(T, at.y_old ? &T_old : nullptr)) return false;
  store(T, at.p, at.y, at.i);
  return true;
}

bool activate(const TensorDamage&, const ProjectPoint& at, const SolidState& ls) {  // the most along any direction
  Particles& p = at.p;
  if (!p.has_flaws()) return false;
  const std::uint32_t opened = tensor_opened_flaws(
      ls.damage_tensor, activating_strain(p, at.y, at.i, ls.eos.pressure, at.solid.bulk_modulus), p, at.i);
  p.active_flaws[at.i] = std::max(p.active_flaws[at.i], static_cast<std::int32_t>(opened));
  return false;  // the state is unchanged
}

}  // namespace models

}  // namespace rubble::hydro
