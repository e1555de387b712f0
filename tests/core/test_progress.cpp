// SPDX-License-Identifier: GPL-3.0-or-later
// Progress reporting: the status text (simulated time, step, dt, rate, ETA)
// computed from known inputs, and duration formatting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rubble/core/progress.hpp"

using namespace rubble;

TEST(Progress, StatusHasTimeStepDtRateAndEta) {
  Progress p("hydro", 0.0, 10.0, ProgressOptions{0.25, 10.0, 0, stderr});
  // Half-way after 10 s of wall time: rate 0.5 sim-s per s, 10 s to go.
  EXPECT_EQ(p.status(5.0, 100, 0.01, 10.0),
            "hydro: t = 5.000e+00 s of 1.000e+01 s (50.0 %), step 100, dt = 1.000e-02 s, 0.5 sim-s/s, "
            "elapsed 10.0 s, ETA 10.0 s");
}

TEST(Progress, DurationsAndSimulatedTimes) {
  EXPECT_EQ(format_duration(0.25), "250 ms");
  EXPECT_EQ(format_duration(12.34), "12.3 s");
  EXPECT_EQ(format_duration(245), "4m05s");
  EXPECT_EQ(format_duration(7380), "2h03m");
  EXPECT_EQ(format_duration(3 * 86400 + 4 * 3600), "3d04h");
  EXPECT_EQ(format_duration(NAN), "?");
  EXPECT_EQ(format_sim_time(2.5e-4), "2.500e-04 s");
  EXPECT_EQ(format_sim_time(7200), "2.000 h");
  EXPECT_EQ(format_sim_time(3 * 86400), "3.000 d");
}

TEST(Progress, TerminalModeDrawsABar) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  Progress p("nbody", 0.0, 1.0, ProgressOptions{0.0, 10.0, 1, f});
  p.update(0.5, 10, 0.1);
  std::fflush(f);
  std::rewind(f);
  char buf[512] = {};
  size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  std::string s(buf, n);
  EXPECT_NE(s.find("[##########----------] nbody: t = "), std::string::npos) << s;
}
