// SPDX-License-Identifier: GPL-3.0-or-later
// Conservation laws and symmetries of the pairwise SPH scheme:
//  - linear momentum to round-off for every effect combination (pair forces
//    are antisymmetric), and angular momentum to round-off without XSPH (the
//    forces are central and the leapfrog conserves it exactly; XSPH moves
//    particles with a smoothed velocity, which conserves linear but not
//    angular momentum: its drift is reported);
//  - total energy drift bounded (the scheme conserves it exactly in
//    continuous time; the leapfrog's error is reported);
//  - Galilean invariance: a periodic box moving uniformly evolves exactly as
//    the same box at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rubble/core/random.hpp"
#include "rubble/hydro/lattice.hpp"
#include "rubble/hydro/leapfrog.hpp"

using namespace rubble;
using namespace rubble::hydro;

namespace {
// A spinning, sloshing gas ball: uniform density, random velocity on top of a
// rigid rotation, hot core.
Particles gas_ball(int n_side) {
  double dx = 2.0 / n_side;
  auto pts = cubic_lattice({-1, -1, -1}, {1, 1, 1}, dx);
  Particles p;
  std::size_t k = 0;
  std::vector<Point> inside;
  for (auto& q : pts)
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] < 1.0) inside.push_back(q);
  p.resize(inside.size());
  RandomStreams rs(11);
  for (auto& q : inside) {
    auto r = rs.stream("ball", k);
    for (int d = 0; d < 3; ++d) p.var(X + d)[k] = q[static_cast<size_t>(d)] + 0.1 * dx * r.uniform(-1, 1);
    p.var(VX)[k] = -0.5 * q[1] + 0.1 * r.normal();
    p.var(VY)[k] = 0.5 * q[0] + 0.1 * r.normal();
    p.var(VZ)[k] = 0.1 * r.normal();
    double r2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    p.var(RHO)[k] = 1.0;
    p.var(U)[k] = 1.0 + 2.0 * std::exp(-r2 / 0.1);
    p.var(H)[k] = 1.3 * dx;
    p.mass[k] = dx * dx * dx;
    p.id[k] = static_cast<std::int64_t>(k);
    ++k;
  }
  return p;
}

// measured_dE: the relative energy change this case gave (the bound is 1.5
// times it); measured_dL: with XSPH, the angular momentum change (not exact).
void check_conservation(const SphSettings& s, const char* label, double measured_dE, double measured_dL = 0.0) {
  const bool angular_exact = s.xsph == 0.0;
  Particles p = gas_ball(16);
  Sph sph(s, {IdealGas{5.0 / 3.0, 0.0}});
  Leapfrog lf(sph, p);
  lf.start();
  Totals t0 = totals(p, p.state.data());
  double pscale = 0.0, lscale = 0.0;  // sum of |m v| and |m x||v|
  for (std::size_t i = 0; i < p.n; ++i) {
    double v = std::sqrt(p.var(VX)[i] * p.var(VX)[i] + p.var(VY)[i] * p.var(VY)[i] + p.var(VZ)[i] * p.var(VZ)[i]);
    double r = std::sqrt(p.var(X)[i] * p.var(X)[i] + p.var(Y)[i] * p.var(Y)[i] + p.var(Z)[i] * p.var(Z)[i]);
    pscale += p.mass[i] * v;
    lscale += p.mass[i] * r * v;
  }
  double t = 0;
  for (int k = 0; k < 40; ++k) t += lf.step(1.0).dt;
  Totals t1 = totals(p, p.state.data());
  double dp = 0, dl = 0;
  for (int d = 0; d < 3; ++d) {
    dp = std::max(dp, std::fabs(t1.momentum[d] - t0.momentum[d]) / pscale);
    dl = std::max(dl, std::fabs(t1.angular_momentum[d] - t0.angular_momentum[d]) / lscale);
  }
  double dE = (t1.total_energy() - t0.total_energy()) / t0.total_energy();
  std::printf("%s: N = %zu, 40 steps to t = %.3f: |dP|/sum|mv| = %.1e, |dL|/sum|m r v| = %.1e, dE/E = %+.2e\n", label,
              p.n, t, dp, dl, dE);
  // Momentum (and without XSPH angular momentum) are conserved pair by pair:
  // round-off of 2,176 sums of terms near 1e-16 of the scale.
  EXPECT_LT(dp, 1e-13) << label;
  if (angular_exact) EXPECT_LT(dl, 1e-13) << label;
  else EXPECT_LT(dl, 1.5 * measured_dL) << label;  // XSPH: bounded, not exact
  EXPECT_LT(std::fabs(dE), 1.5 * measured_dE) << label;
}
}  // namespace

TEST(Conservation, MomentumAndAngularMomentumToRoundOff) {
  SphSettings s;
  check_conservation(s, "viscosity", 4.64e-4);
  s.balsara = true;
  s.xsph = 0.5;
  check_conservation(s, "viscosity+Balsara+XSPH", 3.85e-4, 8.7e-5);
  s.conductivity = 1.0;
  s.density_summation = true;
  s.kernel = KernelKind::cubic_spline;
  check_conservation(s, "all effects, summation, cubic spline", 6.00e-4, 1.5e-4);
  s.xsph = 0.0;
  s.kernel = KernelKind::wendland_c4;
  check_conservation(s, "viscosity+Balsara+conductivity, summation, Wendland C4", 5.82e-4);
  SphSettings recon;
  recon.reconstruction = true;
  recon.conductivity = 1.0;
  check_conservation(recon, "viscosity on the reconstructed jump+conductivity", 5.00e-4);
  SphSettings inviscid;
  inviscid.alpha = inviscid.beta = 0.0;
  check_conservation(inviscid, "inviscid", 9.02e-4);
}

// The reconstructed viscosity acts on the jump between the linear
// reconstructions of v at the pair's midpoint, which is zero for a linear
// velocity field (the corrected gradient is exact for one, at the surface
// too): a homologously compressing lattice (v = -x/2) is heated by the
// standard viscosity but not by the reconstructed one, whose rates equal
// the inviscid ones to round-off.
TEST(Conservation, ReconstructedViscosityVanishesInALinearFlow) {
  const double dx = 0.1;
  auto pts = cubic_lattice({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, dx);
  Particles p;
  p.resize(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    for (int d = 0; d < 3; ++d) {
      p.var(X + d)[k] = pts[k][static_cast<size_t>(d)];
      p.var(VX + d)[k] = -0.5 * pts[k][static_cast<size_t>(d)];
    }
    p.var(RHO)[k] = 1.0;
    p.var(U)[k] = 1.0;
    p.var(H)[k] = 1.3 * dx;
    p.mass[k] = dx * dx * dx;
    p.id[k] = static_cast<std::int64_t>(k);
  }
  auto rates = [&](const SphSettings& s) {
    Sph sph(s, {IdealGas{5.0 / 3.0, 0.0}});
    std::vector<double> dydt(p.state.size());
    sph.derivatives(p, p.state.data(), dydt.data());
    return dydt;
  };
  SphSettings standard, recon, inviscid;
  recon.reconstruction = true;
  inviscid.alpha = inviscid.beta = 0.0;
  const auto a = rates(standard), b = rates(recon), c = rates(inviscid);
  double heat_standard = 0, heat_recon = 0, force_recon = 0, scale = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    heat_standard = std::max(heat_standard, a[U * p.n + i] - c[U * p.n + i]);
    heat_recon = std::max(heat_recon, std::fabs(b[U * p.n + i] - c[U * p.n + i]));
    scale = std::max(scale, std::fabs(c[U * p.n + i]));
    for (int d = 0; d < 3; ++d) {
      const std::size_t k = static_cast<std::size_t>(VX + d) * p.n + i;
      force_recon = std::max(force_recon, std::fabs(b[k] - c[k]));
    }
  }
  std::printf("linear flow, N = %zu: viscous heating %.3e (standard), %.3e (reconstructed); du/dt scale %.3e\n", p.n,
              heat_standard, heat_recon, scale);
  EXPECT_GT(heat_standard, 1e-2 * scale);
  EXPECT_LT(heat_recon, 1e-12 * scale);
  EXPECT_LT(force_recon, 1e-12 * scale);
}

TEST(Conservation, GalileanInvariance) {
  // A periodic box of jittered gas, at rest and moving with v0.
  const double L = 1.0, dx = L / 12;
  auto pts = cubic_lattice({0, 0, 0}, {L, L, L}, dx);
  auto make = [&](double v0x, double v0y, double v0z) {
    Particles p;
    p.resize(pts.size());
    RandomStreams rs(3);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      auto r = rs.stream("jitter", k);
      for (int d = 0; d < 3; ++d) p.var(X + d)[k] = pts[k][static_cast<size_t>(d)] + 0.2 * dx * r.uniform(-0.5, 0.5);
      p.var(VX)[k] = v0x + 0.05 * r.normal();
      p.var(VY)[k] = v0y + 0.05 * r.normal();
      p.var(VZ)[k] = v0z + 0.05 * r.normal();
      p.var(RHO)[k] = 1.0;
      p.var(U)[k] = 1.5;
      p.var(H)[k] = 1.3 * dx;
      p.mass[k] = dx * dx * dx;
      p.id[k] = static_cast<std::int64_t>(k);
    }
    return p;
  };
  SphSettings s;
  s.xsph = 0.3;
  for (int d = 0; d < 3; ++d) {
    s.box.periodic[d] = true;
    s.box.hi[d] = L;
  }
  const double v0[3] = {1.3, -0.7, 0.4};
  Particles rest = make(0, 0, 0), moving = make(v0[0], v0[1], v0[2]);
  Sph sa(s, {IdealGas{1.4, 0.0}}), sb(s, {IdealGas{1.4, 0.0}});
  Leapfrog la(sa, rest), lb(sb, moving);
  la.start();
  lb.start();
  const double dt = 0.5 * la.limit().dt;  // a fixed step below both limits
  for (int k = 0; k < 30; ++k) {
    la.step(dt);
    lb.step(dt);
  }
  double t = 30 * dt, max_dx = 0, max_dv = 0;
  for (std::size_t i = 0; i < rest.n; ++i)
    for (int d = 0; d < 3; ++d) {
      double diff = moving.var(X + d)[i] - v0[d] * t - rest.var(X + d)[i];
      diff -= L * std::round(diff / L);  // periodic images
      max_dx = std::max(max_dx, std::fabs(diff));
      max_dv = std::max(max_dv, std::fabs(moving.var(VX + d)[i] - v0[d] - rest.var(VX + d)[i]));
    }
  std::printf("Galilean: after 30 steps, max position difference %.2e (box 1), velocity difference %.2e\n", max_dx,
              max_dv);
  EXPECT_LT(max_dx, 1e-10);
  EXPECT_LT(max_dv, 1e-9);
}
