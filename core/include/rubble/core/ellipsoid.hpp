// SPDX-License-Identifier: GPL-3.0-or-later
// The gravitational potential of a homogeneous ellipsoid, inside and out
// (Chandrasekhar 1969, Ellipsoidal Figures of Equilibrium, ch. 3; MacMillan
// 1930, The Theory of the Potential, ch. 2). At x in the ellipsoid's principal
// frame (semi-axes a1, a2, a3):
//
//   Phi(x) = -pi G rho a1 a2 a3 [ I(l) - sum_i A_i(l) x_i^2 ],
//   I(l)   = int_l^inf du / D(u)                  = 2 R_F(s1, s2, s3),
//   A_i(l) = int_l^inf du / ((a_i^2 + u) D(u))    = 2/3 R_D(s_j, s_k, s_i),
//
// D(u) = sqrt((a1^2 + u)(a2^2 + u)(a3^2 + u)), s_i = a_i^2 + l, with l = 0
// inside and outside the largest root of sum_i x_i^2 / (a_i^2 + l) = 1 (the
// ellipsoidal coordinate of x); R_F and R_D are Carlson's symmetric elliptic
// integrals. For a sphere this is -G M / r outside and
// -2/3 pi G rho (3 R^2 - r^2) inside.
#pragma once

#include <array>

namespace rubble {

/// Potential [J/kg] at x (principal frame, the centre at the origin) of a
/// homogeneous ellipsoid of density rho [kg/m^3] with the given semi-axes.
double ellipsoid_potential(const std::array<double, 3>& x, const std::array<double, 3>& semi_axes, double rho);

}  // namespace rubble
