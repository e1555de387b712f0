// SPDX-License-Identifier: GPL-3.0-or-later
// Verification: the 3-D Sod shock tube (ideal gas, gamma = 1.4) against the
// exact Riemann solution (Toro 2009, ch. 4: p* = 0.30313, u* = 0.92745 for
// Sod's states), at t = 0.2 in |x| < 0.5. L1 errors of density, velocity and
// pressure are printed and must fall with resolution; the post-shock plateau
// must match p* and u* within 5 % (the remaining error is the smearing of the
// rarefaction tail and the contact over 2h, which falls with resolution). The
// L1 bounds are regression guards about 20 % above the values measured when
// the test was written (dx = 1/40: 0.029, 0.049, 0.039).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rubble/hydro/leapfrog.hpp"
#include "rubble/hydro/problems.hpp"

using namespace rubble::hydro;
using problems::ExactRiemann;

namespace {
struct SodErrors {
  double rho, v, p;             // L1 over particles with |x| < 0.5
  double p_plateau, u_plateau;  // mean p and vx between the contact and the shock
  std::size_t n;
};

SodErrors run_sod(double dx, bool reconstruction = false) {
  auto st = problems::sod(dx);
  st.settings.reconstruction = reconstruction;
  Sph sph(st.settings, st.materials);
  Leapfrog lf(sph, st.particles);
  lf.start();
  double t = 0.0, t_end = 0.2;
  while (t < t_end) t += lf.step(t_end - t).dt;
  lf.start();  // pressure and density of the final state
  ExactRiemann ex({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  const auto& p = st.particles;
  SodErrors e{0, 0, 0, 0, 0, 0};
  double sp = 0, su = 0;
  std::size_t np = 0;
  // Plateau between contact (u* t = 0.1855) and shock (1.7522 t = 0.3504), away from both.
  for (std::size_t i = 0; i < p.n; ++i) {
    double x = p.var(X)[i];
    if (std::fabs(x) >= 0.5) continue;
    auto q = ex.sample(x / t);
    e.rho += std::fabs(sph.density()[i] - q.rho);
    e.v += std::fabs(p.var(VX)[i] - q.u);
    e.p += std::fabs(sph.pressure()[i] - q.p);
    ++e.n;
    if (x > 0.22 && x < 0.32) {
      sp += sph.pressure()[i];
      su += p.var(VX)[i];
      ++np;
    }
  }
  e.rho /= e.n;
  e.v /= e.n;
  e.p /= e.n;
  e.p_plateau = sp / np;
  e.u_plateau = su / np;
  std::printf("Sod dx = 1/%.0f%s: N = %zu, L1(rho) = %.4f, L1(v) = %.4f, L1(p) = %.4f, plateau p = %.5f, u = %.5f\n",
              1.0 / dx, reconstruction ? " (reconstructed viscosity)" : "", p.n, e.rho, e.v, e.p, e.p_plateau,
              e.u_plateau);
  return e;
}
}  // namespace

TEST(Sod, ExactRiemannSolverGivesToroValues) {
  ExactRiemann ex({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  EXPECT_NEAR(ex.p_star(), 0.30313, 5e-6);
  EXPECT_NEAR(ex.u_star(), 0.92745, 5e-6);
  auto far_left = ex.sample(-5.0), far_right = ex.sample(5.0);
  EXPECT_DOUBLE_EQ(far_left.rho, 1.0);
  EXPECT_DOUBLE_EQ(far_right.p, 0.1);
  // Star densities (Toro Table 4.3, test 1): 0.42632 left of the contact, 0.26557 right.
  EXPECT_NEAR(ex.sample(0.5).rho, 0.42632, 5e-5);
  EXPECT_NEAR(ex.sample(1.2).rho, 0.26557, 5e-5);
}

TEST(Sod, ProfilesMatchTheExactSolutionAndConverge) {
  SodErrors coarse = run_sod(1.0 / 20.0);
  SodErrors fine = run_sod(1.0 / 40.0);
  EXPECT_LT(fine.rho, coarse.rho);
  EXPECT_LT(fine.v, coarse.v);
  EXPECT_LT(fine.p, coarse.p);
  // measured at 1/40: L1 0.0284, 0.0487, 0.0388; plateau p -2.9 %, u -4.0 %
  EXPECT_LT(fine.rho, 0.035);
  EXPECT_LT(fine.v, 0.06);
  EXPECT_LT(fine.p, 0.047);
  EXPECT_NEAR(fine.p_plateau, 0.30313, 0.044 * 0.30313);
  EXPECT_NEAR(fine.u_plateau, 0.92745, 0.05 * 0.92745);
}

// The viscosity on the reconstructed velocity jump (Rosswog 2020) keeps the
// shock: the standard viscosity's L1 bounds at dx = 1/40, and its plateau
// closer (measured: L1 0.0279, 0.0465, 0.0379; plateau p -1.1 %, u -2.2 %;
// the plateau bounds are 1.5 times those).
TEST(Sod, ReconstructedViscosityKeepsTheProfiles) {
  SodErrors e = run_sod(1.0 / 40.0, true);
  EXPECT_LT(e.rho, 0.035);
  EXPECT_LT(e.v, 0.06);
  EXPECT_LT(e.p, 0.047);
  EXPECT_NEAR(e.p_plateau, 0.30313, 0.017 * 0.30313);
  EXPECT_NEAR(e.u_plateau, 0.92745, 0.033 * 0.92745);
}

// Each particle's own step limit (Sph::record_particle_steps): their minimum
// is the step the evaluation returns, at the particle it names; a particle
// at rest in a uniform state, away from the interfaces (|x| in [0.3, 0.7]),
// has no acceleration, density change or cooling, so its own limit is the
// Courant one, C h / (c (1 + 0.6 alpha)) (docs/hydro.md). In the first
// evaluation of Sod's tube the smallest limits sit at the interfaces.
TEST(Sod, ParticleStepsAreEachParticlesOwnLimit) {
  auto st = problems::sod(1.0 / 20);
  Sph sph(st.settings, st.materials);
  sph.record_particle_steps(true);
  const Particles& p = st.particles;
  std::vector<double> d(p.state.size());
  const TimestepLimit limit = sph.derivatives(p, p.state.data(), d.data());
  const std::vector<double>& own = sph.particle_steps();
  ASSERT_EQ(own.size(), p.n);
  std::size_t argmin = 0;
  for (std::size_t i = 1; i < p.n; ++i)
    if (own[i] < own[argmin]) argmin = i;
  EXPECT_EQ(own[argmin], limit.dt) << "the smallest own limit is the returned step";
  EXPECT_EQ(argmin, limit.particle);
  const double xa = std::fabs(p.var(X)[argmin]);
  EXPECT_LT(std::min(xa, 1.0 - xa), 0.1) << "the limiting particle should sit at an interface (x = " << xa << ")";
  double worst = 0;
  std::size_t checked = 0;
  const double C = st.settings.courant, alpha = st.settings.alpha;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double ax = std::fabs(p.var(X)[i]);
    if (ax < 0.3 || ax > 0.7) continue;
    const double courant = C * p.var(H)[i] / (sph.sound_speed()[i] * (1.0 + 0.6 * alpha));
    worst = std::max(worst, std::fabs(own[i] / courant - 1.0));
    ++checked;
  }
  EXPECT_GT(checked, 0u);
  // The same expression up to rounding (measured 2.2e-16): a few ulps.
  EXPECT_LT(worst, 1e-14) << "largest relative difference from the Courant limit of particles at rest";
  std::printf(
      "Sod 1/20: %zu particles, step %.4e s at x = %.3f; %zu particles at rest on their Courant limit "
      "(worst %.1e)\n",
      p.n, limit.dt, p.var(X)[argmin], checked, worst);
}
