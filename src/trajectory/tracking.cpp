#include "cdcr/trajectory/tracking.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/plant/plant.hpp"

namespace cdcr {

std::string toString(TrackingMode m) {
  switch (m) {
    case TrackingMode::FeedforwardFeedback: return "feedforward_feedback";
    case TrackingMode::Feedback: return "feedback";
    case TrackingMode::Feedforward: return "feedforward";
  }
  return "?";
}

TrackingMode parseTrackingMode(const std::string& name) {
  if (name == "feedforward_feedback") return TrackingMode::FeedforwardFeedback;
  if (name == "feedback") return TrackingMode::Feedback;
  if (name == "feedforward") return TrackingMode::Feedforward;
  throw InvalidParameter("mode", fmt::format("expected feedforward_feedback, feedback or feedforward, got '{}'", name));
}

RequiredActuation requiredActuation(const Robot& robot, const JointTrajectory& ref, const std::vector<double>& t,
                                    const AllocationOptions& allocation) {
  const int n = robot.nq(), nc = robot.ncables();
  if (ref.nq() != n) throw InvalidParameter("trajectory", fmt::format("has {} angles, the robot {} modules", ref.nq(), n));
  TensionAllocator alloc(robot, allocation);
  Data data(robot);
  const auto rows = static_cast<Eigen::Index>(t.size());
  RequiredActuation out;
  out.tau.resize(rows, n);
  out.F.resize(rows, nc);
  out.L.resize(rows, nc);
  Eigen::VectorXd q(n), qd(n), qdd(n), tau(n), F(nc);
  for (Eigen::Index i = 0; i < rows; ++i) {
    ref.evaluate(t[static_cast<std::size_t>(i)], q, qd, qdd);
    tau = inverseDynamics(robot, data, q, qd, qdd);
    out.saturated = alloc.allocateForce(tau, F) || out.saturated;
    out.tau.row(i) = tau.transpose();
    out.F.row(i) = F.transpose();
    out.L.row(i) = cableLengths(robot, q).transpose();
  }
  return out;
}

void TrackingScenario::validate() const {
  plant.validate();
  if (!plant.inputs.profiles.empty()) throw InvalidParameter("inputs", "a tracking run takes its tensions from the controller");
  if (reference.times().empty()) throw InvalidParameter("trajectory", "missing");
  if (reference.nq() != plant.robot.nq())
    throw InvalidParameter("trajectory", fmt::format("has {} angles, the robot {} modules", reference.nq(), plant.robot.nq()));
  controller.validate(plant.robot.nq());
}

ClosedLoopScenario TrackingScenario::closedLoop() const {
  validate();
  const int n = plant.robot.nq();
  ClosedLoopScenario cl;
  cl.plant = plant;
  cl.controller = controller;
  cl.controller.feedforward = mode != TrackingMode::Feedback;
  if (mode == TrackingMode::Feedforward) {
    // Open loop: no feedback at all (and no fractional filter states to integrate).
    cl.controller.modules.assign(n, PidGains{0.0, 0.0, 0.0, 1.0, 1.0});
    cl.controller.derivative_filter = 0.0;
  }
  Eigen::VectorXd q0(n), d(n), a(n);
  reference.evaluate(reference.startTime(), q0, d, a);
  cl.setpoint = q0;
  const Robot robot = plant.robot;
  const JointTrajectory ref = reference;
  const bool ff = cl.controller.feedforward;
  cl.reference = [robot, ref, ff](double t, Data& data, ReferenceSample& out) {
    Eigen::Map<Eigen::VectorXd> dd(data.qdd.data(), data.qdd.size());  // scratch for ddtheta_d
    ref.evaluate(t, out.theta, out.dtheta, dd);
    if (ff) out.tau_ff = inverseDynamics(robot, data, out.theta, out.dtheta, dd);
  };
  return cl;
}

TrackingRun simulateTracking(const TrackingScenario& sc) {
  TrackingRun r;
  r.run = simulateClosedLoop(sc.closedLoop());
  return r;
}

Table trackingSeries(const TrackingScenario& sc, const TrackingRun& tr) {
  const Robot& robot = sc.plant.robot;
  const int n = robot.nq(), nc = robot.ncables();
  const Trajectory& p = tr.run.plant;
  const RequiredActuation req = requiredActuation(robot, sc.reference, p.t, sc.controller.allocation);
  Table table;
  auto name = [&](const std::string& s) { table.names.push_back(s); };
  name("t");
  for (int k = 1; k <= n; ++k) name(fmt::format("theta{}_d", k));
  for (int k = 1; k <= n; ++k) name(fmt::format("theta{}", k));
  for (int k = 1; k <= n; ++k) name(fmt::format("dtheta{}_d", k));
  for (int k = 1; k <= n; ++k) name(fmt::format("dtheta{}", k));
  for (const char* a : {"tip_x_d", "tip_y_d", "tip_z_d", "tip_x", "tip_y", "tip_z", "tip_error"}) name(a);
  for (int c = 0; c < nc; ++c) name(fmt::format("F{}", cableName(c)));
  for (int c = 0; c < nc; ++c) name(fmt::format("L{}", cableName(c)));
  for (int c = 0; c < nc; ++c) name(fmt::format("F{}_d", cableName(c)));
  for (int c = 0; c < nc; ++c) name(fmt::format("L{}_d", cableName(c)));
  for (int k = 1; k <= n; ++k) name(fmt::format("tau{}_d", k));
  for (int k = 1; k <= n; ++k) name(fmt::format("u{}", k));
  const auto rows = static_cast<Eigen::Index>(p.t.size());
  table.values.resize(rows, static_cast<Eigen::Index>(table.names.size()));
  Data data(robot);
  // The reference is a pose of uniform arcs (the cc model's); the robot's tip comes from its
  // own model (for a resolved model, from the recorded coordinates). The cable lengths depend
  // on the module angles alone (plant.hpp).
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const bool resolved = plant->nq() != n;
  if (resolved && p.x.rows() != rows)
    throw std::invalid_argument(fmt::format("trackingSeries: the {} model needs the run's coordinates", plant->modelName()));
  Eigen::VectorXd q_ref(n), qd_ref(n), qdd_ref(n);
  for (Eigen::Index i = 0; i < rows; ++i) {
    sc.reference.evaluate(p.t[static_cast<std::size_t>(i)], q_ref, qd_ref, qdd_ref);
    const Eigen::VectorXd q = p.q.row(i).transpose();
    forwardKinematics(robot, data, q_ref);
    const Eigen::Vector3d tip_d = data.tip_position[n - 1];
    Eigen::Vector3d tip;
    if (resolved) {
      tip = plant->tipPosition(p.x.row(i).transpose());
    } else {
      forwardKinematics(robot, data, q);
      tip = data.tip_position[n - 1];
    }
    const Eigen::VectorXd L = cableLengths(robot, q);
    Eigen::Index c = 0;
    auto put = [&](double v) { table.values(i, c++) = v; };
    put(p.t[static_cast<std::size_t>(i)]);
    for (int k = 0; k < n; ++k) put(q_ref[k]);
    for (int k = 0; k < n; ++k) put(q[k]);
    for (int k = 0; k < n; ++k) put(qd_ref[k]);
    for (int k = 0; k < n; ++k) put(p.qd(i, k));
    for (int a = 0; a < 3; ++a) put(tip_d[a]);
    for (int a = 0; a < 3; ++a) put(tip[a]);
    put((tip - tip_d).norm());
    for (int j = 0; j < nc; ++j) put(p.F(i, j));
    for (int j = 0; j < nc; ++j) put(L[j]);
    for (int j = 0; j < nc; ++j) put(req.F(i, j));
    for (int j = 0; j < nc; ++j) put(req.L(i, j));
    for (int k = 0; k < n; ++k) put(req.tau(i, k));
    for (int k = 0; k < n; ++k) put(tr.run.u(i, k));
  }
  return table;
}

TrackingSummary summarizeTracking(const TrackingScenario& sc, const Table& s) {
  const int n = sc.plant.robot.nq(), nc = sc.plant.robot.ncables();
  TrackingSummary out;
  const Eigen::Index rows = s.values.rows();
  if (rows == 0) return out;
  const Eigen::VectorXd e = s.values.col(s.column("tip_error"));
  out.tip_rms_error = std::sqrt(e.squaredNorm() / static_cast<double>(rows));
  out.tip_max_error = e.maxCoeff();
  out.tip_final_error = e[rows - 1];
  for (int k = 1; k <= n; ++k) {
    const Eigen::VectorXd ek = s.values.col(s.column(fmt::format("theta{}_d", k))) - s.values.col(s.column(fmt::format("theta{}", k)));
    out.joint_rms_error.push_back(std::sqrt(ek.squaredNorm() / static_cast<double>(rows)));
    out.joint_max_error.push_back(ek.cwiseAbs().maxCoeff());
  }
  const Eigen::Index f0 = s.column("F1_1"), fd0 = s.column("F1_1_d"), l0 = s.column("L1_1");
  out.peak_tension = s.values.middleCols(f0, nc).maxCoeff();
  out.min_tension = s.values.middleCols(f0, nc).minCoeff();
  out.peak_required_tension = s.values.middleCols(fd0, nc).maxCoeff();
  for (int c = 0; c < nc; ++c) {
    out.cable_length_min.push_back(s.values.col(l0 + c).minCoeff());
    out.cable_length_max.push_back(s.values.col(l0 + c).maxCoeff());
  }
  return out;
}

}  // namespace cdcr
