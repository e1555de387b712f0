// SPDX-License-Identifier: GPL-3.0-or-later
// Debris propagation models behind one interface (two-body, patched conics, Sun+Earth(+Moon), LVLH). Part of the orbit
// module (rubble/orbits/orbits.hpp includes every part; docs/orbits.md).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "rubble/core/config.hpp"
#include "rubble/core/constants.hpp"
#include "rubble/core/names.hpp"
#include "rubble/core/params.hpp"
#include "rubble/orbits/ephemeris.hpp"
#include "rubble/orbits/solver.hpp"

namespace rubble::orbits {

/// The debris propagation models (docs/orbits.md, "Which model for which
/// question"):
///  two_body        heliocentric Kepler for the fragment and for Earth, closest
///                  approach from the relative motion near the epoch; Earth
///                  has no gravity, so a hit is a pass within R_E;
///  patched_conics  the same to Earth's sphere of influence, then the
///                  geocentric hyperbola: a hit when the B-plane impact
///                  parameter is below R_E sqrt(1 + v_esc²/v_∞²);
///  numerical       Sun + Earth (+ Moon) integrated with Boost.Odeint, closest
///                  approach found by interpolation inside the step;
///  lvlh            nonlinear relative motion in the LVLH frame of the nominal
///                  (Keplerian, elliptic) orbit, with Earth's attraction as a
///                  perturbation, integrated with Boost.Odeint.
enum class Model { two_body, patched_conics, numerical, lvlh };
inline constexpr auto models = name_table<Model>({{Model::two_body, "two-body"},
                                                  {Model::two_body, "two_body", Named<Model>::alias},
                                                  {Model::patched_conics, "patched-conics"},
                                                  {Model::patched_conics, "patched_conics", Named<Model>::alias},
                                                  {Model::numerical, "numerical"},
                                                  {Model::lvlh, "lvlh"}});
inline const char* model_name(Model m) { return models.name(m); }
Model parse_model(const std::string& name);

/// Boost.Odeint steppers: Dormand-Prince 5(4), Fehlberg 7(8), Bulirsch-Stoer.
enum class Stepper { dopri5, fehlberg78, bulirsch_stoer };
inline constexpr auto steppers =
    name_table<Stepper>({{Stepper::dopri5, "dopri5"},
                         {Stepper::fehlberg78, "fehlberg78"},
                         {Stepper::bulirsch_stoer, "bulirsch-stoer"},
                         {Stepper::bulirsch_stoer, "bulirsch_stoer", Named<Stepper>::alias}});
inline const char* stepper_name(Stepper s) { return steppers.name(s); }
Stepper parse_stepper(const std::string& name);

/// The settings of the propagation models; the member initialisers are the
/// only defaults. Each model reads some of them (propagation_keys): the
/// configuration reader refuses a key the chosen model does not read.
struct PropagationSettings {
  Model model = Model::patched_conics;
  Stepper stepper = Stepper::dopri5;      ///< numerical, lvlh
  double tolerance = 1e-10;               ///< relative error per step (numerical, lvlh)
  bool moon = false;                      ///< numerical: add the Moon (ERFA) as a third body
  double earth_gm = constants::GM_earth;  ///< Earth's GM [m^3/s^2]; 0 makes Earth massless (tests)
  double window = 2 * constants::day;     ///< how long after the epoch encounters are followed [s]
  /// two-body, patched conics: the straight-line closest approach is
  /// re-evaluated on the Kepler orbits while the solar tide could bend the
  /// relative path by more than this [m]
  double approach_tolerance = 1e3;
};

/// The [propagation] keys a model reads besides `model`, with their units
/// and defaults (each model's unit defines its list): two-body and patched
/// conics read window and approach_tolerance; numerical stepper, tolerance,
/// moon and window; lvlh stepper, tolerance and window.
std::vector<KeyDoc> propagation_keys(Model m);
/// A [propagation] table: the model, then the keys that model reads. A key
/// of another model is an error naming the model it belongs to; errors name
/// the key.
PropagationSettings read_propagation(const config::Table& t);

/// One fragment's passage by Earth.
struct Encounter {
  double distance = 0;          ///< closest approach to Earth's centre [m]
  double time = 0;              ///< of the closest approach, relative to the epoch [s]
  double impact_parameter = 0;  ///< B-plane impact parameter (patched conics; otherwise the distance) [m]
  double v_infinity = 0;        ///< speed relative to Earth far from it [m/s] (0 when not computed)
  bool impact = false;
  std::int64_t steps = 0;  ///< integrator steps (numerical, lvlh)
};

/// The nominal impacting orbit, the epoch and the lead time: what every
/// fragment of a study shares.
struct Scenario {
  double epoch_jd = 0;
  double lead_time = 0;   ///< disruption at t = -lead_time before the epoch [s]
  State nominal;          ///< the impacting orbit at the epoch (at Earth's centre)
  State earth;            ///< Earth at the epoch
  State moon_geocentric;  ///< the Moon at the epoch (used when settings.moon)
};

/// Builds the scenario for an impacting orbit from the ephemeris.
Scenario make_scenario(const ImpactingOrbit& orbit, double epoch_jd, double lead_time, bool with_moon,
                       EphemerisModel ephemeris = EphemerisModel::erfa);

/// One interface for the four models. A propagator is built once per
/// scenario (the numerical model integrates Earth and Moon back to the
/// disruption there) and is then safe to call from many threads.
class Propagator {
 public:
  static std::unique_ptr<Propagator> make(const Scenario& scenario, const PropagationSettings& settings);
  virtual ~Propagator();
  /// The nominal body at the disruption, on its two-body orbit.
  const State& disruption_state() const { return disruption_; }
  /// Columns: the LVLH axes of the nominal orbit at the disruption (x radial
  /// out, y along-track in the orbit plane, z along the orbit normal).
  const Eigen::Matrix3d& lvlh_axes() const { return lvlh_; }
  /// Follows a fragment given by its heliocentric state at the disruption.
  virtual Encounter propagate(const State& fragment) const = 0;
  const Scenario& scenario() const { return scenario_; }
  const PropagationSettings& settings() const { return settings_; }

 protected:
  Propagator(const Scenario& scenario, const PropagationSettings& settings);
  Scenario scenario_;
  PropagationSettings settings_;
  State disruption_;
  Eigen::Matrix3d lvlh_;
};

/// The LVLH axes of an orbit at a state (columns x, y, z as above).
Eigen::Matrix3d lvlh_frame(const State& chief);

/// Nonlinear relative motion (Schaub & Junkins 2018, eq 14.15; elliptic
/// chief on a Kepler orbit, no perturbation): the deputy's LVLH position and
/// velocity (rotating-frame derivative) after dt, integrated with
/// Dormand-Prince 5(4) at the relative tolerance. For tests and studies.
State lvlh_relative_propagate(const State& chief, const State& relative, double dt, double mu, double tolerance);

/// Sphere-of-influence radius of Earth, a_E (m_E / m_S)^(2/5) [m].
double earth_sphere_of_influence();
/// The gravitational-focusing capture radius R_E sqrt(1 + v_esc²/v_∞²).
double capture_radius(double v_infinity, double earth_gm, double earth_radius);

}  // namespace rubble::orbits
