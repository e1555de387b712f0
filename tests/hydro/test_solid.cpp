// SPDX-License-Identifier: GPL-3.0-or-later
// The solid models at a material point: Collins et al. (2004) yield curve,
// the P-alpha crush curve and the distention ODE (Jutzi et al. 2008; Rutz n.d.
// eqs 24-27, the chain-rule form of Michel 2011), and the Weibull flaw statistics
// of Benz & Asphaug (1995).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <variant>
#include <vector>

#include "rubble/hydro/materials.hpp"
#include "rubble/hydro/solid.hpp"

using namespace rubble::hydro;

namespace {
Collins collins_basalt(double cohesion) {
  Collins s = *find_material("basalt")->solid.collins;
  s.cohesion = cohesion;
  return s;
}
}  // namespace

// Reference: Collins, Melosh & Ivanov (2004) eqs as in Rutz n.d. eqs 17-19.
TEST(SolidModels, CollinsYieldCurve) {
  const Collins s = collins_basalt(1e6);
  EXPECT_DOUBLE_EQ(yield_stress(s, 0.0, 0.0), 1e6);                          // Y_I(0) = Y0
  EXPECT_NEAR(yield_stress(s, 1e15, 0.0), s.yield_max, 1e-3 * s.yield_max);  // -> Y_M
  const double p = 1e8, mi = std::tan(0.982793), md = std::tan(0.540419);
  const double yi = 1e6 + mi * p / (1.0 + mi * p / (3.5e9 - 1e6));
  EXPECT_NEAR(yield_stress(s, p, 0.0), yi, 1e-9 * yi);
  EXPECT_NEAR(yield_stress(s, p, 1.0), std::min(md * p, yi), 1e-9 * yi);
  EXPECT_NEAR(yield_stress(s, p, 0.25), 0.75 * yi + 0.25 * md * p, 1e-9 * yi);
  // In tension the strength falls to zero and never below; damaged material has none.
  EXPECT_DOUBLE_EQ(yield_stress(s, -1e8, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(yield_stress(s, -1e5, 1.0), 0.0);
  EXPECT_GT(yield_stress(s, -1e5, 0.0), 0.0);
  // Monotone in pressure for intact and damaged rock.
  for (double D : {0.0, 0.5, 1.0})
    for (double q = -1e6; q < 1e10; q += std::max(1e5, 0.5 * std::fabs(q)))
      EXPECT_LE(yield_stress(s, q, D), yield_stress(s, q + std::max(1e5, 0.5 * std::fabs(q)), D));
}

TEST(SolidModels, CrushCurveEndsAndSlope) {
  const double K = find_material("basalt")->solid.bulk_modulus;
  PAlpha s = *find_material("basalt")->solid.p_alpha;
  s.alpha0 = 2.0;
  s.c_0 = 3000.0;
  EXPECT_DOUBLE_EQ(crush_curve(s, 0.5 * s.p_e), 2.0);
  EXPECT_DOUBLE_EQ(crush_curve(s, s.p_e), 2.0);
  EXPECT_DOUBLE_EQ(crush_curve(s, s.p_s), 1.0);
  EXPECT_DOUBLE_EQ(crush_curve(s, 2 * s.p_s), 1.0);
  for (double f : {0.1, 0.4, 0.9}) {
    double p = s.p_e + f * (s.p_s - s.p_e), dp = 1e-6 * (s.p_s - s.p_e);
    double fd = (crush_curve(s, p + dp) - crush_curve(s, p - dp)) / (2 * dp);
    EXPECT_NEAR(crush_slope(s, p), fd, 1e-6 * std::fabs(fd));
  }
  // Elastic branch: h(alpha_e) = c_e / c_0, so the slope there is alpha_e^2/K (1 - (c_0/c_e)^2); 0 at alpha = 1.
  EXPECT_NEAR(elastic_slope(s, K, 2.0), 4.0 / K * (1.0 - 900.0), 1e-9 * 4.0 * 899 / K);
  EXPECT_DOUBLE_EQ(elastic_slope(s, K, 1.0), 0.0);
}

// The closed-form pressure rise along the elastic branch (partial fractions)
// against the integral of dp/d alpha = 1/elastic_slope by composite Simpson
// (20000 panels in alpha), for several spans; no rise without compaction,
// none reachable at alpha = 1 or without an elastic branch (c_e = c_0).
TEST(SolidModels, ElasticBranchPressureRiseIsTheIntegralOfItsSlope) {
  const double K = find_material("basalt")->solid.bulk_modulus;
  PAlpha s = *find_material("basalt")->solid.p_alpha;
  s.alpha0 = 2.0;
  s.c_0 = 3000.0;
  for (auto [from, to] : {std::pair{2.0, 1.9}, std::pair{1.8, 1.3}, std::pair{1.5, 1.01}, std::pair{1.2, 1.1999}}) {
    const int n = 20000;
    const double h = (to - from) / n;
    double sum = 0;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sum += w / elastic_slope(s, K, from + k * h);
    }
    const double simpson = sum * h / 3;
    EXPECT_NEAR(elastic_pressure_rise(s, K, from, to), simpson, 1e-8 * simpson) << from << " -> " << to;
    EXPECT_GT(simpson, 0);
  }
  EXPECT_EQ(elastic_pressure_rise(s, K, 1.5, 1.5), 0.0);
  EXPECT_TRUE(std::isinf(elastic_pressure_rise(s, K, 1.5, 1.0)));
  s.c_e = s.c_0;
  EXPECT_TRUE(std::isinf(elastic_pressure_rise(s, K, 1.5, 1.4)));
}

// A material point compressed at a constant rate with adiabatic heating
// (du = p/rho^2 drho): the distention ODE must keep the state on the crush
// curve once it reaches it (the chain-rule form is exact for p = p(alpha)),
// never rise above it, decrease monotonically, stay within [1, alpha0], and
// end fully compacted above p_s.
TEST(SolidModels, DistentionFollowsTheCrushCurveUnderCompression) {
  const MaterialEntry* basalt = find_material("basalt");
  const double K = basalt->solid.bulk_modulus;
  PAlpha s = *basalt->solid.p_alpha;
  s.alpha0 = 2.0;
  const double rho0 = 2860.0;
  EosState e0 = evaluate(basalt->eos, rho0, 0.0);
  s.c_0 = std::sqrt(e0.dp_drho);
  for (double c_e : {100.0, 1500.0}) {
    s.c_e = c_e;
    double rho = rho0 / s.alpha0, u = 0.0, alpha = s.alpha0;
    const double rate = 1.0;  // drho/dt = rate * rho
    auto pressure = [&](double r, double e, double a) { return evaluate(basalt->eos, a * r, e).pressure / a; };
    bool reached = false;
    double max_off = 0.0, prev = alpha;
    const double dt = 2e-5;
    for (int k = 0; k < 400000 && pressure(rho, u, alpha) < 1.2 * s.p_s; ++k) {
      // RK4 on (rho, u, alpha).
      auto f = [&](double r, double e, double a, double out[3]) {
        double p = pressure(r, e, a), dr = rate * r, de = p / (r * r) * dr;
        out[0] = dr, out[1] = de, out[2] = distention_rate(s, K, basalt->eos, a, r, e, dr, de);
      };
      double k1[3], k2[3], k3[3], k4[3];
      f(rho, u, alpha, k1);
      f(rho + 0.5 * dt * k1[0], u + 0.5 * dt * k1[1], alpha + 0.5 * dt * k1[2], k2);
      f(rho + 0.5 * dt * k2[0], u + 0.5 * dt * k2[1], alpha + 0.5 * dt * k2[2], k3);
      f(rho + dt * k3[0], u + dt * k3[1], alpha + dt * k3[2], k4);
      rho += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      u += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
      alpha += dt / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
      alpha = std::max(alpha, 1.0);
      double p = pressure(rho, u, alpha);
      ASSERT_LE(alpha, prev + 1e-12) << "c_e " << c_e;  // compaction only
      ASSERT_LE(alpha, s.alpha0);
      ASSERT_GE(alpha, 1.0);
      prev = alpha;
      double curve = crush_curve(s, p);
      ASSERT_LE(alpha, curve + 2e-4) << "above the crush curve at p = " << p << ", c_e " << c_e;
      if (p > s.p_e && alpha >= curve - 1e-6) reached = true;
      if (reached && p < s.p_s) max_off = std::max(max_off, std::fabs(alpha - curve));
    }
    EXPECT_TRUE(reached) << "c_e " << c_e;
    EXPECT_LT(max_off, 2e-4) << "c_e " << c_e;
    EXPECT_NEAR(alpha, 1.0, 1e-3) << "c_e " << c_e;
  }
}

// Benz & Asphaug (1995): flaw j of a body of volume V activates at
// (j / (k V))^(1/m); every particle has at least one flaw, n ln n in all; the
// same seed gives the same flaws, another seed other ones.
TEST(SolidModels, WeibullFlaws) {
  const Weibull s = *find_material("basalt")->solid.weibull;
  const std::size_t n = 2000;
  const double V = 8.0;
  auto flaws = [&](std::uint64_t seed) {
    Particles p;
    p.resize(n + 1);  // the last particle belongs to no fracturing body
    FlawBody b{&s, std::vector<std::size_t>(n), V, 0};
    for (std::size_t i = 0; i < n; ++i) b.members[i] = i;
    seed_flaws({b}, seed, p);
    return p;
  };
  Particles a = flaws(42), b = flaws(42), c = flaws(43);
  EXPECT_EQ(a.flaw_strain, b.flaw_strain);
  EXPECT_EQ(a.flaw_start, b.flaw_start);
  EXPECT_NE(a.flaw_strain, c.flaw_strain);
  EXPECT_EQ(a.flaw_count(n), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_GE(a.flaw_count(i), 1u);
    EXPECT_TRUE(std::is_sorted(a.flaw_strain.begin() + a.flaw_start[i], a.flaw_strain.begin() + a.flaw_start[i + 1]));
    EXPECT_EQ(a.active_flaws[i], 0);
  }
  std::vector<double> all = a.flaw_strain;
  EXPECT_GE(all.size(), static_cast<std::size_t>(std::ceil(n * std::log(double(n)))));
  std::sort(all.begin(), all.end());
  // The j-th weakest flaw of the body is (j / (k V))^(1/m).
  for (std::size_t j : {1u, 10u, 1000u})
    EXPECT_NEAR(all[j - 1], std::pow(j / (s.weibull_k * V), 1.0 / 16.0), 1e-12 * all[j - 1]);
  // The expected count below a strain eps is k V eps^m (Weibull): check it at the median flaw.
  double eps = all[all.size() / 2];
  EXPECT_NEAR(s.weibull_k * V * std::pow(eps, 16.0), static_cast<double>(all.size() / 2 + 1), 1.0);
}

// epsilon-alpha (Wuennemann, Collins & Melosh 2006): alpha0 down to eps_e,
// exponential to alpha_x, then the quadratic whose slope matches there and
// reaches 1 with zero slope at eps_c; the slope is the derivative of the curve.
TEST(SolidModels, EpsilonAlphaCurveIsContinuousWithItsSlope) {
  EpsilonAlpha s;
  s.alpha0 = 2.0;
  s.eps_e = -1e-3;
  s.kappa = 0.9;
  s.alpha_x = 1.4;
  const double eps_x = s.eps_e + std::log(1.4 / 2.0) / 0.9, eps_c = eps_x + 2 * (1 - 1.4) / (0.9 * 1.4);
  EXPECT_DOUBLE_EQ(epsilon_alpha_curve(s, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(epsilon_alpha_curve(s, s.eps_e), 2.0);
  EXPECT_NEAR(epsilon_alpha_curve(s, eps_x), 1.4, 1e-12);
  EXPECT_NEAR(epsilon_alpha_curve(s, eps_c), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(epsilon_alpha_curve(s, 2 * eps_c), 1.0);
  const double d = 1e-7;
  for (double e : {s.eps_e - 0.01, eps_x + 1e-5, eps_x - 1e-5, 0.5 * (eps_x + eps_c), eps_c + 1e-3}) {
    double fd = (epsilon_alpha_curve(s, e + d) - epsilon_alpha_curve(s, e - d)) / (2 * d);
    EXPECT_NEAR(epsilon_alpha_slope(s, e), fd, 1e-5 * std::fabs(fd) + 1e-9) << "eps_v " << e;
  }
  // Slopes match across eps_x (C1), and the curve decreases monotonically.
  EXPECT_NEAR(epsilon_alpha_slope(s, eps_x + 1e-12), epsilon_alpha_slope(s, eps_x - 1e-12), 1e-6);
  for (double e = 0.0; e > 2 * eps_c; e -= 1e-3) EXPECT_GE(epsilon_alpha_curve(s, e), epsilon_alpha_curve(s, e - 1e-3));
}

// The filling-factor model (Geretshauser et al. 2013 eqs 3-7; Guettler et al. 2009): the
// calibrated curves at phi = 0.35, and a material point loaded, unloaded and
// pulled: elastic with K(phi) until p reaches Sigma(phi), then on the
// compressive curve while the filling factor grows; unloading is elastic
// from the new zero-pressure density; tension stops at T(phi).
TEST(SolidModels, FillingFactorCurvesAndReturnMap) {
  const FillingFactor s;
  const double phi = 0.35;
  EXPECT_NEAR(ff_bulk_modulus(s, phi), 4.5e3 * std::pow(0.35 / 0.15, 4), 1e-9);
  EXPECT_NEAR(ff_tensile_strength(s, phi), -std::pow(10.0, 2.8 + 1.48 * 0.35), 1e-9);
  const double sigma = 260.0 * std::pow(0.46 / 0.23 - 1.0, 0.58 * std::log(10.0));
  EXPECT_NEAR(ff_compressive_strength(s, phi), sigma, 1e-9 * sigma);
  EXPECT_NEAR(ff_shear_strength(s, phi), std::sqrt(sigma * std::pow(10.0, 2.8 + 1.48 * 0.35)), 1e-6);
  EXPECT_EQ(ff_compressive_strength(s, 0.12), 0.0);
  EXPECT_TRUE(std::isinf(ff_compressive_strength(s, 0.58)));
  // Compression from phi = 0.35 at rest.
  const double rs = s.matrix_density;
  double rho = phi * rs, ref = rho;
  bool plastic = false;
  for (int k = 0; k < 2000; ++k) {
    rho *= 1.0001;
    const double p = ff_pressure(s, rho, ref);
    ref = ff_return(s, rho, ref);
    const double f = rho / rs;
    ASSERT_LE(p, ff_compressive_strength(s, f) * (1 + 1e-12));
    if (!plastic && p >= ff_compressive_strength(s, f) * (1 - 1e-12)) plastic = true;
    if (plastic) {
      ASSERT_NEAR(p, ff_compressive_strength(s, f), 1e-9 * p) << "off the compressive curve at phi " << f;
      ASSERT_NEAR(ff_bulk_modulus(s, f) * (rho / ref - 1.0), p, 1e-9 * p);  // ref follows
    }
  }
  EXPECT_TRUE(plastic);
  // Unloading is elastic from the moved zero-pressure density.
  const double rho_top = rho, ref_top = ref;
  rho = rho_top * 0.9999;
  EXPECT_NEAR(ff_pressure(s, rho, ref), ff_bulk_modulus(s, rho / rs) * (rho / ref_top - 1.0), 1e-9);
  EXPECT_EQ(ff_return(s, rho, ref), ref_top);
  // Pulled apart: the pressure stops at T(phi) and ref moves with it.
  for (int k = 0; k < 3000; ++k) {
    rho /= 1.0001;
    const double p = ff_pressure(s, rho, ref);
    ref = ff_return(s, rho, ref);
    ASSERT_GE(p, ff_tensile_strength(s, rho / rs) * (1 + 1e-12));
  }
  EXPECT_NEAR(ff_pressure(s, rho, ref), ff_tensile_strength(s, rho / rs), 1e-9 * 2e3);
}

// The field table is what the layout, the variable names and the ARKODE
// tolerances read (particles.hpp): every block of a layout with every field
// belongs to exactly one field and has a name, and each registered model's
// layout carries the blocks of the fields it declares and no others.
namespace {
int blocks_of(FieldSet fields) {
  int b = 0;
  for (int f = 0; f < field_count; ++f)
    if (fields.has(static_cast<Field>(f))) b += field_table[f].blocks;
  return b;
}
template <class M>
void check_model(const char* kind) {
  const Layout l = Layout::with(M::evolves);
  EXPECT_FALSE(M::evolves.empty()) << kind << " model " << M::name << " evolves no field";
  EXPECT_EQ(l.nvar, NVAR + blocks_of(M::evolves)) << kind << " model " << M::name;
  for (int f = 0; f < field_count; ++f)
    EXPECT_EQ(l.has(static_cast<Field>(f)), M::evolves.has(static_cast<Field>(f)))
        << kind << " model " << M::name << ", field " << field_table[f].name;
}
template <class Variant, std::size_t... I>
void check_models(const char* kind, std::index_sequence<I...>) {
  (check_model<std::variant_alternative_t<I, Variant>>(kind), ...);
}
template <class Variant>
void check_models(const char* kind) {
  check_models<Variant>(kind, std::make_index_sequence<std::variant_size_v<Variant>>{});
}
}  // namespace

TEST(SolidModels, EveryModelsFieldsAreInTheLayoutAndNamed) {
  FieldSet all;
  for (int f = 0; f < field_count; ++f) all |= FieldSet{static_cast<Field>(f)};
  const Layout l = Layout::with(all);
  ASSERT_EQ(l.nvar, NVAR + blocks_of(all));
  std::vector<int> owner(static_cast<std::size_t>(l.nvar), -1);
  for (int f = 0; f < field_count; ++f)
    for (int c = 0; c < field_table[f].blocks; ++c) {
      const int v = l[static_cast<Field>(f)] + c;
      ASSERT_TRUE(v >= NVAR && v < l.nvar) << field_table[f].name << " block " << c << " at " << v;
      EXPECT_EQ(owner[static_cast<std::size_t>(v)], -1) << "block " << v << " claimed twice";
      owner[static_cast<std::size_t>(v)] = f;
    }
  for (int v = 0; v < l.nvar; ++v) {
    if (v >= NVAR) {
      EXPECT_NE(owner[static_cast<std::size_t>(v)], -1) << "block " << v << " belongs to no field";
    }
    EXPECT_NE(var_name(l, v), "?") << "block " << v;
  }
  check_models<Strength>("strength");
  check_models<Fracture>("fracture");
  check_models<Porosity>("porosity");
}
