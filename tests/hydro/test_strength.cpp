// SPDX-License-Identifier: GPL-3.0-or-later
// Solid-body physics in the SPH solver: elastic waves at the P-wave speed,
// the yield limiter, damage bounds, pre-damaged rock as a fluid, effect
// selection, and the hard cases (hypervelocity impact into porous,
// fracturing, nearly cohesionless rock).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "../support/step_log.hpp"
#include "../support/temp_dir.hpp"
#include "rubble/core/random.hpp"
#include "rubble/hydro/problems.hpp"
#include "rubble/hydro/scene.hpp"
#include "rubble/hydro/simulation.hpp"

using namespace rubble;
using namespace rubble::hydro;

namespace {

Scene scene_of(const std::string& text) {
  auto doc = config::Document::from_string(text, "solid.toml");
  return read_scene(doc, "solid.toml");
}

// A laterally periodic column of rock (uniaxial strain), L long.
std::string column(int cells, const std::string& strength, const std::string& extra = "") {
  const double L = 1.0, dx = L / cells, W = 10 * dx;  // three supports across at the solid eta 1.5
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"(
[run]
end_time = 1
[physics]
viscosity_alpha = 0
viscosity_beta = 0
%s
[boundaries]
periodic_x = true
periodic_y = true
periodic_z = true
box_min = [0, 0, 0]
box_max = [%.17g, %.17g, %.17g]
[materials.rock]
eos = "murnaghan"
rho0 = 2700
K0 = "50 GPa"
n = 4
%s
[bodies.column]
shape = "box"
size = [%.17g, %.17g, %.17g]
center = [%.17g, %.17g, %.17g]
material = "rock"
spacing = %.17g
)",
                extra.c_str(), L, W, W, strength.c_str(), L, W, W, L / 2, W / 2, W / 2, dx);
  return buf;
}

const char* kElastic = R"(
[materials.rock.strength]
model = "von_mises"
shear_modulus = "25 GPa"
cohesion = "1000 GPa"
)";

}  // namespace

// Reference: the longitudinal (P) wave speed of an elastic solid in uniaxial
// strain, c_p = sqrt((K + 4 mu / 3) / rho) (e.g. Kolsky 1963). A standing
// wave v_x = A sin(2 pi x / L) in a periodic column has the velocity mode
// A cos(2 pi c t / L); its zero crossings are L/(4c) and 3L/(4c). The bulk
// speed sqrt(K / rho) is 22 % lower, so a missing shear term cannot pass.
// The stress work is in the energy equation: total energy is conserved.
TEST(Strength, ElasticWaveTravelsAtThePWaveSpeed) {
  problems::ElasticColumn col = problems::elastic_wave(120);
  Sph sph(col.settings, col.materials, col.solids);
  Particles& p = col.particles;
  ASSERT_GE(p.layout[Field::stress], 0);
  const double cp = col.wave_speed, L = col.length;
  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  const double E0 = totals(p, p.state.data()).total_energy();
  double t = 0, a_prev = problems::standing_wave_mode(p, L), t_end = 0.8 * L / cp;
  std::vector<double> zeros;
  double max_drift = 0;
  while (t < t_end) {
    double dt = in.step(t_end - t, Criterion::end_time).dt;
    double a = problems::standing_wave_mode(p, L);
    if ((a_prev > 0) != (a > 0)) zeros.push_back(t + dt * a_prev / (a_prev - a));
    a_prev = a;
    t += dt;
    max_drift = std::max(max_drift, std::fabs(totals(p, p.state.data()).total_energy() - E0));
  }
  ASSERT_EQ(zeros.size(), 2u);
  const double c = L / (2.0 * (zeros[1] - zeros[0]));
  std::printf(
      "P wave: measured %.2f m/s, sqrt((K + 4 mu/3)/rho) = %.2f m/s (%+.4f %%), first zero %+.4f %%; energy drift "
      "%.3e of %.3e J\n",
      c, cp, 100 * (c / cp - 1), 100 * (zeros[0] / (L / (4.0 * cp)) - 1), max_drift, E0);
  // measured with the solid default eta = 1.5 (problems::elastic_wave):
  // speed -0.0118 %, first zero +0.0120 %, energy drift 1.54e-4 of the
  // energy; the bounds are 1.5 times those. (At eta = 1.3 the speed was
  // -1.73 %: Wendland C2's lattice sums, docs/decisions.md.)
  EXPECT_NEAR(c / cp, 1.0, 1.8e-4) << "measured " << c << " m/s, P-wave speed " << cp << " m/s";
  EXPECT_NEAR(zeros[0], L / (4.0 * cp), 1.8e-4 * L / (4.0 * cp));
  EXPECT_LT(max_drift, 2.3e-4 * E0) << "energy drift " << max_drift << " of " << E0 << " J";
}

// Convergence of the same wave with resolution (reference: linear
// elasticity, v_x = A sin(kx) cos(c_p k t)): the relative L2 error of v_x at
// t = 0.8 L/c_p, default kernel (Wendland C2) at the solid default eta.
// Measured: 3.185e-2 at 30 cells per wavelength, 6.633e-3 at 60 (order 2.3),
// 4.2e-4 at 120 (docs/performance.md); at eta = 1.3 the same runs gave 8.2e-2,
// 6.4e-2 and 5.9e-2 (no convergence). Asserted: the error falls from 30 to 60
// by at least a factor 3 (a first-order or stalled scheme would not), and the
// 60-cell error is within 1.5 times its measure and below 2 %.
TEST(Strength, ElasticWaveConvergesWithTheDefaultKernel) {
  double err[2];
  const int cells[2] = {30, 60};
  for (int k = 0; k < 2; ++k) {
    problems::ElasticColumn col = problems::elastic_wave(cells[k]);
    ASSERT_EQ(col.settings.kernel, SphSettings{}.kernel);
    Sph sph(col.settings, col.materials, col.solids);
    LeapfrogIntegrator in(sph, col.particles);
    in.start(0.0);
    const double t_end = 0.8 * col.length / col.wave_speed;
    double t = 0;
    while (t < t_end) t += in.step(t_end - t, Criterion::end_time).dt;
    err[k] = problems::elastic_wave_error(col, t);
    std::printf("elastic wave, %d cells per wavelength, eta %.2f: L2 error of v_x %.4e\n", cells[k], col.settings.eta,
                err[k]);
  }
  EXPECT_LT(err[1], err[0] / 3) << "30 cells: " << err[0] << ", 60 cells: " << err[1];
  EXPECT_LT(err[1], 1.5 * 6.633e-3);
  EXPECT_LT(err[1], 0.02);
}

// The yield limiter: after every step sqrt(3 J2) <= Y(p, D) for every
// particle, von Mises and Collins, leapfrog and ARKODE, in a column driven
// far beyond yield (strain amplitude 1e-3, Y = 1 MPa).
TEST(Strength, YieldLimiterHoldsAfterEveryStep) {
  const char* models[] = {R"(
[materials.rock.strength]
model = "von_mises"
shear_modulus = "25 GPa"
cohesion = "1 MPa"
)",
                          R"(
[materials.rock.strength]
model = "collins"
shear_modulus = "25 GPa"
cohesion = "1 MPa"
friction_angle_intact = "40 deg"
friction_angle_damaged = "30 deg"
yield_max = "1 GPa"
)"};
  for (const char* model : models)
    for (const char* integrator : {"leapfrog", "arkode"}) {
      Scene sc = scene_of(column(40, model, std::string("[numerics]\nintegrator = \"") + integrator + "\""));
      Sph sph = make_sph(sc);
      Particles p = initial_particles(sc, sph);
      const double cp = std::sqrt((50e9 + 4.0 / 3.0 * 25e9) / 2700.0);
      for (std::size_t i = 0; i < p.n; ++i) p.var(VX)[i] = 1e-3 * cp * std::sin(2 * 3.14159265358979 * p.var(X)[i]);
      auto in = make_integrator(sc, sph, p);
      in->start(0.0);
      double t = 0, t_end = 0.5 / cp, worst = 0, max_j2 = 0;
      int steps = 0;
      while (t < t_end) {
        t += in->step(t_end - t, Criterion::end_time).dt;
        ++steps;
        for (std::size_t i = 0; i < p.n; ++i) {
          const double sxx = p.var(p.layout[Field::stress])[i], syy = p.var(p.layout[Field::stress] + 1)[i],
                       szz = -(sxx + syy);
          const double sxy = p.var(p.layout[Field::stress] + 2)[i], sxz = p.var(p.layout[Field::stress] + 3)[i],
                       syz = p.var(p.layout[Field::stress] + 4)[i];
          const double j2 = 0.5 * (sxx * sxx + syy * syy + szz * szz) + sxy * sxy + sxz * sxz + syz * syz;
          const SolidState st = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]);
          worst = std::max(worst, std::sqrt(3 * j2) - st.yield * (1 + 1e-12));
          max_j2 = std::max(max_j2, std::sqrt(3 * j2));
        }
      }
      EXPECT_LE(worst, 0.0) << model << integrator;
      EXPECT_GT(max_j2, 0.5e6) << "the column never reached yield: " << integrator;  // the test drives plasticity
      EXPECT_GT(steps, 10);
    }
}

namespace {
// A basalt block pulled apart uniformly (v = rate (x - c)).
std::string expanding_block(double initial_damage, const std::string& extra_material = "") {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"(
[run]
end_time = 1
seed = 7
[materials.rock]
base = "basalt"
[materials.rock.strength]
model = "collins"
cohesion = "10 MPa"
[materials.rock.fracture]
model = "grady_kipp"
initial_damage = %.17g
%s
[bodies.block]
shape = "box"
size = [1, 1, 1]
material = "rock"
spacing = 0.1
)",
                initial_damage, extra_material.c_str());
  return buf;
}
}  // namespace

// Matter that has come apart or turned to vapour holds no shear stress
// (eos.hpp's shear_free): a Tillotson nylon block with von Mises strength,
// every particle given a deviatoric stress of 10 MPa (below its 50 MPa
// yield), evaluated at four states. Intact at rho0 and at 0.97 rho0
// (above its rho_limit 0.95) it keeps Y = 50 MPa and the stress; cavitated
// at 0.9 rho0 (no pressure either) and vapour at 0.5 rho0 with u above
// E_cv (2.4 MJ/kg) its yield is zero and so is the limited stress.
TEST(Strength, CavitatedAndVaporisedMatterHoldsNoShearStress) {
  Scene sc = scene_of(R"(
[run]
end_time = 1
[materials.nylon]
base = "nylon"
rho_limit = 0.95
[materials.nylon.strength]
model = "von_mises"
shear_modulus = "1.1 GPa"
cohesion = "50 MPa"
[bodies.block]
shape = "box"
size = [1, 1, 1]
material = "nylon"
spacing = 0.25
)");
  Sph sph = make_sph(sc);
  Particles p = initial_particles(sc, sph);
  const int S = p.layout[Field::stress];
  for (std::size_t i = 0; i < p.n; ++i) p.var(S)[i] = 10e6, p.var(S + 1)[i] = -10e6;  // sqrt(3 J2) = 17.3 MPa
  struct Case {
    const char* what;
    double rho_over_rho0, u, yield;
  };
  const Case cases[] = {{"intact at rho0", 1.0, 1e3, 50e6},
                        {"intact above rho_limit", 0.97, 1e3, 50e6},
                        {"cavitated below rho_limit", 0.9, 1e3, 0.0},
                        {"vapour above E_cv", 0.5, 3e6, 0.0}};
  for (const Case& c : cases) {
    const std::size_t i = 0;
    p.var(U)[i] = c.u;
    const SolidState st = sph.solid_state(p, p.state.data(), i, c.rho_over_rho0 * 1185.0);
    EXPECT_EQ(st.yield, c.yield) << c.what;
    const double sxx = c.yield > 0 ? 10e6 : 0.0;
    EXPECT_EQ(st.S[0], sxx) << c.what << ": the limited stress";
  }
}

// Damage under tension (Grady-Kipp, Benz & Asphaug 1995): in [0, 1],
// never decreasing, never above (n_active / n_flaws); activated flaws never
// decrease; a block pulled apart at 100 /s breaks; fully damaged material
// carries no tension and no shear.
TEST(Strength, DamageIsBoundedMonotoneAndRemovesTension) {
  Scene sc = scene_of(expanding_block(0.0));
  Sph sph = make_sph(sc);
  Particles p = initial_particles(sc, sph);
  ASSERT_TRUE(p.has_flaws());
  const double rate = 100.0;
  for (std::size_t i = 0; i < p.n; ++i)
    for (int d = 0; d < 3; ++d) p.var(VX + d)[i] = rate * p.var(X + d)[i];
  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  // Particle order stays fixed (no re-sort here), so index i is one particle throughout.
  std::vector<double> prev(p.n, 0.0);
  std::vector<std::int32_t> prev_active(p.n, 0);
  double t = 0, t_end = 2e-4;
  while (t < t_end) {
    t += in.step(t_end - t, Criterion::end_time).dt;
    for (std::size_t i = 0; i < p.n; ++i) {
      double D = sph.damage(p, p.state.data(), i);
      ASSERT_GE(D, 0.0);
      ASSERT_LE(D, 1.0);
      ASSERT_GE(D, prev[i]) << "damage decreased at particle " << i;
      ASSERT_GE(p.active_flaws[i], prev_active[i]);
      ASSERT_LE(p.active_flaws[i], static_cast<std::int32_t>(p.flaw_count(i)));
      ASSERT_LE(D, static_cast<double>(p.active_flaws[i]) / p.flaw_count(i) * (1 + 1e-12));
      prev[i] = D;
      prev_active[i] = p.active_flaws[i];
      if (D >= 1.0) {
        SolidState st = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]);
        for (int c = 0; c < 3; ++c) ASSERT_LE(st.sigma[static_cast<std::size_t>(c)], 0.0) << "tension in broken rock";
        for (int c = 3; c < 6; ++c) ASSERT_EQ(st.sigma[static_cast<std::size_t>(c)], 0.0) << "shear in broken rock";
      }
    }
  }
  std::size_t broken = 0;
  for (std::size_t i = 0; i < p.n; ++i) broken += prev[i] >= 1.0;
  EXPECT_GT(broken, p.n / 2) << "a block pulled apart at 100 /s should break";
}

// Fully damaged rock is a fluid that carries no tension: with D = 1 and a
// deviatoric stress set to anything, the accelerations, energy and density
// rates equal those of the same rock without strength wherever p >= 0.
TEST(Strength, PredamagedRockIsAFluid) {
  Scene solid = scene_of(expanding_block(1.0));
  // (the fluid at the solid scene's default eta, so that h is the same)
  Scene fluid = scene_of(R"(
[run]
end_time = 1
seed = 7
[numerics]
eta = 1.5
[materials.rock]
base = "basalt"
[bodies.block]
shape = "box"
size = [1, 1, 1]
material = "rock"
spacing = 0.1
)");
  Sph ss = make_sph(solid), sf = make_sph(fluid);
  Particles ps = initial_particles(solid, ss), pf = initial_particles(fluid, sf);
  ASSERT_EQ(ps.n, pf.n);
  for (std::size_t i = 0; i < ps.n; ++i) {
    double v[3] = {std::sin(7.0 * i), std::cos(3.0 * i), std::sin(1.0 + i)};
    for (int d = 0; d < 3; ++d) ps.var(VX + d)[i] = pf.var(VX + d)[i] = 50 * v[d];
    ps.var(U)[i] = pf.var(U)[i] = 1e6;  // p > 0 everywhere
    for (int c = 0; c < 5; ++c) ps.var(ps.layout[Field::stress] + c)[i] = 1e8 * std::sin(3.0 * i + c);
  }
  std::vector<double> ds(ps.state.size()), df(pf.state.size());
  ss.derivatives(ps, ps.state.data(), ds.data());
  sf.derivatives(pf, pf.state.data(), df.data());
  for (std::size_t i = 0; i < ps.n; ++i) ASSERT_GT(sf.pressure()[i], 0.0);
  const std::size_t n = ps.n;
  for (int v : {VX, VY, VZ, RHO, U}) {
    double scale = 0;
    for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::fabs(df[v * n + i]));
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_NEAR(ds[v * n + i], df[v * n + i], 1e-12 * scale) << var_name(ps.layout, v) << " of particle " << i;
  }
}

// Effect selection: a fluid scene carries the nine base variables and no
// solid work array; strength adds S (5 blocks) and the stress and gradient
// arrays, fracture the damage and the flaws, porosity the distention; the
// run log's field list says so.
TEST(Strength, FluidScenesAllocateNoSolidFields) {
  Scene fluid = scene_of(column(20, ""));
  Scene solid = scene_of(column(20, kElastic));
  Sph sf = make_sph(fluid), ss = make_sph(solid);
  Particles pf = initial_particles(fluid, sf), ps = initial_particles(solid, ss);
  EXPECT_EQ(pf.layout.nvar, NVAR);
  EXPECT_EQ(pf.layout[Field::stress], -1);
  EXPECT_EQ(pf.layout[Field::damage], -1);
  EXPECT_EQ(pf.layout[Field::distention], -1);
  EXPECT_FALSE(pf.has_flaws());
  EXPECT_EQ(ps.layout.nvar, NVAR + 5);
  std::vector<double> d(pf.state.size());
  sf.derivatives(pf, pf.state.data(), d.data());
  d.assign(ps.state.size(), 0.0);
  ss.derivatives(ps, ps.state.data(), d.data());
  // sigma/rho^2 (6), the velocity gradient (9) and its correction-matrix sums (6).
  EXPECT_DOUBLE_EQ(ss.bytes_per_particle() - sf.bytes_per_particle(), (6 + 9 + 6) * 8.0);
  EXPECT_DOUBLE_EQ(ps.bytes_per_particle() - pf.bytes_per_particle(), 5 * 8.0);
  EXPECT_EQ(sf.effects().fields().find("DeviatoricStress"), std::string::npos);
  EXPECT_NE(ss.effects().fields().find("DeviatoricStress"), std::string::npos);
  EXPECT_EQ(ss.effects().fields().find("Damage"), std::string::npos);
  Scene all = scene_of(expanding_block(0.0, "[materials.rock.porosity]\nmodel = \"p_alpha\"\nalpha0 = 1.5\n"));
  Sph sa = make_sph(all);
  Particles pa = initial_particles(all, sa);
  EXPECT_EQ(pa.layout.nvar, NVAR + 7);
  EXPECT_TRUE(pa.has_flaws());
  EXPECT_NE(sa.effects().fields().find("Distention"), std::string::npos);
  EXPECT_NE(sa.effects().describe().find("porosity (P-alpha)"), std::string::npos);
  // Every particle starts at alpha0 and with the bulk density rho0 / alpha0.
  for (std::size_t i = 0; i < pa.n; ++i) {
    EXPECT_DOUBLE_EQ(pa.var(pa.layout[Field::distention])[i], 1.5);
    EXPECT_DOUBLE_EQ(pa.var(RHO)[i], 2860.0 / 1.5);
  }
}

namespace fs = std::filesystem;

// Hard cases: the shipped porous kinetic-impactor scene, coarsened,
// at 6 and 10 km/s, head-on and at 45 degrees, with alpha0 = 2 (50 %
// porosity; P-alpha and epsilon-alpha) and a cohesion of 1 kPa, and a fully
// pre-damaged target, run for
// nine crossing times of the impactor (2 r / v = 0.33 ms at 6 km/s). Each
// must finish without a non-finite value or a collapse of dt (every step
// above 1/10 of the first), conserve energy to 1 %, and keep damage in [0, 1]
// and the distention in [1, alpha0].
TEST(StrengthHardCase, HypervelocityImpactsIntoPorousFracturingRockStayStable) {
  // alpha_below: the smallest distention must fall below this. P-alpha
  // crushes the pores near the crater (alpha < 1.05). Epsilon-alpha with
  // kappa ~ 1 keeps the matrix at rho0 along its exponential branch, so the
  // porous rock compacts without building pressure and flows aside instead
  // of being crushed (measured: 1.58); the check there asks only that
  // compaction happened (alpha < 0.9 alpha0).
  struct Case {
    const char* name;
    std::vector<std::string> sets;
    double alpha_below = 1.05;
  };
  const std::vector<Case> cases = {
      {"6 km/s head-on, 50 % porous, 1 kPa", {}},
      {"10 km/s at 45 deg, 50 % porous, 1 kPa, compaction damage",
       {"bodies.impactor.impact.speed=10 km/s", "bodies.impactor.impact.angle=45 deg",
        "materials.target.porosity.compaction_damage=true"}},
      {"6 km/s, pre-damaged, not porous",
       {"materials.target.fracture.initial_damage=1", "materials.target.porosity.porosity=0"}},
      {"6 km/s head-on, 50 % porous epsilon-alpha, 1 kPa",
       {"materials.target.porosity.model=epsilon_alpha", "materials.target.porosity.eps_e=-1e-4",
        "materials.target.porosity.kappa=0.98", "materials.target.porosity.alpha_x=1.5"},
       1.8},
  };
  for (const auto& c : cases) {
    auto file = fs::path(RUBBLE_SOURCE_DIR) / "workflows/scenes/kinetic_impactor_porous.toml";
    auto doc = config::Document::from_file(file);
    std::vector<std::string> sets = {"bodies.target.spacing=1 m",
                                     "bodies.impactor.spacing=0.5 m",
                                     "run.end_time=3 ms",
                                     "output.every=1.5 ms",
                                     "materials.target.porosity.porosity=0.5",
                                     "materials.target.strength.cohesion=1 kPa"};
    sets.insert(sets.end(), c.sets.begin(), c.sets.end());
    for (const auto& s : sets) doc.apply_override(s);
    Scene scene = read_scene(doc, file);
    auto dir = samples::temp_dir("rubble_hard");
    RunOptions o;
    o.out_dir = dir;
    RunSummary s = run_scene(scene, doc, o);
    EXPECT_EQ(s.end, RunEnd::finished) << c.name;
    EXPECT_DOUBLE_EQ(s.time, 3e-3) << c.name;
    const samples::StepLog log = samples::read_step_log(dir / "steps.csv");
    std::printf("%s: %d steps, dt %.3e .. min %.3e, energy change %+.2e\n", c.name, log.rows, log.dt_first, log.dt_min,
                (log.e_last - log.e0) / log.e0);
    EXPECT_GT(log.dt_min, 0.1 * log.dt_first) << c.name;
    EXPECT_LT(std::fabs(log.e_last - log.e0) / log.e0, 1e-2) << c.name;
    StateFile st = read_state(dir / "state_0002.h5", scene);
    Sph sph = make_sph(scene);
    const Particles& p = st.particles;
    const double alpha0 = scene.materials[1].solid.alpha0();
    for (double v : p.state) ASSERT_TRUE(std::isfinite(v)) << c.name;
    double min_alpha = alpha0;
    for (std::size_t i = 0; i < p.n; ++i) {
      double D = sph.damage(p, p.state.data(), i);
      ASSERT_GE(D, 0.0);
      ASSERT_LE(D, 1.0);
      if (p.layout[Field::distention] >= 0 && p.material[i] == 1) {
        ASSERT_GE(p.var(p.layout[Field::distention])[i], 1.0);
        ASSERT_LE(p.var(p.layout[Field::distention])[i], alpha0);
        min_alpha = std::min(min_alpha, p.var(p.layout[Field::distention])[i]);
      }
    }
    if (alpha0 > 1.0) {
      EXPECT_LT(min_alpha, c.alpha_below) << c.name << ": the impact should compact the pores near the crater";
    }
    fs::remove_all(dir);
  }
}

// The macro-porous beta target (solid basalt boulders filling 30 % of a
// 30 m half-sphere, workflows/scenes/beta_structures/macro_porous.toml) at
// a 2 m spacing struck by the 1 m aluminium sphere at a quarter of it
// (0.5 m): particle masses 68 times apart. With the continuity equation
// over the neighbours' masses the impactor's particles, whose kernels hold
// at most one or two target particles, are driven to zero density as the
// crater opens, and their h over the whole body: 757 neighbours at 3.2 ms
// (checked here: more than 500), 2,160 (the whole body) by 4 ms, and the
// step falls to 0.016 of the first by 20 ms (15,466 steps against 894).
// Before cavitated matter lost its shear stress the yield stress's work on
// those particles also broke the energy budget (+0.59 at 3.2 ms) and the
// step fell to 1e-14 s at 3.95 ms; now the mass form keeps the energy to
// 8.4e-4 but not the neighbour counts.
// The scene's automatic choice takes the neighbours' volumes at that mass
// ratio, and the run must reach its 20 ms with every step above 1e-3 of
// the first (the stall criterion), energy to 1.3e-3 and at most 111
// neighbours (measured: 0.742 of the first step, +8.76e-4, 74).
TEST(StrengthHardCase, LightImpactorParticlesAmongHeavyTargetParticlesStayStable) {
  auto run = [](const std::string& continuity, const std::string& end) {
    auto file = fs::path(RUBBLE_SOURCE_DIR) / "workflows/scenes/beta_structures/macro_porous.toml";
    auto doc = config::Document::from_file(file);
    for (const std::string& o : std::vector<std::string>{"bodies.target.spacing=2 m", "bodies.impactor.spacing=0.5 m",
                                                         "run.end_time=" + end, "output.every=" + end})
      doc.apply_override(o);
    if (!continuity.empty()) doc.apply_override("numerics.continuity=" + continuity);
    Scene scene = read_scene(doc, file);
    auto dir = samples::temp_dir("rubble_light");
    RunOptions o;
    o.out_dir = dir;
    RunSummary s = run_scene(scene, doc, o);
    EXPECT_EQ(s.end, RunEnd::finished) << continuity;
    const samples::StepLog log = samples::read_step_log(dir / "steps.csv");
    Sph sph = make_sph(scene);
    sph.adapt_to(read_state(s.last_state, scene).particles);
    fs::remove_all(dir);
    const double de = (log.e_last - log.e0) / log.e0;
    std::printf(
        "macro-porous, 2 m target, 0.5 m impactor, continuity %s, to %s: %d steps, smallest step %.3f of "
        "the first, energy change %+.3e, most neighbours %.0f; %s\n",
        continuity.empty() ? "(automatic)" : continuity.c_str(), end.c_str(), log.rows, log.dt_min / log.dt_first, de,
        log.neighbours_max, sph.effects().describe().c_str());
    return std::tuple{log, de, sph.effects().volume_continuity};
  };
  const auto [lg, de, volume] = run("", "20 ms");
  EXPECT_TRUE(volume) << "masses 68 times apart should take the volume form";
  EXPECT_GT(lg.dt_min, 1e-3 * lg.dt_first) << "the step stalled";
  EXPECT_LT(std::fabs(de), 1.3e-3) << "energy change";
  EXPECT_LE(lg.neighbours_max, 111.0) << "a particle's support spread";
  const auto [lg_m, de_m, volume_m] = run("mass", "3.2 ms");
  EXPECT_FALSE(volume_m);
  EXPECT_GT(lg_m.neighbours_max, 500.0) << "the mass form no longer shows the runaway this test guards against";
}

// The laboratory scene (Nakamura & Fujiwara 1991, the shipped 1.5 mm
// spacing, 47,453 particles) to 9 us: the nylon projectile's jetted
// particles fall to a few per cent of its density. While they kept the
// 50 MPa von Mises yield stress its work on them (S/rho^2) heated them past
// complete vaporisation and the total energy grew by +0.83 by 9.1 us (+0.29
// at half the Courant number: not an error of the step). Cavitated and
// vaporised matter holding no shear stress, energy is conserved (the scene
// has no energy source): measured +1.46e-4; bound 2e-4.
TEST(StrengthHardCase, LaboratoryProjectileKeepsTheEnergyBudget) {
  auto file = fs::path(RUBBLE_SOURCE_DIR) / "workflows/scenes/nakamura_fujiwara_1991.toml";
  auto doc = config::Document::from_file(file);
  for (const char* o : {"run.end_time=9 us", "output.every=9 us"}) doc.apply_override(o);
  Scene scene = read_scene(doc, file);
  auto dir = samples::temp_dir("rubble_nf91");
  RunOptions o;
  o.out_dir = dir;
  RunSummary s = run_scene(scene, doc, o);
  EXPECT_EQ(s.end, RunEnd::finished);
  const samples::StepLog log = samples::read_step_log(dir / "steps.csv");
  fs::remove_all(dir);
  const double de = (log.e_last - log.e0) / log.e0;
  std::printf("Nakamura & Fujiwara scene to 9 us: %d steps, energy change %+.3e, most neighbours %.0f\n", log.rows, de,
              log.neighbours_max);
  EXPECT_LT(std::fabs(de), 2e-4) << "energy change";
}

// A spinning elastic cylinder in its stressed equilibrium (plane strain,
// Timoshenko & Goodier section 32; problems::spinning_cylinder) turned
// through a quarter revolution: the radial and hoop stresses must stay on
// the analytic solution in the interior (r < 0.75 R) and the motion must stay
// a rigid rotation. The Cartesian components of S change completely over a
// quarter turn (S_xx and S_yy of a particle swap), so wrong rotation terms
// in the Jaumann rate move sigma_r and sigma_theta by their difference, about
// 60 % of the centre stress.
TEST(Strength, SpinningCylinderKeepsTheAnalyticStresses) {
  // A quarter turn with the leapfrog; returns the steps it took.
  auto quarter_turn = [](problems::SpinningCylinder& c, Sph& sph) {
    LeapfrogIntegrator in(sph, c.particles);
    in.start(0.0);
    const double t_end = 0.25 * 2 * 3.14159265358979323846 / c.omega;
    int steps = 0;
    for (double t = 0; t < t_end; ++steps) t += in.step(t_end - t, Criterion::end_time).dt;
    return steps;
  };
  problems::SpinningCylinder c5 = problems::spinning_cylinder(5);  // the coarser run of the convergence check
  Sph s5(c5.settings, c5.materials, c5.solids);
  quarter_turn(c5, s5);
  const double coarse = problems::spinning_cylinder_errors(c5, s5)[0];
  problems::SpinningCylinder cyl = problems::spinning_cylinder(10);
  Sph sph(cyl.settings, cyl.materials, cyl.solids);
  const Particles& p = cyl.particles;
  const double scale = cyl.stress(0.0)[0];  // sigma_r = sigma_theta at the centre
  const auto e0 = problems::spinning_cylinder_errors(cyl, sph);
  const int steps = quarter_turn(cyl, sph);
  const auto e1 = problems::spinning_cylinder_errors(cyl, sph);
  std::printf(
      "spinning cylinder (%zu particles, %d steps to a quarter turn): rms error of sigma_r %.2e -> %.2e, "
      "sigma_theta %.2e -> %.2e (of the centre stress %.3g Pa); rms radial speed %.2e of omega R\n",
      p.n, steps, e0[0], e1[0], e0[1], e1[1], scale, e1[2]);
  std::printf("sigma_r error at 5 cells per radius %.4e, at 10 %.4e (eta %.2f)\n", coarse, e1[0], cyl.settings.eta);
  // measured at the solid default eta 1.5: 3.73e-2, 3.89e-2 and 1.90e-4
  // (at eta 1.3: 4.62e-2, 4.93e-2, 4.79e-4, and no convergence: 8.4e-2,
  // 4.6e-2, 4.5e-2 at 5, 10, 20 cells per radius, docs/performance.md);
  // bounds 1.5 times those. The sigma_r error falls from 5 to 10 cells by
  // 1.99 (order 1.0): asserted above 1.5.
  EXPECT_LT(e1[0], 5.6e-2);
  EXPECT_LT(e1[1], 5.8e-2);
  EXPECT_LT(e1[2], 2.9e-4);
  EXPECT_GT(coarse / e1[0], 1.5) << "5 cells: " << coarse << ", 10 cells: " << e1[0];
}

// Colliding elastic rings (Gray, Monaghan & Swift 2001; problems::
// colliding_rings) with Monaghan's artificial stress (eps = 0.3, n = 4): the
// rings meet, rebound and separate intact. Checked at 10 ms: the centroids
// move apart at more than a quarter of the approach speed, and no particle
// is farther than 1.25 outer radii from its ring's centroid. Without the
// artificial stress (measured, not asserted) the same run separates at 0.06
// of the approach speed and throws particles out to 1.65 outer radii (the
// tensile instability); with it, 0.34 and 1.22.
TEST(Strength, CollidingRingsReboundIntactWithArtificialStress) {
  problems::CollidingRings c = problems::colliding_rings(0.0025, 0.3);
  Sph sph(c.settings, c.materials, c.solids);
  ASSERT_TRUE(sph.effects().artificial_stress);
  Particles& p = c.particles;
  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  const double t_end = 1e-2;
  double t = 0;
  while (t < t_end) t += in.step(t_end - t, Criterion::end_time).dt;
  double cx[2] = {0, 0}, cy[2] = {0, 0}, vx[2] = {0, 0}, m[2] = {0, 0};
  for (std::size_t i = 0; i < p.n; ++i) {
    const int b = p.body[i];
    cx[b] += p.mass[i] * p.var(X)[i];
    cy[b] += p.mass[i] * p.var(Y)[i];
    vx[b] += p.mass[i] * p.var(VX)[i];
    m[b] += p.mass[i];
  }
  double r_max = 0;
  for (int b = 0; b < 2; ++b) cx[b] /= m[b], cy[b] /= m[b], vx[b] /= m[b];
  for (std::size_t i = 0; i < p.n; ++i) {
    const int b = p.body[i];
    r_max = std::max(r_max, std::hypot(p.var(X)[i] - cx[b], p.var(Y)[i] - cy[b]));
  }
  const double separation = (vx[1] - vx[0]) / (2 * c.speed);
  std::printf(
      "colliding rings at 10 ms: separation speed %.2f of the approach speed, largest radius %.2f outer radii\n",
      separation, r_max / c.r_out);
  EXPECT_GT(cx[1] - cx[0], 0.0);
  EXPECT_GT(separation, 0.25);
  EXPECT_LT(r_max, 1.25 * c.r_out);
}

// Tensor damage (Spheral style, ADRC n.d. eqs 4-5): a basalt block stretched
// along x only (v = (rate x, 0, 0)) cracks across x and not across y or z.
// Design of the load: under uniaxial strain eps the principal strains are
// sigma/E = (lambda + 2 mu)/E eps = 1.07 eps along x and lambda/E eps = 0.22 eps
// laterally (Table 1 basalt: lambda = 11.6 GPa, E = 53.1 GPa). The block's
// weakest flaw opens at (1/(k V))^(1/m) = 1.5e-4 and its n ln n-th (the
// weakest of the strongest particle) at 2.6e-4, so at rate 5/s for 120 us
// (eps = 6e-4) every flaw has opened along x and none laterally (1.3e-4),
// while cracks grow through a particle in h/c_g = 73 us. A scalar damage
// model breaks every direction alike. Checked along the way: the evolved
// T = D^(1/3) never decreases (each step adds a positive semi-definite
// increment), so neither does the largest directional damage, and the
// eigenvalues of D stay in [0, 1]; at the end a particle broken across x
// carries no tension along x.
TEST(Strength, TensorDamageOpensCracksAcrossTheTension) {
  // (at eta = 1.3, where the guard below was measured: on this 10-particle
  // block eta = 1.5 gives mean D_xx 0.324, the wider kernel's surface layer)
  std::string text = "[numerics]\neta = 1.3\n" + expanding_block(0.0);
  text.replace(text.find("model = \"grady_kipp\""), 20, "model = \"tensor\"");
  // Elastic deviatoric stress (von Mises, 1 GPa): Collins's strength vanishes
  // in tension, which would make the stress isotropic and the test moot.
  text.replace(text.find("model = \"collins\""), 17, "model = \"von_mises\"");
  text.replace(text.find("cohesion = \"10 MPa\""), 19, "cohesion = \"1 GPa\"");
  Scene sc = scene_of(text);
  Sph sph = make_sph(sc);
  ASSERT_TRUE(sph.effects().evolved.has(Field::damage_tensor));
  Particles p = initial_particles(sc, sph);
  ASSERT_GE(p.layout[Field::damage_tensor], 0);
  ASSERT_EQ(p.layout[Field::damage], -1);
  for (std::size_t i = 0; i < p.n; ++i) p.var(VX)[i] = 5.0 * p.var(X)[i];
  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  // T = D^(1/3) (the evolved tensor) must grow in the Loewner order (every
  // increment positive semi-definite) and the largest damage never fall.
  auto T_of = [&](std::size_t i) {
    Eigen::Matrix3d T;
    const double* y = p.state.data();
    auto c = [&](int k) { return y[static_cast<std::size_t>(p.layout[Field::damage_tensor] + k) * p.n + i]; };
    T << c(0), c(3), c(4), c(3), c(1), c(5), c(4), c(5), c(2);
    return T;
  };
  std::vector<std::array<double, 6>> prev(p.n, std::array<double, 6>{});
  std::vector<Eigen::Matrix3d> prev_T(p.n, Eigen::Matrix3d::Zero());
  std::vector<double> prev_D(p.n, 0.0);
  double t = 0, t_end = 1.2e-4;
  while (t < t_end) {
    t += in.step(t_end - t, Criterion::end_time).dt;
    for (std::size_t i = 0; i < p.n; ++i) {
      auto D = sph.damage_tensor(p, p.state.data(), i);
      Eigen::Matrix3d M;
      M << D[0], D[3], D[4], D[3], D[1], D[5], D[4], D[5], D[2];
      const Eigen::Matrix3d T = T_of(i);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M), inc(T - prev_T[i]);
      ASSERT_GE(es.eigenvalues()(0), -1e-12);
      ASSERT_LE(es.eigenvalues()(2), 1.0 + 1e-12);
      ASSERT_GE(inc.eigenvalues()(0), -1e-12) << "T decreased at particle " << i;
      const double Dmax = sph.damage(p, p.state.data(), i);
      ASSERT_GE(Dmax, prev_D[i] - 1e-12) << "the largest damage decreased at particle " << i;
      prev[i] = D;
      prev_T[i] = T;
      prev_D[i] = Dmax;
    }
  }
  double dxx = 0, dlat = 0;
  std::size_t broken = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    dxx += prev[i][0];
    dlat += 0.5 * (prev[i][1] + prev[i][2]);
    if (prev[i][0] > 0.999) {
      ++broken;
      SolidState st = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]);
      EXPECT_LE(st.sigma[0], 1e-3 * std::fabs(st.eos.pressure) + 1.0) << "tension across a crack";
    }
  }
  dxx /= p.n, dlat /= p.n;
  std::printf("tensor damage after uniaxial stretch: mean D_xx %.3f, mean lateral %.3f, %zu of %zu broken across x\n",
              dxx, dlat, broken, p.n);
  // Regression guard: 0.466 since the flaws see the strain from the
  // pseudo-plastic strain (ADRC n.d. eq. 4); 0.51 when they saw the principal
  // stress over E, which overstates uniaxial-strain tension by
  // (K + 4G/3)/E (1.2 for basalt) and more as the damage grows.
  EXPECT_GT(dxx, 0.45);
  EXPECT_LT(dlat, 0.2 * dxx);
}

// With the viscosity reconstruction the velocity gradient comes from the pass
// before the pair loop instead of the pair loop's own sums: Hooke's rates,
// which depend on the gradient and S only, must be the same to round-off
// (the sums run in another order), while the viscosity changes dv/dt.
TEST(Strength, ReconstructionPassGivesThePairLoopsVelocityGradient) {
  Scene sc = scene_of(expanding_block(0.0));
  auto rates = [&](bool reconstruction) {
    sc.sph.reconstruction = reconstruction;
    Sph sph = make_sph(sc);
    Particles p = initial_particles(sc, sph);
    RandomStreams rs(5);
    for (std::size_t i = 0; i < p.n; ++i) {
      auto r = rs.stream("v", p.id[i]);
      p.var(VX)[i] = 30.0 * p.var(Y)[i] - 10.0 * p.var(X)[i] + r.normal();
      p.var(VY)[i] = 20.0 * p.var(Z)[i] + r.normal();
      p.var(VZ)[i] = -15.0 * p.var(X)[i] + r.normal();
    }
    std::vector<double> dydt(p.state.size());
    sph.derivatives(p, p.state.data(), dydt.data());
    return std::make_pair(p, dydt);
  };
  const auto [p, a] = rates(false);
  const auto [q, b] = rates(true);
  ASSERT_EQ(p.n, q.n);
  const std::size_t n = p.n, s0 = static_cast<std::size_t>(p.layout[Field::stress]) * n;
  double scale = 0, diff = 0, dv = 0;
  for (std::size_t k = s0; k < s0 + 5 * n; ++k) {
    scale = std::max(scale, std::fabs(a[k]));
    diff = std::max(diff, std::fabs(a[k] - b[k]));
  }
  for (std::size_t k = VX * n; k < (VZ + 1) * n; ++k) dv = std::max(dv, std::fabs(a[k] - b[k]));
  std::printf("dS/dt with and without the reconstruction: max difference %.2e of %.2e; dv/dt differs by %.2e\n", diff,
              scale, dv);
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(diff, 1e-12 * scale);
  EXPECT_GT(dv, 0.0);
}

// ADRC n.d. eq. 4: the pseudo-plastic strain E_pp has the Jaumann rate
// (1/G) dS/dt of Hooke's law. A block in shear and rotation (v = (20 y, -5 x
// + 10 z, 8 x)) with a von Mises yield far above its stresses stays elastic,
// so E_pp = S/G at every particle and step to round-off (both start at zero
// and follow the same objective rate); with a yield 100 times lower S is
// capped (sqrt(3 J2) <= Y) while E_pp grows on past Y/G, and flaws keep
// activating from it.
TEST(Strength, PseudoPlasticStrainIsTheUnlimitedHookeStrain) {
  auto run = [](const char* yield, double& worst, double& e_ratio) {
    std::string text = expanding_block(0.0);
    text.replace(text.find("model = \"grady_kipp\""), 20, "model = \"tensor\"");
    text.replace(text.find("model = \"collins\""), 17, "model = \"von_mises\"");
    text.replace(text.find("cohesion = \"10 MPa\""), 19, std::string("cohesion = \"") + yield + "\"");
    Scene sc = scene_of(text);
    Sph sph = make_sph(sc);
    Particles p = initial_particles(sc, sph);
    const Layout& l = p.layout;
    EXPECT_GE(l[Field::plastic_strain], 0);
    for (std::size_t i = 0; i < p.n; ++i) {
      p.var(VX)[i] = 20.0 * p.var(Y)[i];
      p.var(VY)[i] = -5.0 * p.var(X)[i] + 10.0 * p.var(Z)[i];
      p.var(VZ)[i] = 8.0 * p.var(X)[i];
    }
    const double G = sc.materials[0].solid.shear_modulus, Y = sc.materials[0].solid.cohesion();
    LeapfrogIntegrator in(sph, p);
    in.start(0.0);
    worst = 0.0;
    double t = 0, t_end = 5e-5, e_max = 0.0;
    while (t < t_end) {
      t += in.step(t_end - t, Criterion::end_time).dt;
      for (std::size_t i = 0; i < p.n; ++i) {
        double scale = 0.0, diff = 0.0, e2 = 0.0;
        for (int c = 0; c < 5; ++c) {
          const double S = p.var(l[Field::stress] + c)[i] / G, E = p.var(l[Field::plastic_strain] + c)[i];
          scale = std::max(scale, std::fabs(S));
          diff = std::max(diff, std::fabs(S - E));
          e2 += (c < 2 ? 1.0 : 2.0) * E * E;
        }
        const double exx = p.var(l[Field::plastic_strain])[i], eyy = p.var(l[Field::plastic_strain] + 1)[i];
        e2 += (exx + eyy) * (exx + eyy);                   // zz
        e_max = std::max(e_max, std::sqrt(1.5 * e2) * G);  // "von Mises" of G E_pp
        if (scale > 0) worst = std::max(worst, diff / scale);
      }
    }
    e_ratio = e_max / Y;
    std::printf("yield %s: max |E_pp - S/G| / |S/G| = %.2e, max sqrt(3/2 E:E) G / Y = %.3g\n", yield, worst, e_ratio);
    return p;
  };
  double worst = 0, ratio = 0;
  run("1 GPa", worst, ratio);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(ratio, 1.0);  // elastic throughout
  Particles p = run("10 MPa", worst, ratio);
  EXPECT_GT(worst, 0.5);  // S capped, E_pp not
  EXPECT_GT(ratio, 3.0);
  std::size_t active = 0;
  for (std::size_t i = 0; i < p.n; ++i) active += p.active_flaws[i] > 0 ? 1 : 0;
  EXPECT_GT(active, p.n / 2);
}

// The shipped dust-aggregate collision (the set-up of Geretshauser et al. 2013, filling-factor
// model), coarsened: it runs to its end without a non-finite value or a
// collapse of dt, conserves energy to 1 %, compacts the contact region
// (plastically, phi rises) and keeps every particle's pressure within
// [T(phi), Sigma(phi)] and its filling factor below phi_max.
TEST(StrengthHardCase, DustAggregateCollisionFollowsTheFillingFactorModel) {
  auto file = fs::path(RUBBLE_SOURCE_DIR) / "workflows/scenes/dust_aggregates.toml";
  auto doc = config::Document::from_file(file);
  for (const char* s :
       {"bodies.target.spacing=1.5 cm", "bodies.projectile.spacing=1.5 cm", "run.end_time=30 ms", "output.every=15 ms"})
    doc.apply_override(s);
  Scene scene = read_scene(doc, file);
  auto dir = samples::temp_dir("rubble_dust");
  RunOptions o;
  o.out_dir = dir;
  RunSummary sum = run_scene(scene, doc, o);
  EXPECT_EQ(sum.end, RunEnd::finished);
  const samples::StepLog log = samples::read_step_log(dir / "steps.csv");
  std::printf("dust aggregates: %d steps, dt %.3e .. min %.3e, energy change %+.2e\n", log.rows, log.dt_first,
              log.dt_min, (log.e_last - log.e0) / log.e0);
  EXPECT_GT(log.dt_min, 0.1 * log.dt_first);
  EXPECT_LT(std::fabs(log.e_last - log.e0) / log.e0, 1e-2);
  StateFile st = read_state(dir / "state_0002.h5", scene);
  Sph sph = make_sph(scene);
  Particles& p = st.particles;
  std::vector<double> d(p.state.size());
  sph.derivatives(p, p.state.data(), d.data());
  const FillingFactor& s = *scene.materials[0].solid.filling_factor();
  double phi_max = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double phi = sph.density()[i] / s.matrix_density, P = sph.pressure()[i];
    ASSERT_LE(P, ff_compressive_strength(s, phi) * (1 + 1e-9));
    ASSERT_GE(P, ff_tensile_strength(s, phi) * (1 + 1e-9));
    phi_max = std::max(phi_max, phi);
  }
  EXPECT_GT(phi_max, 0.4) << "the contact region should compact";
  EXPECT_LT(phi_max, s.phi_max);
  fs::remove_all(dir);
}

// Compaction damage (Michel 2011): with compaction_damage on, crushing the pores
// damages the rock, D_p = 1 - (alpha - 1)/(alpha0 - 1), added to the tensile
// damage and capped at 1; off, the distention does not enter the damage.
TEST(Strength, CompactionTurnsIntoDamage) {
  for (bool on : {true, false}) {
    Scene sc =
        scene_of(expanding_block(0.0, std::string("[materials.rock.porosity]\nmodel = \"p_alpha\"\nalpha0 = 2\n") +
                                          "compaction_damage = " + (on ? "true" : "false") + "\n"));
    Sph sph = make_sph(sc);
    Particles p = initial_particles(sc, sph);
    ASSERT_EQ(sph.effects().compaction_damage, on);
    const std::size_t n = p.n;
    double* alpha = p.var(p.layout[Field::distention]);
    double* delta = p.var(p.layout[Field::damage]);
    alpha[0] = 2.0, delta[0] = 0.0;              // intact, uncrushed
    alpha[1] = 1.5, delta[1] = 0.0;              // half crushed: D_p = 0.5
    alpha[2] = 1.5, delta[2] = std::cbrt(0.25);  // 0.25 + 0.5
    alpha[3] = 1.2, delta[3] = std::cbrt(0.5);   // 0.5 + 0.8 -> 1
    const double expect_on[4] = {0.0, 0.5, 0.75, 1.0}, expect_off[4] = {0.0, 0.0, 0.25, 0.5};
    for (std::size_t i = 0; i < 4 && i < n; ++i)
      EXPECT_NEAR(sph.damage(p, p.state.data(), i), on ? expect_on[i] : expect_off[i], 1e-12) << i << " on " << on;
  }
}

// P-alpha under uniaxial compression in SPH (Jutzi et al. 2008): two porous
// basalt slabs (alpha0 = 1.5, Rutz n.d. Table 1 crush curve), laterally
// periodic so the compaction wave is uniaxial strain, collide at +-150 m/s.
//
// 1. The compacted slab against the Rankine-Hugoniot jump conditions (exact
//    for a steady wave): at rest in the contact frame (u_p = 150 m/s),
//    P = rho00 U_s u_p, rho00 U_s = rho1 (U_s - u_p), e1 = u_p^2/2, with the
//    final state on the crush curve, P = p_s(alpha1 rho1, e1)/alpha1 and
//    alpha1 = alpha_c(P): P = 143.2 MPa, alpha1 = 1.0541, U_s = 500.7 m/s.
//    The plateau's mean pressure within 2 % and alpha within 0.005, the wave
//    speed (the compacted mass swept between 0.75 and 1.5 ms) within 3 %, and
//    the front (0.1-0.9 P, as a length of uncompressed slab) under 12 dx.
// 2. A particle on its virgin loading path (its pressure at the highest it
//    has been) sits on the crush curve alpha(p) once p is above 0.3 p_s (below
//    that the reversible elastic branch, c_e = 100 m/s, compacts faster than
//    the curve; the curve falls below the elastic path near 35 MPa). No
//    particle is ever above the curve, and alpha stays in [1, alpha0].
//
// Measured: plateau 141.6 MPa (-1.1 %), alpha 1.0567, U_s 500.1 m/s (-0.1 %),
// front 10 dx. With the matrix's sound speed in the viscosity (3 km/s against
// the compacting material's 0.4-0.7 km/s) the front spreads diffusively
// (22 dx at 1.5 ms) and the plateau is 3.7 % low, alpha 0.0086 high: all three
// fail. Before Sph::project solved alpha = alpha_c(p(alpha)) (it clamped alpha
// at the pressure of the unclamped state), states came out up to 0.058 below
// the curve.
// Two basalt slabs of width W = 8 dx and length L (laterally periodic, so the
// waves are uniaxial strain) a gap apart, colliding at +-v, the porosity table
// given.
std::string colliding_slabs(double dx, double L, double gap, double v, const char* end_time, const char* porosity) {
  const double W = 8 * dx;
  char text[2048];
  std::snprintf(text, sizeof text, R"(
[run]
end_time = "%s"
[boundaries]
periodic_y = true
periodic_z = true
box_min = [%.17g, 0, 0]
box_max = [%.17g, %.17g, %.17g]
[materials.rock]
base = "basalt"
[materials.rock.porosity]
%s
[bodies.left]
shape = "box"
size = [%.17g, %.17g, %.17g]
center = [%.17g, %.17g, %.17g]
material = "rock"
spacing = %.17g
velocity = ["%.17g m/s", 0, 0]
[bodies.right]
shape = "box"
size = [%.17g, %.17g, %.17g]
center = [%.17g, %.17g, %.17g]
material = "rock"
spacing = %.17g
velocity = ["%.17g m/s", 0, 0]
)",
                end_time, -2 * L, 2 * L, W, W, porosity, L, W, W, -L / 2 - 0.5 * gap, W / 2, W / 2, dx, v, L, W, W,
                L / 2 + 0.5 * gap, W / 2, W / 2, dx, -v);
  return text;
}

TEST(Strength, PAlphaCompactionWaveMatchesTheHugoniotAndTheCrushCurve) {
  const double dx = 0.02, W = 8 * dx;
  const std::string text = colliding_slabs(dx, 1.0, dx, 150.0, "1.5 ms", "model = \"p_alpha\"\nalpha0 = 1.5");
  Scene sc = scene_of(text);
  Sph sph = make_sph(sc);
  Particles p = initial_particles(sc, sph);
  const PAlpha& s = *sc.materials[0].solid.p_alpha();

  // The Rankine-Hugoniot state, by nested bisection.
  const double up = 150.0, rho00 = std::get<Tillotson>(sc.materials[0].eos).rho0 / s.alpha0, e1 = 0.5 * up * up;
  auto bisect = [](auto&& f, double lo, double hi) {
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) > 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto wave_speed = [&](double P) {
    const double a1 = crush_curve(s, P);
    const double rs = bisect([&](double r) { return evaluate(sc.materials[0].eos, r, e1).pressure - a1 * P; },
                             0.9 * rho00 * s.alpha0, 2.0 * rho00 * s.alpha0);
    const double rho1 = rs / a1;
    return up * rho1 / (rho1 - rho00);
  };
  const double P_rh = bisect([&](double P) { return P - rho00 * wave_speed(P) * up; }, 1.1 * s.p_e, 0.999 * s.p_s);
  const double a_rh = crush_curve(s, P_rh), Us_rh = wave_speed(P_rh);

  // The compacted mass of the left slab (alpha's fall as a fraction of the jump's).
  auto compacted = [&] {
    double M = 0;
    for (std::size_t i = 0; i < p.n; ++i)
      if (p.var(X)[i] < 0)
        M += p.mass[i] * std::clamp((s.alpha0 - p.var(p.layout[Field::distention])[i]) / (s.alpha0 - a_rh), 0.0, 1.0);
    return M;
  };

  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  std::vector<double> p_max(p.n, 0.0);
  double t = 0, t_half = 0.5 * sc.end_time, M_half = -1;
  std::size_t loaded = 0;
  double worst = 0;
  while (t < sc.end_time) {
    const double stop = M_half < 0 ? t_half : sc.end_time;
    t += in.step(stop - t, Criterion::end_time).dt;
    if (M_half < 0 && t >= t_half) M_half = compacted();
    for (std::size_t i = 0; i < p.n; ++i) {
      const double a = p.var(p.layout[Field::distention])[i];
      const double P = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]).eos.pressure;
      ASSERT_GE(a, 1.0);
      ASSERT_LE(a, s.alpha0);
      ASSERT_LE(a, crush_curve(s, P) + 1e-9) << "above the crush curve";
      if (P > 0.3 * s.p_s && P < 0.9 * s.p_s && P > p_max[i]) {
        ++loaded;
        worst = std::max(worst, std::fabs(a - crush_curve(s, P)));
      }
      p_max[i] = std::max(p_max[i], P);
    }
  }
  const double Us = (compacted() - M_half) / (rho00 * W * W * (t - t_half));

  // The plateau: left-slab particles between 4 dx from the contact and 10 dx
  // behind the RH front position. The front's width: the left slab's mass
  // between 0.1 and 0.9 P_rh as a length of uncompressed slab.
  const double front = -(Us_rh - up) * t;
  double P_sum = 0, a_sum = 0, u_sum = 0, M_front = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double x = p.var(X)[i], P = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]).eos.pressure;
    if (x < 0 && P > 0.1 * P_rh && P < 0.9 * P_rh) M_front += p.mass[i];
    if (x < -4 * dx && x > front + 10 * dx) {
      P_sum += P;
      a_sum += p.var(p.layout[Field::distention])[i];
      u_sum += p.var(U)[i];
      ++count;
    }
  }
  const double width = M_front / (rho00 * W * W);
  const double nc = static_cast<double>(count);
  std::printf("P-alpha compaction wave: Rankine-Hugoniot P %.4g Pa, alpha %.4f, U_s %.4g m/s, e %.4g J/kg\n", P_rh,
              a_rh, Us_rh, e1);
  std::printf("  SPH plateau (%zu particles): P %.4g Pa, alpha %.4f, u %.4g J/kg; U_s %.4g m/s\n", count, P_sum / nc,
              a_sum / nc, u_sum / nc, Us);
  std::printf(
      "  front width (0.1-0.9 P) %.3g dx; %zu virgin-loading states above 0.3 p_s, largest |alpha - alpha(p)| %.3g\n",
      width / dx, loaded, worst);
  ASSERT_GT(count, 500u);
  EXPECT_LT(width, 12 * dx);
  EXPECT_NEAR(P_sum / nc, P_rh, 0.02 * P_rh);
  EXPECT_NEAR(a_sum / nc, a_rh, 0.005);
  EXPECT_NEAR(Us, Us_rh, 0.03 * Us_rh);
  EXPECT_GT(loaded, 100u);
  EXPECT_LT(worst, 0.02);
}

// Epsilon-alpha's elastic branch (Collins, Melosh & Wuennemann 2011): above
// the elastic strain limit eps_e the porous material is an elastic solid of
// bulk modulus chi^2 K/alpha0 at alpha0, chi = c_e/c_0, so a weak compression
// travels at c_e and the slabs colliding at +-v come to rest at the acoustic
// jump P = rho00 c_e v. Here c_e = 1000 m/s, alpha0 = 1.5, v = 0.02 m/s: the
// strain v/c_e = 2e-5 stays inside eps_e = -1e-4. Checks: the path sound
// speed at rest is c_e; the slabs start in contact (one spacing between
// their surface particles); the plateau pressure within 3 % of rho00 c_e v; the
// wave's reach (the slab mass stopped, sum m (v - v_x)/v, as a length of
// slab) within 5 % of c_e t; the plateau's alpha0 - alpha within 10 % of alpha0 (1 - chi^2) v/c_e.
// Without the branch (alpha fixed) the matrix's c_0 = 3.05 km/s would carry
// the wave and the plateau pressure would be 3 times higher.
TEST(Strength, EpsilonAlphaElasticBranchCarriesWavesAtThePorousSoundSpeed) {
  const double dx = 0.02, W = 8 * dx, v = 0.02, c_e = 1000.0;
  const std::string text = colliding_slabs(
      dx, 0.5, 0.0, v, "0.3 ms",
      "model = \"epsilon_alpha\"\nalpha0 = 1.5\neps_e = -1e-4\nkappa = 0.98\nalpha_x = 1.2\nc_e = \"1000 m/s\"");
  Scene sc = scene_of(text);
  Sph sph = make_sph(sc);
  Particles p = initial_particles(sc, sph);
  const SolidModel& solid = sc.materials[0].solid;
  const EpsilonAlpha& s = *solid.epsilon_alpha();
  const double rho0 = std::get<Tillotson>(sc.materials[0].eos).rho0, rho00 = rho0 / s.alpha0;
  EosState rest = evaluate(sc.materials[0].eos, rho0, 0.0);
  rest.pressure /= s.alpha0;
  EXPECT_NEAR(porous_sound_speed(solid, s.alpha0, rho00, 0.0, rest), c_e, 1e-9 * c_e);

  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  double t = 0;
  while (t < sc.end_time) t += in.step(sc.end_time - t, Criterion::end_time).dt;
  double M_slow = 0, P_sum = 0, a_sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double x = p.var(X)[i];
    if (x >= 0) continue;
    M_slow += p.mass[i] * std::clamp((v - p.var(VX)[i]) / v, 0.0, 1.0);
    if (x < -3 * dx && x > -c_e * t + 5 * dx) {
      P_sum += sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]).eos.pressure;
      a_sum += p.var(p.layout[Field::distention])[i];
      ++count;
    }
  }
  const double nc = static_cast<double>(count), front = M_slow / (rho00 * W * W);
  const double chi = c_e / s.c_0, da = s.alpha0 * (1 - chi * chi) * v / c_e;
  std::printf(
      "epsilon-alpha elastic wave: plateau P %.4g Pa (acoustic %.4g), front %.4g m (c_e t %.4g), "
      "alpha0 - alpha %.4g (%.4g)\n",
      P_sum / nc, rho00 * c_e * v, front, c_e * t, s.alpha0 - a_sum / nc, da);
  ASSERT_GT(count, 300u);
  EXPECT_NEAR(P_sum / nc, rho00 * c_e * v, 0.03 * rho00 * c_e * v);
  EXPECT_NEAR(front, c_e * t, 0.05 * c_e * t);
  EXPECT_NEAR(s.alpha0 - a_sum / nc, da, 0.1 * da);
}

// A tensile bar whose cracks start where and when linear elasticity says
// (reference: the free-free bar's fundamental mode in uniaxial strain, e.g.
// Kolsky 1963: v = A sin(kx) cos(wt), sigma_xx = rho c_p A cos(kx) sin(wt),
// k = pi/L, w = c_p k, stress-free ends at x = +-L/2). Grady-Kipp opens a
// particle's weakest flaw (strain eps_i) when sigma_max / E reaches eps_i
// (Benz & Asphaug 1995), so each particle's analytic onset is t_i =
// asin(E eps_i / (rho c_p A cos(k x_i))) / w from its own flaws, and the
// first crack is the particle with the smallest t_i: near the centre, where
// the stress is largest, at the weakest flaw there. The run must open its
// first flaw at that particle (the runner-up's onset is 10.4 % later) and
// its stress must cross the flaw's strain at that time. Measured (60
// particles along, A = 2.5 m/s, default viscosity; problems::
// tensile_bar_onset): onset +0.098 % of the analytic 15.693 us, sigma_xx
// -0.093 % of the mode's; bounds 1.5 times those.
TEST(Strength, TensileBarCracksWhereAndWhenTheElasticStressReachesItsWeakestFlaw) {
  const problems::TensileBarOnset r = problems::tensile_bar_onset(60);
  std::printf(
      "tensile bar, %zu particles: analytic onset %.3f us at x = %.4f m (the runner-up %+.2f %% later); "
      "the run opened %zu flaw(s), first at x = %.4f m; its stress crossed the flaw at %.4f us (%+.3f %%), "
      "sigma_xx %+.3f %% of the mode's\n",
      r.particles, 1e6 * r.t_pred, r.x_pred, 100 * (r.t_next / r.t_pred - 1), r.opened, r.x_first, 1e6 * r.t_cross,
      100 * (r.t_cross / r.t_pred - 1), 100 * (r.stress_ratio - 1));
  ASSERT_EQ(r.opened, 1u) << "more than the predicted particle opened in the first step with an open flaw";
  EXPECT_EQ(r.first, r.predicted) << "first crack at x = " << r.x_first << " m, predicted " << r.x_pred << " m";
  EXPECT_NEAR(r.t_cross / r.t_pred, 1.0, 1.5e-3) << "onset " << r.t_cross << " s, analytic " << r.t_pred << " s";
  EXPECT_NEAR(r.stress_ratio, 1.0, 1.4e-3);
  // Convergence: at 30 particles along the onset error is 3.29e-3 (3.4 times
  // the 60-particle one; 4.3e-4 at 120, 3.2e-4 at 240, docs/performance.md).
  const problems::TensileBarOnset c = problems::tensile_bar_onset(30);
  EXPECT_EQ(c.first, c.predicted);
  EXPECT_GT(std::fabs(c.t_cross / c.t_pred - 1), 2 * std::fabs(r.t_cross / r.t_pred - 1))
      << "onset error at 30 particles " << c.t_cross / c.t_pred - 1 << ", at 60 " << r.t_cross / r.t_pred - 1;
}
