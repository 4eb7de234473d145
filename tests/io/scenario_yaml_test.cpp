// Scenario files: the paper's scenarios load, overrides apply, and every bad file gets a
// message naming the key path and value.
#include "cdcr/io/scenario_yaml.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

namespace cdcr {
namespace scenario_yaml_test {

const std::string kDir = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    io::parseScenarioYaml(yaml, "s.yaml", ::testing::TempDir(), overrides);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "(accepted)";
}

const char* kBase = "robot: dcm-cdcr\nduration: 0.1\ninputs:\n  - {cable: 1_1, type: step, value: 2}\n";

TEST(ScenarioYaml, PaperScenariosLoad) {
  for (const char* f : {"fig5_free_theta1", "fig6_free_theta2", "fig7a_step_cable11", "fig7b_step_cable21", "fig7c_step_both"}) {
    const Scenario sc = io::loadScenarioFile(kDir + f + ".yaml");
    EXPECT_EQ(sc.name, f);
    EXPECT_EQ(sc.robot.nq(), 2);
  }
  const Scenario c = io::loadScenarioFile(kDir + "fig7c_step_both.yaml");
  ASSERT_EQ(c.inputs.profiles.size(), 2u);
  EXPECT_EQ(c.inputs.profiles[1].cable, 2);
  Eigen::VectorXd F(4);
  c.inputs.tensions(0.1, F);
  EXPECT_EQ(F, Eigen::Vector4d(2, 0, 2, 0));
}

TEST(ScenarioYaml, OverridesChangeAnyKey) {
  const Scenario sc = io::parseScenarioYaml(
      kBase, "s.yaml", "",
      {"integrator.rtol=1e-7", "inputs[0].value=3.5", "initial.q=[0.1, -0.2]", "output.dt=0.002", "integrator.method=rk4"});
  EXPECT_EQ(sc.integrator.rtol, 1e-7);
  EXPECT_EQ(sc.inputs.profiles[0].value, 3.5);
  EXPECT_EQ(sc.q0, Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(sc.dt_out, 0.002);
  EXPECT_EQ(sc.integrator.method, IntegrationMethod::Rk4);
  EXPECT_EQ(errorOf(kBase, {"inputs[3].value=1"}), "--set inputs[3].value: inputs has no element [3]");
  // Errors in values given by --set say so (their nodes have no line in the file).
  EXPECT_EQ(errorOf(kBase, {"integrator.rtl=1"}).substr(0, 32), "--set integrator.rtl: unknown ke");
  EXPECT_EQ(errorOf(kBase, {"integrator.method=euler"}).substr(0, 52), "--set integrator.method: unknown integration method ");
  EXPECT_EQ(errorOf(kBase, {"novalue"}), "--set 'novalue': expected key.path=value");
  EXPECT_EQ(errorOf(kBase, {"robot.modules[0].length=1"}), "--set robot.modules[0].length: robot is not a mapping");
  EXPECT_EQ(errorOf(kBase, {"inputs[-1].value=1"}), "--set inputs[-1].value: '[-1]' is not a valid [index]");
  EXPECT_EQ(errorOf(kBase, {"inputs[0]x.value=1"}), "--set inputs[0]x.value: '[0]x' is not a valid [index]");
}

TEST(ScenarioYaml, BadFilesNameTheKey) {
  const std::string base = kBase;
  EXPECT_EQ(errorOf("robot: dcm-cdcr\n"), "s.yaml:1: duration: missing (a number of seconds > 0)");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: -1\n"), "s.yaml:2: duration: must be > 0 [s], got -1");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: .nan\n"), "s.yaml:2: duration: expected a finite number, got .nan");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: soon\n"), "s.yaml:2: duration: expected a number, got 'soon'");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: \"0.3\"\n"), "s.yaml:2: duration: expected a number, got '0.3'");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\nduration: 2\n"), "s.yaml:3: duration: given twice");
  EXPECT_EQ(errorOf("robot: robby\nduration: 1\n"), "s.yaml:1: robot: robot preset: unknown name 'robby' (known: dcm-cdcr)");
  EXPECT_EQ(errorOf(base + "colour: red\n").substr(0, 32), "s.yaml:5: colour: unknown key (e");
  EXPECT_EQ(errorOf(base + "initial: {q: [0.1]}\n"), "s.yaml:5: initial.q: expected 2 values (one per module), got 1");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {cable: 3_1, type: step, value: 2}\n"),
            "s.yaml:4: inputs[0].cable: expected a cable name <module>_<1|2> between 1_1 and 2_2, got '3_1'");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {cable: 1_1, type: step, value: -2}\n"),
            "s.yaml:4: inputs[0].value: must be a finite tension >= 0 [N] (cables can only pull), got -2");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {cable: 1_1, type: sine, offset: 1, amplitude: 2, frequency: 1}\n"),
            "s.yaml:4: inputs[0].amplitude: must not exceed offset = 1 (the tension would go negative), got 2");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {cable: 1_1, type: pulse}\n"),
            "s.yaml:4: inputs[0].type: unknown input type 'pulse' (expected constant, step, ramp, sine or csv)");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: missing.csv}\n"),
            "s.yaml:4: inputs[0].file: " + ::testing::TempDir() + "missing.csv: cannot open CSV file");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\nintegrator: {method: euler}\n"),
            "s.yaml:3: integrator.method: unknown integration method 'euler' (expected dopri5, rk4, bulirsch_stoer, rosenbrock4 or "
            "generalized_alpha)");
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\nintegrator: {rtol: 0}\n"),
            "s.yaml: integrator.rtol: must be a finite number > 0, got 0");
}

TEST(ScenarioYaml, CsvInputsInterpolateLinearly) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "tensions.csv") << "t,F1_1,F2_2\n0,0,1\n1,2,1\n2,2,0\n";
  const Scenario sc = io::parseScenarioYaml("robot: dcm-cdcr\nduration: 2\ninputs:\n  - {type: csv, file: tensions.csv}\n", "s.yaml", dir);
  Eigen::VectorXd F(4);
  sc.inputs.tensions(0.25, F);
  EXPECT_EQ(F, Eigen::Vector4d(0.5, 0, 0, 1));
  sc.inputs.tensions(5.0, F);  // held after the last row
  EXPECT_EQ(F, Eigen::Vector4d(2, 0, 0, 0));
  std::ofstream(dir + "bad.csv") << "t,F1_1\n0,1\n1,oops\n";
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: bad.csv}\n"),
            "s.yaml:4: inputs[0].file: " + dir + "bad.csv:3: column F1_1: 'oops' is not a finite number");
  std::ofstream(dir + "dup.csv") << "t,F1_1,F1_1\n0,1,1\n";
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: dup.csv}\n"),
            "s.yaml:4: inputs[0].file: " + dir + "dup.csv: column 'F1_1' appears twice");
  std::ofstream(dir + "tonly.csv") << "t\n0\n1\n";
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: tonly.csv}\n"),
            "s.yaml:4: inputs[0].file: " + dir + "tonly.csv: no tension column (F1_1 .. F2_2)");
  std::ofstream(dir + "neg.csv") << "t,F1_2\n0,1\n1,-1\n";
  EXPECT_EQ(errorOf("robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: neg.csv}\n"),
            "s.yaml:4: inputs[0].F1_2[1]: must be a finite tension >= 0 [N] (cables can only pull), got -1");
}

TEST(ScenarioYaml, RobotFromFileOrInline) {
  const std::string robots = std::string(CDCR_SOURCE_DIR) + "/examples/robots";
  const Scenario a = io::parseScenarioYaml("robot: {file: dcm_cdcr.yaml}\nduration: 1\n", "s.yaml", robots);
  EXPECT_EQ(a.robot.name, "dcm-cdcr");
  const Scenario b = io::parseScenarioYaml(
      "robot:\n  modules:\n    - {length: 0.1, plane_angle: 0, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7, "
      "bending_stiffness: 0.2, cable_distance: 0.04}\nduration: 1\n",
      "s.yaml", "");
  EXPECT_EQ(b.robot.nq(), 1);
  EXPECT_EQ(b.q0.size(), 1);
}

}  // namespace scenario_yaml_test
}  // namespace cdcr

namespace cdcr {
namespace scenario_yaml_test {

TEST(ScenarioYaml, ClosedLoopScenarioWithPresetAndEquilibriumSetpoint) {
  const io::ScenarioFile f = io::loadScenario(kDir + "fig15a_module1.yaml");
  ASSERT_TRUE(f.closed_loop.has_value());
  EXPECT_EQ(f.closed_loop->controller.name, "PID");
  EXPECT_EQ(f.closed_loop->controller.modules[1].kd, 1.175);
  EXPECT_NEAR(f.closed_loop->setpoint[0], 0.0256, 1e-4);  // the 2 N equilibrium
  EXPECT_EQ(f.closed_loop->setpoint[1], 0.0);
  EXPECT_THROW(io::loadScenarioFile(kDir + "fig15a_module1.yaml"), InvalidParameter);  // open-loop loader refuses
  const io::ScenarioFile g = io::loadScenario(kDir + "fig15a_module1.yaml",
                                              {"controller.gains={ki: 0}", "controller.feedforward=true", "reference={theta: [0.1, 0.2]}"});
  EXPECT_EQ(g.closed_loop->controller.modules[0].ki, 0.0);
  EXPECT_EQ(g.closed_loop->controller.modules[0].kp, 6.186);  // the rest from the preset
  EXPECT_TRUE(g.closed_loop->controller.feedforward);
  EXPECT_EQ(g.closed_loop->setpoint, Eigen::Vector2d(0.1, 0.2));
}

TEST(ScenarioYaml, BadControllerBlocksNameTheKey) {
  const std::string base = "robot: dcm-cdcr\nduration: 1\n";
  EXPECT_EQ(errorOf(base + "controller: {preset: LQR}\nreference: {theta: [0, 0]}\n"),
            "s.yaml:3: controller.preset: controller: unknown paper controller 'LQR' (PID, OPID or FOPID)");
  EXPECT_EQ(errorOf(base + "controller: {gains: {kp: -1}}\nreference: {theta: [0, 0]}\n"),
            "s.yaml:3: controller.gains[0].kp: must be a finite number >= 0, got -1");
  EXPECT_EQ(errorOf(base + "controller: {preset: PID}\n"), "s.yaml:1: reference: missing (theta: [...] or equilibrium_of: {1_1: 2.0})");
  EXPECT_EQ(errorOf(base + "controller: {preset: PID, feedforward: maybe}\nreference: {theta: [0, 0]}\n"),
            "s.yaml:3: controller.feedforward: expected true or false, got 'maybe'");
  EXPECT_EQ(errorOf(base + "controller: {preset: PID}\nreference: {equilibrium_of: {3_1: 2}}\n").substr(0, 47),
            "s.yaml:4: reference.equilibrium_of.3_1: unknown");
  EXPECT_EQ(errorOf(base + "reference: {theta: [0, 0]}\n"), "s.yaml:3: reference: needs a controller block");
  EXPECT_EQ(errorOf(base + "controller: {preset: FOPID, gains: {mu: 2}}\nreference: {theta: [0, 0]}\n"),
            "s.yaml:3: controller.gains[0].mu: must be in (0, 2), got 2");
}

}  // namespace scenario_yaml_test
}  // namespace cdcr
