// SPDX-License-Identifier: GPL-3.0-or-later
// What the N-body sources share and the public headers do not show: 3-vector
// access to the bodies' flat arrays and the soft-sphere model's contact
// state (System::Contacts).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rubble/nbody/nbody.hpp"

namespace rubble::nbody {

using Vec = Eigen::Vector3d;

namespace detail {
inline Vec get(const std::vector<double>& a, std::size_t i) { return Vec(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }
inline void put(std::vector<double>& a, std::size_t i, const Vec& v) {
  a[3 * i] = v.x();
  a[3 * i + 1] = v.y();
  a[3 * i + 2] = v.z();
}
inline void add(std::vector<double>& a, std::size_t i, const Vec& v) {
  a[3 * i] += v.x();
  a[3 * i + 1] += v.y();
  a[3 * i + 2] += v.z();
}
/// Translational plus spin kinetic energy of body i.
inline double kinetic(const Bodies& b, std::size_t i) {
  return 0.5 * b.m[i] * get(b.v, i).squaredNorm() +
         0.5 * inertia_factor * b.m[i] * b.r[i] * b.r[i] * get(b.w, i).squaredNorm();
}
}  // namespace detail

// Contact history (tangential springs) and cohesive springs of the soft model.
struct System::Contacts {
  struct Tangential {
    Vec xi;     // the spring's stretch
    double kt;  // its stiffness (for the energy it holds)
  };
  std::unordered_map<std::uint64_t, Tangential> tangential;  // by body-id pair
  struct Spring {
    std::uint32_t i, j;
    double length0, k, c;
    double energy = 0.0;  // held at the last evaluation (dissipated when it breaks)
  };
  std::vector<Spring> springs;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::size_t broken = 0;
  double elastic = 0;  // energy stored in contacts and springs at the last force evaluation
  // The dashpot forces of the last evaluation (on body j; -F on i): their
  // work in each kick is what the energy budget counts as dissipated.
  struct Damper {
    std::uint32_t i, j;
    Vec force;
  };
  std::vector<Damper> dampers;
  std::vector<Vec> before;  // relative velocities before a kick (reused)
};

}  // namespace rubble::nbody
