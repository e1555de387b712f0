// SPDX-License-Identifier: GPL-3.0-or-later
// Debris propagation behind one interface (docs/orbits.md): the settings,
// the scenario, the Propagator base and its factory; each model is its own
// unit (propagate_two_body.cpp, propagate_numerical.cpp, propagate_lvlh.cpp).
#include <algorithm>

#include "propagate_detail.hpp"
#include "rubble/core/units.hpp"

namespace rubble::orbits {

using propagate_detail::inf;

namespace propagate_detail {

// The keys the models share, with the defaults of PropagationSettings.
KeyDoc window_key() { return {"window", "s", params_detail::number_text(PropagationSettings{}.window)}; }
KeyDoc approach_tolerance_key() {
  return {"approach_tolerance", "m", params_detail::number_text(PropagationSettings{}.approach_tolerance)};
}
KeyDoc stepper_key() { return {"stepper", "choice", stepper_name(PropagationSettings{}.stepper)}; }
KeyDoc tolerance_key() { return {"tolerance", "1", params_detail::number_text(PropagationSettings{}.tolerance)}; }
KeyDoc moon_key() { return {"moon", "bool", PropagationSettings{}.moon ? "true" : "false"}; }

}  // namespace propagate_detail

namespace {
constexpr Model all_models[] = {Model::two_body, Model::patched_conics, Model::numerical, Model::lvlh};
}  // namespace

std::vector<KeyDoc> propagation_keys(Model m) {
  switch (m) {
    case Model::two_body:
    case Model::patched_conics:
      return propagate_detail::two_body_keys();
    case Model::numerical:
      return propagate_detail::numerical_keys();
    case Model::lvlh:
      return propagate_detail::lvlh_keys();
  }
  return {};
}

PropagationSettings read_propagation(const config::Table& t) {
  PropagationSettings s;
  s.model = t.choice_or("model", models, s.model);
  const std::vector<KeyDoc> mine = propagation_keys(s.model);
  const auto reads = [](const std::vector<KeyDoc>& keys, const std::string& key) {
    return std::any_of(keys.begin(), keys.end(), [&](const KeyDoc& k) { return k.key == key; });
  };
  // A key the chosen model does not read: say which models do (the reader
  // would only call it unknown, and a silently ignored key misleads).
  for (Model other : all_models)
    for (const KeyDoc& k : propagation_keys(other)) {
      if (!t.has(k.key) || reads(mine, k.key)) continue;
      std::string by;
      for (Model m : all_models)
        if (reads(propagation_keys(m), k.key)) by += std::string(by.empty() ? "" : ", ") + model_name(m);
      t.fail(k.key, std::string("is read by the ") + by + " model(s), not by '" + model_name(s.model) +
                        "'; set propagation.model to one of them or remove the key");
    }
  if (reads(mine, "stepper")) s.stepper = t.choice_or("stepper", steppers, s.stepper);
  if (reads(mine, "tolerance")) s.tolerance = t.get_or<double>("tolerance", s.tolerance);
  if (reads(mine, "moon")) s.moon = t.get_or<bool>("moon", s.moon);
  if (reads(mine, "window")) s.window = t.quantity_or("window", units::time, s.window);
  if (reads(mine, "approach_tolerance")) {
    s.approach_tolerance = t.quantity_or("approach_tolerance", units::length, s.approach_tolerance);
    if (!(s.approach_tolerance > 0)) t.fail("approach_tolerance", "must be positive");
  }
  return s;
}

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
