// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/tensor_damage.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace rubble::hydro {

namespace {

Eigen::Matrix3d to_matrix(const SymTensor& s) {
  Eigen::Matrix3d m;
  m << s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2];
  return m;
}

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

}  // namespace rubble::hydro
