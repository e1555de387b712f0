// SPDX-License-Identifier: GPL-3.0-or-later
// Debris propagation behind one interface (docs/orbits.md): the settings,
// the scenario, the Propagator base and its factory; each model is its own
// unit (propagate_two_body.cpp, propagate_numerical.cpp, propagate_lvlh.cpp).
#include "propagate_detail.hpp"

namespace rubble::orbits {

using propagate_detail::inf;

PropagationSettings::PropagationSettings()
    : earth_gm(constants::GM_earth), window(2 * constants::day), approach_tolerance(1e3) {}

Model parse_model(const std::string& n) {
  if (auto m = models.find(n)) return *m;
  throw InputError("model '" + n + "': choose " + models.choices_text());
}

Stepper parse_stepper(const std::string& n) {
  if (auto s = steppers.find(n)) return *s;
  throw InputError("stepper '" + n + "': choose dopri5 (Dormand-Prince 5(4)), fehlberg78 or bulirsch-stoer");
}

double earth_sphere_of_influence() { return constants::au * std::pow(constants::GM_earth / constants::GM_sun, 0.4); }

double capture_radius(double v_inf, double gm, double radius) {
  if (!(v_inf > 0)) return inf;
  return radius * std::sqrt(1 + 2 * gm / (radius * v_inf * v_inf));
}

Eigen::Matrix3d lvlh_frame(const State& c) {
  Eigen::Matrix3d R;
  const Vec3 x = c.r.normalized(), z = c.r.cross(c.v).normalized();
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Scenario make_scenario(const ImpactingOrbit& orbit, double epoch_jd, double lead_time, bool with_moon,
                       EphemerisModel ephemeris) {
  if (!(lead_time > 0)) throw InputError("lead time: must be positive (the disruption comes before the impact)");
  Scenario s;
  s.epoch_jd = epoch_jd;
  s.lead_time = lead_time;
  s.nominal = orbit.state;
  s.earth = earth_state(epoch_jd, ephemeris);
  if (with_moon) s.moon_geocentric = moon_geocentric_state(epoch_jd);
  return s;
}

Propagator::Propagator(const Scenario& sc, const PropagationSettings& s) : scenario_(sc), settings_(s) {
  disruption_ = kepler_propagate(sc.nominal, -sc.lead_time, constants::GM_sun);
  lvlh_ = lvlh_frame(disruption_);
}
Propagator::~Propagator() = default;

std::unique_ptr<Propagator> Propagator::make(const Scenario& sc, const PropagationSettings& s) {
  if (!(s.tolerance > 0 && s.tolerance < 1e-2)) throw InputError("tolerance: must be in (0, 1e-2)");
  if (!(s.window > 0)) throw InputError("window: must be positive");
  if (!(sc.lead_time > 0)) throw InputError("lead time: must be positive");
  if (s.moon && s.model != Model::numerical)
    throw InputError(std::string("model ") + model_name(s.model) + ": the Moon is only in the numerical model");
  switch (s.model) {
    case Model::two_body:
    case Model::patched_conics:
      return propagate_detail::make_two_body(sc, s);
    case Model::numerical:
      return propagate_detail::make_numerical(sc, s);
    case Model::lvlh:
      return propagate_detail::make_lvlh(sc, s);
  }
  return nullptr;
}

}  // namespace rubble::orbits
