// SPDX-License-Identifier: GPL-3.0-or-later
// Physical and astronomical constants in SI units, with their sources.
#pragma once

namespace rubble::constants {

/// Newtonian constant of gravitation [m^3 kg^-1 s^-2]; CODATA 2018.
inline constexpr double G = 6.67430e-11;
/// Astronomical unit [m]; exact by IAU 2012 Resolution B2.
inline constexpr double au = 149597870700.0;
/// Heliocentric gravitational constant GM_sun [m^3 s^-2]; IAU 2015 Resolution B3
/// nominal value (TDB-compatible).
inline constexpr double GM_sun = 1.3271244e20;
/// Geocentric gravitational constant GM_earth [m^3 s^-2]; IAU 2015 Resolution B3
/// nominal value (TCB-compatible; same to the digits given as IERS 2010 TT value).
inline constexpr double GM_earth = 3.986004e14;
/// Nominal equatorial Earth radius [m]; IAU 2015 Resolution B3.
inline constexpr double R_earth = 6.3781e6;
/// Mean Earth radius [m]; IUGG (Moritz 2000, R1).
inline constexpr double R_earth_mean = 6.3710088e6;
/// Day [s]; SI (86400 s).
inline constexpr double day = 86400.0;
/// Julian year [s]; IAU (365.25 d).
inline constexpr double julian_year = 365.25 * day;
/// Julian date of the J2000.0 epoch (2000-01-01 12:00 TT).
inline constexpr double jd_j2000 = 2451545.0;
/// Energy of one kiloton of TNT [J]; conventional definition (1 kt = 10^12 cal_th).
inline constexpr double kiloton_tnt = 4.184e12;
/// Standard acceleration of gravity [m s^-2]; CGPM 1901 (exact).
inline constexpr double g0 = 9.80665;
/// Boltzmann constant [J K^-1]; exact by the 2019 SI redefinition.
inline constexpr double k_B = 1.380649e-23;
/// pi, to double precision.
inline constexpr double pi = 3.14159265358979323846;

}  // namespace rubble::constants
