// SPDX-License-Identifier: GPL-3.0-or-later
// The `rubble orbits` subcommands.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "rubble/core/constants.hpp"
#include "rubble/core/log.hpp"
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
    os << (k ? ", " : "") << "{\"position_m\": " << json_vec(s.state.r) << ", \"velocity_m_s\": "
       << json_vec(s.state.v) << ", \"a_au\": " << el.a / constants::au << ", \"e\": " << el.e
       << ", \"i_deg\": " << el.i / deg << ", \"raan_deg\": " << el.raan / deg << ", \"argp_deg\": "
       << el.argp / deg << ", \"true_anomaly_deg\": " << el.true_anomaly / deg << ", \"node\": \""
       << node_name(s.node) << "\", \"branch\": \"" << branch_name(s.branch) << "\"}";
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
    std::printf("  %-10s %-9s v = [%.6e, %.6e, %.6e] m/s  a = %.6f au  e = %.6f  i = %.4f deg  "
                "raan = %.4f deg  argp = %.4f deg  nu = %.4f deg  (residual %.1e, vs closed form %.1e)\n",
                node_name(s.node), branch_name(s.branch), s.state.v.x(), s.state.v.y(), s.state.v.z(),
                el.a / constants::au, el.e, el.i / deg, el.raan / deg, el.argp / deg, el.true_anomaly / deg,
                s.residual, s.closed_form_difference);
  }
}

}  // namespace

void add_orbits_command(CLI::App& parent, int& exit_code) {
  auto* orb = parent.add_subcommand("orbits", "Impacting orbits, debris dispersion and impacting mass, asymptote "
                                              "optimisation (docs/orbits.md)");
  orb->require_subcommand(1);

  struct SolveOpts {
    double a = 0, e = 0, i = 0;
    std::string epoch, ephemeris = "erfa";
    bool json = false;
  };
  auto so = std::make_shared<SolveOpts>();
  auto* solve = orb->add_subcommand("solve", "Every orbit with the given (a, e, i) that meets Earth's centre at the "
                                             "epoch (seed 002 eqs 6-8)");
  solve->add_option("--a", so->a, "Semi-major axis [au]")->required();
  solve->add_option("--e", so->e, "Eccentricity")->required();
  solve->add_option("--i", so->i, "Inclination to the ecliptic [deg]")->required();
  solve->add_option("--epoch", so->epoch, "Impact epoch: ISO date (TDB) or Julian date")->required();
  solve->add_option("--ephemeris", so->ephemeris, "Earth ephemeris: erfa or standish")->capture_default_str();
  solve->add_flag("--json", so->json, "Print one JSON object (for scripts)");
  solve->callback([so, &exit_code] {
    const double jd = parse_epoch(so->epoch);
    const State earth = earth_state(jd, parse_ephemeris(so->ephemeris));
    const auto sol = solve_impacting_orbits({so->a, so->e, so->i}, earth.r, constants::GM_sun);
    if (so->json)
      std::cout << solutions_json(jd, earth, sol) << "\n";
    else
      print_solutions(jd, earth, sol);
    exit_code = 0;
  });

  struct SampleOpts {
    std::string population = "neo", epoch, mode = "marginal";
    std::size_t count = 10;
    std::uint64_t seed = 1;
    std::vector<double> a_range, e_range, i_range;
  };
  auto sa = std::make_shared<SampleOpts>();
  auto* sample = orb->add_subcommand("sample", "Draw impacting (a, e, i) from a population and report the rejected "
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
    const auto names = Population::builtin_names();
    const Population pop = std::find(names.begin(), names.end(), sa->population) != names.end()
                               ? Population::builtin(sa->population)
                               : Population::from_csv(sa->population);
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
}

}  // namespace rubble::orbits
