// SPDX-License-Identifier: GPL-3.0-or-later
// Approach-asymptote optimisation (ADRC n.d. III.B): cost map over the sphere
// and GSL Nelder-Mead refinement from the best cells.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <numeric>

#include "rubble/core/constants.hpp"
#include "rubble/orbits/orbits.hpp"

namespace rubble::orbits {
namespace {

constexpr double deg = constants::pi / 180.0;

struct Objective {
  const std::function<double(double, double)>* cost;
  int* evaluations;
  std::exception_ptr error;  ///< an exception inside GSL's callback, rethrown after
  double operator()(double az, double el) const {
    ++*evaluations;
    return (*cost)(az, el);
  }
};

/// GSL calls this from C: exceptions must not unwind through it.
double gsl_objective(const gsl_vector* x, void* params) {
  auto& f = *static_cast<Objective*>(params);
  try {
    return f(gsl_vector_get(x, 0), gsl_vector_get(x, 1));
  } catch (...) {
    if (!f.error) f.error = std::current_exception();
    return GSL_NAN;
  }
}

struct GslFree {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
  void operator()(gsl_multimin_fminimizer* m) const { gsl_multimin_fminimizer_free(m); }
};

/// Azimuth in [0, 360) and elevation in [-90, 90] of a direction.
void normalise(double& az, double& el) {
  const Vec3 d = asymptote_direction(az, el);
  el = std::asin(std::clamp(d.z(), -1.0, 1.0)) / deg;
  az = std::atan2(d.y(), d.x()) / deg;
  if (az < 0) az += 360;
}

}  // namespace

Debris rotate_cloud(const Debris& reference, const Vec3& axis) {
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), axis.normalized()).toRotationMatrix();
  Debris d = reference;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Vec3 v = R * Vec3(reference.dv[3 * k], reference.dv[3 * k + 1], reference.dv[3 * k + 2]);
    for (int j = 0; j < 3; ++j) d.dv[3 * k + j] = v[j];
  }
  return d;
}

SphereSearch minimise_on_sphere(const std::function<double(double, double)>& cost, const SearchSettings& s) {
  if (!(s.azimuth_step_deg > 0 && s.azimuth_step_deg <= 180 && s.elevation_step_deg > 0 && s.elevation_step_deg <= 90))
    throw InputError("search: azimuth_step_deg must be in (0, 180] and elevation_step_deg in (0, 90]");
  SphereSearch out;
  const int naz = std::max(1, static_cast<int>(std::lround(360.0 / s.azimuth_step_deg)));
  const int nel = std::max(1, static_cast<int>(std::lround(180.0 / s.elevation_step_deg)));
  for (int a = 0; a < naz; ++a) out.azimuth_deg.push_back((a + 0.5) * 360.0 / naz);
  for (int e = 0; e < nel; ++e) out.elevation_deg.push_back(-90 + (e + 0.5) * 180.0 / nel);
  Objective f{&cost, &out.evaluations, nullptr};
  out.cost.resize(static_cast<std::size_t>(naz) * nel);
  for (int e = 0; e < nel; ++e)
    for (int a = 0; a < naz; ++a) out.cost[e * naz + a] = f(out.azimuth_deg[a], out.elevation_deg[e]);
  std::vector<std::size_t> order(out.cost.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto x, auto y) { return out.cost[x] < out.cost[y]; });
  const std::size_t worst =
      static_cast<std::size_t>(std::max_element(out.cost.begin(), out.cost.end()) - out.cost.begin());
  out.worst_azimuth_deg = out.azimuth_deg[worst % naz];
  out.worst_elevation_deg = out.elevation_deg[worst / naz];
  out.worst_cost = out.cost[worst];
  out.best_azimuth_deg = out.azimuth_deg[order[0] % naz];
  out.best_elevation_deg = out.elevation_deg[order[0] / naz];
  out.best_cost = out.cost[order[0]];
  if (!s.refine) return out;
  gsl_set_error_handler_off();
  const gsl_multimin_fminimizer_type* T = gsl_multimin_fminimizer_nmsimplex2;
  gsl_multimin_function F{&gsl_objective, 2, &f};
  for (int k = 0; k < std::min<int>(s.starts, static_cast<int>(order.size())); ++k) {
    std::unique_ptr<gsl_vector, GslFree> x(gsl_vector_alloc(2)), step(gsl_vector_alloc(2));
    gsl_vector_set(x.get(), 0, out.azimuth_deg[order[k] % naz]);
    gsl_vector_set(x.get(), 1, out.elevation_deg[order[k] / naz]);
    gsl_vector_set(step.get(), 0, 0.5 * 360.0 / naz);
    gsl_vector_set(step.get(), 1, 0.5 * 180.0 / nel);
    std::unique_ptr<gsl_multimin_fminimizer, GslFree> m(gsl_multimin_fminimizer_alloc(T, 2));
    gsl_multimin_fminimizer_set(m.get(), &F, x.get(), step.get());
    for (int it = 0; it < s.max_iterations && !f.error; ++it) {
      if (gsl_multimin_fminimizer_iterate(m.get()) != GSL_SUCCESS) break;
      // Converged when the simplex is smaller than 0.1 deg.
      if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m.get()), 0.1) == GSL_SUCCESS) break;
    }
    if (f.error) std::rethrow_exception(f.error);
    if (m->fval < out.best_cost) {
      out.best_cost = m->fval;
      out.best_azimuth_deg = gsl_vector_get(m->x, 0);
      out.best_elevation_deg = gsl_vector_get(m->x, 1);
    }
  }
  normalise(out.best_azimuth_deg, out.best_elevation_deg);
  return out;
}

AsymptoteSearch search_asymptote(const Propagator& p, const Debris& reference, const SearchSettings& s) {
  if (reference.size() == 0) throw InputError("search: the cloud has no fragments");
  const auto [lightest, heaviest] = std::minmax_element(reference.mass.begin(), reference.mass.end());
  const std::size_t largest = static_cast<std::size_t>(heaviest - reference.mass.begin());
  const double total = std::accumulate(reference.mass.begin(), reference.mass.end(), 0.0);
  const double eps = 0.5 * *lightest / total, R = constants::R_earth;
  // Every evaluation's fraction and miss distance, in the order made: the
  // first ones are the grid's cells.
  struct Seen {
    double cost, fraction, miss;
  };
  std::vector<Seen> seen;
  const std::function<double(double, double)> cost = [&](double az, double el) {
    const Dispersion r = disperse(p, rotate_cloud(reference, asymptote_direction(az, el)));
    const double miss = r.encounters[largest].distance;
    seen.push_back({r.impacting_mass_fraction + eps * R / (R + miss), r.impacting_mass_fraction, miss});
    return seen.back().cost;
  };
  const SphereSearch g = minimise_on_sphere(cost, s);
  AsymptoteSearch out;
  out.azimuth_deg = g.azimuth_deg;
  out.elevation_deg = g.elevation_deg;
  out.evaluations = g.evaluations;
  for (std::size_t k = 0; k < g.cost.size(); ++k) out.fraction.push_back(seen[k].fraction);
  const auto best = std::find_if(seen.begin(), seen.end(), [&](const Seen& x) { return x.cost == g.best_cost; });
  out.best_azimuth_deg = g.best_azimuth_deg;
  out.best_elevation_deg = g.best_elevation_deg;
  out.best_fraction = best->fraction;
  out.best_largest_miss = best->miss;
  const std::size_t worst =
      static_cast<std::size_t>(std::max_element(out.fraction.begin(), out.fraction.end()) - out.fraction.begin());
  out.worst_azimuth_deg = out.azimuth_deg[worst % out.azimuth_deg.size()];
  out.worst_elevation_deg = out.elevation_deg[worst / out.azimuth_deg.size()];
  out.worst_fraction = out.fraction[worst];
  return out;
}

}  // namespace rubble::orbits
