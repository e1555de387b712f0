// SPDX-License-Identifier: GPL-3.0-or-later
// Kernels: normalisation (integral of W over 3-D space = 1), derivative
// against central finite differences, compact support, smoothness at the
// cubic spline's joint, and the Wendland profiles at s = 1/2 against their
// closed forms (Dehnen & Aly 2012, Table 1).
#include <gtest/gtest.h>

#include <cmath>

#include "rubble/hydro/kernels.hpp"

using namespace rubble::hydro;

namespace {
template <class K>
double integral(double h) {
  // 4 pi ∫ r^2 W dr over [0, 2h] by composite Simpson with 20000 panels.
  const int n = 20000;
  double R = K::support * h, dr = R / n, s = 0.0;
  for (int k = 0; k <= n; ++k) {
    double r = k * dr, f = r * r * kernel_value<K>(r, h);
    s += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * f;
  }
  return 4.0 * M_PI * s * dr / 3.0;
}

template <class K>
void check_kernel() {
  for (double h : {0.1, 1.0, 37.0}) EXPECT_NEAR(integral<K>(h), 1.0, 1e-10) << kernel_name(K::kind) << " h=" << h;
  const double h = 1.3;
  for (double q = 0.05; q < 1.99; q += 0.0731) {
    double r = q * h, e = 1e-6 * h;
    double fd = (kernel_value<K>(r + e, h) - kernel_value<K>(r - e, h)) / (2 * e);
    EXPECT_NEAR(kernel_derivative<K>(r, h), fd, 1e-6 * std::fabs(fd) + 1e-9) << kernel_name(K::kind) << " q=" << q;
  }
  EXPECT_EQ(kernel_value<K>(2.0 * h, h), 0.0);
  EXPECT_EQ(kernel_value<K>(2.5 * h, h), 0.0);
  EXPECT_EQ(kernel_derivative<K>(2.0 * h, h), 0.0);
  EXPECT_LT(kernel_derivative<K>(0.5 * h, h), 0.0);  // monotonically decreasing
  EXPECT_NEAR(kernel_derivative<K>(0.0, h), 0.0, 1e-15);
}
}  // namespace

TEST(Kernels, CubicSpline) { check_kernel<CubicSpline>(); }
TEST(Kernels, WendlandC2) { check_kernel<WendlandC2>(); }
TEST(Kernels, WendlandC4) { check_kernel<WendlandC4>(); }
TEST(Kernels, WendlandC6) { check_kernel<WendlandC6>(); }

TEST(Kernels, CubicSplineIsContinuousAtTheJoint) {
  EXPECT_NEAR(CubicSpline::w(1.0 - 1e-12), CubicSpline::w(1.0 + 1e-12), 1e-10);
  EXPECT_NEAR(CubicSpline::dw(1.0 - 1e-12), CubicSpline::dw(1.0 + 1e-12), 1e-10);
  EXPECT_DOUBLE_EQ(CubicSpline::w(0.0), 1.0);
}

TEST(Kernels, WendlandProfilesAtHalfSupport) {
  // s = 1/2 (q = 1): C2 (1-s)^4 (1+4s) = 3/16; C4 (1-s)^6 (1+6s+35/3 s^2) = (1/64)(4 + 35/12);
  // C6 (1-s)^8 (1+8s+25s^2+32s^3) = (1/256)(1 + 4 + 25/4 + 4).
  EXPECT_DOUBLE_EQ(WendlandC2::w(1.0), 3.0 / 16.0);
  EXPECT_DOUBLE_EQ(WendlandC4::w(1.0), (4.0 + 35.0 / 12.0) / 64.0);
  EXPECT_DOUBLE_EQ(WendlandC6::w(1.0), (1.0 + 4.0 + 6.25 + 4.0) / 256.0);
}

TEST(Kernels, RunTimeChoice) {
  KernelKind k;
  ASSERT_TRUE(parse_kernel("wendland_c4", k));
  EXPECT_EQ(k, KernelKind::wendland_c4);
  EXPECT_FALSE(parse_kernel("gaussian", k));
  double w = with_kernel(KernelKind::wendland_c2, [](auto kern) { return decltype(kern)::w(0.0); });
  EXPECT_DOUBLE_EQ(w, 1.0);
}
