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
