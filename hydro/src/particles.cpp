// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/particles.hpp"

#include "rubble/core/sfc.hpp"

namespace rubble::hydro {

Layout Layout::with(FieldSet fields) {
  Layout l;
  for (int f = 0; f < field_count; ++f)
    if (fields.has(static_cast<Field>(f))) {
      l.first[static_cast<std::size_t>(f)] = l.nvar;
      l.nvar += field_table[f].blocks;
    }
  return l;
}

std::string var_name(const Layout& l, int v) {
  static const char* base[] = {"x", "y", "z", "vx", "vy", "vz", "density", "internal energy", "smoothing length"};
  if (v >= 0 && v < NVAR) return base[v];
  for (int f = 0; f < field_count; ++f) {
    const int b = l.first[static_cast<std::size_t>(f)];
    const FieldInfo& info = field_table[f];
    if (b < 0 || v < b || v >= b + info.blocks) continue;
    return info.components ? std::string(info.name) + " " + info.components[v - b] : std::string(info.name);
  }
  return "?";
}

void Particles::resize(std::size_t count, const Layout& l) {
  n = count;
  layout = l;
  state.assign(static_cast<std::size_t>(layout.nvar) * n, 0.0);
  mass.assign(n, 0.0);
  id.assign(n, 0);
  material.assign(n, 0);
  body.assign(n, 0);
  flaw_start.clear();
  flaw_strain.clear();
  active_flaws.clear();
}

namespace {
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t offset, std::size_t n) {
  std::vector<T> tmp(n);
  for (std::size_t k = 0; k < n; ++k) tmp[k] = v[offset + order[k]];
  for (std::size_t k = 0; k < n; ++k) v[offset + k] = tmp[k];
}
}  // namespace

void Particles::reorder(const std::vector<std::uint32_t>& order) {
  for (int v = 0; v < layout.nvar; ++v) permute(state, order, static_cast<std::size_t>(v) * n, n);
  permute(mass, order, 0, n);
  permute(id, order, 0, n);
  permute(material, order, 0, n);
  permute(body, order, 0, n);
  if (has_flaws()) {
    std::vector<std::uint32_t> start(n + 1, 0);
    std::vector<double> strain;
    strain.reserve(flaw_strain.size());
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t i = order[k];
      strain.insert(strain.end(), flaw_strain.begin() + flaw_start[i], flaw_strain.begin() + flaw_start[i + 1]);
      start[k + 1] = static_cast<std::uint32_t>(strain.size());
    }
    flaw_start = std::move(start);
    flaw_strain = std::move(strain);
    permute(active_flaws, order, 0, n);
  }
}

std::vector<std::uint32_t> Particles::curve_order() const {
  std::vector<double> xyz(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) xyz[3 * i + d] = var(X + d)[i];
  return sfc::morton_order(xyz);
}

void Particles::sort_along_curve() { reorder(curve_order()); }

double Particles::bytes_per_particle() const {
  if (n == 0) return 0.0;
  double b = static_cast<double>(
      state.size() * sizeof(double) + mass.size() * sizeof(double) + id.size() * sizeof(std::int64_t) +
      (material.size() + body.size()) * sizeof(std::int32_t) + flaw_start.size() * sizeof(std::uint32_t) +
      flaw_strain.size() * sizeof(double) + active_flaws.size() * sizeof(std::int32_t));
  return b / static_cast<double>(n);
}

Totals totals(const Particles& p, const double* s) {
  Totals t;
  const std::size_t n = p.n;
  const double *x = s, *y = s + n, *z = s + 2 * n, *vx = s + 3 * n, *vy = s + 4 * n, *vz = s + 5 * n, *u = s + U * n;
  for (std::size_t i = 0; i < n; ++i) {
    double m = p.mass[i];
    t.mass += m;
    t.momentum[0] += m * vx[i];
    t.momentum[1] += m * vy[i];
    t.momentum[2] += m * vz[i];
    t.angular_momentum[0] += m * (y[i] * vz[i] - z[i] * vy[i]);
    t.angular_momentum[1] += m * (z[i] * vx[i] - x[i] * vz[i]);
    t.angular_momentum[2] += m * (x[i] * vy[i] - y[i] * vx[i]);
    t.kinetic_energy += 0.5 * m * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    t.internal_energy += m * u[i];
  }
  return t;
}

}  // namespace rubble::hydro
