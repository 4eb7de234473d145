// Time integration of x' = f(t, x) with Boost.Odeint, output on a fixed time grid that is
// independent of the integrator's internal steps.
//
//   dopri5       adaptive Dormand-Prince 5(4) with dense output (default; what MATLAB's ode45 is)
//   rk4          classical fixed-step Runge-Kutta 4; the step is shortened so that it divides
//                the output interval exactly
//   bulirsch_stoer  adaptive-order Bulirsch-Stoer extrapolation with dense output: fewest
//                right-hand-side evaluations at tight tolerances on smooth problems
//   rosenbrock4  adaptive linearly implicit Rosenbrock 4(3) with dense output, for stiff
//                systems (e.g. the paper's stiff closed loops); Jacobian analytic if given,
//                else by central finite differences
//   generalized_alpha  implicit first-order generalized-alpha (Jansen, Whiting & Hulbert 2000),
//                second order, unconditionally stable, with numerical damping of the modes a
//                step cannot resolve (spectral radius rho_inf at infinite step); fixed steps
//                that divide the output interval, as rk4. For structures discretised finely
//                (the pcc model at many segments), whose highest modes are artefacts of the
//                resolution and would force any accurate explicit method to steps below 1e-6 s
//
// A step that produces a non-finite state, or an integrator that cannot make progress,
// ends the run with status Diverged and the time it happened; it never throws or writes NaN.
#pragma once

#include "cdcr/eigen_abi.hpp"  // the Eigen configuration check (before any other Eigen header)
#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cdcr {

enum class IntegrationMethod { Dopri5, Rk4, Rosenbrock4, BulirschStoer, GeneralizedAlpha };

/// "dopri5" etc. <-> enum; parseIntegrationMethod throws std::invalid_argument listing the names.
std::string toString(IntegrationMethod m);
IntegrationMethod parseIntegrationMethod(const std::string& name);

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::Dopri5;
  double rtol = 1e-10;  ///< relative tolerance of the adaptive methods [-]
  double atol = 1e-12;  ///< absolute tolerance of the adaptive methods, and of generalized_alpha's Newton iteration [state units]
  double step = 1e-5;   ///< rk4, generalized_alpha: maximum fixed step; adaptive: initial step [s]
  /// generalized_alpha: spectral radius at infinite step, in [0, 1]: 1 keeps every mode
  /// (no numerical damping, the trapezoidal rule), 0 annihilates unresolved modes in one step [-]
  double rho_inf = 0.5;
  long max_steps = 20'000'000;  ///< a run that needs more steps ends as Diverged (at most limits::kIntegratorSteps)
  /// Optional stop request (e.g. set by a signal handler): once true, the run ends after the
  /// current step with status Interrupted. Not owned; not part of a scenario file.
  const std::atomic<bool>* stop = nullptr;
  /// Throws std::invalid_argument naming the bad option and value.
  void validate() const;
};

/// An ODE x' = f(t, x) of fixed dimension. `jacobian` (optional) writes df/dx.
struct OdeSystem {
  using Vec = Eigen::Ref<const Eigen::VectorXd>;
  using VecOut = Eigen::Ref<Eigen::VectorXd>;
  int dim = 0;
  std::function<void(double t, Vec x, VecOut dxdt)> rhs;
  std::function<void(double t, Vec x, Eigen::Ref<Eigen::MatrixXd> dfdx)> jacobian;
  /// Optional validity test after every accepted step: a non-empty message ends the run as
  /// Diverged with that message (e.g. a state outside the model's range).
  std::function<std::string(double t, Vec x)> check;
};

/// Ok: reached the end. Diverged: a non-finite state, a failed step-size control, the step
/// limit or the system's own check. Interrupted: IntegratorOptions::stop was set.
enum class IntegrationStatus { Ok, Diverged, Interrupted };

struct IntegrationStats {
  long steps = 0;            ///< accepted steps
  long rhs_evaluations = 0;  ///< calls of f (including those for finite-difference Jacobians)
  long jacobian_evaluations = 0;
  double wall_time = 0.0;  ///< [s]
};

struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::Ok;
  double end_time = 0.0;    ///< time reached: the last grid time on Ok, the failure (or stop) time otherwise [s]
  std::string message;      ///< why it diverged or stopped
  std::size_t outputs = 0;  ///< grid points delivered to the observer
  IntegrationStats stats;
};

/// Called at every output grid point with its index, time and the state there.
using Observer = std::function<void(std::size_t, double, const Eigen::VectorXd&)>;

/// Integrates from x0 at times.front() through the increasing output grid `times`,
/// calling observer(i, times[i], x) at every grid point (i = 0 gives x0). `breakpoints`
/// are times where the right-hand side jumps (input steps): the integrator restarts there
/// instead of stepping across the discontinuity. Statistics accumulate over all segments.
IntegrationResult integrate(const OdeSystem& system, const Eigen::VectorXd& x0, const std::vector<double>& times,
                            const IntegratorOptions& options,
                            const std::function<void(std::size_t, double, const Eigen::VectorXd&)>& observer,
                            const std::vector<double>& breakpoints = {});

/// integrate() as an object that keeps its stepper and buffers from one run to the next, for
/// callers that integrate one system over many short intervals (the sampled closed loop
/// restarts at every sample). Every run() and every segment between breakpoints starts the
/// stepper exactly as a freshly built one (Bulirsch-Stoer: a fresh one, its order control
/// cannot be reset), so the numbers are those of integrate(); generalized_alpha alone keeps
/// its Newton iteration matrix, so its numbers agree with integrate()'s to the iteration's
/// tolerance (rtol, atol). Holds a reference to `system`.
class Integrator {
 public:
  /// Throws std::invalid_argument for invalid options (IntegratorOptions::validate).
  Integrator(const OdeSystem& system, const IntegratorOptions& options);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// As integrate(system, x0, times, options, observer, breakpoints).
  IntegrationResult run(const Eigen::VectorXd& x0, const std::vector<double>& times, const Observer& observer,
                        const std::vector<double>& breakpoints = {});

 private:
  struct Steppers;
  const OdeSystem& system_;
  IntegratorOptions options_;
  std::unique_ptr<Steppers> steppers_;
};

}  // namespace cdcr
