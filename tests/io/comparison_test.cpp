// Comparison studies: loading (with every combination checked up front), running, tables.
#include "cdcr/io/comparison.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace cdcr {
namespace comparison_test {

std::string writeStudy(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << body;
  return path;
}

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

TEST(Comparison, RunsEveryControllerOnEveryScenario) {
  const std::string f = writeStudy("cmp_ok.yaml", "name: small\nscenarios: [" + kPaper + "fig15a_module1.yaml, " + kPaper +
                                                      "fig15b_module2.yaml]\ncontrollers:\n"
                                                      "  - {label: P, set: [\"controller.gains={ki: 0}\", duration=0.2]}\n"
                                                      "  - {label: PIDff, set: [controller.feedforward=true, duration=0.2]}\n");
  const ComparisonStudy study = io::loadComparisonFile(f);
  const auto rows = runComparison(study);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].controller, "P");
  EXPECT_EQ(rows[1].scenario, "fig15b_module2");
  EXPECT_EQ(rows[3].controller, "PIDff");
  for (const auto& r : rows) EXPECT_EQ(r.status, RunStatus::Ok);
  // Feedforward beats pure feedback by far on this stiff robot.
  EXPECT_LT(rows[2].metrics.itae, 0.1 * rows[0].metrics.itae);
  const std::string csv = io::comparisonCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "controller,scenario,status,IAE,ISE,ITAE,overshoot,rise_time,settling_time,steady_state_error,peak_tension,"
            "control_effort,wall_time");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_NE(io::comparisonMarkdown(study, rows).find("| PIDff | fig15a_module1 | ok |"), std::string::npos);
}

TEST(Comparison, BadStudiesFailBeforeRunning) {
  auto err = [](const std::string& path) {
    try {
      io::loadComparisonFile(path);
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string base = "scenarios: [" + kPaper + "fig15a_module1.yaml]\n";
  EXPECT_NE(err(writeStudy("c1.yaml", base + "controllers:\n  - {label: X, set: [controller.preset=LQR]}\n")).find("controller 'X': "),
            std::string::npos);
  EXPECT_NE(err(writeStudy("c2.yaml", base + "controllers:\n  - {label: X}\n  - {label: X}\n")).find("'X' is used twice"),
            std::string::npos);
  EXPECT_NE(err(writeStudy("c3.yaml", "scenarios: [" + kPaper + "fig7a_step_cable11.yaml]\ncontrollers:\n  - {label: X}\n"))
                .find("not a closed-loop scenario"),
            std::string::npos);
  EXPECT_NE(err(writeStudy("c4.yaml", base + "controllers: []\n")).find("controllers: expected a non-empty list"), std::string::npos);
}

}  // namespace comparison_test
}  // namespace cdcr
