// Performance metrics of a closed-loop set-point run. Integrals by the
// trapezoidal rule over the output samples; e_k = theta_k,d - theta_k.
//
// Sums over modules: IAE = sum_k int |e_k| dt [rad s], ISE = sum_k int e_k^2 dt [rad^2 s],
// ITAE = sum_k int t |e_k| dt [rad s^2], ITSE = sum_k int t e_k^2 dt [rad^2 s^2], control_effort = sum_k int u_k^2 dt [N^2 s].
// Over the modules whose set-point differs from their initial angle ("active"), the worst:
// overshoot [%] of the step theta_d - theta(0); rise_time [s] from 10 % to 90 % of it;
// settling_time [s], the last time |e| leaves 2 % of it (NaN if it never settles within
// the run, 0 if it never leaves); steady_state_error [rad] = max_k |e_k| at the end (all
// modules); peak_tension [N] = max over cables and time.
#pragma once

#include <string>

#include "cdcr/simulation/closed_loop.hpp"

namespace cdcr {

/// How a scored closed-loop run ended: integrated to the end, diverged (integration.status),
/// or failed (an error, e.g. an order the fractional operators reject, or a non-finite cost),
/// or interrupted (a stop request, e.g. a signal, ended it early).
/// The files say "ok", "diverged", "failed", "interrupted" (io/status.hpp).
enum class RunStatus { Ok, Diverged, Failed, Interrupted };

struct ControlMetrics {
  double iae = 0, ise = 0, itae = 0, itse = 0;
  double overshoot = 0;           ///< [%]
  double rise_time = 0;           ///< [s] (NaN if 90 % is never reached)
  double settling_time = 0;       ///< [s] (NaN if it has not settled by the end)
  double steady_state_error = 0;  ///< [rad]
  double peak_tension = 0;        ///< [N]
  double control_effort = 0;      ///< [N^2 s]
};

ControlMetrics controlMetrics(const ClosedLoopScenario& scenario, const ClosedLoopTrajectory& trajectory);

}  // namespace cdcr
