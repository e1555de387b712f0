// SPDX-License-Identifier: GPL-3.0-or-later
// The orbit module (docs/orbits.md): impacting orbits for a NEO population,
// debris clouds dispersing from a disruption a lead time before impact, the
// impacting mass, and the approach asymptote that makes it least (seed 002
// section III).
//
// Frame and units everywhere: heliocentric, ecliptic and equinox J2000, SI
// (m, m/s, s); epochs are Julian dates in TDB. Elements use degrees and au
// only where their names say so.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rubble/core/error.hpp"
#include "rubble/core/random.hpp"

namespace CLI {
class App;
}

namespace rubble::orbits {

using Vec3 = Eigen::Vector3d;

struct State {
  Vec3 r = Vec3::Zero();  ///< position [m]
  Vec3 v = Vec3::Zero();  ///< velocity [m/s]
};

/// A problem the orbit geometry rules out (no impacting orbit, an orbit that
/// cannot be propagated): the message says why and what to change.
class OrbitError : public InputError {
 public:
  using InputError::InputError;
};

// ------------------------------------------------------------------ time

/// Parses an epoch: an ISO date "2029-04-13", "2029-04-13T12:30:00" (a TDB
/// calendar date), "JD2461500.5" or a bare Julian date "2461500.5" (TDB).
/// Returns the Julian date; throws InputError naming the text otherwise.
double parse_epoch(const std::string& text);
/// The ISO calendar date (TDB) of a Julian date, to the second.
std::string format_epoch(double jd);

// ------------------------------------------------------------------ ephemeris

enum class EphemerisModel { erfa, standish };
const char* ephemeris_name(EphemerisModel m);
EphemerisModel parse_ephemeris(const std::string& name);

/// Earth's heliocentric state at a TDB Julian date: ERFA's eraEpv00 (a few km
/// from DE405) rotated from the ICRS to the ecliptic of J2000, or the Standish
/// (1992, JPL) approximate Keplerian elements of the Earth-Moon barycentre
/// (1800-2050; errors of order 1e4 km).
State earth_state(double jd, EphemerisModel model = EphemerisModel::erfa);
/// The Moon's geocentric state (ERFA eraMoon98, Meeus 1998; about 10 km).
State moon_geocentric_state(double jd);

// ------------------------------------------------------------------ elements

/// Osculating Keplerian elements; angles in radians. For e ≥ 1, a < 0.
struct Elements {
  double a = 0, e = 0, i = 0, raan = 0, argp = 0, true_anomaly = 0;
};
Elements elements_from_state(const State& s, double mu);
State state_from_elements(const Elements& el, double mu);

// ------------------------------------------------------------------ Kepler

/// Universal-variable two-body propagation (Goodyear/Danby formulation with
/// Stumpff functions; Laguerre-Conway iteration), valid for elliptic,
/// parabolic and hyperbolic orbits. Throws OrbitError if it cannot converge
/// (never returns NaN).
State kepler_propagate(const State& s, double dt, double mu);

// ------------------------------------------------------------------ population

/// A (a, e, i) sample; a in au, i in degrees.
struct OrbitSample {
  double a_au = 0, e = 0, i_deg = 0;
};

struct Bounds {
  double a_min_au = 0, a_max_au = 1e9;
  double e_min = 0, e_max = 1;
  double i_min_deg = 0, i_max_deg = 180;
  bool contains(const OrbitSample& s) const;
};

enum class SamplingMode { marginal, joint };

/// Draws (a, e, i) from a population restricted to bounds (see Population).
class PopulationSampler {
 public:
  /// One draw by inverse-transform sampling of the marginals (a, e, i
  /// independent, as seed 002 does) or of the joint table (a cell by its
  /// weight, then uniform inside it); a list population draws a row.
  OrbitSample draw(RandomStream& rng) const;
  /// The cumulative distribution of a marginal ("a_au", "e", "i_deg") at x
  /// that draw() follows (marginal sampling of a table only).
  double marginal_cdf(const std::string& variable, double x) const;

  struct Impl;
  explicit PopulationSampler(std::shared_ptr<const Impl> impl);

 private:
  std::shared_ptr<const Impl> impl_;
};

/// A population table: marginal histograms of a, e, i and a joint 3-D
/// histogram (orbits/data, derived by workflows/orbits/make_population.py
/// from Granvik et al. 2018), or a user's element list.
class Population {
 public:
  /// "neo" (5,000 objects of the debiased model) or "pha" (5,000 with MOID
  /// <= 0.05 au); the tables are compiled into the executable.
  static Population builtin(const std::string& name);
  /// A CSV element list with a header naming columns a (au), e and i (deg)
  /// (a_au, i_deg or inc also accepted); each row one orbit, drawn uniformly.
  static Population from_csv(const std::filesystem::path& path);
  static std::vector<std::string> builtin_names();

  Population(Population&&) noexcept;
  Population& operator=(Population&&) noexcept;
  ~Population();

  /// A sampler within bounds: the tables are cut to the bounds (a bin that
  /// straddles one keeps its overlapping share), so no draw is wasted on them.
  /// Throws InputError when nothing is left inside the bounds.
  PopulationSampler sampler(SamplingMode mode, const Bounds& bounds) const;
  const std::string& name() const;

 private:
  struct Impl;
  explicit Population(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// ------------------------------------------------------------------ impacting orbits

enum class Branch { inbound, outbound };  ///< v_r < 0 (before perihelion) or v_r ≥ 0
enum class Node { ascending, descending };  ///< argument of latitude with cos u > 0, or < 0

struct ImpactingOrbit {
  State state;          ///< heliocentric state at the epoch (r = Earth's centre)
  Elements elements;
  Branch branch = Branch::outbound;
  Node node = Node::ascending;
  double residual = 0;  ///< max |f_k| / scale of the GSL solution
  double closed_form_difference = 0;  ///< |v_gsl - v_geometric| / v
};

/// Why an (a, e, i) draw cannot meet Earth at an epoch (empty: it can).
enum class Rejection { none, distance, inclination, eccentricity };
const char* rejection_name(Rejection r);
/// Checks r within [a(1-e), a(1+e)] and tan i ≥ |tan β| (β: Earth's ecliptic
/// latitude), and 0 ≤ e < 1, a > 0.
Rejection reachable(const OrbitSample& s, const Vec3& earth_position);

/// A draw that can meet Earth, with the count of draws rejected before it
/// (indexed by Rejection).
struct ImpactingDraw {
  OrbitSample sample;
  std::array<std::size_t, 4> rejected{0, 0, 0, 0};
};
/// Draws until reachable(); throws OrbitError after max_tries draws.
ImpactingDraw draw_impacting(const PopulationSampler& sampler, RandomStream& rng, const Vec3& earth_position,
                             std::size_t max_tries = 100000);

/// All orbits with these (a, e, i) that pass through Earth's centre at the
/// epoch: seed 002 eqs 6-8 solved for (v_x, v_y, v_z) with GSL's hybridsj
/// multiroot solver and the analytic Jacobian, from starting points that
/// assume Earth in the ecliptic; each solution is cross-checked against the
/// closed-form geometric solution (angular momentum normal to r with
/// h_z = h cos i). Up to four: inbound/outbound × ascending/descending; a
/// double root (sin θ = 0 or Earth at its extreme latitude) is returned once.
/// Throws OrbitError saying why when there is none.
std::vector<ImpactingOrbit> solve_impacting_orbits(const OrbitSample& s, const Vec3& earth_position,
                                                   double mu);

/// The residuals f1..f3 of seed 002 eq 8 for a velocity (for tests).
std::array<double, 3> velocity_system(const Vec3& v, const Vec3& r, double h, double cos_i, double v_r,
                                      double speed);

const char* branch_name(Branch b);
const char* node_name(Node n);

/// Registers `rubble orbits` (solve, sample, disperse, sweep).
void add_orbits_command(CLI::App& app, int& exit_code);

}  // namespace rubble::orbits
