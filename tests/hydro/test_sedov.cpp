// SPDX-License-Identifier: GPL-3.0-or-later
// Verification: the Sedov-Taylor point explosion in 3-D (gamma = 5/3). The
// shock radius (the radius of the density peak of the radial profile) must
// follow R = xi0 (E t^2/rho0)^(1/5), xi0 = 1.15167 (Sedov 1959; Kamm & Timmes
// 2007), within 5 % at two times, once the blast spans at least six lattice
// spacings (R = 0.24 and 0.30 with 24^3 particles in the unit cube).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "../support/validation_record.hpp"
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

// The blast's hot core has a continuity density far below its neighbours'
// (the similarity solution's rho -> 0 at the centre): with h following it,
// a core particle's support spreads over the whole box. neighbour_limit
// stops h growing above twice the lattice's neighbours. It is not a hard
// cap (neighbours that move in and the scatter neighbours of particles
// with a larger h still count), so the bound is on the measured largest
// count; the same blast without the limit has core particles that see
// every other particle. With the limit the shock radius still follows the
// similarity solution and, at Courant number 0.15, the energy is conserved
// as in the test above (at 0.3 it is not: docs/decisions.md).
TEST(Sedov, NeighbourLimitKeepsTheHotCoresNeighboursBounded) {
  const double gamma = 5.0 / 3.0, E = 1.0, t_end = 0.035;
  auto run = [&](double limit, double courant, double& R, double& energy) {
    auto b = problems::sedov(20, gamma, E);
    b.settings.neighbour_limit = limit;
    b.settings.courant = courant;
    Sph sph(b.settings, b.materials);
    Leapfrog lf(sph, b.particles);
    lf.start();
    std::uint32_t most = 0;
    double t = 0.0;
    while (t < t_end) {
      t += lf.step(t_end - t).dt;
      for (std::uint32_t c : sph.neighbour_count()) most = std::max(most, c);
    }
    lf.start();
    R = problems::shock_radius(b.particles, sph.density(), 0.5, 60) /
            (problems::sedov_xi0(gamma) * std::pow(E * t * t, 0.2)) -
        1.0;
    energy = totals(b.particles, b.particles.state.data()).total_energy() / (E + 1e-6 * E) - 1.0;
    std::printf(
        "Sedov 20^3, neighbour limit %g, C = %g: most neighbours %u (lattice %.1f), shock radius %+.2f %%, energy "
        "%+.2e\n",
        limit, courant, most, lattice_neighbours(2.0, b.settings.eta), 100.0 * R, energy);
    return most;
  };
  double R = 0, energy = 0;
  const double lattice = lattice_neighbours(2.0, SphSettings{}.eta);
  const std::uint32_t unlimited = run(0.0, 0.3, R, energy);
  EXPECT_GT(unlimited, 800u) << "the blast without the limit no longer shows the runaway this test guards";
  const std::uint32_t limited = run(2.0, 0.15, R, energy);
  EXPECT_LE(limited, 354u) << "the lattice has " << lattice;
  // measured: 7999 neighbours without the limit (every other particle), 236
  // with it; shock radius -1.80 % at t = 0.035, energy +1.17e-4: 1.5 times those
  EXPECT_NEAR(R, 0.0, 0.027);
  EXPECT_NEAR(energy, 0.0, 1.8e-4);
}

// Convergence of the L1 density error against the similarity solution
// (problems::sedov_density_l1, every particle within 1.5 R, t = 0.035) with
// the density from the kernel sum, as gas-dynamics SPH codes take it, the
// neighbour bound at 2. With the continuity equation the blast runs 3-5 %
// of R ahead of the solution and L1 rises with resolution (0.324, 0.373,
// 0.436, 0.468 at 32^3 to 96^3: the interior's continuity density falls
// below the kernel sum, 0.42 for 0.57 at 0.7-0.85 R at 48^3, and its
// pressure drives the shell out; docs/performance.md). Summed: 0.2705 at
// 32^3 and 0.2437 at 48^3 (0.2270 at 64^3), the shell at 0.97-1.00 R.
// Asserted: a fall of at least 1.07 from 32^3 to 48^3 (measured 1.11)
// and the 48^3 error below 0.26 (6 % above its measure).
namespace {
double summed_density_l1(int cells) {
  auto b = problems::sedov(cells, 5.0 / 3.0, 1.0);
  b.settings.density_summation = true;
  b.settings.neighbour_limit = 2;
  Sph sph(b.settings, b.materials);
  Leapfrog lf(sph, b.particles);
  lf.start();
  double t = 0.0;
  while (t < 0.035) t += lf.step(0.035 - t, Criterion::end_time).dt;
  lf.start();
  const double e = problems::sedov_density_l1(b.particles, sph.density(), 5.0 / 3.0, 1.0, t);
  std::printf("Sedov %d^3, summed density: L1 %.4f\n", cells, e);
  return e;
}
}  // namespace

TEST(Sedov, SummedDensityConverges) {
  const double coarse = summed_density_l1(32), fine = summed_density_l1(48);
  EXPECT_GT(coarse / fine, 1.07) << "the L1 error should fall from 32^3 (" << coarse << ") to 48^3 (" << fine << ")";
  EXPECT_LT(fine, 0.26) << "the 48^3 L1 error";
}

// The same at 64^3 and 96^3 (262,144 and 884,736 particles; about 2.5 and
// 9 minutes on 2 threads): the error keeps falling (0.2270 at 64^3, 0.1759
// at 96^3, measured with the same problem in a driver) and reaches the 0.2
// that the study asks for at 96^3. Asserted: falling from 64^3 to 96^3 by
// at least 1.2 (measured 1.29) and the 96^3 error below 0.19 (8 % above).
TEST(SedovValidation, SummedDensityReachesTwoTenthsAt96) {
  rubble::samples::ValidationRecord record("sedov_similarity_96", "64^3 and 96^3 particles");
  const double coarse = summed_density_l1(64), fine = summed_density_l1(96);
  record.above("L1 density error, 64^3 over 96^3", coarse / fine, 1.2, "falling with resolution");
  record.below("L1 density error at 96^3", fine, 0.19, "similarity profile");
}
