// SPDX-License-Identifier: GPL-3.0-or-later
// `rubble orbits sweep`: many orbits × lead times × asymptote searches, over
// MPI ranks and OpenMP threads, resumable (docs/orbits.md).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "rubble/core/atomic_write.hpp"
#include "rubble/core/config.hpp"
#include "rubble/core/constants.hpp"
#include "rubble/core/log.hpp"
#include "rubble/core/mpi.hpp"
#include "rubble/core/progress.hpp"
#include "rubble/orbits/orbits.hpp"

namespace rubble::orbits {
namespace fs = std::filesystem;
namespace {

constexpr double deg = constants::pi / 180.0;

struct SweepConfig {
  std::uint64_t seed = 1;
  double epoch_jd = 0;
  EphemerisModel ephemeris = EphemerisModel::erfa;
  std::vector<double> lead_times;
  // orbits: an explicit list, or draws from a population
  std::vector<OrbitSample> explicit_orbits;
  std::string population = "pha";
  SamplingMode mode = SamplingMode::marginal;
  Bounds bounds;
  std::size_t orbit_count = 4;
  std::string branch, node;
  // cloud
  std::string parametric, fragments, cloud_from = "statistics";
  std::size_t fragment_count = 10000;
  bool recentre = true;
  PropagationSettings propagation;
  SearchSettings search;
};

std::pair<double, double> range_or(const config::Table& t, const char* key, double lo, double hi) {
  const auto v = t.quantity_array_or(key, units::dimensionless, {lo, hi});
  if (v.size() != 2 || !(v[0] <= v[1])) t.fail(key, "give the bounds as [min, max] with min <= max");
  return {v[0], v[1]};
}

SweepConfig read_config(config::Document& doc) {
  SweepConfig c;
  auto root = doc.root();
  c.seed = static_cast<std::uint64_t>(root.get_or<std::int64_t>("seed", static_cast<std::int64_t>(c.seed)));
  auto sc = root.section("scenario");
  c.epoch_jd = parse_epoch(sc.get_or<std::string>("epoch", "2030-01-03"));
  c.ephemeris = sc.choice_or("ephemeris", ephemeris_models, EphemerisModel::erfa);
  c.lead_times = sc.quantity_array_or("lead_times", units::time, {15 * constants::day});
  for (double t : c.lead_times)
    if (!(t > 0)) sc.fail("lead_times", "every lead time must be positive");
  if (auto o = root.optional_table("orbits")) {
    const auto a = o->quantity_array("a_au", units::dimensionless);
    const auto e = o->quantity_array("e", units::dimensionless);
    const auto i = o->quantity_array("i_deg", units::dimensionless);
    if (a.size() != e.size() || a.size() != i.size()) o->fail("a_au", "a_au, e and i_deg must have equal lengths");
    for (std::size_t k = 0; k < a.size(); ++k) c.explicit_orbits.push_back({a[k], e[k], i[k]});
    c.branch = o->choice_or("branch", {"", "inbound", "outbound"}, "");
    c.node = o->choice_or("node", {"", "ascending", "descending"}, "");
  } else {
    auto p = root.section("population");
    c.population = p.get_or<std::string>("source", c.population);
    c.mode = p.choice_or("mode", {"marginal", "joint"}, "marginal") == "joint" ? SamplingMode::joint
                                                                               : SamplingMode::marginal;
    c.orbit_count =
        static_cast<std::size_t>(p.get_or<std::int64_t>("orbits", static_cast<std::int64_t>(c.orbit_count)));
    std::tie(c.bounds.a_min_au, c.bounds.a_max_au) = range_or(p, "a_au", 0.0, 1e9);
    std::tie(c.bounds.e_min, c.bounds.e_max) = range_or(p, "e", 0.0, 1.0);
    std::tie(c.bounds.i_min_deg, c.bounds.i_max_deg) = range_or(p, "i_deg", 0.0, 180.0);
  }
  auto cl = root.section("cloud");
  c.parametric = cl.get_or<std::string>("parametric", "");
  c.fragments = cl.get_or<std::string>("fragments", "");
  if (c.parametric.empty() == c.fragments.empty())
    cl.fail("parametric", "give exactly one of cloud.parametric (\"count=1e4,speed=5 m/s,...\") and cloud.fragments");
  c.fragment_count =
      static_cast<std::size_t>(cl.get_or<std::int64_t>("count", static_cast<std::int64_t>(c.fragment_count)));
  c.cloud_from = cl.choice_or("from", {"statistics", "catalogue"}, c.cloud_from);
  c.recentre = cl.get_or<bool>("recentre", c.recentre);
  c.propagation = read_propagation(root.section("propagation"));
  auto se = root.section("search");
  c.search.azimuth_step_deg = se.get_or<double>("azimuth_step_deg", c.search.azimuth_step_deg);
  c.search.elevation_step_deg = se.get_or<double>("elevation_step_deg", c.search.elevation_step_deg);
  c.search.starts = static_cast<int>(se.get_or<std::int64_t>("starts", c.search.starts));
  c.search.max_iterations = static_cast<int>(se.get_or<std::int64_t>("max_iterations", c.search.max_iterations));
  c.search.refine = se.get_or<bool>("refine", c.search.refine);
  doc.check_unknown_keys();
  return c;
}

const char* header =
    "task,orbit,a_au,e,i_deg,branch,node,lead_time_d,model,fragments,best_azimuth_deg,best_elevation_deg,"
    "best_fraction,best_largest_miss_m,worst_azimuth_deg,worst_elevation_deg,worst_fraction,along_track_fraction,"
    "evaluations,wall_s\n";

std::string task_name(std::size_t task) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "task_%06zu.csv", task);
  return buf;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

SweepSummary run_sweep(const fs::path& config_path, const std::vector<std::string>& overrides, const fs::path& out,
                       bool fresh) {
  auto doc = config::Document::from_file(config_path);
  for (const auto& s : overrides) doc.apply_override(s);
  const SweepConfig c = read_config(doc);
  const int rank = mpi::rank(), ranks = mpi::size();
  const std::size_t norbits = c.explicit_orbits.empty() ? c.orbit_count : c.explicit_orbits.size();
  const std::size_t nlead = c.lead_times.size();
  SweepSummary summary;
  summary.tasks = norbits * nlead;
  // Finished tasks are reused only for the same configuration.
  const std::string resolved = doc.resolved_toml();
  const fs::path stamp = out / "config.resolved.toml";
  if (fresh && rank == 0) {
    fs::remove_all(out / "tasks");
    fs::remove_all(out / "maps");
    fs::remove(stamp);
  }
  mpi::barrier();
  if (fs::exists(stamp) && read_text(stamp) != resolved)
    throw InputError(out.string() + " holds a sweep with another configuration (" + stamp.string() +
                     "); choose another --out, or pass --fresh to discard it");
  mpi::barrier();
  fs::create_directories(out / "tasks");
  fs::create_directories(out / "maps");
  if (rank == 0) write_text_atomically(stamp, resolved);
  const State earth = earth_state(c.epoch_jd, c.ephemeris);
  std::optional<Population> pop;
  std::optional<PopulationSampler> sampler;
  if (c.explicit_orbits.empty()) {
    pop = Population::open(c.population);
    sampler = pop->sampler(c.mode, c.bounds);
  }
  log::info("orbits sweep: ", norbits, " orbits × ", nlead, " lead times = ", summary.tasks, " tasks on ", ranks,
            " rank(s) × ", omp_get_max_threads(), " thread(s); model ", model_name(c.propagation.model), ", grid ",
            c.search.azimuth_step_deg, "° × ", c.search.elevation_step_deg, "°, epoch ", format_epoch(c.epoch_jd));
  const auto start = std::chrono::steady_clock::now();
  std::size_t mine = 0, mine_done = 0;
  for (std::size_t t = static_cast<std::size_t>(rank); t < summary.tasks; t += static_cast<std::size_t>(ranks)) ++mine;
  std::array<std::size_t, 4> rejected{0, 0, 0, 0};
  for (std::size_t task = static_cast<std::size_t>(rank); task < summary.tasks;
       task += static_cast<std::size_t>(ranks)) {
    const fs::path file = out / "tasks" / task_name(task);
    if (fs::exists(file)) {
      ++summary.skipped;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t k = task / nlead, j = task % nlead;
    // The orbit and the cloud come from streams keyed by the orbit and the
    // task, so every rank count gives the same numbers.
    const RandomStreams streams(c.seed);
    OrbitSample sample;
    if (c.explicit_orbits.empty()) {
      RandomStream rng = streams.stream("sweep_orbit", k);
      const ImpactingDraw d = draw_impacting(*sampler, rng, earth.r);
      for (int r = 0; r < 4; ++r) rejected[r] += d.rejected[r];
      sample = d.sample;
    } else {
      sample = c.explicit_orbits[k];
    }
    const auto sol = solve_impacting_orbits(sample, earth.r, constants::GM_sun);
    const ImpactingOrbit* orbit = nullptr;
    try {
      orbit = &pick_solution(sol, c.branch, c.node);
    } catch (const InputError& e) {
      throw InputError(config_path.string() + ": [orbits] branch/node, orbit " + std::to_string(k) + ": " + e.what());
    }
    const Scenario scen = make_scenario(*orbit, c.epoch_jd, c.lead_times[j], c.propagation.moon, c.ephemeris);
    const auto prop = Propagator::make(scen, c.propagation);
    const RandomStreams cloud_streams(splitmix64(c.seed ^ splitmix64(task + 1)));
    Debris ref = !c.parametric.empty()
                     ? parametric_cloud(CloudParameters::parse(c.parametric), Vec3::UnitX(), cloud_streams)
                 : c.cloud_from == "catalogue"
                     ? cloud_from_catalogue(c.fragments, Vec3::UnitX())
                     : cloud_from_fragments(c.fragments, c.fragment_count, Vec3::UnitX(), cloud_streams);
    if (c.recentre) recentre(ref);
    const AsymptoteSearch s = search_asymptote(*prop, ref, c.search);
    const double along = disperse(*prop, rotate_cloud(ref, asymptote_direction(90, 0))).impacting_mass_fraction;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ostringstream row;
    row.precision(10);
    row << task << "," << k << "," << sample.a_au << "," << sample.e << "," << sample.i_deg << ","
        << branch_name(orbit->branch) << "," << node_name(orbit->node) << "," << c.lead_times[j] / constants::day << ","
        << model_name(c.propagation.model) << "," << ref.size() << "," << s.best_azimuth_deg << ","
        << s.best_elevation_deg << "," << s.best_fraction << "," << s.best_largest_miss << "," << s.worst_azimuth_deg
        << "," << s.worst_elevation_deg << "," << s.worst_fraction << "," << along << "," << s.evaluations << ","
        << wall << "\n";
    std::ostringstream map;
    map.precision(10);
    map << "azimuth_deg,elevation_deg,impacting_mass_fraction\n";
    for (std::size_t e = 0; e < s.elevation_deg.size(); ++e)
      for (std::size_t a = 0; a < s.azimuth_deg.size(); ++a)
        map << s.azimuth_deg[a] << "," << s.elevation_deg[e] << "," << s.fraction[e * s.azimuth_deg.size() + a] << "\n";
    write_text_atomically(out / "maps" / task_name(task), map.str());
    write_text_atomically(file, row.str());  // last: its presence marks the task done
    ++summary.done_here;
    ++mine_done;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = elapsed / mine_done * double(mine - mine_done - summary.skipped);
    log::info("orbits sweep: task ", task + 1, "/", summary.tasks, " (a = ", sample.a_au, " au, e = ", sample.e,
              ", i = ", sample.i_deg, " deg, lead ", c.lead_times[j] / constants::day, " d): least ", s.best_fraction,
              " at (", s.best_azimuth_deg, ", ", s.best_elevation_deg, ") deg, most ", s.worst_fraction, "; ",
              format_duration(wall), ", ETA ", format_duration(std::max(0.0, eta)));
  }
  if (c.explicit_orbits.empty())
    log::info("orbits sweep: population draws rejected on this rank: ", rejected[1],
              " (Earth's distance outside [q, Q]), ", rejected[2], " (inclination), ", rejected[3], " (not bound)");
  mpi::barrier();
  summary.table = out / "sweep.csv";
  if (rank == 0) {
    std::string table = header;
    for (std::size_t task = 0; task < summary.tasks; ++task) {
      const fs::path file = out / "tasks" / task_name(task);
      if (!fs::exists(file)) throw RunError(file.string() + ": missing after the sweep (a rank failed?)");
      table += read_text(file);
    }
    write_text_atomically(summary.table, table);
  }
  mpi::barrier();
  return summary;
}

}  // namespace rubble::orbits
