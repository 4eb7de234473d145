// Joint-space feedback controllers, one per module (paper Eq. 17):
//     u_k = K_P e_k + K_I D^{-lambda} e_k + K_D D^{mu} e_k,   e_k = theta_k,d - theta_k,
// u_k a differential cable tension [N] (gains in N/rad, N/(rad s), N s/rad), mapped to
// non-negative cable tensions by the TensionAllocator.
//
// This file holds the immutable description (gains and options); controller memory lives
// in the closed-loop state (continuous mode: the controller states are integrated with the
// plant, as in a MATLAB ode run), so one description serves any number of runs.
//
// Continuous mode:
//   integral  lambda = 1: an exact integrator; 0 < lambda < 1: Oustaloup's s^-lambda on e;
//             1 < lambda < 2: an exact integrator followed by Oustaloup's s^(1-lambda)
//   derivative mu = 1: de/dt exactly (= -dtheta/dt for a constant set-point, from the state);
//             otherwise D^mu e = D^(mu-1) (de/dt): Oustaloup's s^(mu-1) on the exact de/dt,
//             which is proper for every mu in (0, 2) (a fractional integral for mu < 1)
// so FOPID(lambda = mu = 1) is the integer PID by construction, and the fractional filters
// are band-limited to `fractional` (fractional.hpp; default [1e-3, 1e6] rad/s, order 5).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "cdcr/control/allocation.hpp"
#include "cdcr/control/fractional.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

/// The gains of one module's controller.
struct PidGains {
  double kp = 0.0;      ///< K_P [N/rad]
  double ki = 0.0;      ///< K_I [N/(rad s)]
  double kd = 0.0;      ///< K_D [N s/rad]
  double lambda = 1.0;  ///< integral order (1: integer PID)
  double mu = 1.0;      ///< derivative order (1: integer PID)
};

struct ControllerSpec {
  std::string name = "PID";
  std::vector<PidGains> modules;  ///< one per module
  /// D term on the measurement (-K_D dtheta/dt; no kick at set-point steps) or on the
  /// error (K_D de/dt). For a constant set-point they agree.
  bool derivative_on_measurement = true;
  /// Time constant T_f of a first-order filter 1/(T_f s + 1) on the D term [s]; 0: none.
  /// Sampled mode uses its exact discretisation y_n = a y_{n-1} + (1 - a) D_n, a = exp(-T_s/T_f).
  double derivative_filter = 0.0;
  double u_min = -std::numeric_limits<double>::infinity();  ///< output limits [N]
  double u_max = std::numeric_limits<double>::infinity();
  /// Add the static feedforward tau_ff = K(theta_d), the generalized force that holds the
  /// set-point at equilibrium, to the feedback (docs/conventions.md, "The Fig. 15 set-point task":
  /// report with and without).
  bool feedforward = false;
  AllocationOptions allocation;
  OustaloupOptions fractional;  ///< band and order of the fractional operators (continuous mode)
  /// Sampled mode when > 0: the controller runs every sample_time [s] on the measured angles
  /// and its output is held (zero-order hold) until the next sample. The integral is a
  /// running sum Ts sum e (lambda = 1) or a Grunwald-Letnikov sum (lambda != 1), the derivative
  /// a backward difference (mu = 1) or a GL sum (mu != 1), each GL sum over the last
  /// `gl_memory` samples. 0: continuous mode.
  double sample_time = 0.0;
  /// Memory of the sampled GL sums [samples]: 0 (default) the whole run, the exact GL sums;
  /// > 0 the last gl_memory samples only (the short-memory principle: fine for derivatives,
  /// but it cuts a fractional integral short, which the run's summary then warns about;
  /// docs/fractional.md).
  int gl_memory = 0;
  /// Sampled mode: realise the fractional terms by the ZOH-discretised Oustaloup filters of
  /// `fractional` instead of GL sums.
  bool sampled_oustaloup = false;
  /// Throws std::invalid_argument naming the field; `nq` is the robot's module count.
  void validate(int nq) const;
};

/// The paper's Table 2 gains (equal for both modules): "PID", "OPID" or "FOPID".
ControllerSpec paperController(const std::string& name, int nq = 2);

}  // namespace cdcr
