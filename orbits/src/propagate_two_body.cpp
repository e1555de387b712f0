// SPDX-License-Identifier: GPL-3.0-or-later
// Propagation models "two-body" and "patched-conics": heliocentric Kepler
// orbits for the fragment and Earth, the closest approach from their relative
// motion, and for patched conics the geocentric hyperbola inside the sphere
// of influence (docs/orbits.md, "Which model for which question").
#include "propagate_detail.hpp"

namespace rubble::orbits::propagate_detail {
namespace {

/// Linear closest approach of relative motion d + u τ: τ* and the distance.
std::pair<double, double> linear_closest(const Vec3& d, const Vec3& u) {
  const double uu = u.squaredNorm();
  const double tau = uu > 0 ? -d.dot(u) / uu : 0.0;
  return {tau, (d + u * tau).norm()};
}
// ------------------------------------------------------------------ analytic models

class AnalyticPropagator final : public Propagator {
 public:
  AnalyticPropagator(const Scenario& sc, const PropagationSettings& s) : Propagator(sc, s) {}

  Encounter propagate(const State& f0) const override {
    const double lead = scenario_.lead_time;
    const double mu_e = gm_sun_earth(settings_);
    // Fragment and Earth at the epoch, then the closest approach of their
    // relative motion along a straight line; re-evaluated on the Kepler
    // orbits at the predicted time while the solar tide could bend the
    // relative path by more than settings.approach_tolerance over the time
    // to the closest approach (the bend is ½ (GM/r³) |d| τ²).
    double t = 0;
    State f = kepler_propagate(f0, lead, constants::GM_sun);
    State E = scenario_.earth;
    auto [tau, dist] = linear_closest(f.r - E.r, f.v - E.v);
    const double rE = E.r.norm(), tide = 0.5 * constants::GM_sun / (rE * rE * rE);
    auto bend = [&](double tau_, const State& a, const State& b) { return tide * (a.r - b.r).norm() * tau_ * tau_; };
    for (int it = 0; it < 8 && bend(tau, f, E) > settings_.approach_tolerance; ++it) {
      const double t_new = std::clamp(t + tau, -lead, settings_.window);
      if (t_new == t) break;
      t = t_new;
      f = kepler_propagate(f0, t + lead, constants::GM_sun);
      E = kepler_propagate(scenario_.earth, t, mu_e);
      std::tie(tau, dist) = linear_closest(f.r - E.r, f.v - E.v);
    }
    Encounter enc;
    const Vec3 d = f.r - E.r, u = f.v - E.v;
    // A closest approach outside the followed interval [disruption, epoch +
    // window] counts at the interval's end, as the integrating models do.
    const double t_ca = std::clamp(t + tau, -lead, settings_.window);
    if (t_ca != t + tau) dist = (d + u * (t_ca - t)).norm();
    enc.time = t_ca;
    enc.distance = dist;
    enc.impact_parameter = dist;
    if (settings_.model == Model::two_body) {
      enc.impact = dist < constants::R_earth;
      return enc;
    }
    // Patched conics: inside the sphere of influence the fragment follows
    // the geocentric hyperbola whose asymptote is this straight line (the
    // heliocentric relative velocity there is v_∞, the line's distance from
    // Earth the B-plane impact parameter b).
    const double soi = earth_sphere_of_influence();
    const double vinf = u.norm();
    enc.v_infinity = vinf;
    if (dist >= soi || settings_.earth_gm <= 0) {
      enc.impact = dist < constants::R_earth;
      return enc;
    }
    const double gm = settings_.earth_gm;
    enc.impact = dist < capture_radius(vinf, gm, constants::R_earth);
    // Perigee of the hyperbola: r_p = (GM/v∞²)(sqrt(1 + (b v∞²/GM)²) - 1).
    const double k = gm / (vinf * vinf);
    if (t_ca != t + tau) {  // the pass is outside the interval: no hyperbola there
      enc.impact = dist < constants::R_earth;
      return enc;
    }
    enc.distance = k * (std::sqrt(1 + (dist / k) * (dist / k)) - 1);
    return enc;
  }
};

}  // namespace

std::vector<KeyDoc> two_body_keys() { return {window_key(), approach_tolerance_key()}; }

std::unique_ptr<Propagator> make_two_body(const Scenario& sc, const PropagationSettings& s) {
  return std::make_unique<AnalyticPropagator>(sc, s);
}

}  // namespace rubble::orbits::propagate_detail
