// SPDX-License-Identifier: GPL-3.0-or-later
// Propagation model "numerical": Sun + Earth (+ Moon) and the fragment
// integrated with Boost.Odeint, the closest approach interpolated inside the
// step (docs/orbits.md, "Which model for which question").
#include "propagate_detail.hpp"

namespace rubble::orbits::propagate_detail {
namespace {

/// Heliocentric Sun + Earth (+ Moon) + one massless fragment, in the scaled
/// units (GM_sun = 1). The Sun sits at the origin, so each body also feels
/// the indirect term -GM_j r_j/r_j³ (the Sun's own acceleration towards body
/// j). Layout: fragment (6), Earth (6), Moon (6, optional). `sign` = -1
/// integrates backwards in time.
template <std::size_t N>
struct HelioSystem {
  double gm_earth = 0, gm_moon = 0, sign = 1;  ///< in units of GM_sun
  void operator()(const Vec<N>& x, Vec<N>& dx, double) const {
    constexpr int nb = N / 6;  // bodies: fragment, Earth, [Moon]
    const double gm[3] = {0.0, gm_earth, gm_moon};
    Vec3 r[3], a[3];
    double k[3];  // 1/r³
    for (int b = 0; b < nb; ++b) r[b] = Vec3(x[6 * b], x[6 * b + 1], x[6 * b + 2]), k[b] = inv_cube(r[b].squaredNorm());
    Vec3 indirect = Vec3::Zero();
    for (int j = 1; j < nb; ++j) indirect += gm[j] * k[j] * r[j];
    for (int b = 0; b < nb; ++b) {
      // Body b's own indirect term is the gm_b in (1 + gm_b).
      a[b] = -(1 + gm[b]) * k[b] * r[b] - indirect + gm[b] * k[b] * r[b];
      for (int j = 1; j < nb; ++j) {
        if (j == b) continue;
        const Vec3 d = r[b] - r[j];
        a[b] -= gm[j] * inv_cube(d.squaredNorm()) * d;
      }
    }
    for (int b = 0; b < nb; ++b)
      for (int c = 0; c < 3; ++c) {
        dx[6 * b + c] = sign * x[6 * b + 3 + c];
        dx[6 * b + 3 + c] = sign * a[b][c];
      }
  }
};

template <std::size_t N>
class NumericalPropagator final : public Propagator {
 public:
  NumericalPropagator(const Scenario& sc, const PropagationSettings& s) : Propagator(sc, s) {
    // Earth (and Moon) back from the epoch to the disruption under the same
    // dynamics, at a tolerance 100 times tighter, so that forward runs bring
    // Earth back to the ephemeris state at the epoch. The fragment slot
    // carries a massless passenger on the far side of the Sun (the nominal
    // body would sit on Earth's centre at the epoch).
    Vec<N> x{};
    put(x, 0, State{-sc.earth.r, -sc.earth.v});
    put(x, 1, sc.earth);
    if (N == 18) put(x, 2, State{sc.earth.r + sc.moon_geocentric.r, sc.earth.v + sc.moon_geocentric.v});
    const double gm_e = s.earth_gm / constants::GM_sun;
    HelioSystem<N> back{gm_e, gm_e * gm_moon_ratio, -1.0};
    PropagationSettings tight = s;
    tight.tolerance = std::max(1e-14, s.tolerance * 1e-2);
    integrate<N>(tight, back, x, 0.0, sc.lead_time / unit_time, never);
    start_ = x;
  }

  Encounter propagate(const State& f0) const override {
    Vec<N> x = start_;
    put(x, 0, f0);
    const double gm_e = settings_.earth_gm / constants::GM_sun;
    HelioSystem<N> sys{gm_e, gm_e * gm_moon_ratio, 1.0};
    ApproachTracker tr;
    const double soi = earth_sphere_of_influence();
    Encounter enc;
    enc.steps = integrate<N>(settings_, sys, x, -scenario_.lead_time / unit_time, settings_.window / unit_time,
                             [&](double t, const Vec<N>& y) {
                               const Vec3 d = unit_length * Vec3(y[0] - y[6], y[1] - y[7], y[2] - y[8]);
                               const Vec3 u = unit_speed * Vec3(y[3] - y[9], y[4] - y[10], y[5] - y[11]);
                               return tr.update(t * unit_time, d, u, soi) / unit_time;
                             });
    enc.distance = enc.impact_parameter = tr.best;
    enc.time = tr.best_t;
    enc.impact = tr.best < constants::R_earth;
    return enc;
  }

 private:
  /// Stores a state in the scaled units.
  static void put(Vec<N>& x, int body, const State& s) {
    for (int c = 0; c < 3; ++c) x[6 * body + c] = s.r[c] / unit_length, x[6 * body + 3 + c] = s.v[c] / unit_speed;
  }
  Vec<N> start_{};
};

}  // namespace

std::vector<KeyDoc> numerical_keys() { return {stepper_key(), tolerance_key(), moon_key(), window_key()}; }

std::unique_ptr<Propagator> make_numerical(const Scenario& sc, const PropagationSettings& s) {
  if (s.moon) return std::make_unique<NumericalPropagator<18>>(sc, s);
  return std::make_unique<NumericalPropagator<12>>(sc, s);
}

}  // namespace rubble::orbits::propagate_detail
