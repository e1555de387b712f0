// SPDX-License-Identifier: GPL-3.0-or-later
// Verification: the Sedov-Taylor point explosion in 3-D (gamma = 5/3). The
// shock radius (the radius of the density peak of the radial profile) must
// follow R = xi0 (E t^2/rho0)^(1/5), xi0 = 1.15167 (Sedov 1959; Kamm & Timmes
// 2007), within 5 % at two times, once the blast spans at least six lattice
// spacings (R = 0.24 and 0.30 with 24^3 particles in the unit cube).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "rubble/hydro/leapfrog.hpp"
#include "rubble/hydro/problems.hpp"

using namespace rubble::hydro;

namespace {
double shock_radius(const Particles& p, const Sph& sph) {
  const int nb = 60;
  const double rmax = 0.5;
  std::vector<double> sum(nb, 0.0);
  std::vector<int> count(nb, 0);
  for (std::size_t i = 0; i < p.n; ++i) {
    double r = std::sqrt(p.var(X)[i] * p.var(X)[i] + p.var(Y)[i] * p.var(Y)[i] + p.var(Z)[i] * p.var(Z)[i]);
    int b = static_cast<int>(r / rmax * nb);
    if (b >= nb) continue;
    sum[b] += sph.density()[i];
    ++count[b];
  }
  int best = 0;
  double best_rho = 0.0;
  for (int b = 0; b < nb; ++b)
    if (count[b] > 0 && sum[b] / count[b] > best_rho) {
      best_rho = sum[b] / count[b];
      best = b;
    }
  return (best + 0.5) * rmax / nb;
}
}  // namespace

TEST(Sedov, ShockRadiusFollowsTheSimilaritySolution) {
  const double gamma = 5.0 / 3.0, E = 1.0;
  auto b = problems::sedov(24, gamma, E);
  Sph sph(b.settings, b.materials);
  Leapfrog lf(sph, b.particles);
  lf.start();
  const double xi0 = problems::sedov_xi0(gamma);
  EXPECT_NEAR(xi0, 1.15167, 1e-4);
  double t = 0.0;
  for (double t_check : {0.02, 0.035}) {
    while (t < t_check) t += lf.step(t_check - t).dt;
    lf.start();
    double R = shock_radius(b.particles, sph);
    double R_exact = xi0 * std::pow(E * t * t, 0.2);
    std::printf("Sedov t = %.3f: shock radius %.4f, similarity solution %.4f (%+.1f %%)\n", t, R, R_exact,
                100.0 * (R / R_exact - 1.0));
    EXPECT_NEAR(R, R_exact, 0.05 * R_exact) << "t = " << t;
  }
  auto tot = totals(b.particles, b.particles.state.data());
  double E0 = E + 1e-6 * E;  // blast plus the cold background's internal energy
  std::printf("Sedov energy: %.6f (initial %.6f, %+.2e relative)\n", tot.total_energy(), E0,
              tot.total_energy() / E0 - 1.0);
  EXPECT_NEAR(tot.total_energy(), E0, 1e-2 * E0);
}
