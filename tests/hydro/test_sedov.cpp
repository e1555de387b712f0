// SPDX-License-Identifier: GPL-3.0-or-later
// Verification: the Sedov-Taylor point explosion in 3-D (gamma = 5/3). The
// shock radius (the radius of the density peak of the radial profile) must
// follow R = xi0 (E t^2/rho0)^(1/5), xi0 = 1.15167 (Sedov 1959; Kamm & Timmes
// 2007), within 5 % at two times, once the blast spans at least six lattice
// spacings (R = 0.24 and 0.30 with 24^3 particles in the unit cube).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rubble/hydro/leapfrog.hpp"
#include "rubble/hydro/problems.hpp"

using namespace rubble::hydro;

// The similarity solution itself (Landau & Lifshitz §106): the Rankine-Hugoniot
// states behind the shock, the mass it holds (all of the swept-up background,
// 4 pi R^3 rho0/3) and the energy integral alpha against Kamm & Timmes
// (2007): 0.4936 (gamma 5/3), 0.8511 (7/5), given to 4 digits.
TEST(Sedov, SimilaritySolutionHoldsTheSweptMassAndTheTabulatedEnergy) {
  for (double gamma : {5.0 / 3.0, 1.4}) {
    const auto s = problems::sedov_profile(gamma, 1.0);
    EXPECT_NEAR(s.density, (gamma + 1) / (gamma - 1), 1e-12);
    EXPECT_NEAR(s.velocity, 2 / (gamma + 1), 1e-12);
    EXPECT_NEAR(s.pressure, 2 / (gamma + 1), 1e-12);
    EXPECT_EQ(problems::sedov_profile(gamma, 1.01).density, 1.0);
    EXPECT_LT(problems::sedov_profile(gamma, 0.3).density, 1e-2);  // the hot, evacuated core
    const int n = 20000;
    double mass = 0.0;  // 3 Int_0^1 rho xi^2 dxi = 1 (Simpson)
    for (int k = 1; k <= n; ++k) {
      const double xi = static_cast<double>(k) / n;
      mass += (k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * problems::sedov_profile(gamma, xi).density * xi * xi;
    }
    mass *= 3.0 / (3.0 * n);
    EXPECT_NEAR(mass, 1.0, 1e-5) << "gamma " << gamma;
  }
  EXPECT_NEAR(problems::sedov_alpha(5.0 / 3.0), 0.4936, 1e-4);
  EXPECT_NEAR(problems::sedov_alpha(1.4), 0.8511, 1e-4);
  EXPECT_THROW(problems::sedov_profile(2.5, 0.5), std::invalid_argument);
}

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
    double R = problems::shock_radius(b.particles, sph.density(), 0.5, 60);
    double R_exact = xi0 * std::pow(E * t * t, 0.2);
    std::printf("Sedov t = %.3f: shock radius %.4f, similarity solution %.4f (%+.1f %%); L1 density error %.4f\n", t, R,
                R_exact, 100.0 * (R / R_exact - 1.0),
                problems::sedov_density_l1(b.particles, sph.density(), gamma, E, t));
    // measured +2.1 % (t = 0.02) and +1.0 % (t = 0.035): 1.5 times the larger
    EXPECT_NEAR(R, R_exact, 0.032 * R_exact) << "t = " << t;
  }
  auto tot = totals(b.particles, b.particles.state.data());
  double E0 = E + 1e-6 * E;  // blast plus the cold background's internal energy
  std::printf("Sedov energy: %.6f (initial %.6f, %+.2e relative)\n", tot.total_energy(), E0,
              tot.total_energy() / E0 - 1.0);
  EXPECT_NEAR(tot.total_energy(), E0, 5e-4 * E0);  // +3.45e-4 measured
}
