// Tension inputs (simulation/inputs.hpp): every profile's value and breakpoints, the
// schedule's per-cable sums, and validation naming the field.
#include "cdcr/simulation/inputs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "cdcr/errors.hpp"

namespace cdcr {
namespace {

TensionProfile make(TensionProfile::Kind kind, int cable = 0) {
  TensionProfile p;
  p.kind = kind;
  p.cable = cable;
  return p;
}

TEST(Inputs, ProfilesHaveTheirValuesAndBreakpoints) {
  TensionProfile c = make(TensionProfile::Kind::Constant);
  c.value = 2.0;
  EXPECT_EQ(c(-1.0), 2.0);
  EXPECT_EQ(c(5.0), 2.0);
  EXPECT_TRUE(c.breakpoints().empty());

  TensionProfile s = make(TensionProfile::Kind::Step);
  s.before = 0.5, s.value = 2.0, s.t0 = 0.1;
  EXPECT_EQ(s(0.0999), 0.5);
  EXPECT_EQ(s(0.1), 2.0);  // the new value from t0 on
  EXPECT_EQ(s.breakpoints(), std::vector<double>{0.1});

  TensionProfile r = make(TensionProfile::Kind::Ramp);
  r.from = 1.0, r.to = 3.0, r.t0 = 1.0, r.t1 = 2.0;
  EXPECT_EQ(r(0.5), 1.0);
  EXPECT_DOUBLE_EQ(r(1.25), 1.5);
  EXPECT_EQ(r(2.5), 3.0);
  EXPECT_EQ(r.breakpoints(), (std::vector<double>{1.0, 2.0}));

  TensionProfile w = make(TensionProfile::Kind::Sine);
  w.offset = 2.0, w.amplitude = 1.5, w.frequency = 4.0, w.phase = 0.3;
  for (double t : {0.0, 0.01, 0.37}) EXPECT_DOUBLE_EQ(w(t), 2.0 + 1.5 * std::sin(2 * std::numbers::pi * 4.0 * t + 0.3));
  EXPECT_TRUE(w.breakpoints().empty());  // smooth

  TensionProfile tab = make(TensionProfile::Kind::Table);
  tab.times = {0.0, 1.0, 3.0};
  tab.values = {0.0, 2.0, 1.0};
  EXPECT_EQ(tab(-1.0), 0.0);  // held before the first knot
  EXPECT_DOUBLE_EQ(tab(0.5), 1.0);
  EXPECT_DOUBLE_EQ(tab(2.0), 1.5);
  EXPECT_EQ(tab(9.0), 1.0);                // and after the last
  EXPECT_TRUE(tab.breakpoints().empty());  // kinks only, no restart
}

TEST(Inputs, ScheduleSumsProfilesPerCableAndMergesBreakpoints) {
  InputSchedule sch;
  sch.ncables = 4;
  TensionProfile a = make(TensionProfile::Kind::Step, 2), b = make(TensionProfile::Kind::Constant, 2),
                 c = make(TensionProfile::Kind::Ramp, 0);
  a.value = 2.0, a.t0 = 0.2;
  b.value = 0.5;
  c.from = 0.0, c.to = 1.0, c.t0 = 0.2, c.t1 = 0.4;
  sch.profiles = {a, b, c};
  Eigen::VectorXd F(4);
  sch.tensions(0.3, F);
  EXPECT_DOUBLE_EQ(F[0], 0.5);
  EXPECT_EQ(F[1], 0.0);
  EXPECT_EQ(F[2], 2.5);
  EXPECT_EQ(F[3], 0.0);
  EXPECT_EQ(sch.breakpoints(), (std::vector<double>{0.2, 0.4}));  // sorted, each once
}

// The key of the error validate() throws (empty if accepted).
std::string rejected(const TensionProfile& p, int ncables = 4) {
  try {
    p.validate("inputs[1]", ncables);
  } catch (const InvalidParameter& e) {
    return e.key();
  }
  return "";
}

TEST(Inputs, ValidationNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TensionProfile c = make(TensionProfile::Kind::Constant);
  c.value = 1.0;
  EXPECT_EQ(rejected(c), "");
  c.cable = 4;
  EXPECT_EQ(rejected(c), "inputs[1].cable");
  c.cable = 0;
  c.value = -0.1;  // cables only pull
  EXPECT_EQ(rejected(c), "inputs[1].value");
  TensionProfile s = make(TensionProfile::Kind::Step);
  s.t0 = nan;
  EXPECT_EQ(rejected(s), "inputs[1].t0");
  TensionProfile r = make(TensionProfile::Kind::Ramp);
  r.t0 = 1.0, r.t1 = 1.0;
  EXPECT_EQ(rejected(r), "inputs[1].t1");
  TensionProfile w = make(TensionProfile::Kind::Sine);
  w.offset = 1.0, w.amplitude = -1.5;  // would go negative
  EXPECT_EQ(rejected(w), "inputs[1].amplitude");
  TensionProfile t = make(TensionProfile::Kind::Table, 1);
  EXPECT_EQ(rejected(t), "inputs[1]");  // no rows
  t.times = {0.0, 0.0};
  t.values = {1.0, 2.0};
  EXPECT_EQ(rejected(t), "inputs[1].t[1]");
  t.times = {0.0, 1.0};
  t.values = {1.0, -2.0};
  EXPECT_EQ(rejected(t), "inputs[1].F1_2[1]");
}

}  // namespace
}  // namespace cdcr
