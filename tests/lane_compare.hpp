// Bit-for-bit comparison of runs, shared by the lane tests (test_lanes.cpp, test_lanes_record.cpp).
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/core/lanes.hpp"

namespace sasmc::test {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline lanes::Job job_of(const RunSetup& s, const RunCase& c) { return {&s.plant, &c.controller, s.q0, s.q0_dot}; }

// Status, end time, reason, integrator steps and every index of two runs: the same bits.
inline void expect_same_bits(const ScaraRun& a, const ScaraRun& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_TRUE(same_bits(a.t_end, b.t_end)) << what;
  EXPECT_EQ(a.reason, b.reason) << what;
  EXPECT_EQ(a.integrator_steps, b.integrator_steps) << what;
  const auto fa = flatten(a.indices), fb = flatten(b.indices);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i)
    EXPECT_TRUE(same_bits(fa[i].second, fb[i].second)) << what << ": " << fa[i].first << " " << fa[i].second << " vs " << fb[i].second;
}

}  // namespace sasmc::test
