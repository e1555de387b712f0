// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/p_alpha.hpp"

#include <boost/math/tools/roots.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

#include "rubble/core/units.hpp"
#include "rubble/hydro/solid.hpp"
#include "step.hpp"

namespace rubble::hydro {

std::vector<KeyDoc> PAlpha::keys() {
  std::vector<KeyDoc> v = distention_keys();
  for (auto& k : describe<PAlpha>(p_alpha_params)) v.push_back(k);
  v.push_back(bulk_modulus_key());
  return v;
}

PAlpha PAlpha::read(const ModelInput& in) {
  const config::Table& t = in.table;
  const double alpha0 = read_distention(t);
  PAlpha m = read_params<PAlpha>(t, p_alpha_params, in.library.p_alpha ? &*in.library.p_alpha : nullptr);
  m.alpha0 = alpha0;
  if (m.alpha_e != 0.0 && (m.alpha_e < 1 || m.alpha_e > m.alpha0)) t.fail("alpha_e", "expected 1 <= alpha_e <= alpha0");
  if (!(m.p_s > m.p_e) || m.p_e < 0) t.fail("p_s", "expected 0 <= p_e < p_s");
  if (!(m.c_e > 0)) t.fail("c_e", "must be positive");
  in.solid.bulk_modulus = t.quantity_or("bulk_modulus", units::pressure, in.solid.bulk_modulus);
  return m;
}

void PAlpha::record(const SolidModel&, std::vector<SolidParameter>& out) const {
  out.push_back({"alpha0", alpha0});
  out.push_back({"alpha_e", alpha_elastic()});
  out.push_back({"p_e", p_e});
  out.push_back({"p_s", p_s});
  out.push_back({"c_e", c_e});
  out.push_back({"c_0", c_0});
  out.push_back({"compaction_damage", compaction_damage ? 1.0 : 0.0});
}

double crush_curve(const PAlpha& m, double p) {
  const double ae = m.alpha_elastic();
  if (p <= m.p_e) return ae;
  if (p >= m.p_s) return 1.0;
  double r = (m.p_s - p) / (m.p_s - m.p_e);
  return 1.0 + (ae - 1.0) * r * r;
}

double crush_slope(const PAlpha& m, double p) {
  if (p <= m.p_e || p >= m.p_s) return 0.0;
  return -2.0 * (m.alpha_elastic() - 1.0) * (m.p_s - p) / ((m.p_s - m.p_e) * (m.p_s - m.p_e));
}

double elastic_slope(const PAlpha& m, double K, double alpha) {
  const double ae = m.alpha_elastic();
  if (alpha <= 1.0 || ae <= 1.0) return 0.0;
  const double hk = 1.0 + (alpha - 1.0) * (m.c_e - m.c_0) / (m.c_0 * (ae - 1.0));
  return alpha * alpha / K * (1.0 - 1.0 / (hk * hk));
}

double elastic_pressure_rise(const PAlpha& m, double K, double from, double to) {
  if (!(to < from)) return 0.0;
  const double ae = m.alpha_elastic(), inf = std::numeric_limits<double>::infinity();
  if (ae <= 1.0 || !(m.c_e < m.c_0) || to <= 1.0) return inf;
  // h = 1 + k u with u = alpha - 1 (k < 0); dp/du = -(K/k) R(u),
  // R = (1 + k u)^2 / ((1 + u)^2 u (2 + k u)) = A/u + B/(1 + u) + C/(1 + u)^2 + D/(2 + k u)
  const double k = (m.c_e - m.c_0) / (m.c_0 * (ae - 1.0));
  const double A = 0.5, D = -k * k * k / (2.0 * (k - 2.0) * (k - 2.0)), C = -(1.0 - k) * (1.0 - k) / (2.0 - k);
  const double B = -A - D / k;
  auto Phi = [&](double u) {
    return A * std::log(u) + B * std::log1p(u) - C / (1.0 + u) + D / k * std::log(2.0 + k * u);
  };
  const double u0 = from - 1.0, u1 = to - 1.0;
  if (!(2.0 + k * u0 > 0.0)) return std::nan("");  // h < -1 (alpha0 far above alpha_e): no branch
  return -(K / k) * (Phi(u0) - Phi(u1));
}

bool on_crush_curve(const PAlpha& m, double alpha, double P) {
  return P > m.p_e && alpha >= crush_curve(m, P) * (1.0 - 1e-12);
}

double distention_rate(const PAlpha& m, double K, const EquationOfState& eos, double alpha, double rho, double u,
                       double drho_dt, double du_dt) {
  if (alpha <= 1.0) return 0.0;
  EosState es = evaluate(eos, alpha * rho, u);
  const double P = es.pressure / alpha;
  if (P >= m.p_s) return 0.0;
  // d alpha/dt = slope (du/dt dPs/du + alpha drho/dt dPs/drho_s) / (alpha + slope (p - rho dPs/drho_s))
  auto rate = [&](double slope) {
    const double denom = alpha + slope * (P - rho * es.dp_drho);
    return denom > 0.0 ? slope * (du_dt * es.dp_du + alpha * drho_dt * es.dp_drho) / denom : 0.0;
  };
  const double elastic = rate(elastic_slope(m, K, alpha));
  if (on_crush_curve(m, alpha, P)) {
    const double plastic = rate(std::min(crush_slope(m, P), elastic_slope(m, K, alpha)));
    if (plastic < 0.0) return plastic;  // loading along the curve
  }
  return elastic;
}

double p_alpha_sound_speed_squared(const PAlpha& m, double K, double alpha, double rho, const EosState& state) {
  const double P = state.pressure, ds = state.dp_drho, du = state.dp_du;
  // dp (alpha + a'(p - rho dps)) = alpha dps drho + dpu du (d alpha = a' dp), du = p/rho^2 drho adiabatically.
  if (!(alpha > 1.0 && P < m.p_s)) return -1.0;
  const double slope = on_crush_curve(m, alpha, P) ? std::min(crush_slope(m, P), elastic_slope(m, K, alpha))
                                                   : elastic_slope(m, K, alpha);
  const double denom = alpha + slope * (P - rho * ds);
  return denom > 0.0 ? (alpha * ds + du * P / (rho * rho)) / denom : -1.0;
}

namespace {

// The pressure of a porous particle depends on its distention (the EOS sees
// the matrix density alpha rho), and it rises with alpha at fixed rho and u
// (rho_s dp_s/drho_s > p_s for a solid). Each constraint on alpha is a
// residual that increases with alpha, with one root in [lo, hi]
// (residual(lo) <= 0 <= residual(hi)), found by Newton's method kept inside
// the bracket (Boost.Math; a step or two for the small corrections of smooth
// loading). NaN where p(alpha) jumps across the constraint instead
// (Tillotson's cold cut-off at rho_limit rho0 below a hot matrix: no
// distention satisfies it).
template <class Residual>
double consistent_distention(Residual&& residual, double guess, double lo, double hi) {
  boost::uintmax_t iterations = 50;
  const double x = boost::math::tools::newton_raphson_iterate(residual, guess, lo, hi, 40, iterations);
  return std::fabs(residual(x).first) < 1e-6 ? x : std::nan("");
}

// p(alpha) at fixed rho and u, and dp/d alpha = (rho dp_s/drho_s - p)/alpha.
std::pair<double, double> porous_pressure(const EquationOfState& eos, double rho, double u, double alpha) {
  const EosState e = evaluate_porous(eos, rho, u, alpha);
  return {e.pressure, (rho * e.dp_drho - e.pressure) / alpha};
}

// The return map for a loaded step: from the state before the step
// (alpha_old at p_old), loading to p follows the reversible branch
// d alpha/dp = elastic_slope(alpha) until it meets the crush curve, then the
// curve: alpha(p) = min(alpha_elastic(p), alpha_c(p), alpha_old). The explicit
// rate undershoots this where p jumps within a step (a compaction front); the
// step's alpha is raised to it (never lowered), with p = p(alpha) consistent.
// The fixed point of that minimum is the smallest of the branches' own fixed
// points: this returns the elastic one (capped at alpha_old), and the crush
// curve's is the cap that below_crush_curve applies next. The elastic
// branch's root: p(x) - p_old equals the branch's closed-form pressure rise
// from alpha_old to x. `at_a` is porous_pressure at a.
double palpha_return(const PAlpha& m, double K, const EquationOfState& eos, double a_old, double p_old, double rho,
                     double u, double a, std::pair<double, double> at_a) {
  if (!(at_a.first > p_old) || at_a.first <= m.p_e || !(a < a_old)) return a;  // not loaded
  auto branch = [&](double x, std::pair<double, double> pd) {
    const double slope = elastic_slope(m, K, x);  // d alpha/dp < 0 along the branch
    return std::make_pair(pd.first - p_old - elastic_pressure_rise(m, K, a_old, x),
                          pd.second - (slope < 0.0 ? 1.0 / slope : 0.0));
  };
  auto residual = [&](double x) { return branch(x, porous_pressure(eos, rho, u, x)); };
  const auto [g, dg] = branch(a, at_a);
  if (!(g < 0.0)) return a;                                    // on or above the elastic path
  if (-g / dg < 1e-9 * a) return std::min(a - g / dg, a_old);  // one Newton step is exact to round-off
  const double x = consistent_distention(residual, a, a, a_old);
  return std::isnan(x) ? a : x;
}

// alpha kept at or below the crush curve at its own pressure; where p(alpha)
// jumps across the curve, the curve's value at the present pressure (the
// explicit rule of Jutzi et al. 2008: all pores crushed above p_s).
double below_crush_curve(const PAlpha& m, const EquationOfState& eos, double rho, double u, double a,
                         std::pair<double, double> at_a) {
  auto curve = [&](double x, std::pair<double, double> pd) {
    return std::make_pair(x - crush_curve(m, pd.first), 1.0 - crush_slope(m, pd.first) * pd.second);
  };
  auto residual = [&](double x) { return curve(x, porous_pressure(eos, rho, u, x)); };
  const auto [r, dr] = curve(a, at_a);
  if (!(r > 0.0)) return a;
  if (r / dr < 1e-9 * a) return a - r / dr;  // one Newton step is exact to round-off
  const double x = consistent_distention(residual, a, 1.0, a);
  return std::isnan(x) ? a - r : x;
}

}  // namespace

double p_alpha_project(const PAlpha& m, double K, const EquationOfState& eos, double rho, double u, double a,
                       const PorousPoint* start) {
  double top = m.alpha0;
  if (rho > 0.0 && std::isfinite(rho) && std::isfinite(a)) {
    auto at_a = porous_pressure(eos, rho, u, a);
    if (start && start->rho > 0.0 && at_a.first > m.p_e && a < start->alpha) {  // possibly loaded
      const double p_old = evaluate_porous(eos, start->rho, start->u, start->alpha).pressure;
      const double r = palpha_return(m, K, eos, start->alpha, p_old, rho, u, a, at_a);
      if (r != a) a = r, at_a = porous_pressure(eos, rho, u, a);
    }
    if (a > top) at_a = porous_pressure(eos, rho, u, top);
    top = below_crush_curve(m, eos, rho, u, std::min(a, top), at_a);
  }
  return std::clamp(a, 1.0, top);
}

namespace models {

void initialise(const PAlpha& m, const ProjectPoint& at) { at.value(Field::distention) = m.alpha0; }

void rates(const PAlpha& m, const RatePoint& at) {
  at.rate(Field::distention) = distention_rate(m, at.solid.bulk_modulus, at.eos, at.value(Field::distention), at.rho,
                                               at.y[at.at(U)], at.dydt[at.at(RHO)], at.dydt[at.at(U)]);
}

bool project(const PAlpha& m, const ProjectPoint& at) {
  double& a = at.value(Field::distention);
  const PorousPoint start =
      at.y_old ? PorousPoint{at.y_old[at.at(RHO)], at.y_old[at.at(U)], at.y_old[at.at(Field::distention)]}
               : PorousPoint{};
  const double c =
      p_alpha_project(m, at.solid.bulk_modulus, at.eos, at.rho, at.y[at.at(U)], a, at.y_old ? &start : nullptr);
  if (c == a) return false;
  a = c;
  return true;
}

}  // namespace models

}  // namespace rubble::hydro
