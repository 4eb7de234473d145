// Robot files: the shipped example is the preset, errors name file, line, key path and value.
#include "cdcr/io/robot_yaml.hpp"

#include <gtest/gtest.h>

#include "cdcr/model/presets.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

void expectSameRobot(const Robot& a, const Robot& b) {
  ASSERT_EQ(a.nq(), b.nq());
  EXPECT_EQ(a.gravity, b.gravity);
  for (int k = 0; k < a.nq(); ++k) {
    const Module &x = a.modules[k], &y = b.modules[k];
    EXPECT_EQ(x.length, y.length);
    EXPECT_EQ(x.plane_angle, y.plane_angle);
    EXPECT_EQ(x.mass, y.mass);
    EXPECT_EQ(x.inertia, y.inertia);
    EXPECT_EQ(x.bending_stiffness, y.bending_stiffness);
    EXPECT_EQ(x.damping, y.damping);
    EXPECT_EQ(x.cable_distance, y.cable_distance);
    EXPECT_EQ(x.sheets.count, y.sheets.count);
    EXPECT_EQ(x.sheets.mass, y.sheets.mass);
    EXPECT_EQ(x.sheets.inertia, y.sheets.inertia);
    EXPECT_EQ(x.sheets.positions, y.sheets.positions);
    EXPECT_EQ(x.bending_stiffness_out, y.bending_stiffness_out);
    EXPECT_EQ(x.torsional_stiffness, y.torsional_stiffness);
    EXPECT_EQ(x.friction_coefficient, y.friction_coefficient);
    ASSERT_EQ(x.routes.size(), y.routes.size());
    for (std::size_t i = 0; i < x.routes.size(); ++i) {
      EXPECT_EQ(x.routes[i].cable, y.routes[i].cable);
      EXPECT_EQ(x.routes[i].holes, y.routes[i].holes);
    }
  }
  EXPECT_EQ(a.model.type, b.model.type);
  EXPECT_EQ(a.model.segments, b.model.segments);
  EXPECT_EQ(a.model.mass_distribution, b.model.mass_distribution);
}

std::string errorOf(const std::string& yaml) {
  try {
    io::parseRobotYaml(yaml, "robot.yaml");
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "(accepted)";
}

const char* kMinimal = R"(
modules:
  - length: 0.09
    plane_angle: 0
    mass: 0.02
    inertia_x: 1e-7
    inertia_y: 1e-7
    bending_stiffness: 0.16
    cable_distance: 0.04
)";

// A robot written out (info --yaml, inputs/) leaves I_z implicit where it is the thin-plate
// rule's I_x + I_y, so that a later change of I_x or I_y keeps the rule; any other I_z is
// written; both read back to the same robot exactly.
TEST(RobotYaml, InertiaZIsWrittenOnlyWhereItIsNotTheThinPlateRule) {
  Robot r = presets::dcmCdcr();
  r.modules[1].inertia.z() = 0.9 * (r.modules[1].inertia.x() + r.modules[1].inertia.y());
  r.modules[1].sheets.inertia.z() = 0.5 * (r.modules[1].sheets.inertia.x() + r.modules[1].sheets.inertia.y());
  const std::string text = io::robotToYaml(r);
  std::size_t count = 0;
  for (std::size_t at = text.find("inertia_z"); at != std::string::npos; at = text.find("inertia_z", at + 1)) ++count;
  EXPECT_EQ(count, 2u) << text;  // module 2 and its sheets only
  const Robot back = io::parseRobotYaml(text);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back.modules[k].inertia, r.modules[k].inertia) << k;
    EXPECT_EQ(back.modules[k].sheets.inertia, r.modules[k].sheets.inertia) << k;
  }
}

TEST(RobotYaml, ShippedExampleIsExactlyThePreset) {
  const Robot file = io::loadRobotFile(std::string(CDCR_SOURCE_DIR) + "/examples/robots/dcm_cdcr.yaml");
  expectSameRobot(file, presets::dcmCdcr());
  EXPECT_EQ(file.name, "dcm-cdcr");
}

TEST(RobotYaml, MinimalFileUsesDocumentedDefaults) {
  const Robot r = io::parseRobotYaml(kMinimal);
  ASSERT_EQ(r.nq(), 1);
  EXPECT_EQ(r.gravity, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ(r.modules[0].inertia.z(), 2e-7);
  EXPECT_EQ(r.modules[0].damping, 0.0);
}

TEST(RobotYaml, WrittenFileRoundTripsExactly) {
  const Robot r = test::irregularRobot(5, 42);
  expectSameRobot(io::parseRobotYaml(io::robotToYaml(r)), r);
  // With sheets (explicit positions on one module) and a pcc model.
  Robot s = presets::dcmCdcr();
  s.model = {ModelType::pcc, 7, MassDistribution::sheets};
  s.modules[1].sheets.count = 3;
  s.modules[1].sheets.positions = {0.01, 0.0333, 0.09};
  expectSameRobot(io::parseRobotYaml(io::robotToYaml(s)), s);
}

TEST(RobotYaml, ModelAndSheetsAreReadWithTheirKeys) {
  const std::string yaml = std::string("model: {type: pcc, segments: 12, mass_distribution: uniform}\n") + kMinimal +
                           "    sheets: {count: 4, mass: 0.001, inertia_x: 1e-8, inertia_y: 2e-8}\n";
  const Robot r = io::parseRobotYaml(yaml);
  EXPECT_EQ(r.model.type, ModelType::pcc);
  EXPECT_EQ(r.model.segments, 12);
  EXPECT_EQ(r.model.mass_distribution, MassDistribution::uniform);
  EXPECT_EQ(r.modules[0].sheets.count, 4);
  EXPECT_DOUBLE_EQ(r.modules[0].sheets.inertia.z(), 3e-8);
  auto err = [&](const std::string& text) { return errorOf(text); };
  EXPECT_NE(err(std::string("model: {type: pcc, segments: 0}\n") + kMinimal).find("model.segments"), std::string::npos);
  EXPECT_NE(err(std::string("model: {type: rod}\n") + kMinimal).find("model.type"), std::string::npos);
  EXPECT_NE(err(std::string("model: {mass_distribution: lumpy}\n") + kMinimal).find("model.mass_distribution"), std::string::npos);
  EXPECT_NE(err(std::string(kMinimal) + "    sheets: {count: 4, mass: 0.1, inertia_x: 0, inertia_y: 0}\n").find("sheets"),
            std::string::npos);  // 4 x 0.1 kg do not fit in 0.02 kg
  EXPECT_NE(err(std::string(kMinimal) + "    sheets: {count: 2, mass: 0.001, inertia_x: 0, inertia_y: 0, positions: [0.05, 0.2]}\n")
                .find("sheets.positions[1]"),
            std::string::npos);  // beyond the module's length
}

TEST(RobotYaml, ZeroSheetsAreNoSheetsWhateverTheirMass) {
  // A module's `sheets: {count: 0, mass: ...}` describes no sheets: read as the empty block, so
  // that the robot written out (which then has no sheets block) reads back the same.
  const Robot r = io::parseRobotYaml(std::string(kMinimal) + "    sheets: {count: 0, mass: 0.004, inertia_x: 1e-7, inertia_y: 0}\n");
  EXPECT_EQ(r.modules[0].sheets.count, 0);
  EXPECT_EQ(r.modules[0].sheets.mass, 0.0);
  EXPECT_EQ(r.modules[0].sheets.inertia, Eigen::Vector3d::Zero());
  expectSameRobot(io::parseRobotYaml(io::robotToYaml(r)), r);
  const Robot back = io::parseRobotYaml(io::robotToYaml(r));
  EXPECT_EQ(back.modules[0].sheets.mass, r.modules[0].sheets.mass);
}

TEST(RobotYaml, CableRoutesAreReadCheckedAndWrittenBack) {
  const std::string sheets = "    sheets: {count: 3, mass: 0.001, inertia_x: 1e-8, inertia_y: 2e-8}\n";
  const std::string head =
      std::string("model: {type: cosserat}\n") + kMinimal + "    bending_stiffness_out: 2.0\n    torsional_stiffness: 0.1\n" + sheets;
  const Robot r = io::parseRobotYaml(head + "    routes:\n      1_2: [[-0.02, 0], [-0.015, 0.001], [-0.01, 0.002]]\n");
  ASSERT_EQ(r.modules[0].routes.size(), 1u);
  EXPECT_EQ(r.modules[0].routes[0].cable, 1);
  EXPECT_EQ(r.modules[0].routes[0].holes[1], Eigen::Vector2d(-0.015, 0.001));
  expectSameRobot(io::parseRobotYaml(io::robotToYaml(r)), r);
  // A helix written out: shortest round-trip numbers, read back bit for bit.
  Robot h = r;
  for (int i = 0; i < 3; ++i)
    h.modules[0].routes[0].holes[static_cast<std::size_t>(i)] = 0.017 * Eigen::Vector2d(std::cos(0.3 * i), std::sin(0.3 * i));
  expectSameRobot(io::parseRobotYaml(io::robotToYaml(h)), h);
  const auto err = [&](const std::string& routes) { return errorOf(head + "    routes:" + routes); };
  EXPECT_NE(err(" [1, 2]\n").find("robot.yaml:14: modules[0].routes: expected a mapping of cable names"), std::string::npos)
      << err(" [1, 2]\n");
  EXPECT_NE(err("\n      cable1: [[0, 0]]\n").find("modules[0].routes: expected a cable name <module>_<1|2>, got cable1"),
            std::string::npos);
  EXPECT_NE(err("\n      1_3: [[0, 0]]\n").find("expected a cable name <module>_<1|2>, got 1_3"), std::string::npos);
  EXPECT_NE(err("\n      1_1: [[0, 0], [0], [0, 0]]\n").find("modules[0].routes.1_1[1]: expected [x, y] [m], got a list"),
            std::string::npos)
      << err("\n      1_1: [[0, 0], [0], [0, 0]]\n");
  EXPECT_NE(err("\n      1_1: [[0, 0], [0, x], [0, 0]]\n").find("modules[0].routes.1_1[1][1]"), std::string::npos);
  EXPECT_NE(err("\n      1_1: [[0, 0]]\n").find("modules[0].routes.1_1: expected 3 holes (one per sheet, sheets.count), got 1"),
            std::string::npos)
      << err("\n      1_1: [[0, 0]]\n");
  EXPECT_NE(err("\n      2_1: [[0, 0], [0, 0], [0, 0]]\n").find("cable 2_1 does not pass through module 1"), std::string::npos)
      << err("\n      2_1: [[0, 0], [0, 0], [0, 0]]\n");
  // Only the cosserat model follows routes; module_defaults cannot hold them.
  EXPECT_NE(errorOf(std::string(kMinimal) + sheets + "    routes: {1_1: [[0, 0], [0, 0], [0, 0]]}\n")
                .find("modules[0].routes: cable routes need model: {type: cosserat}"),
            std::string::npos);
  EXPECT_NE(errorOf("module_defaults: {routes: {1_1: [[0, 0]]}}\n" + head).find("module_defaults.routes: routes name the holes"),
            std::string::npos)
      << errorOf("module_defaults: {routes: {1_1: [[0, 0]]}}\n" + head);
}

TEST(RobotYaml, UnknownKeyIsAnErrorWithLineAndPath) {
  const std::string yaml = std::string(kMinimal) + "    lenght: 0.1\n";
  EXPECT_EQ(errorOf(yaml),
            "robot.yaml:10: modules[0].lenght: unknown key (expected one of: length, plane_angle, plane_angle_deg, mass, "
            "inertia_x, inertia_y, inertia_z, damping, bending_stiffness, youngs_modulus, area_moment, cable_distance, sheets, "
            "bending_stiffness_out, torsional_stiffness, backbone, friction_coefficient, routes)");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "colour: red\n"),
            "robot.yaml:10: colour: unknown key (expected one of: name, gravity, model, module_defaults, modules, uniform)");
}

TEST(RobotYaml, BadValuesNameTheKeyPath) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("0.02\n"), 4, "heavy");
  EXPECT_EQ(errorOf(yaml), "robot.yaml:5: modules[0].mass: expected a number, got 'heavy'");
  yaml = kMinimal;
  yaml.replace(yaml.find("0.02\n"), 4, "-0.02");
  EXPECT_EQ(errorOf(yaml), "robot.yaml: modules[0].mass: must be a finite number > 0 [kg], got -0.02");
  yaml = kMinimal;
  yaml.replace(yaml.find("    mass: 0.02\n"), 15, "");
  EXPECT_EQ(errorOf(yaml), "robot.yaml:3: modules[0].mass: missing (a number in kg)");
  EXPECT_EQ(errorOf("gravity: [0, 0]\nmodules: []\n"), "robot.yaml:1: gravity: expected a list of 3 numbers [m/s^2], got a list");
  EXPECT_EQ(errorOf("modules: []\n"), "robot.yaml:1: modules: expected a non-empty list of modules, got a list");
  EXPECT_EQ(errorOf("modules: [\n"), errorOf("modules: [\n"));  // syntax errors are InvalidParameter too
  EXPECT_NE(errorOf("modules: [\n").find("YAML syntax error"), std::string::npos);
}

TEST(RobotYaml, AlternativeFormsAreExclusive) {
  std::string yaml = std::string(kMinimal) + "    plane_angle_deg: 90\n";
  EXPECT_EQ(errorOf(yaml), "robot.yaml:3: modules[0]: give plane_angle [rad] or plane_angle_deg [deg], not both");
  yaml = std::string(kMinimal) + "    youngs_modulus: 2e11\n";
  EXPECT_NE(errorOf(yaml).find("give bending_stiffness [N m^2] or youngs_modulus"), std::string::npos);
}

TEST(RobotYaml, ModuleKeysOverrideModuleDefaults) {
  const Robot r = io::parseRobotYaml(R"(
module_defaults: {length: 0.1, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7, bending_stiffness: 0.2, cable_distance: 0.04}
modules:
  - {plane_angle_deg: 0}
  - {plane_angle_deg: 45, mass: 0.01}
)");
  ASSERT_EQ(r.nq(), 2);
  EXPECT_EQ(r.modules[0].mass, 0.02);
  EXPECT_EQ(r.modules[1].mass, 0.01);
  EXPECT_DOUBLE_EQ(r.modules[1].plane_angle, M_PI / 4);
  EXPECT_EQ(errorOf("module_defaults: {mass: -1}\nmodules: [{length: 0.1}]\n"),
            "robot.yaml:2: modules[0].plane_angle: missing (plane_angle [rad] or plane_angle_deg [deg])");
}

TEST(RobotYaml, DuplicateAndNonScalarKeysAreErrors) {
  EXPECT_EQ(errorOf(std::string(kMinimal) + "    length: -5\n"), "robot.yaml:10: modules[0].length: given twice");
  EXPECT_EQ(errorOf(std::string("name: {a: 1}\n") + kMinimal), "robot.yaml:1: name: expected text, got a mapping");
  EXPECT_EQ(errorOf(std::string("? [a, b]\n: 1\n") + kMinimal), "robot.yaml:1: (top level): keys must be plain names");
}

TEST(RobotYaml, ModuleKeyOverridesTheDefaultsOfItsGroup) {
  const Robot r = io::parseRobotYaml(R"(
module_defaults: {length: 0.1, plane_angle_deg: 90, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7,
                  youngs_modulus: 2e11, area_moment: 1e-12, cable_distance: 0.04}
modules:
  - {}
  - {plane_angle: 0.5, bending_stiffness: 0.3}
)");
  EXPECT_DOUBLE_EQ(r.modules[0].plane_angle, M_PI / 2);
  EXPECT_DOUBLE_EQ(r.modules[0].bending_stiffness, 0.2);
  EXPECT_EQ(r.modules[1].plane_angle, 0.5);
  EXPECT_EQ(r.modules[1].bending_stiffness, 0.3);
}

// The paper's strip (26 x 0.6 mm, E = 200 GPa, nu = 0.3) by its geometry: the preset's
// out-of-plane and torsional stiffnesses, and the strip's own in-plane E w t^3 / 12 (the
// paper's Table 1 gives a larger I_b, 0.818 mm^4 against the strip's 0.468 mm^4).
const char* kStrip = R"(
module_defaults: {length: 0.09, mass: 0.02621, inertia_x: 1.757e-7, inertia_y: 1.7313e-7, cable_distance: 0.046,
                  backbone: {width: 0.026, thickness: 0.0006, youngs_modulus: 2.0e11, poisson_ratio: 0.3}}
modules:
  - {plane_angle: 0}
  - {plane_angle_deg: 90, backbone: {width: 0.026, thickness: 0.0006, youngs_modulus: 2.0e11, shear_modulus: 7.6923076923076923e10}}
  - {plane_angle: 0, bending_stiffness: 0.2}
)";

TEST(RobotYaml, TheBackbonesGeometryGivesItsThreeStiffnesses) {
  const Robot r = io::parseRobotYaml(kStrip, "robot.yaml");
  const Module paper = presets::dcmCdcr().modules[0];
  for (int k = 0; k < 2; ++k) {
    const Module& m = r.modules[static_cast<std::size_t>(k)];
    EXPECT_NEAR(m.bending_stiffness, 2.0e11 * 0.026 * 0.0006 * 0.0006 * 0.0006 / 12, 1e-15) << k;
    EXPECT_NEAR(m.bending_stiffness, 0.0936, 1e-12) << k;
    EXPECT_NEAR(m.bending_stiffness_out / paper.bending_stiffness_out, 1.0, 1e-14) << k;
    EXPECT_NEAR(m.torsional_stiffness / paper.torsional_stiffness, 1.0, 1e-14) << k;
  }
  // A module that gives a stiffness of its own takes no geometry from the defaults.
  EXPECT_EQ(r.modules[2].bending_stiffness, 0.2);
  EXPECT_EQ(r.modules[2].bending_stiffness_out, 0.0);
  EXPECT_EQ(r.modules[2].torsional_stiffness, 0.0);
  // Written out as the stiffnesses, the robot loads back the same.
  expectSameRobot(io::parseRobotYaml(io::robotToYaml(r)), r);
}

TEST(RobotYaml, BadBackbonesNameTheKey) {
  const std::string module =
      "modules:\n  - {length: 0.09, plane_angle: 0, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7, cable_distance: 0.04,\n";
  const auto error = [&](const std::string& rest) { return errorOf(module + "     " + rest + "}\n"); };
  const std::string ok = "width: 0.026, thickness: 0.0006, youngs_modulus: 2e11";
  EXPECT_EQ(error("backbone: {" + ok + ", poisson_ratio: 0.3}"), "(accepted)");
  EXPECT_EQ(error("backbone: {" + ok + ", poisson_ratio: 0.3}, bending_stiffness: 0.1"),
            "robot.yaml:3: modules[0].bending_stiffness: give backbone (the strip's geometry, which sets every stiffness) or "
            "bending_stiffness, not both");
  EXPECT_NE(
      error("backbone: {" + ok + ", poisson_ratio: 0.3}, torsional_stiffness: 0.1").find("modules[0].torsional_stiffness: give backbone"),
      std::string::npos);
  EXPECT_EQ(error("backbone: {width: 0.026, thickness: 0.03, youngs_modulus: 2e11, poisson_ratio: 0.3}"),
            "robot.yaml:3: modules[0].backbone.thickness: must be <= width (0.026 m) for a strip, got 0.03 m");
  EXPECT_EQ(error("backbone: {thickness: 0.0006, youngs_modulus: 2e11, poisson_ratio: 0.3}"),
            "robot.yaml:3: modules[0].backbone.width: missing (a number in m)");
  EXPECT_EQ(error("backbone: {width: -0.026, thickness: 0.0006, youngs_modulus: 2e11, poisson_ratio: 0.3}"),
            "robot.yaml:3: modules[0].backbone.width: must be > 0 m, got -0.026");
  EXPECT_EQ(error("backbone: {" + ok + ", poisson_ratio: 0.5}"),
            "robot.yaml:3: modules[0].backbone.poisson_ratio: must be in (-1, 0.5), got 0.5");
  EXPECT_EQ(error("backbone: {" + ok + "}"),
            "robot.yaml:3: modules[0].backbone.poisson_ratio: missing (poisson_ratio [-] or shear_modulus [Pa])");
  EXPECT_EQ(error("backbone: {" + ok + ", poisson_ratio: 0.3, shear_modulus: 8e10}"),
            "robot.yaml:3: modules[0].backbone: give poisson_ratio [-] or shear_modulus [Pa], not both");
  EXPECT_NE(error("backbone: {" + ok + ", poisson: 0.3}").find("modules[0].backbone.poisson: unknown key"), std::string::npos);
  EXPECT_NE(error("backbone: 0.026").find("modules[0].backbone: expected a mapping"), std::string::npos);
  // Geometry in the defaults and a stiffness beside it there: refused, naming the defaults' key.
  EXPECT_NE(errorOf(std::string(kStrip).replace(std::string(kStrip).find("cable_distance: 0.046,"), 22,
                                                "cable_distance: 0.046, torsional_stiffness: 0.1,"))
                .find("module_defaults.torsional_stiffness: give backbone"),
            std::string::npos);
}

TEST(RobotYaml, NamesWithYamlSyntaxRoundTrip) {
  Robot r = presets::dcmCdcr();
  r.name = "a: b # c, \"quoted\"";
  EXPECT_EQ(io::parseRobotYaml(io::robotToYaml(r)).name, r.name);
}

TEST(RobotYaml, MissingFileIsAClearError) { EXPECT_THROW(io::loadRobotFile("/nonexistent/robot.yaml"), InvalidParameter); }

}  // namespace
}  // namespace cdcr
