// SPDX-License-Identifier: GPL-3.0-or-later
// The rotating SiO2 dust cylinder of Geretshauser et al. (2013), section 3.3:
// a long cylinder of radius r0 = 10 cm spun about its axis fails where its
// stress first reaches the filling-factor model's strength, by their eqs 8-9
// at the lower of
//   omega_T = sqrt(12 (1 - nu) |T(phi)| / (rho0 r0^2 (3 - nu)))      (tensile)
//   omega_Y = sqrt(8 (1 - nu) Y(phi) / (rho0 r0^2 (3 - 4 nu)))       (shear)
// The model's own onset (model_onset below) applies its criteria to the
// plane-strain stresses of Timoshenko & Goodier 1970 at r = 0, sigma_r =
// sigma_theta = rho w^2 r0^2 (3 - 2 nu) / (8 (1 - nu)), sigma_z = 2 nu sigma_r,
// and comes out later; the spin-up itself is [bodies.NAME] angular_acceleration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/temp_dir.hpp"
#include "../support/validation_record.hpp"
#include "rubble/core/config.hpp"
#include "rubble/hydro/models/filling_factor.hpp"
#include "rubble/hydro/scene.hpp"
#include "rubble/hydro/simulation.hpp"

using namespace rubble;
using namespace rubble::hydro;
namespace fs = std::filesystem;

namespace {

struct Critical {
  double tensile, shear;
  double omega() const { return std::min(tensile, shear); }
};

// eqs 8-9 with the model's own T(phi), Y(phi) and nu from K(phi) and
// mu(phi) = shear_to_bulk K(phi) (so nu does not depend on phi).
// The model's density, Poisson ratio, |T(phi)| and Y(phi) at phi.
struct Dust {
  double rho, nu, T, Y;
};
Dust dust_at(const FillingFactor& m, double phi) {
  const double K = ff_bulk_modulus(m, phi), mu = m.shear_to_bulk * K;
  return {phi * m.matrix_density, (3 * K - 2 * mu) / (2 * (3 * K + mu)), std::fabs(ff_tensile_strength(m, phi)),
          ff_shear_strength(m, phi)};
}

Critical critical_spin(const FillingFactor& m, double phi, double r0) {
  const auto [rho, nu, T, Y] = dust_at(m, phi);
  return {std::sqrt(12 * (1 - nu) * T / (rho * r0 * r0 * (3 - nu))),
          std::sqrt(8 * (1 - nu) * Y / (rho * r0 * r0 * (3 - 4 * nu)))};
}

}  // namespace

// Reference: Geretshauser et al. (2013), Table 1, the theory column (omega_c
// in 1/s for phi_i = 0.15 ... 0.55, printed to 4 significant digits, 14.3
// to 3). The model's calibration (Guettler et al. 2009: Sigma, T, Y) with
// mu = K/2 (nu = 2/7) must give each to within half its last printed
// digit; the shear criterion sets it up to phi = 0.45, the tensile one at
// 0.55. A change of T(phi) or Y(phi) by 0.2 % (or of nu by 0.01) moves one
// of them out.
TEST(DustCylinder, CalibrationGivesThePublishedCriticalSpin) {
  const FillingFactor m;  // the library's SiO2 dust defaults
  const double r0 = 0.1;
  struct Row {
    double phi, omega, half_digit;
    bool tensile;
  };
  const Row rows[] = {{0.15, 9.52, 0.005, false},
                      {0.25, 14.3, 0.05, false},
                      {0.35, 17.98, 0.005, false},
                      {0.45, 23.56, 0.005, false},
                      {0.55, 34.36, 0.005, true}};
  rubble::samples::ValidationRecord record("rotating_dust_cylinder_theory", "closed form (no simulation)");
  for (const Row& r : rows) {
    const Critical c = critical_spin(m, r.phi, r0);
    char q[96];
    std::snprintf(q, sizeof q, "critical spin at phi = %.2f (1/s), %s criterion", r.phi,
                  r.tensile ? "tensile" : "shear");
    record.near(q, c.omega(), r.omega, r.half_digit, "Geretshauser et al. 2013 Table 1 (theory):");
    EXPECT_EQ(c.tensile < c.shear, r.tensile)
        << "phi " << r.phi << ": omega_T " << c.tensile << ", omega_Y " << c.shear << " (wrong criterion sets it)";
  }
}

// The spin-up torque ([bodies.NAME] angular_acceleration) on an elastic
// cylinder at rest (plane strain, the examples/spinning_cylinder material:
// Murnaghan K = 50 MPa, mu = 25 MPa, rho0 = 1000 kg/m^3, R = 1 m, periodic
// along z over 2 m, 5 particles per radius): alpha = 100 rad/s^2 for 50 ms,
// to omega = 5 rad/s (edge speed 5 m/s against c_p = 289 m/s: quasi-static).
// Reference: Newton's second law for rotation. Internal forces keep the
// angular momentum, so L_z(t) = alpha I t with I = sum m r^2 (the body's
// centrifugal expansion raises I a little: measured +5.3e-5 at the end;
// bound 8e-5). The torques' work, which steps.csv counts in
// deposited_energy, must balance the kinetic and internal energy: total -
// deposited stays at its start to the leapfrog's energy error (measured
// +4.7e-7 of the work; bound 7e-7). Without the torque L_z stays 0; without
// its work in the budget the budget is off by the whole work.
TEST(DustCylinder, SpinUpGivesTheTorquesAngularMomentumAndWork) {
  const std::string toml = R"(
[run]
name = "spin_up"
end_time = "50 ms"
[output]
every = "50 ms"
[numerics]
h_max = "0.33333333333333333 m"
[boundaries]
periodic_z = true
box_min = ["-2 m", "-2 m", "0 m"]
box_max = ["2 m", "2 m", "2 m"]
[materials.matrix]
eos = "murnaghan"
rho0 = "1000 kg/m^3"
K0 = "50 MPa"
n = 4
[materials.matrix.strength]
model = "von_mises"
shear_modulus = "25 MPa"
cohesion = "1e12 Pa"
[bodies.cylinder]
shape = "cylinder"
radius = "1 m"
height = "2 m"
center = ["0 m", "0 m", "1 m"]
material = "matrix"
spacing = "0.2 m"
angular_acceleration = ["0 rad/s^2", "0 rad/s^2", "100 rad/s^2"]
)";
  auto doc = config::Document::from_string(toml, "spin_up.toml");
  Scene scene = read_scene(doc, "spin_up.toml");
  ASSERT_EQ(scene.sph.spin_up.size(), 1u);
  Sph sph = make_sph(scene);
  const Particles p0 = initial_particles(scene, sph);
  double I0 = 0.0;
  for (std::size_t i = 0; i < p0.n; ++i) I0 += p0.mass[i] * (p0.var(X)[i] * p0.var(X)[i] + p0.var(Y)[i] * p0.var(Y)[i]);
  auto dir = samples::temp_dir("rubble_spin_up");
  RunOptions o;
  o.out_dir = dir;
  RunSummary s = run_scene(scene, doc, o);
  ASSERT_EQ(s.end, RunEnd::finished);
  // steps.csv: time (1), total_energy (7), deposited_energy (9), angular_momentum_z (15).
  std::ifstream log(dir / "steps.csv");
  std::string line;
  std::getline(log, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(log, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> c;
    for (int k = 0; std::getline(ss, cell, ','); ++k) c.push_back(k == 3 ? 0.0 : std::stod(cell));
    rows.push_back(c);
  }
  fs::remove_all(dir);
  ASSERT_GT(rows.size(), 10u);
  const auto& last = rows.back();
  const double t = last[1], Lz = last[15], e0 = rows.front()[7] - rows.front()[9];
  const double work = last[9], budget = (last[7] - last[9] - e0) / work;
  const double l_err = Lz / (100.0 * I0 * t) - 1.0;
  std::printf(
      "spin-up: %zu particles, %zu steps to t = %.3g s: L_z / (alpha I0 t) - 1 = %+.3e, work %.6g J, "
      "(total - work - E0) / work = %+.3e\n",
      p0.n, rows.size(), t, l_err, work, budget);
  EXPECT_NEAR(t, 0.05, 1e-12);
  EXPECT_LT(std::fabs(l_err), 8e-5) << "angular momentum against the torque's";
  EXPECT_GT(work, 0.0);
  EXPECT_LT(std::fabs(budget), 7e-7) << "energy budget with the torques' work";
}

namespace {

// The model's own onset at the centre of the plane-strain cylinder, where
// sigma_r = sigma_theta = s = rho w^2 r0^2 (3 - 2 nu) / (8 (1 - nu)) and
// sigma_z = 2 nu s: the von Mises stress sqrt(3 J2) = s (1 - 2 nu) reaches
// Y(phi), or the pressure -(2 + 2 nu) s / 3 reaches T(phi).
Critical model_onset(const FillingFactor& m, double phi, double r0) {
  const auto [rho, nu, T, Y] = dust_at(m, phi);
  const double s_per_w2 = rho * r0 * r0 * (3 - 2 * nu) / (8 * (1 - nu));
  return {std::sqrt(3 * T / ((2 + 2 * nu) * s_per_w2)), std::sqrt(Y / ((1 - 2 * nu) * s_per_w2))};
}

struct SpinUpRun {
  double omega = 0.0;  ///< the body's angular velocity at the onset
  std::size_t particles = 0;
  int steps = 0;
  /// At the first check past half the closed-form onset: the inner
  /// particles' mean pressure and von Mises stress over the plane-strain
  /// solution's at the body's omega and their mean density, less 1.
  double omega_half = 0.0, pressure_error = 0.0, von_mises_error = 0.0;
};

// A long SiO2 dust cylinder (r0 = 10 cm, periodic along its axis over 10
// spacings, the filling-factor model and its strength) spun up from rest at
// omega_dot until half of the particles within 0.3 r0 of the axis are at
// their strength (the von Mises stress of the limited deviator at the yield
// stress, or the pressure at T(phi)).
SpinUpRun spin_up_to_failure(double phi, double omega_dot, double per_radius, double omega_half, double omega_stop) {
  const double r0 = 0.1, dx = r0 / per_radius, period = 10 * dx;
  char toml[2048];
  std::snprintf(toml, sizeof toml, R"(
[run]
name = "dust_cylinder"
end_time = "%.17g s"
[physics]
artificial_stress = 0.3
[numerics]
h_max = "%.17g m"
[boundaries]
periodic_z = true
box_min = ["-0.3 m", "-0.3 m", "0 m"]
box_max = ["0.3 m", "0.3 m", "%.17g m"]
[materials.dust]
base = "silica_dust"
[materials.dust.porosity]
model = "filling_factor"
filling_factor = %.17g
[materials.dust.strength]
model = "filling_factor"
[bodies.cylinder]
shape = "cylinder"
radius = "%.17g m"
height = "%.17g m"
center = ["0 m", "0 m", "%.17g m"]
material = "dust"
spacing = "%.17g m"
angular_acceleration = ["0 rad/s^2", "0 rad/s^2", "%.17g rad/s^2"]
)",
                omega_stop / omega_dot, period / 6.0, period, phi, r0, period, 0.5 * period, dx, omega_dot);
  auto doc = config::Document::from_string(toml, "dust_cylinder.toml");
  Scene scene = read_scene(doc, "dust_cylinder.toml");
  Sph sph = make_sph(scene);
  Particles p = initial_particles(scene, sph);
  const FillingFactor& ff = *std::get_if<FillingFactor>(&*sph.solids()[0].porosity);
  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  SpinUpRun run;
  run.particles = p.n;
  const double t_end = omega_stop / omega_dot;
  double t = 0.0;
  for (; t < t_end; ++run.steps) {
    t += in.step(t_end - t, Criterion::end_time).dt;
    if (run.steps % 10 != 0) continue;
    int inner = 0, failed = 0;
    double L = 0, I = 0, P_sum = 0, vm_sum = 0, rho_sum = 0;
    for (std::size_t i = 0; i < p.n; ++i) {
      const double x = p.var(X)[i], y = p.var(Y)[i], r2 = x * x + y * y;
      L += p.mass[i] * (x * p.var(VY)[i] - y * p.var(VX)[i]);
      I += p.mass[i] * r2;
      if (r2 > 0.09 * r0 * r0) continue;
      ++inner;
      const double rho = p.var(RHO)[i];
      const SolidState st = sph.solid_state(p, p.state.data(), i, rho);
      const auto& S = st.S;
      const double vm =
          std::sqrt(1.5 * (S[0] * S[0] + S[1] * S[1] + S[2] * S[2]) + 3.0 * (S[3] * S[3] + S[4] * S[4] + S[5] * S[5]));
      const bool at_yield = vm >= (1 - 1e-6) * st.yield;
      const bool at_tension = st.eos.pressure <= ff_tensile_strength(ff, rho / ff.matrix_density) * (1 - 1e-9);
      failed += at_yield || at_tension;
      P_sum += st.eos.pressure, vm_sum += vm, rho_sum += rho;
    }
    const double omega = L / I;
    if (run.omega_half == 0.0 && omega >= omega_half) {
      const double nu = dust_at(ff, phi).nu;
      const double s = rho_sum / inner * omega * omega * r0 * r0 * (3 - 2 * nu) / (8 * (1 - nu));
      run.omega_half = omega;
      run.pressure_error = (P_sum / inner) / (-(2 + 2 * nu) * s / 3) - 1;
      run.von_mises_error = (vm_sum / inner) / ((1 - 2 * nu) * s) - 1;
    }
    if (2 * failed >= inner) {
      run.omega = omega;
      return run;
    }
  }
  return run;  // omega = 0: no onset before omega_stop
}

// One spin-up's figures against Geretshauser et al. 2013's Table 1 (their
// theory and simulated critical spins).
void print_run(double phi, double omega_dot, const SpinUpRun& run, const Critical& c, double theory,
               double simulation) {
  std::printf(
      "dust cylinder phi %.2f, omega_dot %g/s^2: %zu particles, %d steps: onset at omega %.4g/s; model's "
      "closed form %.4g/s (von Mises %.4g, tension %.4g); Geretshauser et al. 2013: theory %.4g, "
      "simulation %.4g. At omega %.4g/s the centre's pressure and von Mises stress are off the "
      "plane-strain solution's by %+.3e and %+.3e\n",
      phi, omega_dot, run.particles, run.steps, run.omega, c.omega(), c.shear, c.tensile, theory, simulation,
      run.omega_half, run.pressure_error, run.von_mises_error);
}

}  // namespace

// The spun-up dust cylinder of Geretshauser et al. (2013), section 3.3 and
// Table 1 (phi_i = 0.15, omega_dot = 1/s^2), as a long cylinder (periodic
// along its axis; theirs was 60 cm long), 8 particles per radius, with
// Monaghan's artificial stress (0.3): the whole body is in tension, and
// without it the particles clump (the tensile instability) and the body
// fails at 8.32/s. Reference: their simulation's 9.64/s; measured 10.77/s
// (+11.7 %), asserted within 1.5 times that miss (17.5 %). Reported: their
// eqs 8-9 (9.52/s, which CalibrationGivesThePublishedCriticalSpin
// reproduces) and the model's own closed form at the centre (model_onset:
// the linear plane-strain stresses with the 3-D von Mises stress and
// pressure, 12.72/s), later than eq 9 because eq 9 has (3 - 4 nu) where
// that von Mises stress gives (3 - 2 nu)(1 - 2 nu). The run fails before that closed form because its centre
// stresses grow faster than the linear solution's: at half the closed
// form's onset its pressure and von Mises stress are 10 % and 14 % above
// it (asserted within 1.5 times: a regression guard; without the
// artificial stress 4 % and 7 %; at 10 per radius without it 1.2 % and
// 0.1 % at 3.8/s). Why they grow faster is not settled: the artificial
// stress, the resolution and the dilation's softening of K(phi) each
// contribute, and their sum is not yet separated.
TEST(DustCylinderValidation, SpinUpFailsWhereTheStressReachesTheStrength) {
  const FillingFactor m;
  const double phi = 0.15, omega_dot = 1.0;
  const Critical c = model_onset(m, phi, 0.1);
  const SpinUpRun run = spin_up_to_failure(phi, omega_dot, 8.0, 0.5 * c.omega(), 1.3 * c.omega());
  print_run(phi, omega_dot, run, c, 9.52, 9.64);
  ASSERT_GT(run.omega, 0.0) << "no onset up to 1.3 times the closed form's " << c.omega();
  rubble::samples::ValidationRecord record("rotating_dust_cylinder", "8 particles per radius (2,080), long cylinder");
  record.near("critical spin at phi = 0.15 (1/s)", run.omega, 9.64, 0.175 * 9.64,
              "Geretshauser et al. 2013 Table 1, simulation:");
  record.report("critical spin at phi = 0.15 (1/s)", run.omega, "Geretshauser et al. 2013 Table 1, theory: 9.52");
  record.report("critical spin at phi = 0.15 (1/s)", run.omega, "the model's linear closed form: 12.72");
  record.below("centre pressure over the plane-strain solution's, less 1, at half the closed form's onset",
               std::fabs(run.pressure_error), 0.155, "measured 0.103:");
  record.below("centre von Mises stress over the plane-strain solution's, less 1, at half the closed form's onset",
               std::fabs(run.von_mises_error), 0.21, "measured 0.141:");
}

// The same spin-up at Table 1's next filling factor, phi_i = 0.25 (omega_dot
// = 1/s^2): their simulation failed at 9.86/s, 69 % of their eqs 8-9's
// 14.3/s, which they trace to density waves that rarefy the material (their
// section 3.3). Reference: that simulated 9.86/s. Measured 11.86/s (+20.3 %,
// 2026-12-25; 37,220 steps, 15 min on one core), asserted within 1.5 times
// that miss (30.4 %). Like theirs, the run fails well before the closed
// form (the model's 19.12/s; their eqs 8-9 give 14.3/s), and its centre
// stresses at half the closed form are far off the plane-strain solution
// (pressure +24 %, von Mises stress +259 %): reported, not asserted, since
// which of the density waves, the artificial stress and the resolution sets
// them is not separated (docs/validation.md).
TEST(DustCylinderValidation, QuarterFilledCylinderFailsBelowItsClosedForm) {
  const FillingFactor m;
  const double phi = 0.25, omega_dot = 1.0;
  const Critical c = model_onset(m, phi, 0.1);
  const SpinUpRun run = spin_up_to_failure(phi, omega_dot, 8.0, 0.5 * c.omega(), 1.3 * c.omega());
  print_run(phi, omega_dot, run, c, 14.3, 9.86);
  ASSERT_GT(run.omega, 0.0) << "no onset up to 1.3 times the closed form's " << c.omega();
  rubble::samples::ValidationRecord record("rotating_dust_cylinder_025",
                                           "8 particles per radius (2,080), long cylinder");
  record.near("critical spin at phi = 0.25 (1/s)", run.omega, 9.86, 0.304 * 9.86,
              "Geretshauser et al. 2013 Table 1, simulation:");
  record.report("critical spin at phi = 0.25 (1/s)", run.omega, "Geretshauser et al. 2013 Table 1, theory: 14.3");
  record.report("critical spin at phi = 0.25 (1/s)", run.omega, "the model's linear closed form: 19.12");
  record.report("centre pressure over the plane-strain solution's, less 1, at half the closed form's onset",
                run.pressure_error, "");
  record.report("centre von Mises stress over the plane-strain solution's, less 1, at half the closed form's onset",
                run.von_mises_error, "");
}
