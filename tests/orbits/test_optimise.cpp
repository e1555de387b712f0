// SPDX-License-Identifier: GPL-3.0-or-later
// Verification of the approach-asymptote optimiser: a cost surface with a
// known minimum, and a plateau of zero impacting mass where the tie-break
// (the largest fragment's miss distance) must pick the direction that the
// geometry of the encounter gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../support/validation_record.hpp"
#include "rubble/core/constants.hpp"
#include "rubble/orbits/orbits.hpp"

using namespace rubble;
using namespace rubble::orbits;

namespace {
constexpr double deg = constants::pi / 180.0;
double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / deg;
}
}  // namespace

// A smooth cost with one minimum, 1 - cos(angle to a target direction), for
// targets in the open, next to a pole and across the azimuth's 0/360 seam:
// the grid (15 deg cells) and the simplex (stopping at 0.1 deg) must land on
// the target. Measured: 0.049, 0.013 and 0.026 deg off (the simplex's
// 0.1 deg size); bound 0.075 deg.
TEST(Optimise, FindsAKnownMinimumOnTheSphere) {
  samples::ValidationRecord record("asymptote_optimum_known", "15 deg grid, simplex to 0.1 deg");
  const double targets[][2] = {{123.4, 37.8}, {301.7, -81.2}, {358.9, 2.0}};
  for (const auto& t : targets) {
    const Vec3 target = asymptote_direction(t[0], t[1]);
    const std::function<double(double, double)> cost = [&](double az, double el) {
      return 1 - asymptote_direction(az, el).dot(target);
    };
    const SphereSearch s = minimise_on_sphere(cost, SearchSettings{});
    const double off = angle_deg(asymptote_direction(s.best_azimuth_deg, s.best_elevation_deg), target);
    std::printf("target (%g, %g): found (%.4f, %.4f), %.4f deg off, %d evaluations\n", t[0], t[1], s.best_azimuth_deg,
                s.best_elevation_deg, off, s.evaluations);
    char what[80];
    std::snprintf(what, sizeof what, "angle off the target (%g, %g) [deg]", t[0], t[1]);
    record.below(what, off, 0.075, "the known minimum");
    EXPECT_GE(s.best_azimuth_deg, 0.0);
    EXPECT_LT(s.best_azimuth_deg, 360.0);
    EXPECT_NEAR(s.worst_cost, 2.0, 0.02) << "the grid's worst cell is near the antipode";
  }
}

// A plateau: two fragments (2 kg and 1 kg) pushed together at 200 m/s along
// the asymptote one day before an encounter at v_inf = 13.96 km/s (a = 1.5
// au, e = 0.4, i = 20 deg; patched conics). They hit only where the push is
// within about 28 deg of the relative velocity or its opposite (the
// straight-line miss T v_inf s sin(psi) / |u| below the capture radius),
// so most directions score zero and the impacting mass alone has no
// optimum. The tie-break maximises the heavier fragment's closest approach
// (for patched conics the hyperbola's perigee), largest on a ring about
// v_inf where psi, the angle between the push and v_inf, is a little above
// 90 deg (the straight-line miss is largest at cos psi = -s/v_inf, and
// the perigee also depends on |u|). The search must end on that ring with
// nothing hitting: checked against a scan of psi in 0.01 deg steps on the
// meridian through the found direction. Measured: psi 90.651 deg against
// the scan's 90.65, the miss 7.5e-10 above the scan's best. Bounds: psi
// within 0.1 deg (the simplex's size), the miss within 2e-6 (what 0.1 deg
// off the top of a sin-like profile costs).
TEST(Optimise, BreaksTiesOnAPlateauByTheLargestFragmentsMiss) {
  const double jd = parse_epoch("2030-01-03");
  const auto sol = solve_impacting_orbits({1.5, 0.4, 20.0}, earth_state(jd).r, constants::GM_sun);
  const Scenario sc = make_scenario(sol.front(), jd, constants::day, false);
  PropagationSettings ps;
  ps.model = Model::patched_conics;
  const auto p = Propagator::make(sc, ps);
  Debris d;
  d.mass = {2.0, 1.0};
  d.radius = {1.0, 1.0};
  d.dv = {200.0, 0, 0, 200.0, 0, 0};  // along the asymptote (+x of the reference cloud)
  const AsymptoteSearch s = search_asymptote(*p, d, SearchSettings{});
  const std::size_t zero = static_cast<std::size_t>(std::count(s.fraction.begin(), s.fraction.end(), 0.0));
  const Vec3 v_inf = sc.nominal.v - sc.earth.v;
  const Vec3 push = p->lvlh_axes() * asymptote_direction(s.best_azimuth_deg, s.best_elevation_deg);
  const double psi = angle_deg(push, v_inf);
  // The scan: pushes in the plane of v_inf and the found push, psi from 80 to 100 deg.
  const Vec3 e1 = v_inf.normalized(), e2 = (push - push.dot(e1) * e1).normalized();
  double best_scan = 0, psi_scan = 0;
  for (double q = 80; q <= 100; q += 0.01) {
    const Vec3 dir = std::cos(q * deg) * e1 + std::sin(q * deg) * e2;
    const Encounter e = p->propagate(State{p->disruption_state().r, p->disruption_state().v + 200.0 * dir});
    if (e.distance > best_scan) best_scan = e.distance, psi_scan = q;
  }
  std::printf(
      "zero cells %zu of %zu; optimum (%.3f, %.3f) deg: fraction %g, heavier fragment's miss %.6e m, psi %.3f "
      "deg; scan: best miss %.6e m at psi %.2f deg (%+.2e)\n",
      zero, s.fraction.size(), s.best_azimuth_deg, s.best_elevation_deg, s.best_fraction, s.best_largest_miss, psi,
      best_scan, psi_scan, s.best_largest_miss / best_scan - 1);
  EXPECT_GT(zero, s.fraction.size() / 2) << "most directions should score zero (the plateau)";
  EXPECT_EQ(s.best_fraction, 0.0);
  samples::ValidationRecord record("asymptote_optimum_plateau", "15 deg grid, simplex to 0.1 deg");
  record.near("push angle to the relative velocity at the optimum [deg]", psi, psi_scan, 0.1, "scan's ring at");
  record.near("optimum's miss / the scan's largest", s.best_largest_miss / best_scan, 1.0, 2e-6, "the scan:");
}
