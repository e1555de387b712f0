// SPDX-License-Identifier: GPL-3.0-or-later
// `rubble nbody run`: the configuration, the time loop, snapshots, the
// energy log and the final aggregate catalogue.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "rubble/core/atomic_write.hpp"
#include "rubble/core/constants.hpp"
#include "rubble/core/error.hpp"
#include "rubble/core/formats.hpp"
#include "rubble/core/log.hpp"
#include "rubble/core/progress.hpp"
#include "rubble/core/provenance.hpp"
#include "rubble/core/signals.hpp"
#include "rubble/core/units.hpp"
#include "rubble/core/xdmf.hpp"
#include "rubble/nbody/nbody.hpp"

namespace rubble::nbody {
namespace fs = std::filesystem;

namespace {

Settings read_settings(config::Table root) {
  Settings s;
  auto g = root.section("gravity");
  const std::string method = g.choice_or("method", {"tree", "direct", "none"}, "tree");
  s.gravity = method == "tree" ? GravityMethod::tree : method == "direct" ? GravityMethod::direct : GravityMethod::none;
  s.tree.G = g.get_or<double>("G", s.tree.G);
  s.tree.theta = g.get_or<double>("theta", s.tree.theta);
  if (!(s.tree.theta > 0 && s.tree.theta < 1.5)) g.fail("theta", "must be in (0, 1.5)");
  s.tree.order = g.choice_or("multipole", {"quadrupole", "monopole"}, "quadrupole") == "quadrupole" ? 2 : 0;
  s.tree.opening = g.choice_or("opening", {"angle", "relative"}, "angle") == "angle" ? octree::Opening::angle
                                                                                     : octree::Opening::relative;
  s.tree.relative_tolerance = g.get_or<double>("relative_tolerance", s.tree.relative_tolerance);
  s.tree.softening = g.choice_or("softening", {"spline", "plummer"}, "spline") == "spline" ? octree::Softening::spline
                                                                                           : octree::Softening::plummer;
  s.softening_length = g.quantity_or("softening_length", units::length, s.softening_length);
  if (!(s.tree.relative_tolerance > 0)) g.fail("relative_tolerance", "must be positive");

  auto in = root.section("integrator");
  s.dt = in.quantity_or("dt", units::time, s.dt);
  s.eta = in.get_or<double>("eta", s.eta);
  s.eta_collision = in.get_or<double>("eta_collision", s.eta_collision);
  s.dt_max = in.quantity_or("dt_max", units::time, s.dt_max);
  s.block_levels = static_cast<int>(in.get_or<std::int64_t>("block_levels", s.block_levels));
  if (s.block_levels < 0 || s.block_levels > 30) in.fail("block_levels", "expected 0 (one global step) to 30");
  if (s.block_levels > 0 && s.dt > 0) in.fail("block_levels", "a fixed dt leaves nothing to choose per body");
  s.block_limiter = in.get_or<bool>("block_limiter", s.block_limiter);
  if (s.dt < 0) in.fail("dt", "must be positive (or absent for the automatic step)");
  if (!(s.eta > 0)) in.fail("eta", "must be positive");

  s.collisions = read_collisions(root.section("collisions"));
  return s;
}

std::string snapshot_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "bodies_%04d.h5", k);
  return buf;
}

// The catalogue of aggregates (rubble-fragments): one row per aggregate.
void write_catalogue(const fs::path& path, const Bodies& b, const std::vector<std::int64_t>& agg, std::size_t count,
                     double time, std::int64_t step, const config::Document& resolved) {
  std::vector<double> mass(count, 0), x(3 * count, 0), v(3 * count, 0), L(3 * count, 0), radius(count, 0),
      dmg(count, 0), I(6 * count, 0);
  std::vector<std::int64_t> members(count, 0), ids(count);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto k = static_cast<std::size_t>(agg[i]);
    mass[k] += b.m[i];
    members[k] += 1;
    dmg[k] += b.m[i] * b.damage[i];
    radius[k] += b.r[i] * b.r[i] * b.r[i];
    for (int d = 0; d < 3; ++d) x[3 * k + d] += b.m[i] * b.x[3 * i + d], v[3 * k + d] += b.m[i] * b.v[3 * i + d];
  }
  for (std::size_t k = 0; k < count; ++k) {
    for (int d = 0; d < 3; ++d) x[3 * k + d] /= mass[k], v[3 * k + d] /= mass[k];
    dmg[k] /= mass[k];
    radius[k] = std::cbrt(radius[k]);  // the members' volume as one sphere (voids not counted)
    ids[k] = static_cast<std::int64_t>(k);
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto k = static_cast<std::size_t>(agg[i]);
    double r[3], u[3];
    for (int d = 0; d < 3; ++d) r[d] = b.x[3 * i + d] - x[3 * k + d], u[d] = b.v[3 * i + d] - v[3 * k + d];
    const double Is = inertia_factor * b.m[i] * b.r[i] * b.r[i], m = b.m[i];
    L[3 * k] += m * (r[1] * u[2] - r[2] * u[1]) + Is * b.w[3 * i];
    L[3 * k + 1] += m * (r[2] * u[0] - r[0] * u[2]) + Is * b.w[3 * i + 1];
    L[3 * k + 2] += m * (r[0] * u[1] - r[1] * u[0]) + Is * b.w[3 * i + 2];
    const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    I[6 * k] += m * (r2 - r[0] * r[0]) + Is;
    I[6 * k + 1] += m * (r2 - r[1] * r[1]) + Is;
    I[6 * k + 2] += m * (r2 - r[2] * r[2]) + Is;
    I[6 * k + 3] -= m * r[0] * r[1];
    I[6 * k + 4] -= m * r[0] * r[2];
    I[6 * k + 5] -= m * r[1] * r[2];
  }
  // cumulative size distribution: fraction of aggregates at least this large
  formats::Distribution size{"size", "m", {}, {}, "aggregate radius: fraction of aggregates with radius <= value"};
  std::vector<double> sorted = radius;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    if (!size.values.empty() && sorted[k] == size.values.back()) {
      size.cdf.back() = static_cast<double>(k + 1) / static_cast<double>(count);
      continue;
    }
    size.values.push_back(sorted[k]);
    size.cdf.push_back(static_cast<double>(k + 1) / static_cast<double>(count));
  }
  using formats::Column;
  auto d = [](const std::vector<double>& a) { return std::span<const double>(a); };
  formats::Writer w(path, formats::Format::fragments);
  w.set_time(time, step);
  w.set_parameters(resolved);
  w.add_group("Fragments", count,
              {Column{"Masses", "kg", 1, d(mass), ""}, Column{"Coordinates", "m", 3, d(x), ""},
               Column{"Velocities", "m/s", 3, d(v), ""}, Column{"Radii", "m", 1, d(radius), ""},
               Column{"AngularMomenta", "kg m^2/s", 3, d(L), ""},
               Column{"NumMembers", "1", 1, std::span<const std::int64_t>(members), ""},
               Column{"MeanDamage", "1", 1, d(dmg), ""}, Column{"InertiaTensors", "kg m^2", 6, d(I), ""},
               Column{"FragmentIDs", "1", 1, std::span<const std::int64_t>(ids), ""}});
  w.add_group("Membership", b.size(),
              {Column{"ParticleIDs", "1", 1, std::span<const std::int64_t>(b.id), ""},
               Column{"FragmentIDs", "1", 1, std::span<const std::int64_t>(agg), ""}});
  if (count > 0) w.add_distribution(size);
  w.commit();
}

}  // namespace

RunSummary run(config::Document& doc, const fs::path& input, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto root = doc.root();
  const std::string name = root.get_or<std::string>("name", input.empty() ? "nbody" : input.stem().string());
  Settings settings = read_settings(root);
  auto run_t = root.section("run");
  double duration = run_t.quantity_or("duration", units::time, 0.0);
  if (opt.duration > 0) duration = opt.duration;
  if (!(duration > 0)) run_t.fail("duration", "give the time to follow, e.g. run.duration = \"2 d\" or --duration 2d");
  const auto outputs = run_t.get_or<std::int64_t>("outputs", 10);
  if (outputs < 1) run_t.fail("outputs", "must be at least 1");
  const auto max_steps = run_t.get_or<std::int64_t>("max_steps", 0);
  const double max_wall = run_t.quantity_or("max_wall_time", units::time, 0.0);
  const double tolerance = run_t.get_or<double>("aggregate_tolerance", 0.01);

  double t0 = 0, dissipated0 = 0;
  Bodies bodies;
  if (!input.empty()) {
    bodies = read_bodies(input, t0, dissipated0);
    root.accept("initial");
    root.accept("seed");
  } else {
    bodies = initial_bodies(root, settings.tree.G);
  }
  doc.check_unknown_keys();
  if (bodies.size() == 0) throw InputError((input.empty() ? std::string("[initial]") : input.string()) + ": no bodies");

  fs::create_directories(opt.out_dir);
  write_text_atomically(opt.out_dir / "config.resolved.toml", doc.resolved_toml());
  log::info("nbody '", name, "': ", bodies.size(), " bodies from ", input.empty() ? "[initial]" : input.string(),
            ", t = ", format_sim_time(t0), " to ", format_sim_time(t0 + duration));
  const char* grav = settings.gravity == GravityMethod::tree     ? "tree"
                     : settings.gravity == GravityMethod::direct ? "direct"
                                                                 : "none";
  log::info("gravity: ", grav,
            settings.gravity == GravityMethod::tree ? (" (theta " + std::to_string(settings.tree.theta) + ", " +
                                                       (settings.tree.order == 2 ? "quadrupole" : "monopole") + ")")
                                                    : std::string(),
            ", softening ", settings.tree.softening == octree::Softening::spline ? "spline" : "plummer",
            settings.softening_length >= 0 ? " " + std::to_string(settings.softening_length) + " m" : " = body radius",
            "; collisions: ", collision_model_name(settings.collisions), "; time steps: ",
            settings.block_levels > 0 ? "block (" + std::to_string(settings.block_levels) + " levels, limiter " +
                                            (settings.block_limiter ? "on" : "off") + ")"
                                      : "global",
            "; threads ", omp_get_max_threads());

  System sys(std::move(bodies), settings, t0);
  sys.set_dissipated(dissipated0);
  if (const auto* m = std::get_if<SoftSphere>(&settings.collisions); m && m->cohesion)
    log::info("cohesive springs: ", sys.springs());
  const Totals tot0 = sys.totals();
  const double E0 = tot0.energy() + dissipated0;

  std::vector<fs::path> written;
  int index = 0;
  auto snapshot = [&](const char* why) {
    fs::path p = opt.out_dir / snapshot_name(index++);
    std::size_t count = 0;
    auto agg = aggregates(sys.bodies(), tolerance, count);
    write_bodies(p, sys.bodies(), agg, sys.time(), sys.steps(), sys.dissipated(), doc);
    written.push_back(p);
    xdmf::write_series(opt.out_dir / "series.xmf", written);
    log::info("wrote ", p.string(), " (", why, ", t = ", format_sim_time(sys.time()), ", ", sys.bodies().size(),
              " bodies, ", count, " aggregates)");
  };

  std::ofstream log_csv(opt.out_dir / "energy.csv");
  if (!log_csv) throw RunError("cannot write " + (opt.out_dir / "energy.csv").string());
  log_csv << "step,time,dt,bodies,collisions,merges,bounces,kinetic_energy,spin_energy,potential_energy,"
             "total_energy,dissipated_energy,momentum_x,momentum_y,momentum_z,angular_momentum_x,"
             "angular_momentum_y,angular_momentum_z,wall_time\n";
  log_csv.precision(17);
  auto log_row = [&](const StepReport& r) {
    const Totals t = sys.totals();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    log_csv << sys.steps() << ',' << sys.time() << ',' << r.dt << ',' << sys.bodies().size() << ',' << r.collisions
            << ',' << r.merges << ',' << r.bounces << ',' << t.kinetic << ',' << t.spin << ',' << t.potential << ','
            << t.energy() << ',' << sys.dissipated() << ',' << t.momentum[0] << ',' << t.momentum[1] << ','
            << t.momentum[2] << ',' << t.angular_momentum[0] << ',' << t.angular_momentum[1] << ','
            << t.angular_momentum[2] << ',' << wall << '\n';
  };
  log_row(StepReport{});
  snapshot("initial state");

  RunSummary sum;
  const double t_end = t0 + duration;
  SignalGuard signals;
  Progress progress("nbody", t0, t_end);
  std::size_t collisions = 0, merges = 0;
  bool limit = false;
  for (std::int64_t k = 1; k <= outputs; ++k) {
    const double target = t0 + duration * static_cast<double>(k) / static_cast<double>(outputs);
    while (sys.time() < target * (1 - 1e-14)) {
      if (SignalGuard::received()) {
        sum.interrupted = true;
        break;
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      if ((max_steps > 0 && sys.steps() >= max_steps) || (max_wall > 0 && wall >= max_wall)) {
        log::info("stopping at ", max_steps > 0 && sys.steps() >= max_steps ? "run.max_steps" : "run.max_wall_time");
        limit = true;
        break;
      }
      StepReport r;
      try {
        r = sys.step(target - sys.time());
      } catch (const NumericalError& e) {
        throw RunError(std::string(e.what()) + " at t = " + format_sim_time(sys.time()) + "; the last good state is " +
                       written.back().string());
      }
      collisions += r.collisions;
      merges += r.merges;
      log_row(r);
      progress.update(sys.time(), sys.steps(), r.dt);
    }
    if (sum.interrupted || limit) {
      snapshot(limit ? "step or wall-time limit" : "interrupted");
      break;
    }
    snapshot(k == outputs ? "end time" : "output time");
  }
  progress.finish(sys.time(), sys.steps());
  log_csv.flush();

  std::size_t count = 0;
  auto agg = aggregates(sys.bodies(), tolerance, count);
  sum.catalogue = opt.out_dir / "fragments.h5";
  write_catalogue(sum.catalogue, sys.bodies(), agg, count, sys.time(), sys.steps(), doc);
  const Totals tot = sys.totals();
  double largest = 0;
  for (std::size_t i = 0; i < sys.bodies().size(); ++i)
    if (agg[i] == 0) largest += sys.bodies().m[i];
  sum.time = sys.time();
  sum.steps = sys.steps();
  sum.bodies = sys.bodies().size();
  sum.aggregates = count;
  sum.largest_fraction = tot.mass > 0 ? largest / tot.mass : 0;
  sum.energy_error = std::abs(tot.energy() + sys.dissipated() - E0) / std::max(std::abs(E0), 1e-300);
  log::info("collisions: ", collisions, " (", merges, " merges); energy: E0 = ", tot0.energy(),
            " J, E = ", tot.energy(), " J, dissipated ", sys.dissipated(),
            " J, |E + dissipated - E0|/|E0| = ", sum.energy_error);
  // size-frequency distribution: cumulative number of aggregates above a radius
  std::vector<double> radii(count, 0);
  for (std::size_t i = 0; i < sys.bodies().size(); ++i)
    radii[static_cast<std::size_t>(agg[i])] += std::pow(sys.bodies().r[i], 3);
  for (double& r : radii) r = std::cbrt(r);
  std::sort(radii.begin(), radii.end(), std::greater<>());
  std::printf("largest remnant: %.4f of the mass, %zu aggregates of %zu bodies\n", sum.largest_fraction, count,
              sum.bodies);
  std::printf("size-frequency distribution (aggregates with radius >= R):\n");
  for (std::size_t k = 0; k < radii.size();) {
    std::printf("  R >= %-12.4g m  N = %zu\n", radii[k], k + 1);
    k = k < 8 ? k + 1 : k * 2;
  }
  std::printf("catalogue: %s\n", sum.catalogue.string().c_str());
  return sum;
}

}  // namespace rubble::nbody
