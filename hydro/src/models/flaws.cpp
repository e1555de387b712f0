// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/models/flaws.hpp"

#include <algorithm>
#include <cmath>

#include "rubble/core/random.hpp"
#include "rubble/core/units.hpp"
#include "rubble/hydro/solid.hpp"

namespace rubble::hydro {

Weibull read_weibull(const config::Table& t, const Weibull* library) {
  Weibull m = read_params<Weibull>(t, weibull_params, library);
  if (!(m.weibull_k > 0)) t.fail("weibull_k", "must be positive (flaws per m^3)");
  if (!(m.weibull_m > 0)) t.fail("weibull_m", "must be positive");
  if (m.initial_damage < 0 || m.initial_damage > 1) t.fail("initial_damage", "expected 0 <= initial_damage <= 1");
  if (m.flaws_per_particle < 0) t.fail("flaws_per_particle", "must not be negative (0: ln N per particle)");
  return m;
}

std::vector<KeyDoc> fracture_keys() {
  std::vector<KeyDoc> v = describe<Weibull>(weibull_params);
  v.push_back(bulk_modulus_key());
  return v;
}

Weibull read_fracture(const ModelInput& in) {
  const Weibull w = read_weibull(in.table, in.library.weibull ? &*in.library.weibull : nullptr);
  in.solid.bulk_modulus = in.table.quantity_or("bulk_modulus", units::pressure, in.solid.bulk_modulus);
  if (!in.solid.has_strength())
    in.table.fail("model", "fracture needs [strength] for the same material (the flaws open under its stress)");
  return w;
}

void record_fracture(const Weibull& w, const SolidModel& s, std::vector<SolidParameter>& out) {
  out.push_back({"bulk_modulus", s.bulk_modulus});
  out.push_back({"weibull_k", w.weibull_k});
  out.push_back({"weibull_m", w.weibull_m});
  out.push_back({"initial_damage", w.initial_damage});
}

double crack_rate(double K, double mu, double D, double rho, double h) {
  return 0.4 * std::sqrt((K + 4.0 / 3.0 * (1.0 - D) * mu) / rho) / h;
}

std::uint32_t opened_flaws(const Particles& p, std::size_t i, double strain) {
  const double* f = p.flaw_strain.data() + p.flaw_start[i];
  return static_cast<std::uint32_t>(std::upper_bound(f, f + p.flaw_count(i), strain) - f);
}

void seed_flaws(const std::vector<FlawBody>& bodies, std::uint64_t seed, Particles& p) {
  const RandomStreams streams(seed);
  p.flaw_start.assign(p.n + 1, 0);
  // Calls f(particle, j) for every flaw of body b, in the order they are drawn.
  auto draw = [&](const FlawBody& b, auto&& f) {
    const std::size_t n = b.members.size();
    if (n == 0) return;
    const double nd = static_cast<double>(n);
    const std::size_t wanted = b.model->flaws_per_particle > 0.0
                                   ? static_cast<std::size_t>(std::ceil(b.model->flaws_per_particle * nd))
                                   : static_cast<std::size_t>(std::ceil(std::max(nd, nd * std::log(nd))));
    std::vector<bool> has(n, false);
    std::size_t without = n;  // particles that have no flaw yet
    RandomStream rng = streams.stream("weibull_flaws", b.stream);
    for (std::size_t j = 1; j <= wanted || without > 0; ++j) {
      std::size_t k = rng.below(n);
      if (!has[k]) has[k] = true, --without;
      f(b.members[k], j);
    }
  };
  for (const auto& b : bodies) draw(b, [&](std::size_t i, std::size_t) { ++p.flaw_start[i + 1]; });
  for (std::size_t i = 0; i < p.n; ++i) p.flaw_start[i + 1] += p.flaw_start[i];
  p.flaw_strain.assign(p.flaw_start[p.n], 0.0);
  std::vector<std::uint32_t> next(p.flaw_start.begin(), p.flaw_start.end() - 1);
  for (const auto& b : bodies) {
    const double kv = b.model->weibull_k * b.volume, inv_m = 1.0 / b.model->weibull_m;
    draw(b, [&](std::size_t i, std::size_t j) {
      p.flaw_strain[next[i]++] = std::pow(static_cast<double>(j) / kv, inv_m);  // j increases: sorted per particle
    });
  }
  p.active_flaws.assign(p.n, 0);
}

}  // namespace rubble::hydro
