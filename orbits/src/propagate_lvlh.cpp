// SPDX-License-Identifier: GPL-3.0-or-later
// Propagation model "lvlh": nonlinear relative motion in the LVLH frame of
// the nominal orbit with Earth's attraction as a perturbation (docs/orbits.md, "Which model for which question").
#include "propagate_detail.hpp"

namespace rubble::orbits::propagate_detail {
namespace {

// ------------------------------------------------------------------ LVLH relative motion

/// Layout: ρ (3), ρ' (3) in the LVLH frame; the chief's r, ṙ, θ, θ̇ (4);
/// Earth's heliocentric r, v (6).
using LvlhState = Vec<16>;

struct LvlhSystem {
  double mu = constants::GM_sun, gm_earth = 0;
  Vec3 P, Q, W;  ///< perifocal axes of the chief orbit
  void operator()(const LvlhState& s, LvlhState& ds, double) const {
    const double x = s[0], y = s[1], z = s[2], xd = s[3], yd = s[4], zd = s[5];
    const double rc = s[6], rcd = s[7], th = s[8], thd = s[9];
    const double thdd = -2 * rcd * thd / rc;
    const double k = mu * inv_cube((rc + x) * (rc + x) + y * y + z * z);
    Vec3 a(-k * (rc + x) + mu / (rc * rc), -k * y, -k * z);
    const Vec3 rE(s[10], s[11], s[12]);
    const double kE = inv_cube(rE.squaredNorm());
    const Vec3 aE = -(mu + gm_earth) * kE * rE;  // Earth's own heliocentric motion
    if (gm_earth > 0) {
      const double c = std::cos(th), sn = std::sin(th);
      const Vec3 ex = c * P + sn * Q, ey = -sn * P + c * Q;
      const Vec3 r_dep = (rc + x) * ex + y * ey + z * W;
      const Vec3 d = r_dep - rE;
      // Earth's pull on the deputy and the indirect term (the chief feels
      // neither: it is the Keplerian nominal orbit).
      const Vec3 g = -gm_earth * inv_cube(d.squaredNorm()) * d - gm_earth * kE * rE;
      a += Vec3(g.dot(ex), g.dot(ey), g.dot(W));
    }
    ds[0] = xd, ds[1] = yd, ds[2] = zd;
    ds[3] = 2 * thd * yd + thdd * y + thd * thd * x + a.x();
    ds[4] = -2 * thd * xd - thdd * x + thd * thd * y + a.y();
    ds[5] = a.z();
    ds[6] = rcd;
    ds[7] = rc * thd * thd - mu / (rc * rc);
    ds[8] = thd;
    ds[9] = thdd;
    for (int c = 0; c < 3; ++c) ds[10 + c] = s[13 + c], ds[13 + c] = aE[c];
  }
};

struct ChiefSetup {
  Vec3 P, Q, W;
  double r, rdot, theta, thetadot;
};

ChiefSetup chief_setup(const State& chief, double mu) {
  const Elements el = elements_from_state(chief, mu);
  const Vec3 h = chief.r.cross(chief.v);
  ChiefSetup c;
  c.W = h.normalized();
  c.r = chief.r.norm();
  c.rdot = chief.r.dot(chief.v) / c.r;
  c.thetadot = h.norm() / (c.r * c.r);
  // Perifocal axes from the radial direction and the true anomaly (works for
  // e = 0 too, where the "periapsis" is the reference direction of the
  // elements).
  c.theta = el.true_anomaly;
  const Vec3 ex = chief.r / c.r, ey = c.W.cross(ex);
  c.P = std::cos(c.theta) * ex - std::sin(c.theta) * ey;
  c.Q = std::sin(c.theta) * ex + std::cos(c.theta) * ey;
  return c;
}

/// Inertial relative state → LVLH (rotating-frame velocity).
State to_lvlh(const Eigen::Matrix3d& R, double thetadot, const State& rel_inertial) {
  State s;
  s.r = R.transpose() * rel_inertial.r;
  s.v = R.transpose() * rel_inertial.v - Vec3(0, 0, thetadot).cross(s.r);
  return s;
}

/// The LVLH integration state in the scaled units from SI quantities.
LvlhState lvlh_start(const State& rel, const ChiefSetup& c, const State& earth) {
  return LvlhState{rel.r.x() / unit_length,   rel.r.y() / unit_length,   rel.r.z() / unit_length,
                   rel.v.x() / unit_speed,    rel.v.y() / unit_speed,    rel.v.z() / unit_speed,
                   c.r / unit_length,         c.rdot / unit_speed,       c.theta,
                   c.thetadot * unit_time,    earth.r.x() / unit_length, earth.r.y() / unit_length,
                   earth.r.z() / unit_length, earth.v.x() / unit_speed,  earth.v.y() / unit_speed,
                   earth.v.z() / unit_speed};
}

/// Relative coordinates are small (1e-5 au for a 1e6 m cloud): the absolute
/// tolerance is 1e-4 of the relative one, in au.
constexpr double lvlh_abs_factor = 1e-4;

class LvlhPropagator final : public Propagator {
 public:
  LvlhPropagator(const Scenario& sc, const PropagationSettings& s) : Propagator(sc, s) {
    chief_ = chief_setup(disruption_, constants::GM_sun);
    earth0_ = kepler_propagate(sc.earth, -sc.lead_time, gm_sun_earth(s));
  }

  Encounter propagate(const State& f0) const override {
    const State rel = to_lvlh(lvlh_, chief_.thetadot, State{f0.r - disruption_.r, f0.v - disruption_.v});
    LvlhState x = lvlh_start(rel, chief_, earth0_);
    const LvlhSystem sys{1.0, settings_.earth_gm / constants::GM_sun, chief_.P, chief_.Q, chief_.W};
    ApproachTracker tr;
    const double soi = earth_sphere_of_influence();
    Encounter enc;
    auto observe = [&](double t, const LvlhState& y) {
      // Earth in the LVLH frame, R^T (r_E - r_c), with the rotating-frame
      // derivative.
      const double c = std::cos(y[8]), sn = std::sin(y[8]);
      const Vec3 ex = c * chief_.P + sn * chief_.Q, ey = -sn * chief_.P + c * chief_.Q;
      Eigen::Matrix3d R;
      R.col(0) = ex, R.col(1) = ey, R.col(2) = chief_.W;
      const Vec3 rc = y[6] * ex, vc = y[7] * ex + y[6] * y[9] * ey;
      const State e = to_lvlh(R, y[9], State{Vec3(y[10], y[11], y[12]) - rc, Vec3(y[13], y[14], y[15]) - vc});
      const Vec3 d = unit_length * (Vec3(y[0], y[1], y[2]) - e.r);
      const Vec3 u = unit_speed * (Vec3(y[3], y[4], y[5]) - e.v);
      return tr.update(t * unit_time, d, u, soi) / unit_time;
    };
    enc.steps = integrate<16>(settings_, sys, x, -scenario_.lead_time / unit_time, settings_.window / unit_time,
                              observe, lvlh_abs_factor);
    enc.distance = enc.impact_parameter = tr.best;
    enc.time = tr.best_t;
    enc.impact = tr.best < constants::R_earth;
    return enc;
  }

 private:
  ChiefSetup chief_;
  State earth0_;
};

}  // namespace

std::vector<KeyDoc> lvlh_keys() { return {stepper_key(), tolerance_key(), window_key()}; }

std::unique_ptr<Propagator> make_lvlh(const Scenario& sc, const PropagationSettings& s) {
  return std::make_unique<LvlhPropagator>(sc, s);
}

}  // namespace rubble::orbits::propagate_detail

namespace rubble::orbits {

using namespace propagate_detail;

State lvlh_relative_propagate(const State& chief, const State& rel, double dt, double mu, double tolerance) {
  const ChiefSetup c = chief_setup(chief, mu);
  LvlhState x = lvlh_start(rel, c, State{Vec3(unit_length, 0, 0), Vec3::Zero()});
  const LvlhSystem sys{mu / constants::GM_sun, 0.0, c.P, c.Q, c.W};
  PropagationSettings s;
  s.stepper = Stepper::dopri5;
  s.tolerance = tolerance;
  integrate<16>(s, sys, x, 0.0, dt / unit_time, never, lvlh_abs_factor);
  return State{unit_length * Vec3(x[0], x[1], x[2]), unit_speed * Vec3(x[3], x[4], x[5])};
}

}  // namespace rubble::orbits
