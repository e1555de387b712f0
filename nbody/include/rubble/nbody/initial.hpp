// SPDX-License-Identifier: GPL-3.0-or-later
// Initial conditions: a Plummer sphere, a uniform cloud, a rubble pile, a Kepler pair. Part of the N-body stage
// (rubble/nbody/nbody.hpp includes every part; docs/nbody.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rubble/core/config.hpp"
#include "rubble/nbody/bodies.hpp"

namespace rubble::nbody {

/// A Plummer (1911) sphere of n equal bodies in virial equilibrium (velocities
/// from the distribution function, Aarseth, Hénon & Wielen 1974), total mass M,
/// scale radius a, bodies of density rho; centred, at rest as a whole.
Bodies plummer_sphere(std::size_t n, double M, double a, double rho, double G, std::uint64_t seed);
/// A uniform sphere of radius R filled with n equal bodies (no two overlapping),
/// total mass M, body density rho, with isotropic random velocities of
/// dispersion sigma (per component) and solid rotation omega about z.
Bodies uniform_cloud(std::size_t n, double M, double R, double rho, double sigma, double omega, std::uint64_t seed);
/// A rubble pile: n equal spheres of radius r_body on a hexagonal close packed
/// lattice cut to a sphere of radius R (jittered by `jitter` of the gap), at rest.
Bodies rubble_pile(double R, double r_body, double rho, double jitter, std::uint64_t seed);
/// Two bodies on a Kepler orbit of semi-major axis a and eccentricity e, at
/// pericentre, centre of mass at rest at the origin.
Bodies kepler_pair(double m1, double m2, double r1, double r2, double a, double e, double G);

/// The bodies of a scene's [initial] table (`kind` = plummer, uniform_cloud,
/// rubble_pile or kepler, with that kind's keys; docs/nbody.md), the
/// scene's `seed` from `root`; G the scene's gravitational constant.
/// Errors name the key.
Bodies initial_bodies(config::Table root, double G);

}  // namespace rubble::nbody
