// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/hydro/problems.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "rubble/core/constants.hpp"
#include "rubble/core/random.hpp"
#include "rubble/core/config.hpp"
#include "rubble/hydro/integrator.hpp"
#include "rubble/hydro/lattice.hpp"
#include "rubble/hydro/scene.hpp"

namespace rubble::hydro::problems {

ExactRiemann::ExactRiemann(Primitive left, Primitive right, double gamma) : L_(left), R_(right), g_(gamma) {
  cL_ = std::sqrt(g_ * L_.p / L_.rho);
  cR_ = std::sqrt(g_ * R_.p / R_.rho);
  // Newton iteration from the two-rarefaction guess (Toro 4.46).
  double z = (g_ - 1.0) / (2.0 * g_);
  double p = std::pow(
      (cL_ + cR_ - 0.5 * (g_ - 1.0) * (R_.u - L_.u)) / (cL_ / std::pow(L_.p, z) + cR_ / std::pow(R_.p, z)), 1.0 / z);
  for (int it = 0; it < 100; ++it) {
    double dfl, dfr;
    double fl = f(p, L_, cL_, dfl), fr = f(p, R_, cR_, dfr);
    double next = p - (fl + fr + R_.u - L_.u) / (dfl + dfr);
    if (next < 0) next = 1e-8 * p;
    if (std::fabs(next - p) < 1e-14 * p) {
      p = next;
      break;
    }
    p = next;
  }
  p_star_ = p;
  double dfl, dfr;
  u_star_ = 0.5 * (L_.u + R_.u) + 0.5 * (f(p, R_, cR_, dfr) - f(p, L_, cL_, dfl));
}

double ExactRiemann::f(double p, const Primitive& k, double c, double& df) const {
  if (p > k.p) {  // shock
    double A = 2.0 / ((g_ + 1.0) * k.rho), B = (g_ - 1.0) / (g_ + 1.0) * k.p;
    double s = std::sqrt(A / (p + B));
    df = s * (1.0 - 0.5 * (p - k.p) / (p + B));
    return (p - k.p) * s;
  }
  double e = (g_ - 1.0) / (2.0 * g_);  // rarefaction
  df = 1.0 / (k.rho * c) * std::pow(p / k.p, -(g_ + 1.0) / (2.0 * g_));
  return 2.0 * c / (g_ - 1.0) * (std::pow(p / k.p, e) - 1.0);
}

Primitive ExactRiemann::sample(double s) const {
  const double g = g_, gm = (g - 1.0) / (g + 1.0);
  if (s <= u_star_) {  // left of the contact
    if (p_star_ > L_.p) {
      double SL = L_.u - cL_ * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / L_.p + (g - 1.0) / (2.0 * g));
      if (s <= SL) return L_;
      return {L_.rho * (p_star_ / L_.p + gm) / (gm * p_star_ / L_.p + 1.0), u_star_, p_star_};
    }
    double SHL = L_.u - cL_, cstar = cL_ * std::pow(p_star_ / L_.p, (g - 1.0) / (2.0 * g)), STL = u_star_ - cstar;
    if (s <= SHL) return L_;
    if (s > STL) return {L_.rho * std::pow(p_star_ / L_.p, 1.0 / g), u_star_, p_star_};
    double c = 2.0 / (g + 1.0) * (cL_ + 0.5 * (g - 1.0) * (L_.u - s));
    return {L_.rho * std::pow(c / cL_, 2.0 / (g - 1.0)), 2.0 / (g + 1.0) * (cL_ + 0.5 * (g - 1.0) * L_.u + s),
            L_.p * std::pow(c / cL_, 2.0 * g / (g - 1.0))};
  }
  if (p_star_ > R_.p) {
    double SR = R_.u + cR_ * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / R_.p + (g - 1.0) / (2.0 * g));
    if (s >= SR) return R_;
    return {R_.rho * (p_star_ / R_.p + gm) / (gm * p_star_ / R_.p + 1.0), u_star_, p_star_};
  }
  double SHR = R_.u + cR_, cstar = cR_ * std::pow(p_star_ / R_.p, (g - 1.0) / (2.0 * g)), STR = u_star_ + cstar;
  if (s >= SHR) return R_;
  if (s < STR) return {R_.rho * std::pow(p_star_ / R_.p, 1.0 / g), u_star_, p_star_};
  double c = 2.0 / (g + 1.0) * (cR_ - 0.5 * (g - 1.0) * (R_.u - s));
  return {R_.rho * std::pow(c / cR_, 2.0 / (g - 1.0)), 2.0 / (g + 1.0) * (-cR_ + 0.5 * (g - 1.0) * R_.u + s),
          R_.p * std::pow(c / cR_, 2.0 * g / (g - 1.0))};
}

namespace {
void add_points(Particles& p, const std::vector<Point>& pts, double m, double rho, double u, double h, std::size_t& k) {
  for (const auto& q : pts) {
    for (int d = 0; d < 3; ++d) p.var(X + d)[k] = q[static_cast<size_t>(d)];
    p.var(RHO)[k] = rho;
    p.var(U)[k] = u;
    p.var(H)[k] = h;
    p.mass[k] = m;
    p.id[k] = static_cast<std::int64_t>(k);
    ++k;
  }
}
}  // namespace

ShockTube shock_tube(Primitive left, Primitive right, double gamma, double dx_left, double eta, KernelKind kernel) {
  ShockTube st;
  double dx_right = dx_left * std::cbrt(left.rho / right.rho);
  // The cross-section holds whole cells of both lattices and at least three
  // support radii of the sparser side.
  double H_max = 2.0 * eta * std::max(dx_left, dx_right);
  double cell = std::max(dx_left, dx_right);
  double W = std::ceil(3.2 * H_max / cell) * cell;
  auto lp = cubic_lattice({-1.0, 0.0, 0.0}, {0.0, W, W}, dx_left);
  auto rp = cubic_lattice({0.0, 0.0, 0.0}, {1.0, W, W}, dx_right);
  // Make the right lattice's cross-section commensurate with the left one.
  if (std::fabs(std::round(W / dx_left) * dx_left - W) > 1e-12 ||
      std::fabs(std::round(W / dx_right) * dx_right - W) > 1e-12)
    throw std::invalid_argument("shock_tube: cross-section not commensurate with both lattices");
  st.particles.resize(lp.size() + rp.size());
  double m = left.rho * dx_left * dx_left * dx_left;
  std::size_t k = 0;
  add_points(st.particles, lp, m, left.rho, left.p / ((gamma - 1.0) * left.rho), eta * dx_left, k);
  add_points(st.particles, rp, m, right.rho, right.p / ((gamma - 1.0) * right.rho), eta * dx_right, k);
  for (std::size_t i = 0; i < lp.size(); ++i) st.particles.var(VX)[i] = left.u;
  for (std::size_t i = lp.size(); i < k; ++i) st.particles.var(VX)[i] = right.u;
  st.settings.kernel = kernel;
  for (int d = 0; d < 3; ++d) st.settings.box.periodic[d] = true;
  st.settings.box.lo[0] = -1.0;
  st.settings.box.hi[0] = 1.0;
  st.settings.box.hi[1] = W;
  st.settings.box.hi[2] = W;
  st.settings.h_max = W / 6.0;  // keeps 2h within a third of the period
  st.materials = {IdealGas{gamma, 0.0}};
  auto& p = st.particles;
  // Jitter: on a perfect lattice a one-dimensional expansion only pulls the
  // layers apart, and once they are further apart than the smoothing length
  // grows they decouple and the expansion stalls (tried: the Sod plateau
  // comes out at p = 0.41 instead of 0.303 at every resolution). Displacing
  // each particle by up to +-15 % of its spacing lets them rearrange.
  RandomStreams rs(20240601);
  for (std::size_t i = 0; i < p.n; ++i) {
    auto r = rs.stream("shock_tube_jitter", i);
    double s = i < lp.size() ? dx_left : dx_right;
    for (int d = 0; d < 3; ++d) {
      double& x = p.var(X + d)[i];
      x += 0.3 * s * r.uniform(-0.5, 0.5);
      double lo = st.settings.box.lo[d], L = st.settings.box.length(d);
      if (x < lo) x += L;
      if (x >= lo + L) x -= L;
    }
  }
  // Pressure-consistent start: the density is the kernel sum and u is set so
  // that each particle has the pressure of its side (no start-up blip at the
  // interface from densities that disagree with the particle positions).
  {
    Sph sph(st.settings, st.materials);
    auto rho = sph.summed_density(p, p.state.data());
    for (std::size_t i = 0; i < p.n; ++i) {
      double pressure = i < lp.size() ? left.p : right.p;
      p.var(RHO)[i] = rho[i];
      p.var(U)[i] = pressure / ((gamma - 1.0) * rho[i]);
    }
  }
  p.sort_along_curve();
  return st;
}

ShockTube sod(double dx_left, KernelKind kernel, double eta) {
  return shock_tube({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4, dx_left, eta, kernel);
}

Blast sedov(int n, double gamma, double energy, KernelKind kernel, double eta) {
  Blast b;
  double dx = 1.0 / n;
  auto pts = cubic_lattice({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, dx);
  b.particles.resize(pts.size());
  double m = dx * dx * dx, h = eta * dx;
  std::size_t k = 0;
  const double u_cold = 1e-6 * energy;  // a cold background (p ~ 1e-6 of the blast's)
  add_points(b.particles, pts, m, 1.0, u_cold, h, k);
  // Deposit E with kernel weights in the particles within 2h of the centre.
  std::vector<double> w(pts.size(), 0.0);
  double wsum = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double r = std::sqrt(pts[i][0] * pts[i][0] + pts[i][1] * pts[i][1] + pts[i][2] * pts[i][2]);
    w[i] = kernel_value<WendlandC2>(r, h);
    wsum += w[i];
  }
  for (std::size_t i = 0; i < pts.size(); ++i) b.particles.var(U)[i] += energy * w[i] / (wsum * m);
  b.settings.kernel = kernel;
  b.materials = {IdealGas{gamma, 0.0}};
  b.energy = energy;
  b.particles.sort_along_curve();
  return b;
}

Blast noh(int n, double radius, double gamma, KernelKind kernel, double eta) {
  Blast b;
  double dx = radius / n;
  auto all = cubic_lattice({-radius, -radius, -radius}, {radius, radius, radius}, dx);
  std::vector<Point> pts;
  for (const auto& q : all)
    if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] < radius * radius) pts.push_back(q);
  b.particles.resize(pts.size());
  std::size_t k = 0;
  add_points(b.particles, pts, dx * dx * dx, 1.0, 1e-6, eta * dx, k);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double r = std::sqrt(pts[i][0] * pts[i][0] + pts[i][1] * pts[i][1] + pts[i][2] * pts[i][2]);
    for (int d = 0; d < 3; ++d) b.particles.var(VX + d)[i] = -pts[i][static_cast<std::size_t>(d)] / r;
  }
  b.settings.kernel = kernel;
  b.materials = {IdealGas{gamma, 0.0}};
  b.energy = 0.0;
  b.particles.sort_along_curve();
  return b;
}

double shock_radius(const Particles& p, const double* density, double r_max, int bins) {
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0);
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (std::size_t i = 0; i < p.n; ++i) {
    double r = std::sqrt(p.var(X)[i] * p.var(X)[i] + p.var(Y)[i] * p.var(Y)[i] + p.var(Z)[i] * p.var(Z)[i]);
    auto b = static_cast<std::size_t>(r / r_max * bins);
    if (b >= sum.size()) continue;
    sum[b] += density[i];
    ++count[b];
  }
  std::size_t best = 0;
  double best_rho = 0.0;
  for (std::size_t b = 0; b < sum.size(); ++b)
    if (count[b] > 0 && sum[b] / count[b] > best_rho) {
      best_rho = sum[b] / count[b];
      best = b;
    }
  return (static_cast<double>(best) + 0.5) * r_max / bins;
}

namespace {

// Landau & Lifshitz §106 (j = 3, uniform background): with V = 5tv/(2r),
//   xi^5 = [(g+1)V/2]^-2 [(g+1)/(7-g) (5-(3g-1)V)]^n1 [(g+1)/(g-1) (gV-1)]^n2,
//   rho/rho1 = [(g+1)/(g-1) (gV-1)]^n3 [(g+1)/(7-g) (5-(3g-1)V)]^n4 [(g+1)/(g-1) (1-V)]^n5,
//   c^2 = (2r/5t)^2 Z,  Z = g(g-1)(1-V)V^2 / (2(gV-1)),
// n1 = -(13g^2-7g+12)/((3g-1)(2g+1)), n2 = 5(g-1)/(2g+1), n3 = 3/(2g+1),
// n4 = -n1/(2-g), n5 = -2/(2-g); rho1 = rho0 (g+1)/(g-1) behind the shock.
struct SedovForm {
  double g, n1, n2, n3, n4, n5;
  explicit SedovForm(double gamma) : g(gamma) {
    if (!(gamma > 1.0 && gamma < 2.0))
      throw std::invalid_argument("Sedov solution: gamma must lie in (1, 2), got " + std::to_string(gamma));
    n1 = -(13 * g * g - 7 * g + 12) / ((3 * g - 1) * (2 * g + 1));
    n2 = 5 * (g - 1) / (2 * g + 1);
    n3 = 3 / (2 * g + 1);
    n4 = -n1 / (2 - g);
    n5 = -2 / (2 - g);
  }
  double v_centre() const { return 1.0 / g; }
  double v_shock() const { return 2.0 / (g + 1); }
  double log_xi(double V) const {
    return 0.2 * (-2 * std::log((g + 1) * V / 2) + n1 * std::log((g + 1) / (7 - g) * (5 - (3 * g - 1) * V)) +
                  n2 * std::log((g + 1) / (g - 1) * (g * V - 1)));
  }
  SedovProfile at(double V, double xi) const {
    const double rho = (g + 1) / (g - 1) * std::pow((g + 1) / (g - 1) * (g * V - 1), n3) *
                       std::pow((g + 1) / (7 - g) * (5 - (3 * g - 1) * V), n4) *
                       std::pow((g + 1) / (g - 1) * (1 - V), n5);
    const double Z = g * (g - 1) * (1 - V) * V * V / (2 * (g * V - 1));
    // v/U = xi V, p/(rho0 U^2) = rho c^2/g / U^2 = rho xi^2 Z / g.
    return {rho, xi * V, rho * xi * xi * Z / g};
  }
  // V(xi) by bisection: xi(V) rises from 0 at the centre to 1 at the shock.
  double V_of(double xi) const {
    double lo = v_centre(), hi = v_shock();
    const double target = std::log(xi);
    for (int it = 0; it < 100 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (log_xi(mid) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

}  // namespace

SedovProfile sedov_profile(double gamma, double xi) {
  const SedovForm f(gamma);
  if (xi >= 1.0) return xi == 1.0 ? f.at(f.v_shock(), 1.0) : SedovProfile{1.0, 0.0, 0.0};
  if (xi <= 0.0) return {0.0, 0.0, 0.0};
  return f.at(f.V_of(xi), xi);
}

double sedov_alpha(double gamma) {
  // E = 4 pi R^3 U^2 rho0 Int_0^1 (rho v^2/2 + p/(g-1)) xi^2 dxi with U = 2R/(5t):
  // alpha = (16 pi/25) Int_0^1 (rho (v/U)^2/2 + p/((g-1) rho0 U^2)) xi^2 dxi (Simpson).
  const int n = 20000;
  double sum = 0.0;
  for (int k = 1; k < n; ++k) {  // the integrand vanishes at xi = 0
    const double xi = static_cast<double>(k) / n;
    const SedovProfile q = sedov_profile(gamma, xi);
    sum += (k % 2 ? 4.0 : 2.0) * (0.5 * q.density * q.velocity * q.velocity + q.pressure / (gamma - 1)) * xi * xi;
  }
  const SedovProfile s = sedov_profile(gamma, 1.0);
  sum += 0.5 * s.density * s.velocity * s.velocity + s.pressure / (gamma - 1);
  return 16.0 * M_PI / 25.0 * sum / (3.0 * n);
}

double sedov_xi0(double gamma) { return std::pow(sedov_alpha(gamma), -0.2); }

double sedov_density_l1(const Particles& p, const double* density, double gamma, double energy, double t) {
  const double R = sedov_xi0(gamma) * std::pow(energy * t * t, 0.2);
  double sum = 0.0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double r = std::sqrt(p.var(X)[i] * p.var(X)[i] + p.var(Y)[i] * p.var(Y)[i] + p.var(Z)[i] * p.var(Z)[i]);
    if (r >= 1.5 * R) continue;
    sum += std::fabs(density[i] - sedov_profile(gamma, r / R).density);
    ++m;
  }
  return m ? sum / static_cast<double>(m) : 0.0;
}

namespace {

// The solid of the elastic verification problems: shear modulus mu and a von
// Mises yield stress far above any stress they reach.
SolidModel elastic_solid(double mu) {
  SolidModel s;
  s.strength = VonMises{1e12};
  s.shear_modulus = mu;
  return s;
}

// Particles at the points pts, at rest, each of volume dx^3 at density rho,
// h = eta dx, with the evolved variables the settings and solids need.
Particles lattice_particles(const std::vector<Point>& pts, double dx, double rho, double eta,
                            const SphSettings& settings, const std::vector<SolidModel>& solids) {
  Particles p;
  p.resize(pts.size(), effects_of(settings, solids).layout());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (int d = 0; d < 3; ++d) p.var(X + d)[i] = pts[i][static_cast<std::size_t>(d)];
    p.var(RHO)[i] = rho;
    p.var(H)[i] = eta * dx;
    p.mass[i] = rho * dx * dx * dx;
    p.id[i] = static_cast<std::int64_t>(i);
  }
  return p;
}

}  // namespace

ElasticColumn elastic_wave(int cells, double strain, KernelKind kernel, double eta) {
  ElasticColumn c;
  // (the lateral period, 10 spacings, holds three support radii up to eta = 1.66)
  const double L = 1.0, dx = L / cells, W = 10 * dx, rho0 = 2700.0, K = 50e9, mu = 25e9;
  c.materials = {Murnaghan{rho0, K, 4.0, 0.0}};
  c.solids = {elastic_solid(mu)};
  c.wave_speed = std::sqrt((K + 4.0 / 3.0 * mu) / rho0);
  c.amplitude = strain * c.wave_speed;
  c.length = L;
  c.settings.kernel = kernel;
  c.settings.eta = eta;
  c.settings.alpha = c.settings.beta = 0.0;
  for (int d = 0; d < 3; ++d) c.settings.box.periodic[d] = true;
  c.settings.box.hi[0] = L;
  c.settings.box.hi[1] = c.settings.box.hi[2] = W;
  Particles& p = c.particles;
  p = lattice_particles(cubic_lattice({0.0, 0.0, 0.0}, {L, W, W}, dx), dx, rho0, eta, c.settings, c.solids);
  const double k = 2.0 * constants::pi / L;
  for (std::size_t i = 0; i < p.n; ++i) p.var(VX)[i] = c.amplitude * std::sin(k * p.var(X)[i]);
  p.sort_along_curve();
  return c;
}

double standing_wave_mode(const Particles& p, double length) {
  const double k = 2.0 * constants::pi / length;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < p.n; ++i) {
    double s = std::sin(k * p.var(X)[i]);
    num += p.mass[i] * p.var(VX)[i] * s;
    den += p.mass[i] * s * s;
  }
  return num / den;
}

double elastic_wave_error(const ElasticColumn& c, double t) {
  const Particles& p = c.particles;
  const double k = 2.0 * constants::pi / c.length, w = k * c.wave_speed;
  double num = 0.0, mass = 0.0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double e = p.var(VX)[i] - c.amplitude * std::sin(k * p.var(X)[i]) * std::cos(w * t);
    num += p.mass[i] * e * e;
    mass += p.mass[i];
  }
  return std::sqrt(num / mass) / c.amplitude;
}

std::array<double, 2> SpinningCylinder::stress(double r) const {
  const double w2 = rho0 * omega * omega, R2 = radius * radius;
  return {w2 * (3 - 2 * nu) / (8 * (1 - nu)) * (R2 - r * r),
          w2 / (8 * (1 - nu)) * ((3 - 2 * nu) * R2 - (1 + 2 * nu) * r * r)};
}

SpinningCylinder spinning_cylinder(int cells, KernelKind kernel, double eta) {
  SpinningCylinder c;
  const double R = c.radius, dx = R / cells, T = 10 * dx, K = 50e6, mu = 25e6, n = 4.0;
  c.nu = (3 * K - 2 * mu) / (2 * (3 * K + mu));
  c.materials = {Murnaghan{c.rho0, K, n, 0.0}};
  c.solids = {elastic_solid(mu)};
  c.settings.kernel = kernel;
  c.settings.eta = eta;
  c.settings.box.periodic[2] = true;
  c.settings.box.lo[2] = 0.0;
  c.settings.box.hi[2] = T;
  c.settings.h_max = T / 6.0;  // the period must hold three support radii
  std::vector<Point> in;
  for (const auto& q : cubic_lattice({-R, -R, 0.0}, {R, R, T}, dx))
    if (q[0] * q[0] + q[1] * q[1] < R * R) in.push_back(q);
  Particles& p = c.particles;
  p = lattice_particles(in, dx, c.rho0, eta, c.settings, c.solids);
  const int st = p.layout[Field::stress];
  for (std::size_t i = 0; i < p.n; ++i) {
    const double x = p.var(X)[i], y = p.var(Y)[i], r = std::hypot(x, y);
    const double cs = r > 0 ? x / r : 1.0, sn = r > 0 ? y / r : 0.0;
    auto [sr, st_] = c.stress(r);
    const double sz = c.nu * (sr + st_);
    const double sxx = sr * cs * cs + st_ * sn * sn, syy = sr * sn * sn + st_ * cs * cs, sxy = (sr - st_) * sn * cs;
    const double P = -(sxx + syy + sz) / 3.0;
    const double rho = c.rho0 * std::pow(1.0 + n * P / K, 1.0 / n);  // Murnaghan inverted
    p.var(VX)[i] = -c.omega * y;
    p.var(VY)[i] = c.omega * x;
    p.var(RHO)[i] = rho;
    p.mass[i] = rho * dx * dx * dx;
    p.var(st)[i] = sxx + P;
    p.var(st + 1)[i] = syy + P;
    p.var(st + 2)[i] = sxy;
  }
  p.sort_along_curve();
  return c;
}

std::array<double, 3> spinning_cylinder_errors(const SpinningCylinder& c, Sph& sph) {
  const Particles& p = c.particles;
  const double scale = c.stress(0.0)[0];  // sigma_r = sigma_theta at the centre
  std::vector<double> d(p.state.size());
  sph.derivatives(p, p.state.data(), d.data());
  double er = 0, et = 0, vr = 0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const double x = p.var(X)[i], y = p.var(Y)[i], r = std::hypot(x, y);
    if (r > 0.75 * c.radius) continue;
    const SolidState st = sph.solid_state(p, p.state.data(), i, p.var(RHO)[i]);
    const auto& s = st.sigma;  // xx yy zz xy xz yz
    const double cs = x / r, sn = y / r;
    const double sr = s[0] * cs * cs + s[1] * sn * sn + 2 * s[3] * sn * cs;
    const double sth = s[0] * sn * sn + s[1] * cs * cs - 2 * s[3] * sn * cs;
    const auto ex = c.stress(r);
    er += (sr - ex[0]) * (sr - ex[0]);
    et += (sth - ex[1]) * (sth - ex[1]);
    const double v_r = p.var(VX)[i] * cs + p.var(VY)[i] * sn;
    vr += v_r * v_r;
    ++m;
  }
  return {std::sqrt(er / m) / scale, std::sqrt(et / m) / scale, std::sqrt(vr / m) / (c.omega * c.radius)};
}

CollidingRings colliding_rings(double dx, double artificial_stress, KernelKind kernel, double eta) {
  CollidingRings c;
  const double rho0 = 1200.0, E = 1e7, nu = 0.4, K = E / (3 * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  c.materials = {Murnaghan{rho0, K, 4.0, 0.0}};
  c.solids = {elastic_solid(mu)};
  c.speed = 0.059 * std::sqrt(K / rho0);
  c.settings.kernel = kernel;
  c.settings.eta = eta;
  c.settings.artificial_stress = artificial_stress;
  const double T = 8 * dx, gap = 2 * dx, x0 = c.r_out + 0.5 * gap;
  c.settings.box.periodic[2] = true;
  c.settings.box.hi[2] = T;
  c.settings.h_max = T / 6.0;  // the period must hold three support radii
  std::vector<Point> pts;
  std::vector<std::int32_t> body;
  for (int b = 0; b < 2; ++b)
    for (const auto& q : cubic_lattice({-c.r_out, -c.r_out, 0.0}, {c.r_out, c.r_out, T}, dx)) {
      double r = std::hypot(q[0], q[1]);
      if (r < c.r_in || r >= c.r_out) continue;
      pts.push_back({q[0] + (b == 0 ? -x0 : x0), q[1], q[2]});
      body.push_back(b);
    }
  Particles& p = c.particles;
  p = lattice_particles(pts, dx, rho0, eta, c.settings, c.solids);
  p.body = body;
  for (std::size_t i = 0; i < p.n; ++i) p.var(VX)[i] = p.body[i] == 0 ? c.speed : -c.speed;
  p.sort_along_curve();
  return c;
}

TensileBarOnset tensile_bar_onset(int cells, double A) {
  const double L = 0.6, dx = L / cells, W = 10 * dx;
  char text[2048];
  std::snprintf(text, sizeof text, R"(
[run]
end_time = 1
seed = 3
[boundaries]
periodic_y = true
periodic_z = true
box_min = [-2, 0, 0]
box_max = [2, %.17g, %.17g]
[materials.rock]
base = "basalt"
[materials.rock.strength]
model = "von_mises"
cohesion = "1 GPa"
[materials.rock.fracture]
model = "grady_kipp"
[bodies.bar]
shape = "box"
size = [%.17g, %.17g, %.17g]
center = [0, %.17g, %.17g]
material = "rock"
spacing = %.17g
[bodies.bar.velocity_wave]
amplitude = "%.17g m/s"
wavelength = "%.17g m"
)",
                W, W, L, W, W, W / 2, W / 2, dx, A, 2 * L);
  config::Document doc = config::Document::from_string(text, "tensile_bar");
  const Scene sc = read_scene(doc, "tensile_bar.toml");
  Sph sph = make_sph(sc);
  Particles p = initial_particles(sc, sph);
  LeapfrogIntegrator in(sph, p);
  in.start(0.0);
  TensileBarOnset r;
  r.particles = p.n;
  const double rho = p.var(RHO)[0], cp = sph.sound_speed()[0], E = sc.materials[0].solid.youngs_modulus();
  const double k = constants::pi / L, w = cp * k;
  r.predicted = p.n;
  r.t_pred = r.t_next = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n; ++i) {
    const double s = E * p.flaw_strain[p.flaw_start[i]] / (rho * cp * A * std::cos(k * p.var(X)[i]));
    if (!(s > 0 && s < 1)) continue;
    const double ti = std::asin(s) / w;
    if (ti < r.t_pred) r.t_next = r.t_pred, r.t_pred = ti, r.predicted = i;
    else r.t_next = std::min(r.t_next, ti);
  }
  if (r.predicted == p.n) throw std::invalid_argument("tensile bar: no flaw reachable at this amplitude");
  const std::size_t i0 = r.predicted;
  r.x_pred = p.var(X)[i0];
  // sigma_xx / E of that particle (the largest principal stress in uniaxial strain)
  auto strain = [&] { return sph.solid_state(p, p.state.data(), i0, p.var(RHO)[i0]).sigma[0] / E; };
  double t = 0, t_before = 0, s_before = 0, s_after = strain();
  while (t < 2 * r.t_pred && r.opened == 0) {
    t_before = t, s_before = s_after;
    t += in.step(2 * r.t_pred - t, Criterion::end_time).dt;
    s_after = strain();
    for (std::size_t i = p.n; i-- > 0;)
      if (p.active_flaws[i] > 0) ++r.opened, r.first = i;
  }
  if (r.opened == 0) throw std::runtime_error("tensile bar: no flaw opened by twice the analytic onset");
  r.x_first = p.var(X)[r.first];
  const double eps = p.flaw_strain[p.flaw_start[i0]];
  r.t_cross = t_before + (eps - s_before) / (s_after - s_before) * (t - t_before);
  r.stress_ratio = s_after / (rho * cp * A * std::cos(k * r.x_pred) * std::sin(w * t) / E);
  return r;
}

}  // namespace rubble::hydro::problems
