// SPDX-License-Identifier: GPL-3.0-or-later
// The Weibull flaw population that both fracture models open (Benz &
// Asphaug 1995; Rutz n.d. eqs 11-13): n(eps) = k V eps^m flaws per body,
// flaw j activated at the strain eps_j = (j / (k V))^(1/m), cracks growing
// at c_g = 0.4 sqrt((K + 4/3 (1 - D) mu) / rho) over the particle size.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rubble/hydro/models/input.hpp"
#include "rubble/core/params.hpp"
#include "rubble/hydro/particles.hpp"

namespace rubble::hydro {

struct Weibull {
  double weibull_k = 0.0;           ///< [m^-3]
  double weibull_m = 0.0;           ///< [1]
  double initial_damage = 0.0;      ///< D at t = 0
  double flaws_per_particle = 0.0;  ///< 0: ln(N) per particle (Benz & Asphaug 1995)
};

inline constexpr Param<Weibull> weibull_params[] = {
    {"weibull_k", "m^-3", &Weibull::weibull_k, nullptr, Need::required},
    {"weibull_m", "1", &Weibull::weibull_m, nullptr, Need::required},
    {"initial_damage", "1", &Weibull::initial_damage},
    {"flaws_per_particle", "1", &Weibull::flaws_per_particle},
};

/// The Weibull keys of a [materials.NAME.fracture] table, checked.
Weibull read_weibull(const config::Table& t, const Weibull* library);
/// What both fracture models read and record: the flaws and the bulk modulus.
std::vector<KeyDoc> fracture_keys();
Weibull read_fracture(const ModelInput& in);
void record_fracture(const Weibull& w, const SolidModel& s, std::vector<SolidParameter>& out);

/// Crack growth over the particle size, c_g / R_s with R_s = h (Rutz n.d. eq. 13).
double crack_rate(double bulk_modulus, double shear_modulus, double damage, double rho, double h);

/// How many of particle i's flaws a strain opens (they are sorted).
std::uint32_t opened_flaws(const Particles& p, std::size_t i, double strain);

/// The particles of one body of a fracturing material, for seed_flaws.
struct FlawBody {
  const Weibull* model = nullptr;
  std::vector<std::size_t> members;  ///< particle indices
  double volume = 0.0;               ///< the body's volume (sum of m/rho)
  std::uint64_t stream = 0;          ///< random stream index (the body's index)
};

/// Weibull flaws (Benz & Asphaug 1995) for every particle of p: each body
/// gets n_flaws = max(n, n ln n) (or flaws_per_particle * n) flaws, flaw j
/// with activation strain (j / (k V))^(1/m), each given to one of the body's
/// particles drawn at random, until every particle has at least one. Fills
/// p.flaw_start, p.flaw_strain (increasing per particle) and p.active_flaws
/// (zero); particles outside the bodies get no flaw. Two passes over the same
/// random stream, so nothing but the result is allocated.
void seed_flaws(const std::vector<FlawBody>& bodies, std::uint64_t seed, Particles& p);

}  // namespace rubble::hydro
