// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/ellipsoid.hpp"

#include <boost/math/special_functions/ellint_rd.hpp>
#include <boost/math/special_functions/ellint_rf.hpp>
#include <boost/math/tools/roots.hpp>
#include <cstdint>

#include "rubble/core/constants.hpp"

namespace rubble {

double ellipsoid_potential(const std::array<double, 3>& x, const std::array<double, 3>& a, double rho) {
  auto excess = [&](double l) {
    double s = -1.0;
    for (int i = 0; i < 3; ++i) s += x[i] * x[i] / (a[i] * a[i] + l);
    return s;
  };
  double l = 0.0;
  if (excess(0.0) > 0.0) {
    // Outside: excess falls from > 0 at l = 0 to < 0 at l = |x|^2.
    const double hi = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    std::uintmax_t iterations = 100;
    const auto root = boost::math::tools::toms748_solve(excess, 0.0, hi, excess(0.0), excess(hi),
                                                        boost::math::tools::eps_tolerance<double>(50), iterations);
    l = 0.5 * (root.first + root.second);
  }
  const std::array<double, 3> s{a[0] * a[0] + l, a[1] * a[1] + l, a[2] * a[2] + l};
  using boost::math::ellint_rd;
  const double I = 2.0 * boost::math::ellint_rf(s[0], s[1], s[2]);
  const double A0 = 2.0 / 3.0 * ellint_rd(s[1], s[2], s[0]);
  const double A1 = 2.0 / 3.0 * ellint_rd(s[2], s[0], s[1]);
  const double A2 = 2.0 / 3.0 * ellint_rd(s[0], s[1], s[2]);
  return -constants::pi * constants::G * rho * a[0] * a[1] * a[2] *
         (I - A0 * x[0] * x[0] - A1 * x[1] * x[1] - A2 * x[2] * x[2]);
}

}  // namespace rubble
