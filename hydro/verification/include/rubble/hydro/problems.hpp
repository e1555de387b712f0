// SPDX-License-Identifier: GPL-3.0-or-later
// Verification problems with known solutions: initial conditions and the
// reference solutions they are compared with (tests, benchmarks and the
// accuracy-versus-time study use the same set-ups).
#pragma once

#include <array>

#include "rubble/hydro/particles.hpp"
#include "rubble/hydro/sph.hpp"

namespace rubble::hydro::problems {

// ------------------------------------------------------------------ Riemann

struct Primitive {
  double rho, u, p;
};

/// Exact solution of the Riemann problem for an ideal gas (Toro 2009,
/// "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4).
class ExactRiemann {
 public:
  ExactRiemann(Primitive left, Primitive right, double gamma);
  double p_star() const { return p_star_; }
  double u_star() const { return u_star_; }
  /// The solution at x/t = s (interface at x = 0).
  Primitive sample(double s) const;

 private:
  double f(double p, const Primitive& k, double c, double& df) const;
  Primitive L_, R_;
  double g_, cL_, cR_, p_star_, u_star_;
};

/// A periodic 3-D shock tube: x in [-1, 1), left state for x < 0, right state
/// for x >= 0 (a second, mirrored interface sits at x = +-1; its waves stay
/// out of |x| < 0.5 until t = 0.35 for Sod). Equal-mass particles on cubic
/// lattices with spacing dx_left and dx_left * (rho_L/rho_R)^(1/3).
/// Returns the settings with the periodic box filled in.
struct ShockTube {
  Particles particles;
  SphSettings settings;
  std::vector<EquationOfState> materials;
};
ShockTube shock_tube(Primitive left, Primitive right, double gamma, double dx_left, double eta, KernelKind kernel);

/// Sod's problem: (1, 0, 1) | (0.125, 0, 0.1), gamma = 1.4.
ShockTube sod(double dx_left, KernelKind kernel = KernelKind::wendland_c2, double eta = 1.3);

// ------------------------------------------------------------------ Sedov

/// Sedov-Taylor point explosion: energy E in the particles within 2h of the
/// centre of a uniform cube (side 1, density 1, cold), on a cubic lattice.
struct Blast {
  Particles particles;
  SphSettings settings;
  std::vector<EquationOfState> materials;
  double energy;
};
Blast sedov(int cells_per_side, double gamma, double energy, KernelKind kernel = KernelKind::wendland_c2,
            double eta = 1.3);
/// The Sedov-Taylor similarity solution in 3-D for a uniform, cold
/// background (Landau & Lifshitz, Fluid Mechanics §106, in the parametric
/// form with V = 5 t v/(2 r) from 1/gamma at the centre to 2/(gamma + 1) at
/// the shock), 1 < gamma < 2. sedov_profile gives rho/rho0, v/U and
/// p/(rho0 U^2) at xi = r/R (U = dR/dt = 2R/(5t)); 0 for xi > 1 (v, p) and
/// 1 (rho).
struct SedovProfile {
  double density, velocity, pressure;
};
SedovProfile sedov_profile(double gamma, double xi);
/// alpha of E = alpha rho0 R^5/t^2, by quadrature of the profile's energy
/// (0.4936 for gamma = 5/3, 0.8511 for 7/5: Kamm & Timmes 2007).
double sedov_alpha(double gamma);
/// xi0 = alpha^(-1/5) of R = xi0 (E t^2/rho0)^(1/5): 1.15167 for gamma = 5/3,
/// 1.03275 for 7/5.
double sedov_xi0(double gamma);
/// The blast's L1 density error: the mean |rho_i - rho_exact(r_i)| over the
/// particles within 1.5 R of the centre (R the exact shock radius), in units
/// of rho0 (the background density 1 of problems::sedov).
double sedov_density_l1(const Particles& p, const double* density, double gamma, double energy, double t);
/// The blast's shock radius: the centre of the densest shell of a radial
/// profile with `bins` shells over [0, r_max].
double shock_radius(const Particles& p, const double* density, double r_max, int bins);

// ------------------------------------------------------------------ Noh

/// Noh's implosion in 3-D: a cold gas sphere (density 1) of radius R falling
/// in at unit speed. The shock moves out at 1/3 and the shocked gas has
/// density ((gamma+1)/(gamma-1))^3 = 64 for gamma = 5/3 (Noh 1987).
Blast noh(int cells_across_radius, double radius, double gamma, KernelKind kernel = KernelKind::wendland_c2,
          double eta = 1.3);

// ------------------------------------------------------------------ elastic wave

/// A standing longitudinal wave in an elastic solid under uniaxial strain: a
/// column periodic in all three directions (one wavelength L = 1 m long, 10
/// cells wide), Murnaghan rock (rho0 = 2700 kg/m^3, K = 50 GPa, n = 4) with
/// shear modulus 25 GPa and a von Mises yield far above the stresses, no
/// artificial viscosity, v_x = A sin(2 pi x / L) with A = strain * c_p. The
/// linear solution is v_x = A sin(kx) cos(c_p k t), c_p = sqrt((K + 4 mu/3)/rho).
struct ElasticColumn {
  Particles particles;
  SphSettings settings;
  std::vector<EquationOfState> materials;
  std::vector<SolidModel> solids;
  double wave_speed = 0.0;  ///< c_p [m/s]
  double amplitude = 0.0;   ///< A [m/s]
  double length = 1.0;      ///< L [m]
};
ElasticColumn elastic_wave(int cells_per_wavelength, double strain = 1e-4, KernelKind kernel = KernelKind::wendland_c2,
                           double eta = solid_eta);
/// The amplitude of the sin(2 pi x / L) mode of v_x (mass-weighted projection).
double standing_wave_mode(const Particles& p, double length);
/// The relative L2 error of v_x against the linear solution at time t: the
/// mass-weighted rms of v_x - A sin(kx) cos(c_p k t), over A.
double elastic_wave_error(const ElasticColumn& c, double t);

// ------------------------------------------------------------------ spinning cylinder

/// A long elastic cylinder (radius R = 1 m, periodic along z, 10 cells thick)
/// spinning rigidly at omega about z, started in its stressed equilibrium:
/// the classical plane-strain solution (Timoshenko & Goodier, Theory of
/// Elasticity, section 32):
///   sigma_r     = rho w^2 (3 - 2 nu)/(8 (1 - nu)) (R^2 - r^2)
///   sigma_theta = rho w^2 / (8 (1 - nu)) ((3 - 2 nu) R^2 - (1 + 2 nu) r^2)
///   sigma_z     = nu (sigma_r + sigma_theta)
/// Murnaghan matrix (rho0 = 1000 kg/m^3, K = 50 MPa, n = 4), mu = 25 MPa
/// (nu = 2/7), omega = 20 rad/s (edge speed 20 m/s, c_p = 289 m/s). The
/// density follows the pressure through the EOS and S is the analytic
/// deviator, so an exact method would keep every field steady while the
/// Cartesian stress components rotate with the body (Jaumann terms).
struct SpinningCylinder {
  Particles particles;
  SphSettings settings;
  std::vector<EquationOfState> materials;
  std::vector<SolidModel> solids;
  double radius = 1.0, omega = 20.0, rho0 = 1000.0, nu = 2.0 / 7.0;
  /// The analytic (sigma_r, sigma_theta) at radius r.
  std::array<double, 2> stress(double r) const;
};
SpinningCylinder spinning_cylinder(int cells_per_radius, KernelKind kernel = KernelKind::wendland_c2,
                                   double eta = solid_eta);
/// The errors of a spinning cylinder's state against its equilibrium, over
/// the particles within 0.75 R: rms of sigma_r and of sigma_theta over the
/// centre stress, rms radial speed over omega R (one evaluation of sph for
/// the stress state).
std::array<double, 3> spinning_cylinder_errors(const SpinningCylinder& c, Sph& sph);

// ------------------------------------------------------------------ colliding rings

/// Two elastic rings (inner radius 3 cm, outer 4 cm, in the x-y plane,
/// periodic along z, 8 cells thick) approaching along x at +-v = 0.059 c0
/// each, after Gray, Monaghan & Swift (2001, CMAME 190, 6641): rubber-like
/// Murnaghan matrix rho0 = 1200 kg/m^3, E = 10 MPa, nu = 0.4 (K = 16.7 MPa,
/// mu = 3.57 MPa), von Mises yield far above the stresses, a gap of two cells.
/// Particle bodies are 0 (left) and 1 (right).
struct CollidingRings {
  Particles particles;
  SphSettings settings;
  std::vector<EquationOfState> materials;
  std::vector<SolidModel> solids;
  double speed = 0.0;  ///< each ring's initial speed [m/s]
  double r_in = 0.03, r_out = 0.04;
};
CollidingRings colliding_rings(double spacing, double artificial_stress, KernelKind kernel = KernelKind::wendland_c2,
                               double eta = 1.3);

// ------------------------------------------------------------------ tensile bar

/// A free-free basalt bar (length 0.6 m, `cells` particles along it, 10
/// across, periodic across: uniaxial strain) in its fundamental elastic
/// mode, v = A sin(kx) cos(wt), sigma_xx = rho c_p A cos(kx) sin(wt), k =
/// pi/L, w = c_p k (Kolsky 1963), with von Mises strength (1 GPa: elastic)
/// and the library basalt's Grady-Kipp flaws (seed 3), the default
/// viscosity and the solid default eta. Each particle's analytic onset is
/// t_i = asin(E eps_i / (rho c_p A cos(k x_i))) / w from its weakest flaw
/// eps_i; the run goes on until a flaw opens.
struct TensileBarOnset {
  std::size_t particles = 0;
  std::size_t predicted = 0;  ///< the particle with the smallest analytic onset
  std::size_t first = 0;      ///< the (lowest-index) particle the run opened first
  std::size_t opened = 0;     ///< how many opened in that step
  double t_pred = 0;          ///< its analytic onset [s]
  double t_next = 0;          ///< the runner-up particle's [s]
  double t_cross = 0;         ///< when the run's sigma_xx / E of `predicted` crossed its flaw (within the step) [s]
  double stress_ratio = 0;    ///< the run's sigma_xx of `predicted` at that step's end over the mode's
  double x_pred = 0, x_first = 0;
};
TensileBarOnset tensile_bar_onset(int cells, double amplitude = 2.5);

}  // namespace rubble::hydro::problems
