// Closed-loop simulation: the robot under a feedback controller holding a set-point
// (paper Sec. 5.4, Fig. 15), controller states integrated with the plant (continuous mode).
#pragma once

#include <Eigen/Core>

#include "cdcr/control/controller.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace cdcr {

struct ClosedLoopScenario {
  Scenario plant;            ///< robot, initial state, duration, output grid, integrator (no open-loop inputs)
  ControllerSpec controller;
  Eigen::VectorXd setpoint;  ///< theta_d [rad], constant
  void validate() const;
};

struct ClosedLoopTrajectory {
  Trajectory plant;          ///< t, q, qd and the applied tensions F
  Eigen::MatrixXd integral;  ///< samples x N: the integral term D^-lambda e [rad s^lambda]
  Eigen::MatrixXd u;         ///< samples x N: controller output after limits [N]
  bool saturated = false;    ///< the output limits or the allocation clipped at some sample
};

/// Integrates [q, dq, controller states] with the (FO)PID law of controller.hpp, output
/// limits with conditional integration (anti-windup), optional static feedforward, and
/// tension allocation. Fractional filters make the system stiff: use rosenbrock4.
ClosedLoopTrajectory simulateClosedLoop(const ClosedLoopScenario& scenario);

/// Continuous mode as an ODE in x = [q, dq, controller states] (what simulateClosedLoop
/// integrates): right-hand side, Jacobian (the law's exact derivatives and central
/// differences of the plant), and the model-range check. Sets x0 to the initial state.
/// The system holds a copy of the scenario and its own workspace: call it from one thread at a time.
OdeSystem closedLoopOde(const ClosedLoopScenario& scenario, Eigen::VectorXd& x0);

/// The time series of timeSeries() plus theta<k>_d [rad] and u<k> [N].
Table closedLoopSeries(const ClosedLoopScenario& scenario, const ClosedLoopTrajectory& trajectory);

/// summarize() of a closed loop: never `conservative` (the controller does work).
RunSummary summarize(const ClosedLoopScenario& scenario, const Table& series);

}  // namespace cdcr
