// SPDX-License-Identifier: GPL-3.0-or-later
// Bodies: the container, aggregates and rubble-bodies files.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "rubble/core/error.hpp"
#include "rubble/core/formats.hpp"
#include "rubble/nbody/nbody.hpp"

namespace rubble::nbody {

void Bodies::resize(std::size_t n) {
  for (auto* a : {&x, &v, &w}) a->resize(3 * n, 0.0);
  for (auto* a : {&m, &r, &damage}) a->resize(n, 0.0);
  id.resize(n, 0);
}

std::size_t Bodies::add(const double pos[3], const double vel[3], double mass, double radius, std::int64_t body_id) {
  x.insert(x.end(), pos, pos + 3);
  v.insert(v.end(), vel, vel + 3);
  w.insert(w.end(), 3, 0.0);
  m.push_back(mass);
  r.push_back(radius);
  damage.push_back(0.0);
  id.push_back(body_id);
  return m.size() - 1;
}

void Bodies::remove(const std::vector<char>& dead) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (dead[i]) continue;
    if (k != i) {
      for (int d = 0; d < 3; ++d) {
        x[3 * k + d] = x[3 * i + d];
        v[3 * k + d] = v[3 * i + d];
        w[3 * k + d] = w[3 * i + d];
      }
      m[k] = m[i];
      r[k] = r[i];
      damage[k] = damage[i];
      id[k] = id[i];
    }
    ++k;
  }
  resize(k);
}

std::vector<std::int64_t> aggregates(const Bodies& b, double tolerance, std::size_t& count) {
  const std::size_t n = b.size();
  std::vector<double> reach(n);
  for (std::size_t i = 0; i < n; ++i) reach[i] = (1 + tolerance) * b.r[i];
  octree::Octree tree;
  tree.build(b.x, {}, {}, reach);
  return octree::rank_by_mass(tree.close_pair_components(), b.m, b.id, count);
}

Bodies read_bodies(const std::filesystem::path& path, double& time, double& dissipated) {
  auto f = formats::open(path, formats::Format::bodies);
  time = formats::file_time(f);
  Bodies b;
  b.x = formats::read_field<double>(f, "PartType1", "Coordinates", 3);
  b.v = formats::read_field<double>(f, "PartType1", "Velocities", 3);
  b.w = formats::read_field<double>(f, "PartType1", "Spins", 3);
  b.m = formats::read_field<double>(f, "PartType1", "Masses", 1);
  b.r = formats::read_field<double>(f, "PartType1", "Radii", 1);
  b.id = formats::read_field<std::int64_t>(f, "PartType1", "ParticleIDs", 1);
  if (f.group("PartType1").has_dataset("Damage")) b.damage = formats::read_field<double>(f, "PartType1", "Damage", 1);
  else b.damage.assign(b.m.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.m[i] > 0) || !std::isfinite(b.m[i]))
      throw InputError(path.string() + ": /PartType1/Masses: body " + std::to_string(b.id[i]) + " has mass " +
                       std::to_string(b.m[i]) + " (must be positive)");
    if (!(b.r[i] > 0) || !std::isfinite(b.r[i]))
      throw InputError(path.string() + ": /PartType1/Radii: body " + std::to_string(b.id[i]) + " has radius " +
                       std::to_string(b.r[i]) + " (must be positive)");
  }
  dissipated = 0;
  if (f.has_group("NBody") && f.group("NBody").has_attribute("DissipatedEnergy"))
    dissipated = f.group("NBody").attribute_double("DissipatedEnergy");
  return b;
}

void write_bodies(const std::filesystem::path& path, const Bodies& b, const std::vector<std::int64_t>& aggregate,
                  double time, std::int64_t step, double dissipated, const config::Document& resolved) {
  using formats::Column;
  auto d = [](const std::vector<double>& v) { return std::span<const double>(v); };
  std::vector<Column> cols = {
      Column{"Coordinates", "m", 3, d(b.x), ""}, Column{"Velocities", "m/s", 3, d(b.v), ""},
      Column{"Masses", "kg", 1, d(b.m), ""},     Column{"ParticleIDs", "1", 1, std::span<const std::int64_t>(b.id), ""},
      Column{"Radii", "m", 1, d(b.r), ""},       Column{"Spins", "rad/s", 3, d(b.w), ""},
      Column{"Damage", "1", 1, d(b.damage), ""},
  };
  if (!aggregate.empty()) cols.push_back(Column{"AggregateIDs", "1", 1, std::span<const std::int64_t>(aggregate), ""});
  formats::Writer w(path, formats::Format::bodies);
  w.set_time(time, step);
  w.set_parameters(resolved);
  w.add_group("PartType1", b.size(), cols);
  w.file().create_group("NBody").set_attribute("DissipatedEnergy", dissipated);
  w.commit();
}

}  // namespace rubble::nbody
