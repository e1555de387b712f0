// SPDX-License-Identifier: GPL-3.0-or-later
// Verification of the debris propagation models and the impacting-mass score.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "../support/validation_record.hpp"
#include "rubble/core/constants.hpp"
#include "rubble/core/formats.hpp"
#include "rubble/orbits/orbits.hpp"

using namespace rubble;
using namespace rubble::orbits;

namespace {

/// The sample mission of ADRC n.d. (a = 0.968 au, e = 0.0242, i = 7.309 deg) at an
/// epoch where Earth is inside its aphelion, with a lead time.
Scenario sample_scenario(double lead_days, bool moon = false) {
  const double jd = parse_epoch("2030-01-03");
  const auto sol = solve_impacting_orbits({0.968, 0.0242, 7.309}, earth_state(jd).r, constants::GM_sun);
  return make_scenario(sol.front(), jd, lead_days * constants::day, moon);
}

PropagationSettings settings(Model m, double tol = 1e-10) {
  PropagationSettings s;
  s.model = m;
  s.tolerance = tol;
  return s;
}

State with_dv(const Propagator& p, const Vec3& dv_lvlh) {
  return State{p.disruption_state().r, p.disruption_state().v + p.lvlh_axes() * dv_lvlh};
}

/// Writes a rubble-fragments catalogue of fragments with masses m, radii r
/// and velocities v (N×3), at the origin, with these /Statistics.
void write_catalogue(const std::filesystem::path& path, const std::vector<double>& m, const std::vector<double>& r,
                     const std::vector<double>& v, const std::vector<formats::Distribution>& stats = {}) {
  const std::size_t n = m.size();
  const std::vector<double> zero3(3 * n, 0.0), damage(n, 0.5);
  const std::vector<std::int64_t> members(n, 1);
  using formats::Column;
  formats::Writer w(path, formats::Format::fragments);
  w.add_group("Fragments", n,
              {Column{"Masses", "kg", 1, std::span<const double>(m), ""},
               Column{"Coordinates", "m", 3, std::span<const double>(zero3), ""},
               Column{"Velocities", "m/s", 3, std::span<const double>(v), ""},
               Column{"Radii", "m", 1, std::span<const double>(r), ""},
               Column{"AngularMomenta", "kg m^2/s", 3, std::span<const double>(zero3), ""},
               Column{"NumMembers", "1", 1, std::span<const std::int64_t>(members), ""},
               Column{"MeanDamage", "1", 1, std::span<const double>(damage), ""}});
  for (const auto& d : stats) w.add_distribution(d);
  w.commit();
}

}  // namespace

TEST(Propagation, ZeroRelativeVelocityHitsEarthInEveryModel) {
  const Scenario sc = sample_scenario(15);
  for (Model m : {Model::two_body, Model::patched_conics, Model::numerical, Model::lvlh}) {
    const auto p = Propagator::make(sc, settings(m));
    const Encounter e = p->propagate(p->disruption_state());
    std::printf("%s: impact time %.6e s\n", model_name(m), e.time);
    EXPECT_TRUE(e.impact) << model_name(m);
    // At the epoch, or earlier where Earth's pull acts: the fragment gains
    // about (GM/v_inf³) ln(r_0/R_E) ≈ 12 h on the way in (3.9 km/s, from
    // 5e9 m), and the surface comes 1,600 s before the centre: bound 12 h;
    // measured -2.74e4 s (7.6 h; numerical, lvlh). The models without
    // Earth's pull hit at the epoch itself: their time is a zero to
    // round-off (-6.8e-11 s here, +1.4e-10 s in a -march=native build).
    EXPECT_LE(e.time, 1e-9) << model_name(m);
    EXPECT_GT(e.time, -0.5 * constants::day) << model_name(m);
    // A cloud of zero spread scores 100 %.
    Debris d;
    d.mass = {1, 2, 3};
    d.radius = {1, 1, 1};
    d.dv.assign(9, 0.0);
    const Dispersion r = disperse(*p, d);
    EXPECT_DOUBLE_EQ(r.impacting_mass_fraction, 1.0) << model_name(m);
    EXPECT_DOUBLE_EQ(r.impacting_number_fraction, 1.0) << model_name(m);
  }
}

TEST(Propagation, KeplerAgreesWithTheNumericalModelWithoutEarthsMass) {
  // Earth's GM = 0: the numerical model integrates pure two-body motion of
  // fragment and Earth, which the analytic model solves exactly; the
  // analytic closest approach adds the straight-line relative motion,
  // re-evaluated until the solar tide bends it by less than 1 m.
  const Scenario sc = sample_scenario(15);
  auto s2 = settings(Model::two_body), sn = settings(Model::numerical, 1e-12);
  s2.earth_gm = sn.earth_gm = 0;
  s2.approach_tolerance = 1.0;  // straight-line closest approach good to 1 m
  sn.stepper = Stepper::fehlberg78;
  const auto two = Propagator::make(sc, s2), num = Propagator::make(sc, sn);
  // Velocity changes that make the fragments miss (a pass inside Earth ends
  // the integration at the surface).
  for (const Vec3& dv : {Vec3(0, 10, 0), Vec3(20, 0, 0), Vec3(0, 0, 80), Vec3(-30, 5, 60), Vec3(0, -8, 40)}) {
    const Encounter a = two->propagate(with_dv(*two, dv)), b = num->propagate(with_dv(*num, dv));
    ASSERT_FALSE(a.impact);
    std::printf("dv (%g, %g, %g): distance %.6e m, two-body - numerical %.3e m; time %.6e s, difference %.3e s\n",
                dv.x(), dv.y(), dv.z(), a.distance, a.distance - b.distance, a.time, a.time - b.time);
    // The straight line is good to the approach tolerance: measured 0.569 m
    // at dv (20, 0, 0), below 2e-4 m for the rest.
    EXPECT_NEAR(a.distance, b.distance, s2.approach_tolerance) << "closest-approach distance, dv " << dv.transpose();
    // Measured 2.39e-3 s at dv (20, 0, 0) (2.57e-3 s with -march=native),
    // below 1.8e-4 s for the rest.
    EXPECT_NEAR(a.time, b.time, 3.9e-3) << "closest-approach time, dv " << dv.transpose();
  }
}

TEST(Propagation, LvlhRelativeMotionMatchesTwoInertialPropagations) {
  // Nonlinear relative motion against the difference of two
  // Kepler propagations rotated into the chief's LVLH frame, to the
  // reference's round-off over 30 days, for an eccentric chief and a deputy
  // 100 km away.
  const double mu = constants::GM_sun;
  const State chief = state_from_elements({1.2 * constants::au, 0.3, 0.2, 0.4, 1.0, 0.5}, mu);
  const Eigen::Matrix3d R0 = lvlh_frame(chief);
  const double w0 = chief.r.cross(chief.v).norm() / chief.r.squaredNorm();
  const Vec3 rho0(1e5, -4e4, 2e4), rhod0(0.3, -0.2, 0.5);
  const State deputy{chief.r + R0 * rho0, chief.v + R0 * (rhod0 + Vec3(0, 0, w0).cross(rho0))};
  for (double days : {1.0, 10.0, 30.0}) {
    const double dt = days * constants::day;
    const State rel = lvlh_relative_propagate(chief, State{rho0, rhod0}, dt, mu, 1e-12);
    const State c = kepler_propagate(chief, dt, mu), d = kepler_propagate(deputy, dt, mu);
    const Eigen::Matrix3d R = lvlh_frame(c);
    const double w = c.r.cross(c.v).norm() / c.r.squaredNorm();
    const Vec3 rho = R.transpose() * (d.r - c.r);
    const Vec3 rhod = R.transpose() * (d.v - c.v) - Vec3(0, 0, w).cross(rho);
    const double dr = (rel.r - rho).norm() / rho.norm(), dv = (rel.v - rhod).norm() / rhod.norm();
    std::printf("%g d: LVLH - inertial |dr|/rho %.3e, |dv|/rho' %.3e\n", days, dr, dv);
    // Round-off of the inertial reference: the deputy's state is rounded to
    // an ulp of r (1.5e-5 m, 1.4e-10 of rho) and of v (7.3e-12 m/s, 1.2e-11
    // of rho'). Measured 5.1e-11 and 1.8e-11.
    EXPECT_LT(dr, 3e-10) << "relative position, " << days << " d";
    EXPECT_LT(dv, 3e-11) << "relative velocity, " << days << " d";
  }
}

TEST(Propagation, GravitationalFocusingMatchesTheNumericalModel) {
  // Fragments pushed across the orbit plane arrive at Earth with impact
  // parameters of 0 to 4 R_E. Patched conics capture those within
  // R_E sqrt(1 + v_esc²/v_∞²) (≈ 3 R_E here); the full Sun + Earth model must
  // agree on the perigee to 2 % and on every hit or miss away from the
  // boundary, and so must LVLH relative motion; two-body (no Earth gravity)
  // only hits within R_E.
  const Scenario sc = sample_scenario(15);
  const auto pc = Propagator::make(sc, settings(Model::patched_conics));
  const auto num = Propagator::make(sc, settings(Model::numerical, 1e-11));
  const auto two = Propagator::make(sc, settings(Model::two_body));
  const auto rel = Propagator::make(sc, settings(Model::lvlh, 1e-11));
  int focused = 0;
  for (double dvz = 2; dvz <= 130; dvz += 8) {  // 2e5 m of miss distance per m/s
    const Vec3 dv(0, 0, dvz);
    const Encounter a = pc->propagate(with_dv(*pc, dv)), b = num->propagate(with_dv(*num, dv)),
                    c = two->propagate(with_dv(*two, dv));
    const double cap = capture_radius(a.v_infinity, constants::GM_earth, constants::R_earth);
    const Encounter l = rel->propagate(with_dv(*rel, dv));
    std::printf("dv_z %g: impact pc %d num %d lvlh %d two %d, b/b_cap %.4f", dvz, a.impact, b.impact, l.impact,
                c.impact, a.impact_parameter / cap);
    if (!b.impact)
      std::printf(", pc/num - 1 %.3e, lvlh/num - 1 %.3e", a.distance / b.distance - 1, l.distance / b.distance - 1);
    std::printf("\n");
    EXPECT_EQ(l.impact, b.impact) << "dv_z = " << dvz;
    if (!b.impact) {
      // A model difference: measured 1.17e-2 (dv_z = 98 m/s).
      EXPECT_NEAR(a.distance / b.distance, 1.0, 0.02) << "patched conics vs numerical perigee, dv_z = " << dvz;
      // LVLH relative motion with Earth as a perturbation is the same physics
      // as the inertial Sun + Earth integration: measured 6.5e-9 (dv_z =
      // 130 m/s; 6.3e-9 with -march=native).
      EXPECT_NEAR(l.distance / b.distance, 1.0, 1e-8) << "LVLH vs numerical perigee, dv_z = " << dvz;
    }
    if (std::fabs(a.impact_parameter / cap - 1) > 0.02) {
      EXPECT_EQ(a.impact, b.impact) << "dv_z = " << dvz << ", b/b_cap = " << a.impact_parameter / cap;
    }
    EXPECT_EQ(c.impact, c.distance < constants::R_earth);
    focused += a.impact && !c.impact;
  }
  std::printf("focused by patched conics, missed by two-body: %d\n", focused);
  EXPECT_GT(focused, 5);  // focusing captures fragments that two-body lets pass: 8 (dv_z = 34 to 90 m/s)
  // The capture radius is where the hyperbola's perigee touches the surface.
  const double v = 5000, gm = constants::GM_earth, b = capture_radius(v, gm, constants::R_earth);
  const double k = gm / (v * v);
  std::printf("perigee at the capture radius - R_E: %.3e m\n",
              k * (std::sqrt(1 + (b / k) * (b / k)) - 1) - constants::R_earth);
  // Round-off: 1.6e-13 of R_E (measured 9.3e-10 m, 1.9e-9 m with -march=native).
  EXPECT_NEAR(k * (std::sqrt(1 + (b / k) * (b / k)) - 1), constants::R_earth, 1e-6) << "perigee at the capture radius";
}

TEST(Propagation, TheMoonInTheNumericalModel) {
  // Earth and Moon start from ERFA at the epoch and are integrated back: the
  // nominal fragment still hits, and misses move by the Moon's pull over the
  // last days (up to 0.87 % of the distance here); other models refuse the Moon.
  const Scenario sc = sample_scenario(15, true);
  auto with = settings(Model::numerical), without = settings(Model::numerical);
  with.moon = true;
  const auto pm = Propagator::make(sc, with), p0 = Propagator::make(sc, without);
  EXPECT_TRUE(pm->propagate(pm->disruption_state()).impact);
  for (const Vec3& dv : {Vec3(0, 0, 130), Vec3(0, 0, -150), Vec3(0, 30, 0)}) {
    const Encounter a = pm->propagate(with_dv(*pm, dv)), b = p0->propagate(with_dv(*p0, dv));
    ASSERT_FALSE(b.impact);
    std::printf("dv (%g, %g, %g): with/without Moon - 1 = %.3e\n", dv.x(), dv.y(), dv.z(), a.distance / b.distance - 1);
    EXPECT_NE(a.distance, b.distance);
    // Measured 8.66e-3 at dv (0, 30, 0).
    EXPECT_NEAR(a.distance / b.distance, 1.0, 1.3e-2) << "distance with/without the Moon, dv " << dv.transpose();
  }
  auto lv = settings(Model::lvlh);
  lv.moon = true;
  EXPECT_THROW(Propagator::make(sc, lv), InputError);
}

TEST(Propagation, HyperbolicAndNearParabolicFragmentsStayFinite) {
  // A fragment given 20 km/s leaves the Sun on a hyperbola; one given just
  // the local escape speed is parabolic. No model may return NaN or hang.
  const Scenario sc = sample_scenario(15);
  for (Model m : {Model::two_body, Model::patched_conics, Model::numerical, Model::lvlh}) {
    const auto p = Propagator::make(sc, settings(m, 1e-9));
    const State s0 = p->disruption_state();
    const double v_esc = std::sqrt(2 * constants::GM_sun / s0.r.norm());
    for (const State& f :
         {State{s0.r, s0.v + p->lvlh_axes() * Vec3(0, 20000, 0)}, State{s0.r, s0.v.normalized() * v_esc},
          State{s0.r, s0.v.normalized() * v_esc * (1 + 1e-9)}}) {
      const Encounter e = p->propagate(f);
      std::printf("%s, v/v_esc %.9f: distance %.3e m\n", model_name(m), f.v.norm() / v_esc, e.distance);
      EXPECT_TRUE(std::isfinite(e.distance) && std::isfinite(e.time)) << model_name(m);
      EXPECT_FALSE(e.impact) << model_name(m);
      // Earth is 5e9 m away at the disruption: measured 4.90e9 m at least.
      EXPECT_GT(e.distance, 3.2e9) << model_name(m);
    }
  }
}

TEST(Propagation, ParametricCloudIsReproducibleAndRecentred) {
  CloudParameters c = CloudParameters::parse("count=500,speed=3 m/s,sigma=0.2,cone=20,rmin=2 m,rmax=20 m");
  EXPECT_EQ(c.count, 500u);
  EXPECT_DOUBLE_EQ(c.speed_median, 3.0);
  const Vec3 axis = asymptote_direction(90, 0);
  std::printf("|axis - y| %.3e\n", (axis - Vec3(0, 1, 0)).norm());
  EXPECT_NEAR((axis - Vec3(0, 1, 0)).norm(), 0.0, 1e-15) << "asymptote direction at 90 deg";  // round-off: 6.1e-17
  const Debris a = parametric_cloud(c, axis, RandomStreams(5)), b = parametric_cloud(c, axis, RandomStreams(5));
  EXPECT_EQ(a.dv, b.dv);
  double cone_margin = 1;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Vec3 dv(a.dv[3 * k], a.dv[3 * k + 1], a.dv[3 * k + 2]);
    cone_margin = std::min(cone_margin, dv.normalized().dot(axis) - std::cos(20 * constants::pi / 180));
    EXPECT_GE(dv.normalized().dot(axis), std::cos(20 * constants::pi / 180) - 1e-12);  // 1e-12: round-off at the edge
    EXPECT_GE(a.radius[k], 2.0);
    EXPECT_LE(a.radius[k], 20.0);
  }
  std::printf("least cos(angle to axis) - cos 20 deg: %.3e\n", cone_margin);
  Debris r = a;
  recentre(r);
  Vec3 p = Vec3::Zero();
  double m = 0;
  for (std::size_t k = 0; k < r.size(); ++k)
    p += r.mass[k] * Vec3(r.dv[3 * k], r.dv[3 * k + 1], r.dv[3 * k + 2]), m += r.mass[k];
  std::printf("recentred mean velocity %.3e m/s\n", (p / m).norm());
  // Round-off: measured 2.4e-16 m/s (1.8e-15 m/s with -march=native).
  EXPECT_LT((p / m).norm(), 1e-13) << "mean velocity after recentre";
  EXPECT_THROW(CloudParameters::parse("count=0"), InputError);
  EXPECT_THROW(CloudParameters::parse("speed=3 kg"), InputError);
  EXPECT_THROW(CloudParameters::parse("colour=red"), InputError);
}

TEST(Propagation, CloudFromHandoffStatisticsFollowsTheCdfs) {
  // A catalogue with tabulated CDFs as the handoff writes them: radii 1-10 m,
  // speeds 1-3 m/s, direction cosines to the impact axis in [0.5, 1]. The
  // drawn cloud must follow them (inverse transform, linear between points).
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / "rubble_orbits_stats_test.h5";
  write_catalogue(path, {8e6, 1e6}, {10.0, 5.0}, std::vector<double>(6, 0.0),
                  {{"size", "m", {1.0, 10.0}, {0.0, 1.0}, ""},
                   {"speed_centre_of_mass", "m/s", {1.0, 3.0}, {0.0, 1.0}, ""},
                   {"direction_cosine", "1", {0.5, 1.0}, {0.0, 1.0}, ""}});
  const Vec3 axis = asymptote_direction(30, 20);
  const Debris d = cloud_from_fragments(path, 20000, axis, RandomStreams(9));
  ASSERT_EQ(d.size(), 20000u);
  double mean_speed = 0, mean_cos = 0, mean_r = 0, speed_min = 10, speed_max = 0, cos_min = 1, density_err = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Vec3 dv(d.dv[3 * k], d.dv[3 * k + 1], d.dv[3 * k + 2]);
    ASSERT_GE(dv.norm(), 1.0 - 1e-12);  // 1e-12 here and below: round-off at the ends
    ASSERT_LE(dv.norm(), 3.0 + 1e-12);
    ASSERT_GE(dv.normalized().dot(axis), 0.5 - 1e-12);
    mean_speed += dv.norm(), mean_cos += dv.normalized().dot(axis), mean_r += d.radius[k];
    speed_min = std::min(speed_min, dv.norm()), speed_max = std::max(speed_max, dv.norm());
    cos_min = std::min(cos_min, dv.normalized().dot(axis));
    density_err = std::max(density_err, std::fabs(d.mass[k] / (4.0 / 3 * constants::pi * std::pow(d.radius[k], 3)) -
                                                  9e6 / (4.0 / 3 * constants::pi * 1125)));
    // Masses at the catalogue's bulk density, 9e6 kg / (4/3 π (10³ + 5³) m³),
    // to round-off (1e-13 of it; measured 9.1e-13 kg/m³).
    ASSERT_NEAR(d.mass[k] / (4.0 / 3 * constants::pi * std::pow(d.radius[k], 3)),
                9e6 / (4.0 / 3 * constants::pi * 1125), 2e-10)
        << "density, fragment " << k;
  }
  std::printf("speeds %.15f to %.15f m/s, least cosine %.15f, largest density error %.3e kg/m^3\n", speed_min,
              speed_max, cos_min, density_err);
  // Uniform CDFs: means 2 m/s, 0.75 and 5.5 m, with standard errors over
  // 20,000 draws of 4.1e-3 m/s, 1.0e-3 and 1.8e-2 m; the bounds are about 5
  // of them (measured 2.8e-3 m/s, -1.8e-3 and -6.8e-3 m).
  std::printf("means - expected: speed %.3e m/s, cosine %.3e, radius %.3e m\n", mean_speed / d.size() - 2.0,
              mean_cos / d.size() - 0.75, mean_r / d.size() - 5.5);
  EXPECT_NEAR(mean_speed / d.size(), 2.0, 0.02) << "mean speed";
  EXPECT_NEAR(mean_cos / d.size(), 0.75, 0.005) << "mean direction cosine";
  EXPECT_NEAR(mean_r / d.size(), 5.5, 0.1) << "mean radius";
  fs::remove(path);
}

TEST(Propagation, CloudFromACatalogueKeepsItsFragments) {
  // Two fragments moving along +z (the impact axis: the system's momentum):
  // the cloud keeps their masses and radii, and turns their velocities so
  // that +z becomes the asymptote, keeping speeds and the angle between them.
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / "rubble_orbits_catalogue_test.h5";
  write_catalogue(path, {9e6, 1e6}, {10.0, 5.0}, {0, 0, 1, 3, 0, 4});
  const Vec3 axis = asymptote_direction(270, 0);
  Debris d = cloud_from_catalogue(path, axis);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d.mass, (std::vector<double>{9e6, 1e6}));
  EXPECT_EQ(d.radius, (std::vector<double>{10.0, 5.0}));
  const Vec3 a(d.dv[0], d.dv[1], d.dv[2]), b(d.dv[3], d.dv[4], d.dv[5]);
  std::printf("|a| - 1 %.3e, |b| - 5 %.3e, a.b - 4 %.3e\n", a.norm() - 1, b.norm() - 5, a.dot(b) - 4);
  // Round-off: measured 0, and 4.4e-16 for a·b with -march=native.
  EXPECT_NEAR(a.norm(), 1.0, 1e-13) << "speed of fragment 1";
  EXPECT_NEAR(b.norm(), 5.0, 1e-13) << "speed of fragment 2";
  EXPECT_NEAR(a.dot(b), 4.0, 1e-13) << "angle between the fragments";  // (0,0,1)·(3,0,4)
  // The total momentum (9e6 (0,0,1) + 1e6 (3,0,4)) now points along the asymptote.
  const Vec3 p = 9e6 * a + 1e6 * b;
  std::printf("momentum . axis - 1 %.3e\n", p.normalized().dot(axis) - 1);
  EXPECT_NEAR(p.normalized().dot(axis), 1.0, 1e-13) << "momentum along the asymptote";  // round-off: measured 0
  recentre(d);
  const double p_left = (9e6 * Vec3(d.dv[0], d.dv[1], d.dv[2]) + 1e6 * Vec3(d.dv[3], d.dv[4], d.dv[5])).norm();
  std::printf("momentum after recentre %.3e kg m/s\n", p_left);
  // Round-off: 1e-13 of the 9e6 kg m/s momenta (measured 4.7e-10, 1.0e-9
  // with -march=native).
  EXPECT_LT(p_left, 1e-6) << "momentum after recentre";
  fs::remove(path);
}

namespace {
/// The impacting fraction of an isotropic shell of fragments, all at speed s
/// relative to a nominal orbit that meets Earth's centre with the relative
/// velocity v_inf, released a lead time T before, under straight-line
/// relative motion: a fragment moving at u = v_inf + dv from -v_inf T
/// passes Earth's centre at b = T |v_inf x dv| / |u|, and hits where b is
/// below the capture radius R sqrt(1 + v_esc^2/|u|^2) (focus) or R (none).
/// Averaged over mu = cos(v_inf, dv), uniform on [-1, 1] for an isotropic
/// shell, by the midpoint rule on 2e6 intervals (the hit set is two
/// intervals of mu, so the rule's error is below 1e-6).
double shell_fraction(double v_inf, double s, double T, bool focus) {
  const int n = 2'000'000;
  const double R = constants::R_earth, vesc2 = 2 * constants::GM_earth / R;
  long hits = 0;
  for (int k = 0; k < n; ++k) {
    const double mu = -1 + (k + 0.5) * 2.0 / n;
    const double u2 = v_inf * v_inf + s * s + 2 * v_inf * s * mu;
    const double b = T * v_inf * s * std::sqrt(1 - mu * mu) / std::sqrt(u2);
    const double cap = focus ? R * std::sqrt(1 + vesc2 / u2) : R;
    hits += b < cap;
  }
  return static_cast<double>(hits) / n;
}
}  // namespace

// The impacting-mass score against the geometry of the impact cross-section
// (an independent computation: shell_fraction above). An orbit meeting
// Earth at v_inf = 13.96 km/s (a = 1.5 au, e = 0.4, i = 20 deg); 200,000
// equal fragments at 200 m/s in directions of a Fibonacci sphere (uniform
// to 1/N, no sampling noise), one day before: the shell is 1.73e7 m across,
// 2.7 R_E, and starts 1.2e9 m out, beyond the sphere of influence, so
// patched conics is the straight line and then the hyperbola. Expected:
// two-body 0.0706 (the cross-section pi R_E^2), patched conics and the
// numerical model 0.1189 (focusing to 1.28 R_E). What the closed form
// leaves out is the Sun's tide over the lead time, (n T)^2 = 3e-4 of the
// shell's size at one day, 1.2e-3 at two (100 m/s, the same shell), and
// for the numerical model Earth's pull before the sphere of influence: the
// measured differences are of that order (bounds below).
TEST(Scoring, IsotropicShellMatchesTheImpactCrossSection) {
  const double jd = parse_epoch("2030-01-03");
  const auto sol = solve_impacting_orbits({1.5, 0.4, 20.0}, earth_state(jd).r, constants::GM_sun);
  const std::size_t n = 200'000;
  Debris d;
  d.mass.assign(n, 1.0);
  d.radius.assign(n, 1.0);
  d.dv.resize(3 * n);
  const double golden = constants::pi * (3 - std::sqrt(5.0));
  for (std::size_t k = 0; k < n; ++k) {
    const double z = 1 - (k + 0.5) * 2.0 / n, r = std::sqrt(1 - z * z), phi = golden * static_cast<double>(k);
    d.dv[3 * k] = r * std::cos(phi), d.dv[3 * k + 1] = r * std::sin(phi), d.dv[3 * k + 2] = z;
  }
  samples::ValidationRecord record("impacting_mass_cross_section", "200,000 fragments");
  for (double days : {1.0, 2.0}) {
    const double T = days * constants::day, s = 200.0 / days;
    const Scenario sc = make_scenario(sol.front(), jd, T, false);
    const double v_inf = (sc.nominal.v - sc.earth.v).norm();
    Debris shell = d;
    for (double& x : shell.dv) x *= s;
    for (Model m : {Model::two_body, Model::patched_conics, Model::numerical}) {
      const auto p = Propagator::make(sc, settings(m, 1e-8));
      const Dispersion r = disperse(*p, shell);
      const double expected = shell_fraction(v_inf, s, T, m != Model::two_body);
      const double rel = r.impacting_mass_fraction / expected - 1;
      std::printf("%s, %.0f d, %.0f m/s, v_inf %.1f m/s: impacting mass fraction %.6f, cross-section %.6f (%+.2e)\n",
                  model_name(m), days, s, v_inf, r.impacting_mass_fraction, expected, rel);
      EXPECT_DOUBLE_EQ(r.impacting_mass_fraction, r.impacting_number_fraction) << "equal masses";
      // Measured (1 d, 2 d): two-body +7.9e-4, -7.8e-4; patched conics
      // +1.3e-5, +1.4e-4; numerical (Earth's pull from the start too, Sun's
      // tide; dopri5 at 1e-8) -1.9e-3, -7.8e-4. Bounds 1.5 times the larger.
      const double bound = m == Model::two_body ? 1.2e-3 : m == Model::patched_conics ? 2.2e-4 : 2.8e-3;
      char what[96];
      std::snprintf(what, sizeof what, "relative error of the score, %s, %.0f d (share %.4f)", model_name(m), days,
                    expected);
      record.below(what, std::fabs(rel), bound, "closed-form share");
    }
  }
}
