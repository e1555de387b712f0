// SPDX-License-Identifier: GPL-3.0-or-later
// Small sample files of every rubble format, written through the real writer,
// for the round-trip, CLI and Python tests.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace rubble::samples {

/// The particle data written by write_sample_state (n = side^3 particles on a
/// unit lattice centred on the origin).
struct SampleState {
  std::size_t n = 0;
  std::vector<double> coordinates, velocities, masses, density, internal_energy, smoothing_length, pressure,
      sound_speed, damage, deviatoric_stress;
  std::vector<std::int64_t> ids;
  std::vector<std::int32_t> material_ids, body_ids;
};

SampleState make_sample_state(int side);

/// rubble-state at t = 0.25 s, step 42, with Damage and DeviatoricStress.
SampleState write_sample_state(const std::filesystem::path& path, int side = 4);
/// rubble-bodies with n bodies.
void write_sample_bodies(const std::filesystem::path& path, std::size_t n = 10);
/// rubble-fragments with 3 fragments, a membership table and a size CDF.
void write_sample_fragments(const std::filesystem::path& path);

}  // namespace rubble::samples
