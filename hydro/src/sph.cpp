// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/sph.hpp"

#include <omp.h>

#include <cmath>

namespace rubble::hydro {

std::string Effects::describe() const {
  std::string s = "hydrodynamics";
  if (viscosity) s += ", artificial viscosity";
  if (balsara) s += " (Balsara switch)";
  if (xsph) s += ", XSPH";
  if (conductivity) s += ", artificial conductivity";
  s += density_summation ? ", density summation" : ", continuity equation";
  return s;
}

Effects effects_of(const SphSettings& s) {
  Effects e;
  e.viscosity = s.alpha != 0.0 || s.beta != 0.0;
  e.balsara = e.viscosity && s.balsara;
  e.xsph = s.xsph != 0.0;
  e.conductivity = s.conductivity != 0.0;
  e.density_summation = s.density_summation;
  return e;
}

const char* criterion_name(Criterion c) {
  switch (c) {
    case Criterion::courant: return "courant";
    case Criterion::acceleration: return "acceleration";
    case Criterion::smoothing_length: return "smoothing_length";
    case Criterion::output_time: return "output_time";
    case Criterion::end_time: return "end_time";
    case Criterion::error_control: return "error_control";
    case Criterion::none: return "none";
  }
  return "?";
}

Sph::Sph(const SphSettings& settings, std::vector<EquationOfState> materials)
    : settings_(settings), effects_(effects_of(settings)), materials_(std::move(materials)) {}

void Sph::resize(std::size_t n) {
  if (support_.size() == n) return;
  support_.resize(n);
  hinv_.resize(n);
  pressure_.resize(n);
  sound_speed_.resize(n);
  neighbours_.resize(n);
  if (effects_.density_summation) summed_density_.resize(n);  // only what an effect needs
  if (effects_.balsara) balsara_.resize(n);
}

namespace {

// Keeps the smallest (dt, index): a total order, so the result does not depend
// on how particles were shared among threads.
inline void keep_min(TimestepLimit& best, double dt, Criterion c, std::size_t i) {
  if (dt < best.dt || (dt == best.dt && i < best.particle && c != Criterion::none)) {
    best.dt = dt;
    best.criterion = c;
    best.particle = i;
  }
}

}  // namespace

template <class K>
void Sph::density_loop(const Particles& p, const double* y, double* rho) {
  const std::size_t n = p.n;
  const double* h = y + H * n;
  const double* m = p.mass.data();
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < n; ++i) {
    const double hi = h[i];
    double sum = m[i] * kernel_value<K>(0.0, hi);
    cells_.for_each_neighbour(i, [&](std::uint32_t j, double, double, double, double r2) {
      sum += m[j] * kernel_value<K>(std::sqrt(r2), hi);
    });
    rho[i] = sum;
  }
}

template <class K>
void Sph::balsara_loop(const Particles& p, const double* y) {
  const std::size_t n = p.n;
  const double *vx = y + VX * n, *vy = y + VY * n, *vz = y + VZ * n, *h = y + H * n;
  const double* m = p.mass.data();
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < n; ++i) {
    const double hi = h[i];
    double div = 0.0, cx = 0.0, cy = 0.0, cz = 0.0;
    cells_.for_each_neighbour(i, [&](std::uint32_t j, double dx, double dy, double dz, double r2) {
      double r = std::sqrt(r2);
      if (r == 0.0) return;
      double g = 0.5 * (kernel_derivative<K>(r, hi) + kernel_derivative<K>(r, h[j])) / r;
      double gx = g * dx, gy = g * dy, gz = g * dz;
      double ux = vx[i] - vx[j], uy = vy[i] - vy[j], uz = vz[i] - vz[j];
      div += m[j] * (ux * gx + uy * gy + uz * gz);
      cx += m[j] * (uy * gz - uz * gy);
      cy += m[j] * (uz * gx - ux * gz);
      cz += m[j] * (ux * gy - uy * gx);
    });
    double rho = density_[i];
    double adiv = std::fabs(div) / rho, acurl = std::sqrt(cx * cx + cy * cy + cz * cz) / rho;
    balsara_[i] = adiv / (adiv + acurl + 1e-4 * sound_speed_[i] / hi);
  }
}

template <class K, bool Visc, bool Balsara, bool Xsph, bool Cond>
TimestepLimit Sph::force_loop(const Particles& p, const double* y, double* dydt) {
  const std::size_t n = p.n;
  const double *x = y, *vx = y + VX * n, *vy = y + VY * n, *vz = y + VZ * n, *h = y + H * n;
  (void)x;
  const double* m = p.mass.data();
  const double* rho = density_;
  const double* P = pressure_.data();
  const double* c = sound_speed_.data();
  const double alpha = settings_.alpha, beta = settings_.beta, eps = settings_.xsph, alpha_u = settings_.conductivity;
  const double* u = y + U * n;
  const double C = settings_.courant, fa = settings_.acceleration_factor, fh = settings_.smoothing_factor;
  const double h_min = settings_.h_min, h_max = settings_.h_max;
  const double* hinv = hinv_.data();
  TimestepLimit best;
  std::size_t pairs = 0;
#pragma omp parallel
  {
    TimestepLimit local;
#pragma omp for schedule(dynamic, 64) reduction(+ : pairs)
    for (std::size_t i = 0; i < n; ++i) {
      const double hi = h[i], rhoi = rho[i], Pi_rho2 = P[i] / (rhoi * rhoi), ci = c[i];
      const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
      double ax = 0, ay = 0, az = 0, drho = 0, du = 0, mu_max = 0;
      double sx = 0, sy = 0, sz = 0;
      std::uint32_t count = 0;
      cells_.for_each_neighbour(i, [&](std::uint32_t j, double dx, double dy, double dz, double r2) {
        ++count;
        if (r2 == 0.0) return;
        const double r = std::sqrt(r2), rinv = 1.0 / r;
        const double hj = h[j];
        // Each particle's pressure term with its own kernel (Springel & Hernquist
        // 2002, without grad-h terms); viscosity with the mean gradient.
        const double hii = hinv[i], hij = hinv[j];
        const double gi = K::sigma * hii * hii * hii * hii * K::dw(r * hii) * rinv;
        const double gj = K::sigma * hij * hij * hij * hij * K::dw(r * hij) * rinv;
        const double g = 0.5 * (gi + gj);
        double ux = vxi - vx[j], uy = vyi - vy[j], uz = vzi - vz[j];
        double vdotr = ux * dx + uy * dy + uz * dz;
        double visc = 0.0;
        if constexpr (Visc) {
          if (vdotr < 0.0) {
            double hbar = 0.5 * (hi + hj);
            double mu = hbar * vdotr / (r2 + 0.01 * hbar * hbar);
            visc = (-alpha * 0.5 * (ci + c[j]) * mu + beta * mu * mu) / (0.5 * (rhoi + rho[j]));
            if constexpr (Balsara) visc *= 0.5 * (balsara_[i] + balsara_[j]);
            mu_max = std::max(mu_max, -mu);
          }
        }
        const double f = Pi_rho2 * gi + P[j] / (rho[j] * rho[j]) * gj + visc * g;
        ax -= m[j] * f * dx;
        ay -= m[j] * f * dy;
        az -= m[j] * f * dz;
        drho += m[j] * gi * vdotr;
        du += m[j] * (Pi_rho2 * gi + 0.5 * visc * g) * vdotr;
        if constexpr (Cond) {
          double rhobar = 0.5 * (rhoi + rho[j]);
          double vsig = std::sqrt(std::fabs(P[i] - P[j]) / rhobar);
          du += m[j] * alpha_u * vsig * (u[i] - u[j]) / rhobar * g * r;  // g r = dW/dr (symmetrised)
        }
        if constexpr (Xsph) {
          double w = 0.5 * K::sigma * (hii * hii * hii * K::w(r * hii) + hij * hij * hij * K::w(r * hij)) * m[j] /
                     (0.5 * (rhoi + rho[j]));
          sx -= w * ux;
          sy -= w * uy;
          sz -= w * uz;
        }
      });
      pairs += count;
      neighbours_[i] = count;
      dydt[X * n + i] = vxi + (Xsph ? eps * sx : 0.0);
      dydt[Y * n + i] = vyi + (Xsph ? eps * sy : 0.0);
      dydt[Z * n + i] = vzi + (Xsph ? eps * sz : 0.0);
      dydt[VX * n + i] = ax;
      dydt[VY * n + i] = ay;
      dydt[VZ * n + i] = az;
      dydt[RHO * n + i] = effects_.density_summation ? 0.0 : drho;
      dydt[U * n + i] = du;
      double dh = -hi / (3.0 * rhoi) * drho;  // (h/3) div v
      if ((hi <= h_min && dh < 0.0) || (hi >= h_max && dh > 0.0)) dh = 0.0;
      dydt[H * n + i] = dh;

      double signal = ci + (Visc ? 0.6 * (alpha * ci + beta * mu_max) : 0.0);
      keep_min(local, C * hi / signal, Criterion::courant, i);
      double a = std::sqrt(ax * ax + ay * ay + az * az);
      if (a > 0.0) keep_min(local, fa * std::sqrt(hi / a), Criterion::acceleration, i);
      if (dh != 0.0) keep_min(local, fh * hi / std::fabs(dh), Criterion::smoothing_length, i);
    }
#pragma omp critical
    keep_min(best, local.dt, local.criterion, local.particle);
  }
  pairs_ = pairs;
  return best;
}

// One instantiation of the pair loop per effect combination: the choice is
// made once per evaluation, never per pair.
template <class K>
TimestepLimit Sph::dispatch(const Particles& p, const double* y, double* dydt) {
  const unsigned key = (effects_.viscosity ? 1u : 0u) | (effects_.balsara ? 2u : 0u) | (effects_.xsph ? 4u : 0u) |
                       (effects_.conductivity ? 8u : 0u);
  switch (key) {
#define RUBBLE_CASE(k) \
  case k: return force_loop<K, (k & 1) != 0, (k & 2) != 0, (k & 4) != 0, (k & 8) != 0>(p, y, dydt);
    RUBBLE_CASE(0) RUBBLE_CASE(1) RUBBLE_CASE(3) RUBBLE_CASE(4) RUBBLE_CASE(5) RUBBLE_CASE(7)
    RUBBLE_CASE(8) RUBBLE_CASE(9) RUBBLE_CASE(11) RUBBLE_CASE(12) RUBBLE_CASE(13) RUBBLE_CASE(15)
#undef RUBBLE_CASE
    default: return force_loop<K, false, false, false, false>(p, y, dydt);  // Balsara needs viscosity
  }
}

std::vector<double> Sph::summed_density(const Particles& p, const double* y) {
  const std::size_t n = p.n;
  resize(n);
  for (std::size_t i = 0; i < n; ++i) support_[i] = 2.0 * y[H * n + i];
  cells_.build(y + X * n, y + Y * n, y + Z * n, support_, settings_.box);
  std::vector<double> rho(n);
  with_kernel(settings_.kernel, [&](auto kernel) { density_loop<decltype(kernel)>(p, y, rho.data()); });
  return rho;
}

TimestepLimit Sph::derivatives(const Particles& p, const double* y, double* dydt) {
  const std::size_t n = p.n;
  resize(n);
  fault_ = NumericalFault{};
  const double* h = y + H * n;
  // Positions and smoothing lengths must be finite before they go into the grid.
  for (int v : {X, Y, Z, H})
    for (std::size_t i = 0; i < n; ++i) {
      double q = y[static_cast<std::size_t>(v) * n + i];
      if (!std::isfinite(q) || (v == H && !(q > 0.0))) {
        fault_ = {true, i, var_name(v), q};
        return {};
      }
    }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    support_[i] = 2.0 * h[i];
    hinv_[i] = 1.0 / h[i];
  }
  cells_.build(y + X * n, y + Y * n, y + Z * n, support_, settings_.box);

  return with_kernel(settings_.kernel, [&](auto kernel) -> TimestepLimit {
    using K = decltype(kernel);
    if (effects_.density_summation) {
      density_loop<K>(p, y, summed_density_.data());
      density_ = summed_density_.data();
    } else {
      density_ = y + RHO * n;
    }
    // Equation of state, and the state's own sanity (the lowest faulty index
    // is reported, whatever the thread count).
    std::size_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
    for (std::size_t i = 0; i < n; ++i) {
      double rho = density_[i], u = y[U * n + i];
      if (!(rho > 0.0) || !std::isfinite(rho) || !std::isfinite(u)) {
        bad = std::min(bad, i);
        continue;
      }
      EosState s = evaluate(materials_[static_cast<std::size_t>(p.material[i])], rho, u);
      pressure_[i] = s.pressure;
      sound_speed_[i] = s.sound_speed;
    }
    if (bad < n) {
      double rho = density_[bad], u = y[U * n + bad];
      fault_ = (!(rho > 0.0) || !std::isfinite(rho)) ? NumericalFault{true, bad, "density", rho}
                                                      : NumericalFault{true, bad, "internal energy", u};
      return {};
    }
    if (effects_.balsara) balsara_loop<K>(p, y);
    TimestepLimit limit;
    limit = dispatch<K>(p, y, dydt);
    std::size_t first = static_cast<std::size_t>(NVAR) * n;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (std::size_t k = 0; k < static_cast<std::size_t>(NVAR) * n; ++k)
      if (!std::isfinite(dydt[k])) first = std::min(first, k);
    if (first < static_cast<std::size_t>(NVAR) * n)
      fault_ = {true, first % n, std::string("rate of ") + var_name(static_cast<int>(first / n)), dydt[first]};
    return limit;
  });
}

}  // namespace rubble::hydro
