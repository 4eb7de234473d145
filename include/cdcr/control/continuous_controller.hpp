// One module's Eq. (17) in continuous mode, as the closed loop integrates it: the controller
// states live in the loop's state vector x = [q, qd, controller states] and this file gives
// their rates, the output u and the exact derivatives of both (the sampled counterpart is
// sampled_controller.hpp; the operators themselves are in fractional.hpp).
//
//   integral    lambda = 1: an exact integrator z' = e; 0 < lambda < 1: Oustaloup's s^-lambda
//               on e; 1 < lambda < 2: an exact integrator followed by Oustaloup's s^(1-lambda)
//   derivative  mu = 1: de/dt exactly; otherwise Oustaloup's s^(mu-1) on the exact de/dt
//   filter      optional first-order low-pass w' = (D - w) / T_f on the D term
//   limits      u = clamp(raw, u_min, u_max); conditional integration: every integral state
//               is held while the output is clipped and the error pushes it further in
//
// The law is linear between the kinks of the limits and of the anti-windup switch, so
// lawJacobian is exact wherever law() was last evaluated. law() allocates nothing.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cdcr/control/controller.hpp"
#include "cdcr/control/fractional.hpp"

namespace cdcr {

/// One module's continuous law: which operators are exact and which are Oustaloup filters,
/// and where its states sit in the controller state vector.
struct ModuleLaw {
  PidGains g;
  bool exact_integrator = false;   ///< lambda >= 1: z' = e
  bool integral_filter = false;    ///< lambda != 1: Oustaloup on e (lambda < 1) or on z (lambda > 1)
  bool derivative_filter = false;  ///< mu != 1: Oustaloup s^(mu-1) on de/dt
  StateSpace fi, fd;               ///< the integral's and the derivative's filters
  double tf = 0.0;                 ///< derivative low-pass time constant [s] (0: none); one state, last
  int offset = 0;                  ///< first state of this module in the controller state vector
  int integral_states() const { return (exact_integrator ? 1 : 0) + (integral_filter ? fi.states() : 0); }
  int states() const { return integral_states() + (derivative_filter ? fd.states() : 0) + (tf > 0 ? 1 : 0); }
};

/// One ModuleLaw per module of `controller`, states laid out module after module.
std::vector<ModuleLaw> buildLaws(const ControllerSpec& controller);

/// The number of controller states of `laws` (the sum of their states()).
int controllerStates(const std::vector<ModuleLaw>& laws);

/// The law at one state: u after limits, whether it saturated, the controller state rates
/// and the integral term I (for the record).
struct LawOutput {
  LawOutput() = default;
  /// Sized for `modules` modules and `states` controller states.
  LawOutput(int modules, int states);
  Eigen::VectorXd u;                ///< output after limits [N]
  Eigen::VectorXd integral;         ///< the integral term D^-lambda e [rad s^lambda]
  Eigen::VectorXd cdot;             ///< controller state rates
  bool saturated = false;           ///< some module's output was clipped
  std::vector<char> clipped, held;  ///< per module: output clipped; integral states held
};

/// Evaluates Eq. (17) for every module: e = theta_d - theta [rad], edot the signal the D term
/// differentiates exactly [rad/s], cs the controller states. `out` must be sized (LawOutput's
/// sizing constructor). Output limits and conditional integration from `controller`.
void law(const ControllerSpec& controller, const std::vector<ModuleLaw>& laws, const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
         const Eigen::Ref<const Eigen::VectorXd>& cs, LawOutput& out);

/// The derivatives of law() at the point it was last evaluated (its clip and hold flags in
/// `lo`): du, n x (2n + ns), and dc, ns x (2n + ns), over the inputs (e, edot, controller
/// states).
void lawJacobian(const std::vector<ModuleLaw>& laws, const LawOutput& lo, Eigen::Ref<Eigen::MatrixXd> du, Eigen::Ref<Eigen::MatrixXd> dc);

}  // namespace cdcr
