// SPDX-License-Identifier: GPL-3.0-or-later
// Unit strings: values against hand-computed SI conversions (exact by the SI
// and IAU definitions in constants.hpp), dimension checks and error messages.
#include <gtest/gtest.h>

#include <cmath>

#include "rubble/core/constants.hpp"
#include "rubble/core/units.hpp"

using namespace rubble;

TEST(Units, ParsesCommonQuantitiesToSI) {
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("6 km/s", units::velocity), 6000.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("2 d", units::time), 172800.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("100 m", units::length), 100.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("2.7 g/cm^3", units::density), 2700.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("2700 kg/m^3", units::density), 2700.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("1 MPa", units::pressure), 1e6);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("70 kt", units::energy), 70 * 4.184e12);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("45 deg", units::dimensionless), constants::pi / 4);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("1.5 au", units::length), 1.5 * 149597870700.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("1 yr", units::time), 365.25 * 86400.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("1e6 J/kg", units::specific_energy), 1e6);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("3 1/s", units::frequency), 3.0);
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("25 %", units::dimensionless), 0.25);
  // A bare number is taken in SI.
  EXPECT_DOUBLE_EQ(units::parse_quantity_as("42", units::length), 42.0);
}

TEST(Units, CompoundExpressions) {
  auto g = units::parse_unit("m^3 kg^-1 s^-2");
  EXPECT_EQ(g.dimension, (units::Dimension{{-1, 3, -2, 0}}));
  auto am = units::parse_unit("kg m^2/s");
  EXPECT_EQ(am.dimension, units::angular_momentum);
  auto p = units::parse_unit("kg/(m s^2)");
  EXPECT_EQ(p.dimension, units::pressure);
  EXPECT_EQ(units::parse_unit("1").dimension, units::dimensionless);
  EXPECT_EQ(units::velocity.si_unit(), "m/s");
  EXPECT_EQ(units::density.si_unit(), "kg/m^3");
  EXPECT_EQ(units::pressure.describe(), "pressure");
}

TEST(Units, CgsConversionFactors) {
  // 1 kg/m^3 = 1e-3 g/cm^3; 1 Pa = 10 dyn/cm^2; 1 J = 1e7 erg; 1 m/s = 100 cm/s.
  EXPECT_DOUBLE_EQ(units::cgs_factor(units::density), 1e-3);
  EXPECT_DOUBLE_EQ(units::cgs_factor(units::pressure), 10.0);
  EXPECT_DOUBLE_EQ(units::cgs_factor(units::energy), 1e7);
  EXPECT_DOUBLE_EQ(units::cgs_factor(units::velocity), 100.0);
}

TEST(Units, ErrorsSayWhatIsWrong) {
  try {
    units::parse_quantity_as("6 furlongs", units::length);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown unit symbol 'furlongs'"), std::string::npos) << e.what();
  }
  try {
    units::parse_quantity_as("6 km", units::velocity);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "'6 km' is a length, expected a velocity (SI unit m/s)");
  }
  EXPECT_THROW(units::parse_quantity("fast"), std::invalid_argument);
  EXPECT_THROW(units::parse_unit("m/s/s"), std::invalid_argument);
  EXPECT_THROW(units::parse_unit("m^x"), std::invalid_argument);
}
