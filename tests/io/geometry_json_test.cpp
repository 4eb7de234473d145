// geometry.json and the drawing layout: counts, the robot written exactly, the cable holes
// on the model's cables (the polyline through them converges to cableLengths() at second
// order), and every run writer putting geometry.json beside its table.
#include "cdcr/io/geometry_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cdcr;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string freshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_geometry_" + name;
  fs::remove_all(d);
  return d;
}

// Length of the polyline through a cable's holes at state q.
double holePolylineLength(const Robot& robot, const io::DrawingLayout& d, const io::CableDrawing& c, const Eigen::VectorXd& q) {
  double length = 0;
  Eigen::Vector3d prev;
  for (std::size_t i = 0; i < c.holes.size(); ++i) {
    const auto& n = d.nodes[c.holes[i].node];
    const Pose p = backbonePose(robot, q, n.module, n.s);
    const Eigen::Vector3d hole = p.position + p.rotation * c.holes[i].offset;
    if (i) length += (hole - prev).norm();
    prev = hole;
  }
  return length;
}

TEST(DrawingLayout, CountsOfNodesSheetsCablesAndHoles) {
  const Robot robot = presets::uniform(3, {0.0, 2.0, 4.0});
  const io::DrawingLayout d = io::drawingLayout(robot, 7);
  EXPECT_EQ(d.model, "constant-curvature");
  ASSERT_EQ(d.nodes.size(), 3u * 8u);
  EXPECT_EQ(d.sheets.size(), 3u * 7u);
  ASSERT_EQ(d.cables.size(), 6u);
  for (int c = 0; c < 6; ++c) {
    EXPECT_EQ(d.cables[c].name, cableName(c));
    EXPECT_EQ(d.cables[c].holes.size(), 1u + 7u * static_cast<unsigned>(c / 2 + 1));  // base + sheets of modules 1..k
    EXPECT_EQ(d.cables[c].holes.front().node, 0);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(d.nodes[8 * k].s, 0.0);
    EXPECT_DOUBLE_EQ(d.nodes[8 * k + 7].s, robot.modules[k].length);
  }
  // Sheets: arms along the module's bending direction and its normal, of unit length.
  for (const io::SheetDrawing& s : d.sheets) {
    EXPECT_NEAR(s.arm_a.norm(), 1.0, 1e-15);
    EXPECT_NEAR(s.arm_a.dot(s.arm_b), 0.0, 1e-15);
    EXPECT_GT(s.half_span, 0.5 * robot.modules[d.nodes[s.node].module].cable_distance);  // the holes lie on the arms
  }
  EXPECT_THROW(io::drawingLayout(robot, 0), InvalidParameter);
}

TEST(DrawingLayout, CableHolesLieOnTheModelsCables) {
  // Between two sheets a cable is straight; the model's cable is the offset arc. The chords
  // converge to cableLengths() at second order in the sheet spacing, for every cable, in
  // both bending directions, for crossed and for oblique planes.
  for (const Robot& robot : {presets::byName("dcm-cdcr"), presets::uniform(3, {0.3, 1.2, -2.0})}) {
    Eigen::VectorXd q(robot.nq());
    for (int k = 0; k < robot.nq(); ++k) q[k] = (k % 2 ? -0.4 : 0.55) + 0.1 * k;
    const Eigen::VectorXd L = cableLengths(robot, q);
    const io::DrawingLayout coarse = io::drawingLayout(robot, 15), fine = io::drawingLayout(robot, 60);
    for (int c = 0; c < robot.ncables(); ++c) {
      const double e15 = L[c] - holePolylineLength(robot, coarse, coarse.cables[c], q);
      const double e60 = L[c] - holePolylineLength(robot, fine, fine.cables[c], q);
      EXPECT_GE(e15, 0.0) << "a chord is never longer than its arc, cable " << cableName(c);
      // Inside module j the cable is a circle arc of length len_j turning by theta_j; S chords
      // of it are shorter by len_j (theta_j / S)^2 / 24 to leading order.
      const int k = c / 2;
      const double sign = c % 2 == 0 ? 1.0 : -1.0;
      double predicted = 0;
      for (int j = 0; j <= k; ++j) {
        const Module& mj = robot.modules[j];
        const double len =
            mj.length - sign * 0.5 * robot.modules[k].cable_distance * std::cos(robot.modules[k].plane_angle - mj.plane_angle) * q[j];
        predicted += len * std::pow(q[j] / 15.0, 2) / 24.0;
      }
      EXPECT_NEAR(e15, predicted, 1e-3 * predicted) << cableName(c);
      EXPECT_NEAR(e15 / e60, 16.0, 0.01) << cableName(c);
    }
  }
}

TEST(DrawingLayout, RoutedCablesAreDrawnThroughTheirHoles) {
  // A converging route on module 1's cable 1_1: drawn at the robot's own 15 sheets, every hole
  // is the route's; the base plate takes the first hole's offset; the unrouted cables keep +-d/2.
  Robot robot = presets::dcmCdcr();
  robot.model.type = ModelType::cosserat;
  CableRoute rt;
  rt.cable = 0;
  for (int i = 1; i <= 15; ++i) rt.holes.emplace_back(0.023 - 0.01 * i / 15.0, 0.001 * i);
  robot.modules[0].routes = {rt};
  const io::DrawingLayout d = io::drawingLayout(robot, 15);
  const auto& holes = d.cables[0].holes;
  ASSERT_EQ(holes.size(), 16u);
  EXPECT_EQ(holes[0].offset, Eigen::Vector3d(rt.holes[0].x(), rt.holes[0].y(), 0.0));
  for (int i = 1; i <= 15; ++i) {
    const Eigen::Vector2d& h = rt.holes[static_cast<std::size_t>(i - 1)];
    EXPECT_NEAR((holes[static_cast<std::size_t>(i)].offset - Eigen::Vector3d(h.x(), h.y(), 0.0)).norm(), 0.0, 1e-17) << i;
  }
  for (const auto& hole : d.cables[1].holes) EXPECT_EQ(hole.offset, Eigen::Vector3d(-0.023, 0, 0));
}

TEST(GeometryJson, WritesTheRobotExactlyAndTheLayout) {
  Robot robot = presets::byName("dcm-cdcr");
  robot.modules[1].mass = 0.0312345678901234;
  robot.name = "a \"quoted\" robot";
  const auto j = nlohmann::json::parse(io::geometryJson(robot, {2}));
  EXPECT_EQ(j["format"], "cdcr-geometry");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["model"], "constant-curvature");
  EXPECT_EQ(j["robot"]["name"], robot.name);
  ASSERT_EQ(j["robot"]["modules"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const auto& m = j["robot"]["modules"][k];
    const Module& r = robot.modules[k];
    EXPECT_EQ(m["length"].get<double>(), r.length);
    EXPECT_EQ(m["plane_angle"].get<double>(), r.plane_angle);
    EXPECT_EQ(m["mass"].get<double>(), r.mass);
    EXPECT_EQ(m["bending_stiffness"].get<double>(), r.bending_stiffness);
    EXPECT_EQ(m["cable_distance"].get<double>(), r.cable_distance);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(m["inertia"][a].get<double>(), r.inertia[a]);
  }
  EXPECT_EQ(j["state"], nlohmann::json::array({"theta1", "theta2"}));
  EXPECT_EQ(j["nodes"].size(), 32u);
  EXPECT_EQ(j["sheets"].size(), 30u);
  EXPECT_EQ(j["cables"].size(), 4u);
  EXPECT_EQ(j["cables"][3]["holes"].size(), 31u);
  EXPECT_EQ(j["swept_cables"], nlohmann::json::array({"2_1"}));
  EXPECT_FALSE(nlohmann::json::parse(io::geometryJson(robot)).contains("swept_cables"));
  // Cable (2, 1) at +d/2 along module 2's bending direction (phi = 90 deg: +y), in every node frame.
  const auto& off = j["cables"][2]["holes"][5]["offset"];
  EXPECT_NEAR(off[0].get<double>(), 0.0, 1e-17);
  EXPECT_DOUBLE_EQ(off[1].get<double>(), 0.023);
}

TEST(GeometryJson, EveryRunWriterPutsItBesideItsTable) {
  const std::string sim = freshDir("simulate"), st = freshDir("static"), tr = freshDir("track");
  ASSERT_EQ(runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --duration 0.01 --out " + sim).code, 0);
  ASSERT_EQ(runCli("static --cables 1_2 --tension 0:2:1 --out " + st).code, 0);
  ASSERT_EQ(runCli("track " + kPaper + "track_p2p.yaml --set duration=0.05 --out " + tr).code, 0);
  for (const std::string& d : {sim, st, tr}) {
    const auto j = nlohmann::json::parse(slurp(d + "/geometry.json"));
    EXPECT_EQ(j["format"], "cdcr-geometry") << d;
    EXPECT_EQ(j["robot"]["name"], "dcm-cdcr") << d;
  }
  EXPECT_EQ(nlohmann::json::parse(slurp(st + "/geometry.json"))["swept_cables"], nlohmann::json::array({"1_2"}));
  // The robot as run, with its overrides.
  const std::string over = freshDir("override");
  fs::create_directories(over);
  std::string yaml = slurp(std::string(CDCR_SOURCE_DIR) + "/examples/robots/dcm_cdcr.yaml");
  yaml.replace(yaml.find("length: 0.090"), 13, "length: 0.070");
  std::ofstream(over + "/short.yaml") << yaml;
  const auto r = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --duration 0.01 --set 'robot={file: " + over +
                        "/short.yaml}' --out " + over + "/run");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(over + "/run/geometry.json"));
  EXPECT_EQ(j["robot"]["modules"][1]["length"].get<double>(), 0.07);
  EXPECT_DOUBLE_EQ(j["nodes"][31]["s"].get<double>(), 0.07);
}

// A robot that keeps a preset's name but not its parameters is not drawn under that name.
TEST(GeometryJson, AModifiedPresetIsNamedAsModified) {
  Robot robot = presets::byName("dcm-cdcr");
  EXPECT_EQ(nlohmann::json::parse(io::geometryJson(robot, {2}))["robot"]["name"], "dcm-cdcr");
  robot.modules[0].mass *= 1.01;
  EXPECT_EQ(nlohmann::json::parse(io::geometryJson(robot, {2}))["robot"]["name"], "dcm-cdcr (modified)");
}

}  // namespace
