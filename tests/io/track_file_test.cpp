// Tracking files: the examples load; every bad value is an error naming the file, line and key.
#include "cdcr/io/track_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace cdcr::io {
namespace {

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parseTrackYaml(yaml, "t.yaml", ::testing::TempDir(), overrides);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kBase =
    "robot: dcm-cdcr\n"
    "trajectory: {type: path, shape: circle, center: [0.02, 0], radius: 0.02, duration: 1}\n"
    "controller: {preset: PID}\n";

TEST(TrackFile, ExamplesLoadWithTheirDefaults) {
  const TrackFile p2p = loadTrackFile(kPaper + "track_p2p.yaml");
  EXPECT_EQ(p2p.trajectory, "waypoints tip");
  EXPECT_EQ(p2p.scenario.reference.times().size(), 5u);
  EXPECT_EQ(p2p.scenario.plant.duration, 5.0);
  EXPECT_FALSE(p2p.scenario.controller.derivative_on_measurement);  // tracking default: on the error
  EXPECT_LT(p2p.ik_report.max_distance, 1e-6);
  const TrackFile sp = loadTrackFile(kPaper + "track_spatial.yaml");
  EXPECT_EQ(sp.trajectory, "path figure_eight");
  EXPECT_EQ(sp.ik.weights, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(sp.scenario.reference.times().size(), 801u);
  EXPECT_EQ(sp.workspace_samples, 61);
  // Defaults: initial state = the reference's start, duration = its end.
  const TrackFile b = parseTrackYaml(kBase, "t.yaml", "");
  EXPECT_EQ(b.scenario.plant.duration, 1.0);
  EXPECT_EQ(b.scenario.plant.q0, b.scenario.reference.knotTheta().row(0).transpose());
  EXPECT_EQ(b.scenario.mode, TrackingMode::FeedforwardFeedback);
}

TEST(TrackFile, ErrorsNameTheField) {
  const std::pair<std::string, std::string> cases[] = {
      {kBase + "bogus: 1\n", "t.yaml:4: bogus: unknown key"},
      {"robot: dcm-cdcr\ncontroller: {preset: PID}\n", "trajectory: missing"},
      {"robot: dcm-cdcr\ntrajectory: {type: spline}\ncontroller: {preset: PID}\n",
       "trajectory.type: expected path or waypoints, got 'spline'"},
      {"robot: dcm-cdcr\ntrajectory: {type: path, shape: square}\ncontroller: {preset: PID}\n", "trajectory.shape: expected circle"},
      {"robot: dcm-cdcr\ntrajectory: {type: path, radius: -1}\ncontroller: {preset: PID}\n",
       "trajectory.radius: must be a finite distance > 0"},
      {"robot: dcm-cdcr\ntrajectory: {type: path, duration: [1]}\ncontroller: {preset: PID}\n",
       "trajectory.duration: expected a number, got a list"},
      {"robot: dcm-cdcr\ntrajectory: {type: path, speed: 1}\ncontroller: {preset: PID}\n", "trajectory.speed: unknown key"},
      {kBase + "ik: {limits: [1, 0]}\n", "ik.limits[1]: must be a finite angle > 0"},
      {kBase + "ik: {weights: [1, 1]}\n", "ik.weights: expected 3 values"},
      {kBase + "mode: magic\n", "mode: expected feedforward_feedback, feedback or feedforward, got 'magic'"},
      {"robot: dcm-cdcr\ntrajectory: {type: path}\n", "controller: missing (mode feedforward_feedback needs a controller"},
      {kBase + "duration: -2\n", "duration: must be > 0 [s], got -2"},
      {kBase + "output: {dt: 0}\n", "output.dt: must be > 0 [s], got 0"},
      {kBase + "initial: {q: [0.1]}\n", "initial.q: expected 2 values"},
      {kBase + "workspace: {samples: 1}\n", "workspace.samples: must be in 2..100000"},
      {kBase + "integrator: {method: euler}\n", "integrator.method"},
      {"robot: dcm-cdcr\ntrajectory:\n  type: waypoints\n  points:\n    - {t: 0, theta: [0, 0]}\n    - {t: 0, theta: [0.1, 0]}\n"
       "controller: {preset: PID}\n",
       "t.yaml:6: trajectory.points[1].t: must be later than the previous waypoint's 0 s, got 0"},
      {"robot: dcm-cdcr\ntrajectory:\n  type: waypoints\n  points:\n    - {t: 0, theta: [0, 0]}\n    - {t: 1, theta: [0.1]}\n"
       "controller: {preset: PID}\n",
       "trajectory.points[1].theta: expected 2 values"},
      {"robot: dcm-cdcr\ntrajectory: {type: waypoints, file: /nonexistent.csv}\ncontroller: {preset: PID}\n",
       "trajectory.file: /nonexistent.csv: cannot open CSV file"},
      {"robot: dcm-cdcr\ntrajectory: {type: path, knot_spacing: 0}\ncontroller: {preset: PID}\n",
       "trajectory.knot_spacing: must be a finite time > 0"},
      {kBase + "controller: {preset: PID, feedforward: true}\n", "given twice"},
  };
  for (const auto& [yaml, message] : cases) {
    const std::string e = errorOf(yaml);
    EXPECT_NE(e.find(message), std::string::npos) << "expected '" << message << "' in: " << e;
  }
  EXPECT_NE(errorOf("robot: dcm-cdcr\ntrajectory: {type: path}\ncontroller: {preset: PID, feedforward: true}\n")
                .find("controller.feedforward: not used"),
            std::string::npos);
  EXPECT_NE(errorOf(kBase, {"trajectory.radius=0"}).find("--set trajectory.radius"), std::string::npos)
      << errorOf(kBase, {"trajectory.radius=0"});
}

TEST(TrackFile, CsvWaypointsInJointOrTipSpace) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "wp_joint.csv") << "t,theta1,theta2\n0,0,0\n1,0.2,-0.1\n2,0,0\n";
  std::ofstream(dir + "wp_tip.csv") << "t,tip_x,tip_y,tip_z\n0,0,0,0.18\n1,0.5,0.5,0\n";  // the second is unreachable
  std::ofstream(dir + "wp_bad.csv") << "t,theta1\n0,0\n1,0.2\n";
  const TrackFile j =
      parseTrackYaml("robot: dcm-cdcr\ntrajectory: {type: waypoints, file: wp_joint.csv}\nmode: feedforward\n", "t.yaml", dir);
  EXPECT_EQ(j.trajectory, "waypoints joint");
  EXPECT_EQ(j.scenario.reference.knotTheta()(1, 0), 0.2);
  const TrackFile t =
      parseTrackYaml("robot: dcm-cdcr\ntrajectory: {type: waypoints, file: wp_tip.csv}\nmode: feedforward\n", "t.yaml", dir);
  EXPECT_EQ(t.ik_report.points, 2);
  EXPECT_EQ(t.ik_report.nearest_points, 1);  // the nearest point is used, and reported
  EXPECT_GT(t.ik_report.max_distance, 0.3);
  const std::string e = errorOf("robot: dcm-cdcr\ntrajectory: {type: waypoints, file: wp_bad.csv}\nmode: feedforward\n");
  EXPECT_NE(e.find("expected columns t and theta1..theta2"), std::string::npos) << e;
}

}  // namespace
}  // namespace cdcr::io
