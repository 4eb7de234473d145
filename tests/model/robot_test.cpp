// Robot::validate: every non-physical value is rejected with its field and value named.
#include "cdcr/model/robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "cdcr/model/presets.hpp"

namespace cdcr {
namespace {

TEST(Robot, PresetIsValidAndMatchesTable1) {
  const Robot r = presets::dcmCdcr();
  EXPECT_NO_THROW(r.validate());
  ASSERT_EQ(r.nq(), 2);
  EXPECT_EQ(r.ncables(), 4);
  EXPECT_DOUBLE_EQ(r.modules[0].bending_stiffness / r.modules[0].length, 1.8177111111111111);  // docs/conventions.md: ~1.818
  EXPECT_DOUBLE_EQ(r.modules[1].plane_angle, M_PI / 2);
  EXPECT_DOUBLE_EQ(r.modules[0].inertia.z(), r.modules[0].inertia.x() + r.modules[0].inertia.y());
}

struct BadCase {
  const char* name;
  std::function<void(Robot&)> mutate;
  const char* expected;  // exact message
};

TEST(Robot, ValidateNamesTheFieldAndTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const BadCase cases[] = {
      {"no modules", [](Robot& r) { r.modules.clear(); }, "modules: a robot needs at least one module, got 0"},
      {"length", [](Robot& r) { r.modules[1].length = -0.09; }, "modules[1].length: must be a finite number > 0 [m], got -0.09"},
      {"zero length", [](Robot& r) { r.modules[0].length = 0; }, "modules[0].length: must be a finite number > 0 [m], got 0"},
      {"nan length", [nan](Robot& r) { r.modules[0].length = nan; }, "modules[0].length: must be a finite number > 0 [m], got nan"},
      {"plane", [](Robot& r) { r.modules[0].plane_angle = INFINITY; }, "modules[0].plane_angle: must be finite [rad], got inf"},
      {"mass", [](Robot& r) { r.modules[1].mass = 0; }, "modules[1].mass: must be a finite number > 0 [kg], got 0"},
      {"inertia", [](Robot& r) { r.modules[0].inertia.y() = -1e-7; },
       "modules[0].inertia_y: must be a finite number >= 0 [kg m^2], got -1e-07"},
      {"triangle", [](Robot& r) { r.modules[0].inertia.z() = 1e-6; },
       "modules[0].inertia_z: principal moments must satisfy the triangle inequality (inertia_z <= inertia_x + inertia_y), got 1e-06 > "
       "3.4883e-07"},
      {"stiffness", [](Robot& r) { r.modules[1].bending_stiffness = 0; },
       "modules[1].bending_stiffness: must be a finite number > 0 [N m^2], got 0"},
      {"damping", [](Robot& r) { r.modules[0].damping = -0.1; }, "modules[0].damping: must be a finite number >= 0 [N m s/rad], got -0.1"},
      {"cable", [](Robot& r) { r.modules[1].cable_distance = 0; }, "modules[1].cable_distance: must be a finite number > 0 [m], got 0"},
      {"gravity", [nan](Robot& r) { r.gravity.z() = nan; }, "gravity[2]: must be finite [m/s^2], got nan"},
  };
  for (const BadCase& c : cases) {
    Robot r = presets::dcmCdcr();
    c.mutate(r);
    try {
      r.validate();
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(std::string(e.what()), c.expected) << c.name;
    }
  }
}

TEST(Robot, ZeroInertiaAndDampingAreAllowed) {
  Robot r = presets::dcmCdcr();
  r.modules[0].inertia.setZero();  // a point mass is physical
  r.modules[1].damping = 0.5;
  EXPECT_NO_THROW(r.validate());
}

TEST(Robot, CableNames) {
  EXPECT_EQ(cableName(0), "1_1");
  EXPECT_EQ(cableName(1), "1_2");
  EXPECT_EQ(cableName(5), "3_2");
}

TEST(Presets, UnknownNameListsTheKnownOnes) {
  EXPECT_THROW(presets::byName("nope"), InvalidParameter);
  try {
    presets::byName("nope");
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(std::string(e.what()), "robot preset: unknown name 'nope' (known: dcm-cdcr)");
  }
}

}  // namespace
}  // namespace cdcr
