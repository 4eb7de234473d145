// Tracking: feedforward alone reproduces a trajectory the model computed (inverse against
// forward dynamics) to the integrator's tolerance; feedback removes an initial error;
// tensions never go negative; sampled mode tracks too.
#include "cdcr/trajectory/tracking.hpp"

#include <gtest/gtest.h>

#include "cdcr/model/presets.hpp"

namespace cdcr {
namespace {

JointTrajectory circle(double duration) {
  const Robot r = presets::dcmCdcr();
  PathShape shape;
  shape.shape = "circle";
  shape.center = Eigen::Vector2d(0.03, 0.0);
  shape.radius = 0.03;
  shape.duration = duration;
  IkOptions ik;
  ik.weights = Eigen::Vector3d(1, 1, 0);
  return followPath(r, builtInPath(shape), ik, 0.01);
}

TrackingScenario scenario(const JointTrajectory& ref, TrackingMode mode, double duration) {
  TrackingScenario s;
  s.plant.robot = presets::dcmCdcr();
  Eigen::VectorXd q(2), qd(2), qdd(2);
  ref.evaluate(0.0, q, qd, qdd);
  s.plant.q0 = q;
  s.plant.qd0 = qd;
  s.plant.inputs.ncables = 4;
  s.plant.duration = duration;
  s.plant.dt_out = 1e-3;
  s.controller = paperController("PID");
  s.controller.derivative_on_measurement = false;
  s.mode = mode;
  s.reference = ref;
  return s;
}

double maxJointError(const Table& t) {
  return std::max((t.values.col(t.column("theta1_d")) - t.values.col(t.column("theta1"))).cwiseAbs().maxCoeff(),
                  (t.values.col(t.column("theta2_d")) - t.values.col(t.column("theta2"))).cwiseAbs().maxCoeff());
}

TEST(Tracking, FeedforwardAloneReproducesTheModelsOwnTrajectoryToTheIntegratorTolerance) {
  // Open loop: the tensions of the inverse dynamics, fed to the forward dynamics from the
  // reference's initial state, must give the reference back; any inconsistency between
  // inverse and forward dynamics (a missing Coriolis or damping term, a wrong sign) or
  // between theta_d and its rates shows as an error of order 1e-3 rad here.
  const JointTrajectory ref = circle(2.0);
  for (double rtol : {1e-8, 1e-10, 1e-12}) {
    TrackingScenario s = scenario(ref, TrackingMode::Feedforward, 2.5);
    s.plant.integrator.rtol = rtol;
    s.plant.integrator.atol = rtol * 1e-2;
    const TrackingRun run = simulateTracking(s);
    ASSERT_EQ(run.status(), IntegrationStatus::Ok) << run.run.plant.integration.message;
    const Table t = trackingSeries(s, run);
    const TrackingSummary sum = summarizeTracking(s, t);
    EXPECT_LT(maxJointError(t), std::min(1e3 * rtol, 1e-9)) << "rtol " << rtol;
    EXPECT_LT(sum.tip_max_error, 1e-10) << "rtol " << rtol;
    EXPECT_GE(sum.min_tension, 0.0);
    // Feedforward only: the applied tensions are the required ones.
    EXPECT_LT((t.values.middleCols(t.column("F1_1"), 4) - t.values.middleCols(t.column("F1_1_d"), 4)).cwiseAbs().maxCoeff(), 1e-12);
  }
  // The same run started 1e-5 rad/s off the reference's rate stays off by ~1e-7 rad: the
  // bound above is not met by accident.
  TrackingScenario s = scenario(ref, TrackingMode::Feedforward, 2.5);
  s.plant.qd0[0] += 1e-5;
  const TrackingRun run = simulateTracking(s);
  EXPECT_GT(maxJointError(trackingSeries(s, run)), 1e-8);
}

TEST(Tracking, FeedbackRemovesAnInitialErrorThatFeedforwardAloneKeeps) {
  const JointTrajectory ref = circle(2.0);
  double err_ff = 0, err_fffb = 0;
  for (TrackingMode mode : {TrackingMode::Feedforward, TrackingMode::FeedforwardFeedback}) {
    TrackingScenario s = scenario(ref, mode, 3.0);
    s.plant.q0 += Eigen::Vector2d(0.02, -0.02);
    const TrackingRun run = simulateTracking(s);
    ASSERT_EQ(run.status(), IntegrationStatus::Ok);
    const Table t = trackingSeries(s, run);
    const Eigen::Index last = t.values.rows() - 1;
    const double e = std::abs(t.values(last, t.column("theta1_d")) - t.values(last, t.column("theta1"))) +
                     std::abs(t.values(last, t.column("theta2_d")) - t.values(last, t.column("theta2")));
    (mode == TrackingMode::Feedforward ? err_ff : err_fffb) = e;
    EXPECT_GE(summarizeTracking(s, t).min_tension, 0.0);
  }
  EXPECT_GT(err_ff, 1e-3);    // undamped: the initial error keeps oscillating
  EXPECT_LT(err_fffb, 1e-4);  // the PID damps it out
}

TEST(Tracking, FeedbackOnlyLagsAndSampledModeTracks) {
  const JointTrajectory ref = circle(2.0);
  TrackingScenario fb = scenario(ref, TrackingMode::Feedback, 2.0);
  const TrackingRun a = simulateTracking(fb);
  ASSERT_EQ(a.status(), IntegrationStatus::Ok);
  const TrackingSummary sa = summarizeTracking(fb, trackingSeries(fb, a));
  TrackingScenario sm = scenario(ref, TrackingMode::FeedforwardFeedback, 2.0);
  sm.controller.sample_time = 1e-4;
  const TrackingRun b = simulateTracking(sm);
  ASSERT_EQ(b.status(), IntegrationStatus::Ok) << b.run.plant.integration.message;
  const TrackingSummary sb = summarizeTracking(sm, trackingSeries(sm, b));
  EXPECT_GT(sa.tip_rms_error, 1e-3);  // Table 2's weak gains cannot hold the bent robot without feedforward
  EXPECT_LT(sb.tip_rms_error, 1e-5);
  EXPECT_GE(sa.min_tension, 0.0);
  EXPECT_GE(sb.min_tension, 0.0);
}

}  // namespace
}  // namespace cdcr
