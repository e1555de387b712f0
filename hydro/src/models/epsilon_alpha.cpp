// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/epsilon_alpha.hpp"

#include <algorithm>
#include <cmath>

#include "rubble/hydro/solid.hpp"
#include "step.hpp"

namespace rubble::hydro {

std::vector<KeyDoc> EpsilonAlpha::keys() {
  std::vector<KeyDoc> v = distention_keys();
  for (auto& k : describe<EpsilonAlpha>(epsilon_alpha_params)) v.push_back(k);
  return v;
}

EpsilonAlpha EpsilonAlpha::read(const ModelInput& in) {
  const config::Table& t = in.table;
  const double alpha0 = read_distention(t);
  EpsilonAlpha m = read_params<EpsilonAlpha>(t, epsilon_alpha_params, nullptr);
  m.alpha0 = alpha0;
  if (m.eps_e > 0) t.fail("eps_e", "the elastic volumetric strain limit is <= 0 (compaction)");
  if (!(m.kappa > 0 && m.kappa <= 1)) t.fail("kappa", "expected 0 < kappa <= 1");
  if (!(m.alpha_x > 1 && m.alpha_x <= m.alpha0)) t.fail("alpha_x", "expected 1 < alpha_x <= alpha0");
  if (m.c_e < 0) t.fail("c_e", "must be positive (or left out: no elastic compaction)");
  return m;
}

void EpsilonAlpha::record(const SolidModel&, std::vector<SolidParameter>& out) const {
  out.push_back({"alpha0", alpha0});
  out.push_back({"eps_e", eps_e});
  out.push_back({"kappa", kappa});
  out.push_back({"alpha_x", alpha_x});
  if (c_e > 0.0) out.insert(out.end(), {{"c_e", c_e}, {"c_0", c_0}});
  out.push_back({"compaction_damage", compaction_damage ? 1.0 : 0.0});
}

namespace {
struct Points {
  double eps_x, eps_c;
};
Points points(const EpsilonAlpha& m) {
  const double eps_x = m.eps_e + std::log(m.alpha_x / m.alpha0) / m.kappa;
  return {eps_x, eps_x + 2.0 * (1.0 - m.alpha_x) / (m.kappa * m.alpha_x)};
}
}  // namespace

double epsilon_alpha_curve(const EpsilonAlpha& m, double e) {
  if (e >= m.eps_e) return m.alpha0;
  const Points k = points(m);
  if (e >= k.eps_x) return m.alpha0 * std::exp(m.kappa * (e - m.eps_e));
  if (e > k.eps_c) {
    double r = (k.eps_c - e) / (k.eps_c - k.eps_x);
    return 1.0 + (m.alpha_x - 1.0) * r * r;
  }
  return 1.0;
}

double epsilon_alpha_slope(const EpsilonAlpha& m, double e) {
  if (e >= m.eps_e) return 0.0;
  const Points k = points(m);
  if (e >= k.eps_x) return m.kappa * m.alpha0 * std::exp(m.kappa * (e - m.eps_e));
  if (e > k.eps_c) return 2.0 * (m.alpha_x - 1.0) * (e - k.eps_c) / ((k.eps_c - k.eps_x) * (k.eps_c - k.eps_x));
  return 0.0;
}

double epsilon_alpha_elastic_slope(const EpsilonAlpha& m, double alpha) {
  if (!(m.c_e > 0.0) || !(m.alpha0 > 1.0) || alpha <= 1.0) return 0.0;
  const double chi = 1.0 + (alpha - 1.0) / (m.alpha0 - 1.0) * (m.c_e / m.c_0 - 1.0);
  return alpha * (1.0 - chi * chi);
}

double epsilon_alpha_sound_speed_squared(const EpsilonAlpha& m, double alpha, double rho, double eps_v,
                                         const EosState& state) {
  if (!(alpha > 1.0)) return -1.0;
  const double P = state.pressure, ds = state.dp_drho, du = state.dp_du;
  // d alpha = -alpha_eps' drho/rho along the branch the state is on.
  double slope = 0.0;  // d alpha/d eps_v
  if (eps_v > m.eps_e) slope = epsilon_alpha_elastic_slope(m, alpha);
  else if (alpha >= epsilon_alpha_curve(m, eps_v) * (1.0 - 1e-12)) slope = epsilon_alpha_slope(m, eps_v);
  return ds + du * P / (alpha * rho * rho) - (rho * ds - P) / (alpha * rho) * slope;
}

namespace models {

// alpha0 at eps_v = 0: the initial density is the reference of eps_v.
void initialise(const EpsilonAlpha& m, const ProjectPoint& at) {
  at.value(Field::distention) = m.alpha0;
  at.value(Field::volumetric_strain) = 0.0;
}

// d eps_v/dt = -(drho/dt)/rho; alpha follows alpha(eps_v) under compaction only.
void rates(const EpsilonAlpha& m, const RatePoint& at) {
  const double de = -at.dydt[at.at(RHO)] / at.rho;
  at.rate(Field::volumetric_strain) = de;
  at.rate(Field::distention) =
      epsilon_alpha_rate(m, at.value(Field::volumetric_strain), at.y[at.at(Field::distention)], de);
}

// 1 <= alpha <= alpha0, and never above the crush curve alpha(eps_v).
bool project(const EpsilonAlpha& m, const ProjectPoint& at) {
  double& a = at.value(Field::distention);
  const double top = std::min(m.alpha0, epsilon_alpha_curve(m, at.value(Field::volumetric_strain)));
  const double c = std::clamp(a, 1.0, top);
  if (c == a) return false;
  a = c;
  return true;
}

}  // namespace models

}  // namespace rubble::hydro
