// SPDX-License-Identifier: GPL-3.0-or-later
// The `rubble orbits` subcommands.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <utility>

#include "rubble/core/atomic_write.hpp"
#include "rubble/core/constants.hpp"
#include "rubble/core/log.hpp"
#include "rubble/core/provenance.hpp"
#include "rubble/core/units.hpp"
#include "rubble/orbits/cli.hpp"
#include "rubble/orbits/orbits.hpp"

namespace rubble::orbits {
namespace {

constexpr double deg = constants::pi / 180.0;

std::string json_vec(const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

std::string solutions_json(double jd, const State& earth, const std::vector<ImpactingOrbit>& sol) {
  std::ostringstream os;
  os.precision(17);
  os << "{\"epoch_jd\": " << jd << ", \"earth\": {\"position_m\": " << json_vec(earth.r)
     << ", \"velocity_m_s\": " << json_vec(earth.v) << "}, \"solutions\": [";
  for (std::size_t k = 0; k < sol.size(); ++k) {
    const auto& s = sol[k];
    const auto& el = s.elements;
    os << (k ? ", " : "") << "{\"position_m\": " << json_vec(s.state.r) << ", \"velocity_m_s\": " << json_vec(s.state.v)
       << ", \"a_au\": " << el.a / constants::au << ", \"e\": " << el.e << ", \"i_deg\": " << el.i / deg
       << ", \"raan_deg\": " << el.raan / deg << ", \"argp_deg\": " << el.argp / deg
       << ", \"true_anomaly_deg\": " << el.true_anomaly / deg << ", \"node\": \"" << node_name(s.node)
       << "\", \"branch\": \"" << branch_name(s.branch) << "\"}";
  }
  os << "]}";
  return os.str();
}

void print_solutions(double jd, const State& earth, const std::vector<ImpactingOrbit>& sol) {
  std::printf("epoch %s (JD %.6f TDB)\n", format_epoch(jd).c_str(), jd);
  std::printf("Earth (heliocentric, ecliptic J2000): r = [%.6e, %.6e, %.6e] m, v = [%.6e, %.6e, %.6e] m/s\n",
              earth.r.x(), earth.r.y(), earth.r.z(), earth.v.x(), earth.v.y(), earth.v.z());
  std::printf("%zu impacting orbit%s:\n", sol.size(), sol.size() == 1 ? "" : "s");
  for (const auto& s : sol) {
    const auto& el = s.elements;
    std::printf(
        "  %-10s %-9s v = [%.6e, %.6e, %.6e] m/s  a = %.6f au  e = %.6f  i = %.4f deg  "
        "raan = %.4f deg  argp = %.4f deg  nu = %.4f deg  (residual %.1e, vs closed form %.1e)\n",
        node_name(s.node), branch_name(s.branch), s.state.v.x(), s.state.v.y(), s.state.v.z(), el.a / constants::au,
        el.e, el.i / deg, el.raan / deg, el.argp / deg, el.true_anomaly / deg, s.residual, s.closed_form_difference);
  }
}

/// The options that pick one impacting orbit: (a, e, i), the epoch, the
/// ephemeris and which of the solutions.
struct OrbitOptions {
  double a = 0, e = 0, i = 0;
  std::string epoch, ephemeris = "erfa", branch, node;
  void add(CLI::App* app, bool pick) {
    app->add_option("--a", a, "Semi-major axis [au]")->required();
    app->add_option("--e", e, "Eccentricity")->required();
    app->add_option("--i", i, "Inclination to the ecliptic [deg]")->required();
    app->add_option("--epoch", epoch, "Impact epoch: ISO date (TDB) or Julian date")->required();
    app->add_option("--ephemeris", ephemeris, "Earth ephemeris: erfa or standish")->capture_default_str();
    if (pick) {
      app->add_option("--branch", branch, "Which solution: inbound or outbound (default: the first found)");
      app->add_option("--node", node, "Which solution: ascending or descending (default: the first found)");
    }
  }
  /// The chosen solution (the first that matches --branch and --node).
  ImpactingOrbit pick(const std::vector<ImpactingOrbit>& sol) const {
    try {
      return pick_solution(sol, branch, node);
    } catch (const InputError& e) {
      throw InputError(std::string("--branch/--node: ") + e.what());
    }
  }
};

double parse_duration(const std::string& text, const char* option) {
  try {
    const double t = units::parse_quantity_as(text, units::time);
    if (!(t > 0)) throw InputError(std::string(option) + ": must be positive");
    return t;
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(option) + ": " + e.what() + " (write e.g. 15d or \"36 h\")");
  }
}

}  // namespace

void add_orbits_command(CLI::App& parent, int& exit_code) {
  auto* orb = parent.add_subcommand("orbits",
                                    "Impacting orbits, debris dispersion and impacting mass, asymptote "
                                    "optimisation (docs/orbits.md)");
  orb->require_subcommand(1);

  struct SolveOpts {
    OrbitOptions orbit;
    bool json = false;
  };
  auto so = std::make_shared<SolveOpts>();
  auto* solve = orb->add_subcommand("solve",
                                    "Every orbit with the given (a, e, i) that meets Earth's centre at the "
                                    "epoch (ADRC n.d. eqs 6-8)");
  so->orbit.add(solve, false);
  solve->add_flag("--json", so->json, "Print one JSON object (for scripts)");
  solve->callback([so, &exit_code] {
    const double jd = parse_epoch(so->orbit.epoch);
    const State earth = earth_state(jd, parse_ephemeris(so->orbit.ephemeris));
    const auto sol = solve_impacting_orbits({so->orbit.a, so->orbit.e, so->orbit.i}, earth.r, constants::GM_sun);
    if (so->json) std::cout << solutions_json(jd, earth, sol) << "\n";
    else print_solutions(jd, earth, sol);
    exit_code = 0;
  });

  struct SampleOpts {
    std::string population = "neo", epoch, mode = "marginal";
    std::size_t count = 10;
    std::uint64_t seed = 1;
    std::vector<double> a_range, e_range, i_range;
  };
  auto sa = std::make_shared<SampleOpts>();
  auto* sample = orb->add_subcommand("sample",
                                     "Draw impacting (a, e, i) from a population and report the rejected "
                                     "draws");
  sample->add_option("--population", sa->population, "Built-in table (neo, pha) or a CSV element list")
      ->capture_default_str();
  sample->add_option("--epoch", sa->epoch, "Impact epoch: ISO date (TDB) or Julian date")->required();
  sample->add_option("--count", sa->count, "Number of impacting orbits")->capture_default_str();
  sample->add_option("--mode", sa->mode, "marginal (a, e, i independent) or joint")->capture_default_str();
  sample->add_option("--seed", sa->seed, "Random seed")->capture_default_str();
  sample->add_option("--a-range", sa->a_range, "Bounds on a [au]: MIN MAX")->expected(2);
  sample->add_option("--e-range", sa->e_range, "Bounds on e: MIN MAX")->expected(2);
  sample->add_option("--i-range", sa->i_range, "Bounds on i [deg]: MIN MAX")->expected(2);
  sample->callback([sa, &exit_code] {
    const double jd = parse_epoch(sa->epoch);
    const State earth = earth_state(jd);
    Bounds b;
    if (!sa->a_range.empty()) std::tie(b.a_min_au, b.a_max_au) = std::pair(sa->a_range[0], sa->a_range[1]);
    if (!sa->e_range.empty()) std::tie(b.e_min, b.e_max) = std::pair(sa->e_range[0], sa->e_range[1]);
    if (!sa->i_range.empty()) std::tie(b.i_min_deg, b.i_max_deg) = std::pair(sa->i_range[0], sa->i_range[1]);
    if (sa->mode != "marginal" && sa->mode != "joint")
      throw InputError("--mode: '" + sa->mode + "' is neither 'marginal' nor 'joint'");
    const Population pop = Population::open(sa->population);
    const auto sampler = pop.sampler(sa->mode == "joint" ? SamplingMode::joint : SamplingMode::marginal, b);
    const RandomStreams streams(sa->seed);
    std::array<std::size_t, 4> rejected{0, 0, 0, 0};
    std::printf("# population %s, %s sampling, epoch %s, seed %llu\n", pop.name().c_str(), sa->mode.c_str(),
                format_epoch(jd).c_str(), static_cast<unsigned long long>(sa->seed));
    std::printf("index,a_au,e,i_deg,solutions\n");
    for (std::size_t k = 0; k < sa->count; ++k) {
      RandomStream rng = streams.stream("orbit_sample", k);
      const ImpactingDraw d = draw_impacting(sampler, rng, earth.r);
      for (int r = 0; r < 4; ++r) rejected[r] += d.rejected[r];
      const auto sol = solve_impacting_orbits(d.sample, earth.r, constants::GM_sun);
      std::printf("%zu,%.9g,%.9g,%.9g,%zu\n", k, d.sample.a_au, d.sample.e, d.sample.i_deg, sol.size());
    }
    const std::size_t total = sa->count + rejected[1] + rejected[2] + rejected[3];
    log::info("orbits sample: ", sa->count, " impacting orbits from ", total, " draws; rejected ", rejected[1],
              " (Earth's distance outside [q, Q]), ", rejected[2], " (inclination below Earth's latitude), ",
              rejected[3], " (not bound)");
    exit_code = 0;
  });

  struct DisperseOpts {
    OrbitOptions orbit;
    // The propagation defaults are PropagationSettings' own.
    std::string lead = "15d", model = model_name(PropagationSettings{}.model),
                stepper = stepper_name(PropagationSettings{}.stepper), fragments, cloud, out = "dispersion.h5", summary,
                window = params_detail::number_text(PropagationSettings{}.window) + " s",
                approach = params_detail::number_text(PropagationSettings{}.approach_tolerance) + " m",
                cloud_from = "statistics";
    double tolerance = PropagationSettings{}.tolerance, azimuth = 90, elevation = 0;
    std::size_t count = 10000;
    std::uint64_t seed = 1;
    bool moon = false, keep_drift = false;
    int threads = 0;
  };
  auto dp = std::make_shared<DisperseOpts>();
  auto* dis = orb->add_subcommand("disperse",
                                  "Disperse a debris cloud from the disruption a lead time before impact "
                                  "and score the mass that still hits Earth");
  dp->orbit.add(dis, true);
  dis->add_option("--lead-time", dp->lead, "Time from the disruption to the impact epoch")->capture_default_str();
  dis->add_option("--model", dp->model, "two-body, patched-conics, numerical or lvlh")->capture_default_str();
  dis->add_option("--stepper", dp->stepper, "numerical/lvlh: dopri5, fehlberg78 or bulirsch-stoer")
      ->capture_default_str();
  dis->add_option("--tolerance", dp->tolerance, "numerical/lvlh: relative tolerance per step")->capture_default_str();
  dis->add_flag("--moon", dp->moon, "numerical: include the Moon");
  dis->add_option("--approach-tolerance", dp->approach,
                  "two-body/patched-conics: largest solar-tide bend of the "
                  "straight-line closest approach")
      ->capture_default_str();
  dis->add_option("--window", dp->window, "Follow encounters this long after the epoch")->capture_default_str();
  auto* frag = dis->add_option("--fragments", dp->fragments,
                               "Draw the cloud from this catalogue's /Statistics "
                               "(rubble-fragments, from rubble handoff)");
  auto* cl = dis->add_option("--cloud", dp->cloud,
                             "Parametric cloud: count=1e4,speed=5 m/s,sigma=0.5,cone=30,"
                             "rmin=1 m,rmax=50 m,slope=2.5,density=2000");
  frag->excludes(cl);
  dis->add_option("--count", dp->count, "Fragments drawn from --fragments")->capture_default_str();
  dis->add_option("--cloud-from", dp->cloud_from,
                  "--fragments: draw 'statistics' (count fragments from the CDFs) "
                  "or take the 'catalogue' fragments themselves")
      ->capture_default_str();
  dis->add_option("--azimuth", dp->azimuth, "Approach asymptote azimuth in the orbit plane from radial [deg]")
      ->capture_default_str();
  dis->add_option("--elevation", dp->elevation, "Approach asymptote elevation towards the orbit normal [deg]")
      ->capture_default_str();
  dis->add_option("--seed", dp->seed, "Random seed of the cloud")->capture_default_str();
  dis->add_flag("--keep-drift", dp->keep_drift,
                "Keep the cloud's mean velocity (default: the centre of mass "
                "stays on the nominal orbit)");
  dis->add_option("--out", dp->out, "rubble-dispersion file to write")->capture_default_str();
  dis->add_option("--summary", dp->summary, "Also write a one-row CSV summary here");
  dis->add_option("--threads", dp->threads, "OpenMP threads");
  dis->callback([dp, dis, &exit_code] {
    if (dp->threads > 0) omp_set_num_threads(dp->threads);
    if (dp->fragments.empty() && dp->cloud.empty())
      throw InputError("disperse: give --fragments F.h5 or --cloud PARAMS");
    log::banner(current_provenance());
    const double jd = parse_epoch(dp->orbit.epoch);
    const EphemerisModel eph = parse_ephemeris(dp->orbit.ephemeris);
    const State earth = earth_state(jd, eph);
    const auto sol = solve_impacting_orbits({dp->orbit.a, dp->orbit.e, dp->orbit.i}, earth.r, constants::GM_sun);
    const ImpactingOrbit orbit = dp->orbit.pick(sol);
    PropagationSettings ps;
    ps.model = parse_model(dp->model);
    // An option the model does not read is an error, as in a sweep's [propagation].
    const auto keys = propagation_keys(ps.model);
    for (const auto& [option, key] :
         {std::pair{"--stepper", "stepper"}, std::pair{"--tolerance", "tolerance"}, std::pair{"--moon", "moon"},
          std::pair{"--approach-tolerance", "approach_tolerance"}, std::pair{"--window", "window"}})
      if (dis->count(option) > 0 &&
          std::none_of(keys.begin(), keys.end(), [&](const KeyDoc& k) { return k.key == key; }))
        throw InputError(std::string(option) + ": the " + model_name(ps.model) +
                         " model does not read it (`rubble orbits models` lists what each model reads)");
    ps.stepper = parse_stepper(dp->stepper);
    ps.tolerance = dp->tolerance;
    ps.moon = dp->moon;
    ps.window = parse_duration(dp->window, "--window");
    try {
      ps.approach_tolerance = units::parse_quantity_as(dp->approach, units::length);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--approach-tolerance: ") + e.what());
    }
    if (!(ps.approach_tolerance > 0)) throw InputError("--approach-tolerance: must be positive");
    const Scenario sc = make_scenario(orbit, jd, parse_duration(dp->lead, "--lead-time"), ps.moon, eph);
    const auto prop = Propagator::make(sc, ps);
    const Vec3 axis = asymptote_direction(dp->azimuth, dp->elevation);
    const RandomStreams streams(dp->seed);
    if (dp->cloud_from != "statistics" && dp->cloud_from != "catalogue")
      throw InputError("--cloud-from: '" + dp->cloud_from + "' is neither 'statistics' nor 'catalogue'");
    Debris d = !dp->fragments.empty() && dp->cloud_from == "catalogue" ? cloud_from_catalogue(dp->fragments, axis)
               : !dp->fragments.empty() ? cloud_from_fragments(dp->fragments, dp->count, axis, streams)
                                        : parametric_cloud(CloudParameters::parse(dp->cloud), axis, streams);
    if (!dp->keep_drift) recentre(d);
    log::info("orbits disperse: ", d.size(), " fragments, ", branch_name(orbit.branch), " ", node_name(orbit.node),
              " orbit a = ", orbit.elements.a / constants::au, " au, e = ", orbit.elements.e,
              ", i = ", orbit.elements.i / deg, " deg, impact ", format_epoch(jd), ", lead time ",
              sc.lead_time / constants::day, " d, model ", model_name(ps.model),
              (ps.model == Model::numerical || ps.model == Model::lvlh
                   ? std::string(" (") + stepper_name(ps.stepper) + ", tolerance " + std::to_string(ps.tolerance) +
                         (ps.moon ? ", Moon" : "") + ")"
                   : std::string()),
              ", asymptote (", dp->azimuth, ", ", dp->elevation, ") deg, threads ", omp_get_max_threads());
    const Dispersion r = disperse(*prop, d);
    DispersionRecord rec{
        &sc,           &orbit,
        &ps,           dp->azimuth,
        dp->elevation, dp->fragments.empty() ? "parametric: " + dp->cloud : dp->cloud_from + " of " + dp->fragments};
    write_dispersion(dp->out, *prop, d, r, rec);
    std::printf("impacting mass fraction %.6g, number fraction %.6g (%zu fragments, %.3g s, %.3g propagations/s)\n",
                r.impacting_mass_fraction, r.impacting_number_fraction, d.size(), r.wall_seconds,
                d.size() / std::max(r.wall_seconds, 1e-9));
    std::printf("wrote %s\n", dp->out.c_str());
    if (!dp->summary.empty()) {
      std::ostringstream os;
      os.precision(10);
      os << "model,lead_time_d,azimuth_deg,elevation_deg,fragments,impacting_mass_fraction,"
            "impacting_number_fraction,wall_s\n"
         << model_name(ps.model) << "," << sc.lead_time / constants::day << "," << dp->azimuth << "," << dp->elevation
         << "," << d.size() << "," << r.impacting_mass_fraction << "," << r.impacting_number_fraction << ","
         << r.wall_seconds << "\n";
      write_text_atomically(dp->summary, os.str());
      std::printf("wrote %s\n", dp->summary.c_str());
    }
    exit_code = 0;
  });

  struct SweepOpts {
    std::string config, out = "sweep";
    std::vector<std::string> sets;
    int threads = 0;
    bool fresh = false;
  };
  auto sw = std::make_shared<SweepOpts>();
  auto tsv = std::make_shared<bool>(false);
  auto* mods = orb->add_subcommand("models", "List the propagation models with the [propagation] keys each reads");
  mods->add_flag("--tsv", *tsv, "One key per line: table, model, key, unit, default (tab-separated)");
  mods->callback([tsv, &exit_code] {
    for (Model m : {Model::two_body, Model::patched_conics, Model::numerical, Model::lvlh}) {
      if (!*tsv) std::printf("[propagation] model = \"%s\"\n", model_name(m));
      for (const auto& k : propagation_keys(m)) {
        if (*tsv)
          std::printf("propagation\t%s\t%s\t%s\t%s\n", model_name(m), k.key.c_str(), k.unit.c_str(),
                      k.fallback.c_str());
        else std::printf("    %-24s %-8s %s\n", k.key.c_str(), k.unit.c_str(), k.fallback.c_str());
      }
    }
    exit_code = 0;
  });

  auto* swc = orb->add_subcommand("sweep",
                                  "Orbits × lead times × approach-asymptote searches (MPI across ranks, "
                                  "OpenMP inside; resumable)");
  swc->add_option("CONFIG", sw->config, "Sweep configuration (TOML, docs/orbits.md)")->required();
  swc->add_option("--out", sw->out, "Output folder (tasks/, maps/, sweep.csv)")->capture_default_str();
  swc->add_option("--set", sw->sets, "Override a key: --set search.azimuth_step_deg=30 (repeatable)");
  swc->add_option("--threads", sw->threads, "OpenMP threads per rank");
  swc->add_flag("--fresh", sw->fresh, "Discard finished tasks in --out and start over");
  swc->callback([sw, &exit_code] {
    if (sw->threads > 0) omp_set_num_threads(sw->threads);
    log::banner(current_provenance());
    const SweepSummary s = run_sweep(sw->config, sw->sets, sw->out, sw->fresh);
    std::printf("%zu tasks (%zu run on this rank, %zu already done); table %s\n", s.tasks, s.done_here, s.skipped,
                s.table.string().c_str());
    exit_code = 0;
  });
}

}  // namespace rubble::orbits
