// Closed-loop simulation: the robot under a feedback controller holding a set-point
// (paper Sec. 5.4, Fig. 15), controller states integrated with the plant (continuous mode),
// or following a time-varying reference theta_d(t) with its own feedforward (trajectory
// tracking: cdcr/trajectory/tracking.hpp builds that reference). The state layout:
// docs/model.md, "Closed-loop state".
#pragma once

#include <Eigen/Core>
#include <functional>

#include "cdcr/control/controller.hpp"
#include "cdcr/model/data.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace cdcr {

/// One value of a time-varying reference.
struct ReferenceSample {
  Eigen::VectorXd theta;   ///< theta_d(t) [rad]
  Eigen::VectorXd dtheta;  ///< dtheta_d(t) [rad/s]: the D term's de/dt = dtheta_d - dtheta when the
                           ///< derivative is on the error (on the measurement it is -dtheta)
  Eigen::VectorXd tau_ff;  ///< feedforward generalized force [N m], used when controller.feedforward
};
/// Fills `out` (vectors already of size N) for time t [s]. `workspace` is the loop's own Data,
/// free to overwrite (it is recomputed afterwards). Called inside the integrator: it must be
/// deterministic and should not allocate.
using ReferenceFunction = std::function<void(double t, Data& workspace, ReferenceSample& out)>;

struct ClosedLoopScenario {
  Scenario plant;  ///< robot, initial state, duration, output grid, integrator (no open-loop inputs)
  ControllerSpec controller;
  Eigen::VectorXd setpoint;  ///< theta_d [rad], constant (with `reference`: its value at t = 0, for the record)
  /// Empty: hold `setpoint`, static feedforward K(setpoint). Set: track it (replaces both).
  ReferenceFunction reference;
  void validate() const;
};

struct ClosedLoopTrajectory {
  Trajectory plant;          ///< t, q, qd and the applied tensions F
  Eigen::MatrixXd integral;  ///< samples x N: the integral term D^-lambda e [rad s^lambda]
  Eigen::MatrixXd u;         ///< samples x N: controller output after limits [N]
  bool saturated = false;    ///< the output limits or the allocation clipped at some sample
};

/// Integrates [q, qd, controller states] with the (FO)PID law of controller.hpp, output
/// limits with conditional integration (anti-windup), optional static feedforward, and
/// tension allocation. Fractional filters make the system stiff: use rosenbrock4.
ClosedLoopTrajectory simulateClosedLoop(const ClosedLoopScenario& scenario);

/// Continuous mode as an ODE in x = [q, qd, controller states] (what simulateClosedLoop
/// integrates): right-hand side, Jacobian (the law's exact derivatives and central
/// differences of the plant), and the model-range check. Sets x0 to the initial state.
/// The system holds a copy of the scenario and its own workspace: call it from one thread at a time.
OdeSystem closedLoopOde(const ClosedLoopScenario& scenario, Eigen::VectorXd& x0);

/// The time series of timeSeries() plus theta<k>_d [rad] (the reference's, if any) and u<k> [N].
Table closedLoopSeries(const ClosedLoopScenario& scenario, const ClosedLoopTrajectory& trajectory);

/// summarize() of a closed loop: never `conservative` (the controller does work).
RunSummary summarize(const ClosedLoopScenario& scenario, const Table& series);

}  // namespace cdcr
