// SPDX-License-Identifier: GPL-3.0-or-later
// What the propagation models share (private to orbits/src): the scaled
// units of the integrated systems, the Boost.Odeint driver, the closest-
// approach tracker, and the factory of each model's unit
// (propagate_two_body.cpp, propagate_numerical.cpp, propagate_lvlh.cpp).
#pragma once

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "rubble/core/constants.hpp"
#include "rubble/core/error.hpp"
#include "rubble/orbits/orbits.hpp"

namespace rubble::orbits::propagate_detail {
namespace odeint = boost::numeric::odeint;

inline constexpr double gm_moon_ratio = 1 / 81.30056;  // M_moon / M_earth (IERS 2010 / DE430)
inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr std::int64_t max_steps = 2000000;

/// GM of Earth's two-body orbit about the Sun (analytic and LVLH models).
inline double gm_sun_earth(const PropagationSettings& s) { return constants::GM_sun + s.earth_gm; }

/// Units of the integrated systems: lengths in au, times in 1/n of a 1 au
/// orbit (58.1 d), so positions and velocities are of order one and one
/// absolute tolerance fits every component; GM_sun = 1.
inline constexpr double unit_length = constants::au;
inline const double unit_time = std::sqrt(constants::au * constants::au * constants::au / constants::GM_sun);
inline const double unit_speed = unit_length / unit_time;

/// 1/|r|³ from |r|².
inline double inv_cube(double r2) { return 1.0 / (r2 * std::sqrt(r2)); }

template <std::size_t N>
using Vec = std::array<double, N>;

/// Hermite cubic through (p0, v0) at s = 0 and (p1, v1) at s = 1 (h = step):
/// the closest approach of the relative path inside a step.
inline double hermite_min(const Vec3& p0, const Vec3& v0, const Vec3& p1, const Vec3& v1, double h, double& s_min) {
  auto at = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return Vec3((2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * v1);
  };
  // Golden-section search on |p(s)|² (unimodal across a sign change of p·v).
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double a = 0, b = 1, c = b - g * (b - a), d = a + g * (b - a);
  double fc = at(c).squaredNorm(), fd = at(d).squaredNorm();
  for (int it = 0; it < 60; ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = at(c).squaredNorm();
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = at(d).squaredNorm();
    }
  }
  s_min = 0.5 * (a + b);
  return at(s_min).norm();
}

/// Tracks the closest approach over accepted steps; the path between two
/// steps is a cubic Hermite interpolant, so near Earth the steps are kept
/// below a quarter of the time to cover the current distance (the
/// interpolant then resolves the pass to well below a metre), and while the
/// fragment approaches from further out.
struct ApproachTracker {
  double best = inf, best_t = 0;
  bool have_prev = false;
  Vec3 dp, dv;
  double tp = 0, gp = 0;

  /// Returns the largest next step [s] (infinity: none), or -1 to stop: the
  /// fragment is inside Earth, or (after the epoch) recedes beyond the
  /// sphere of influence.
  double update(double t, const Vec3& d, const Vec3& u, double soi) {
    const double g = d.dot(u);
    const double r = d.norm();
    if (r < best) best = r, best_t = t;
    if (have_prev && gp < 0 && g >= 0) {
      double s = 0;
      const double m = hermite_min(dp, dv, d, u, t - tp, s);
      if (m < best) best = m, best_t = tp + s * (t - tp);
    }
    dp = d, dv = u, tp = t, gp = g, have_prev = true;
    if (best < constants::R_earth) return -1;
    if (t > 0 && g > 0 && r > soi) return -1;
    return (g < 0 || r < soi) ? 0.25 * r / std::max(u.norm(), 1e-3) : inf;
  }
};

/// Steps until t1. After each accepted step the observer returns the largest
/// next step it allows (scaled time; infinity for no limit), or a negative
/// number to stop.
template <class System, std::size_t N, class Stepper, class Observer>
std::int64_t drive(Stepper stepper, const System& sys, Vec<N>& x, double t0, double t1, const Observer& observe) {
  double t = t0, dt = std::min(3600.0 / unit_time, t1 - t0), dt_max = inf;
  std::int64_t steps = 0;
  while (t < t1) {
    dt = std::min({dt, dt_max, t1 - t});
    const Vec<N> before = x;
    odeint::controlled_step_result r = stepper.try_step(sys, x, t, dt);
    if (r == odeint::fail) {
      x = before;
      if (!(dt * unit_time > 1e-6)) throw RunError("orbit integration: the step size fell below 1 us");
      continue;
    }
    ++steps;
    for (double c : x)
      if (!std::isfinite(c)) throw RunError("orbit integration produced a non-finite state");
    if (steps > max_steps) throw RunError("orbit integration: more than 2e6 steps; loosen the tolerance");
    dt_max = observe(t, x);
    if (dt_max < 0) break;
  }
  return steps;
}

/// Runs a system (in the scaled units) with the chosen Boost.Odeint
/// stepper; abs_factor scales the absolute tolerance (relative-motion
/// coordinates are small). Backward runs flip the system's sign instead.
template <std::size_t N, class System, class Observer>
std::int64_t integrate(const PropagationSettings& s, const System& sys, Vec<N>& x, double t0, double t1,
                       const Observer& observe, double abs_factor = 1.0) {
  const double rel = s.tolerance, abs = s.tolerance * abs_factor;
  switch (s.stepper) {
    case Stepper::dopri5:
      return drive<System, N>(odeint::make_controlled(abs, rel, odeint::runge_kutta_dopri5<Vec<N>>()), sys, x, t0, t1,
                              observe);
    case Stepper::fehlberg78:
      return drive<System, N>(odeint::make_controlled(abs, rel, odeint::runge_kutta_fehlberg78<Vec<N>>()), sys, x, t0,
                              t1, observe);
    case Stepper::bulirsch_stoer:
      return drive<System, N>(odeint::bulirsch_stoer<Vec<N>>(abs, rel), sys, x, t0, t1, observe);
  }
  return 0;
}

inline constexpr auto never = [](double, const auto&) { return inf; };

/// The models' units: two-body and patched conics (one class, the model
/// chosen in the settings), Sun + Earth (+ Moon), LVLH relative motion.
/// The [propagation] keys each model reads (its unit defines the list) and
/// the shared key documents they are made of (propagate.cpp).
std::vector<KeyDoc> two_body_keys();
std::vector<KeyDoc> numerical_keys();
std::vector<KeyDoc> lvlh_keys();
KeyDoc window_key();
KeyDoc approach_tolerance_key();
KeyDoc stepper_key();
KeyDoc tolerance_key();
KeyDoc moon_key();

std::unique_ptr<Propagator> make_two_body(const Scenario& sc, const PropagationSettings& s);
std::unique_ptr<Propagator> make_numerical(const Scenario& sc, const PropagationSettings& s);
std::unique_ptr<Propagator> make_lvlh(const Scenario& sc, const PropagationSettings& s);

}  // namespace rubble::orbits::propagate_detail
