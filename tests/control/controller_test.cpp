// Controller descriptions (control/controller.hpp): the paper's Table 2 presets and the
// validation of every field, each error naming its key.
#include "cdcr/control/controller.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace cdcr {
namespace {

TEST(Controller, PaperPresetsAreTable2OnEveryModule) {
  struct Row {
    const char* name;
    PidGains g;
  };
  for (const Row& r : {Row{"PID", {6.186, 3.725, 1.175, 1.0, 1.0}}, Row{"OPID", {1.0964, 0.7885, 5.7056, 1.0, 1.0}},
                       Row{"FOPID", {2.1635, 11.2252, 5.2320, 0.778, 0.712}}}) {
    const ControllerSpec c = paperController(r.name, 3);
    EXPECT_EQ(c.name, r.name);
    ASSERT_EQ(c.modules.size(), 3u);
    for (const PidGains& g : c.modules) {
      EXPECT_EQ(g.kp, r.g.kp) << r.name;
      EXPECT_EQ(g.ki, r.g.ki) << r.name;
      EXPECT_EQ(g.kd, r.g.kd) << r.name;
      EXPECT_EQ(g.lambda, r.g.lambda) << r.name;
      EXPECT_EQ(g.mu, r.g.mu) << r.name;
    }
    EXPECT_NO_THROW(c.validate(3));
  }
  EXPECT_THROW(paperController("LQR"), InvalidParameter);
}

// The key and the message of the error validate() throws for `c` (empty if it accepts).
std::pair<std::string, std::string> rejection(const ControllerSpec& c, int nq = 2) {
  try {
    c.validate(nq);
  } catch (const InvalidParameter& e) {
    return {e.key(), e.what()};
  }
  return {};
}

TEST(Controller, ValidationNamesTheKeyAndTheValue) {
  const ControllerSpec ok = paperController("FOPID");
  EXPECT_EQ(rejection(ok).first, "");
  EXPECT_EQ(rejection(ok, 3).first, "controller.gains");
  ControllerSpec c = ok;
  c.modules[1].kd = -1.0;
  EXPECT_EQ(rejection(c), std::make_pair(std::string("controller.gains[1].kd"),
                                         std::string("controller.gains[1].kd: must be a finite number >= 0, got -1")));
  c = ok;
  c.modules[0].ki = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejection(c).first, "controller.gains[0].ki");
  for (double order : {0.0, 2.0, -0.5}) {
    c = ok;
    c.modules[0].lambda = order;
    EXPECT_EQ(rejection(c).first, "controller.gains[0].lambda") << order;
    c = ok;
    c.modules[1].mu = order;
    EXPECT_EQ(rejection(c).first, "controller.gains[1].mu") << order;
  }
  c = ok;
  c.u_min = 1.0;
  c.u_max = 1.0;
  EXPECT_EQ(rejection(c).first, "controller.u_max");
  c = ok;
  c.derivative_filter = -1e-3;
  EXPECT_EQ(rejection(c).first, "controller.derivative_filter");
  c = ok;
  c.sample_time = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rejection(c).first, "controller.sample_time");
  c = ok;
  c.gl_memory = -1;
  EXPECT_EQ(rejection(c).first, "controller.gl_memory");
  c.gl_memory = GrunwaldLetnikov::kMaxMemory + 1;
  EXPECT_EQ(rejection(c).first, "controller.gl_memory");
  c.gl_memory = 0;  // the whole run
  EXPECT_EQ(rejection(c).first, "");
  c.gl_memory = GrunwaldLetnikov::kMaxMemory;
  EXPECT_EQ(rejection(c).first, "");
}

}  // namespace
}  // namespace cdcr
