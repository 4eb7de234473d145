// Trajectory tracking (paper Sec. 5.2, Figs. 8-11).
//
// Inverse dynamics along the reference (Eq. 14 solved for Q):
//   tau_ff(t) = M(theta_d) ddtheta_d + c(theta_d, dtheta_d) + K(theta_d) + D dtheta_d
// and the required cable tensions F_d(t) from it through the TensionAllocator (non-negative,
// pretension and upper limit), the cable lengths L_d(t) = L(theta_d(t)) of the kinematics.
//
// The tracking run is the closed loop of closed_loop.hpp with the reference theta_d(t):
//   feedforward_feedback  u = PID/FOPID(e) on top of tau_ff(t)       (the default)
//   feedback              u = PID/FOPID(e) alone
//   feedforward           tau_ff(t) alone (open loop: the controller's gains are ignored)
// so the control law is the one of controller.hpp (no second copy), continuous or sampled.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdcr/control/allocation.hpp"
#include "cdcr/simulation/closed_loop.hpp"
#include "cdcr/trajectory/trajectory.hpp"

namespace cdcr {

enum class TrackingMode { FeedforwardFeedback, Feedback, Feedforward };
/// "feedforward_feedback", "feedback", "feedforward" <-> enum (parse throws std::invalid_argument).
std::string toString(TrackingMode mode);
TrackingMode parseTrackingMode(const std::string& name);

/// The required actuation along a reference on the times `t` (rows).
struct RequiredActuation {
  Eigen::MatrixXd tau;     ///< samples x N: inverse dynamics [N m]
  Eigen::MatrixXd F;       ///< samples x 2N: allocated tensions [N], >= pretension >= 0
  Eigen::MatrixXd L;       ///< samples x 2N: cable lengths [m]
  bool saturated = false;  ///< the allocation clipped at max_tension somewhere
};
RequiredActuation requiredActuation(const Robot& robot, const JointTrajectory& reference, const std::vector<double>& t,
                                    const AllocationOptions& allocation);

struct TrackingScenario {
  /// Robot, initial state (normally theta_d(0), dtheta_d(0)), duration, output grid and
  /// integrator; no open-loop inputs.
  Scenario plant;
  ControllerSpec controller;  ///< gains, limits, allocation; `feedforward` is set by `mode`
  TrackingMode mode = TrackingMode::FeedforwardFeedback;
  JointTrajectory reference;
  void validate() const;
  /// The closed-loop scenario that runs it (reference function with the inverse dynamics).
  ClosedLoopScenario closedLoop() const;
};

struct TrackingRun {
  ClosedLoopTrajectory run;  ///< actual angles, rates, applied tensions, controller outputs
  IntegrationStatus status() const { return run.plant.integration.status; }
};
TrackingRun simulateTracking(const TrackingScenario& scenario);

/// The time series: t, theta<k>_d, theta<k>, dtheta<k>_d, dtheta<k>, tip_x_d, tip_y_d,
/// tip_z_d (FK of theta_d), tip_x, tip_y, tip_z, tip_error (|tip - tip_d|) [m],
/// F<k>_<j> (applied) [N], L<k>_<j> (actual) [m], F<k>_<j>_d (required, inverse dynamics)
/// [N], L<k>_<j>_d [m], tau<k>_d [N m], u<k> (feedback output) [N].
Table trackingSeries(const TrackingScenario& scenario, const TrackingRun& run);

/// Reductions of a tracking series.
struct TrackingSummary {
  double tip_rms_error = 0;                                ///< sqrt(mean_t |tip - tip_d|^2) over the samples [m]
  double tip_max_error = 0;                                ///< [m]
  double tip_final_error = 0;                              ///< at the last sample [m]
  std::vector<double> joint_rms_error, joint_max_error;    ///< per module [rad]
  double peak_tension = 0;                                 ///< applied, max over cables and samples [N]
  double peak_required_tension = 0;                        ///< inverse dynamics, max over cables and samples [N]
  double min_tension = 0;                                  ///< applied, min over cables and samples [N] (never < 0)
  std::vector<double> cable_length_min, cable_length_max;  ///< per cable, actual [m]
};
TrackingSummary summarizeTracking(const TrackingScenario& scenario, const Table& series);

}  // namespace cdcr
