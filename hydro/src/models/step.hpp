// SPDX-License-Identifier: GPL-3.0-or-later
// What a solid model sees of one particle when Sph evaluates the rates of
// its fields and when it projects a state after a step, and the hooks every
// model unit defines for them in its own source file:
//
//   void initialise(const M&, const ProjectPoint&);  its fields at t = 0 (y_old null)
//   void rates(const M&, const RatePoint&);      the rates of the fields M evolves
//   bool project(const M&, const ProjectPoint&);  bounds and monotonicity after a step
//   bool activate(const M&, const ProjectPoint&, const SolidState&);
//                                                 fracture: flaws the new stress opens
//
// Sph::solid_rates and Sph::project call them through a material's
// strength, fracture and porosity variants (std::visit), in that order for
// the rates and porosity, fracture, strength limiter, flaw activation for
// the projection: the stress state a projection's limiter and activation
// read is that of the projected distention and damage. Every strength
// model shares the Jaumann rate and the yield limiter (solid.hpp), so the
// strength models define no hook of their own.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "rubble/hydro/sph.hpp"

namespace rubble::hydro::models {

/// Particle i of an evaluation of the rates. The rates of every optional
/// field of the particle are zero on entry; a hook writes those of its own.
struct RatePoint {
  const Particles& p;
  std::size_t i;
  const SolidModel& solid;
  const EquationOfState& eos;
  double rho;               ///< this evaluation's density
  const SolidState& state;  ///< the stress state (with strength or fracture; empty otherwise)
  const double* gradv;      ///< the velocity gradient L, row-major (9 values; with strength, else null)
  const double* y;
  double* dydt;

  std::size_t at(int block) const { return static_cast<std::size_t>(block) * p.n + i; }
  std::size_t at(Field f, int c = 0) const { return at(p.layout[f] + c); }
  double value(Field f, int c = 0) const { return y[at(f, c)]; }
  double& rate(Field f, int c = 0) const { return dydt[at(f, c)]; }
};

/// Particle i after a step: y is the new state (changed in place), y_old the
/// state before the step (null when there is none, as at the start).
struct ProjectPoint {
  Particles& p;
  std::size_t i;
  const SolidModel& solid;
  const EquationOfState& eos;
  double rho;  ///< the density of y
  double* y;
  const double* y_old;

  std::size_t at(int block) const { return static_cast<std::size_t>(block) * p.n + i; }
  std::size_t at(Field f, int c = 0) const { return at(p.layout[f] + c); }
  double& value(Field f, int c = 0) const { return y[at(f, c)]; }
};

/// The Jaumann rate of a traceless symmetric tensor A (xx yy xy xz yz, zz =
/// -xx - yy) under the velocity gradient L (row-major, L_ab = dv_a/dx_b):
/// dA/dt = c (eps - tr(eps)/3 I) + W A - A W, with eps and W the symmetric and
/// antisymmetric parts of L; written to out[0], out[stride], ... (5 values).
void jaumann_rate(const double* L, double c, double Axx, double Ayy, double Axy, double Axz, double Ayz, double* out,
                  std::size_t stride);

/// A symmetric tensor (xx yy zz xy xz yz) as a matrix, and its largest eigenvalue.
Eigen::Matrix3d to_matrix(const SymTensor& s);
double max_principal(const SymTensor& s);

/// Tensor damage: T (the cube-root damage tensor) of particle i in y, and its store.
SymTensor cube_root_damage(const Particles& p, const double* y, std::size_t i);
void store(const SymTensor& T, const Particles& p, double* y, std::size_t i);
/// The strain that activates tensor damage: particle i's pseudo-plastic
/// strain and its undamaged pressure.
ActivatingStrain activating_strain(const Particles& p, const double* y, std::size_t i, double pressure, double K);

// The hooks of the fracture and porosity models (each in its unit's source).
void initialise(const GradyKipp& m, const ProjectPoint& at);
void rates(const GradyKipp& m, const RatePoint& at);
bool project(const GradyKipp& m, const ProjectPoint& at);
bool activate(const GradyKipp& m, const ProjectPoint& at, const SolidState& state);

void initialise(const TensorDamage& m, const ProjectPoint& at);
void rates(const TensorDamage& m, const RatePoint& at);
bool project(const TensorDamage& m, const ProjectPoint& at);
bool activate(const TensorDamage& m, const ProjectPoint& at, const SolidState& state);

void initialise(const PAlpha& m, const ProjectPoint& at);
void rates(const PAlpha& m, const RatePoint& at);
bool project(const PAlpha& m, const ProjectPoint& at);

void initialise(const EpsilonAlpha& m, const ProjectPoint& at);
void rates(const EpsilonAlpha& m, const RatePoint& at);
bool project(const EpsilonAlpha& m, const ProjectPoint& at);

void initialise(const FillingFactor& m, const ProjectPoint& at);
void rates(const FillingFactor& m, const RatePoint& at);
bool project(const FillingFactor& m, const ProjectPoint& at);

}  // namespace rubble::hydro::models
