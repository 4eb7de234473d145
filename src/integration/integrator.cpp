#include "cdcr/integration/integrator.hpp"

#include "cdcr/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
// Before odeint: the Eigen LU behind its Rosenbrock stepper.
#include "ublas_lu_eigen.hpp"
// clang-format off
#include <boost/numeric/odeint.hpp>
// clang-format on
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

namespace cdcr {
namespace odeint = boost::numeric::odeint;
namespace ublas = boost::numeric::ublas;

std::string toString(IntegrationMethod m) {
  switch (m) {
    case IntegrationMethod::Dopri5: return "dopri5";
    case IntegrationMethod::Rk4: return "rk4";
    case IntegrationMethod::Rosenbrock4: return "rosenbrock4";
    case IntegrationMethod::BulirschStoer: return "bulirsch_stoer";
  }
  return "?";
}

IntegrationMethod parseIntegrationMethod(const std::string& name) {
  if (name == "dopri5") return IntegrationMethod::Dopri5;
  if (name == "rk4") return IntegrationMethod::Rk4;
  if (name == "rosenbrock4") return IntegrationMethod::Rosenbrock4;
  if (name == "bulirsch_stoer") return IntegrationMethod::BulirschStoer;
  throw InvalidParameter(
      fmt::format("unknown integration method '{}' (expected dopri5, rk4, bulirsch_stoer or rosenbrock4)", name));
}

void IntegratorOptions::validate() const {
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || !(v > 0)) throw InvalidParameter(name, fmt::format("must be a finite number > 0, got {}", v));
  };
  positive("rtol", rtol);
  positive("atol", atol);
  positive("step", step);
  if (max_steps < 1) throw InvalidParameter("max_steps", fmt::format("must be >= 1, got {}", max_steps));
}

namespace {

// A state counts as diverged once any component is non-finite or beyond 1e100 in size
// (no physical state of these models is anywhere near; it stops a blow-up before overflow).
bool finite(const double* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::abs(x[i]) < 1e100)) return false;
  return true;
}

// Counts evaluations and adapts the system to odeint's state types. Inside a segment that
// ends at an input jump the right-hand side is evaluated at most at t_max = the double just
// below the segment's end, so a stage at the end of a landing step sees the input's value
// before the jump, not after it.
struct Counter {
  const OdeSystem& sys;
  IntegrationStats& stats;
  double t_max = std::numeric_limits<double>::infinity();
  void operator()(const std::vector<double>& x, std::vector<double>& dx, double t) const {
    ++stats.rhs_evaluations;
    sys.rhs(std::min(t, t_max), Eigen::Map<const Eigen::VectorXd>(x.data(), sys.dim), Eigen::Map<Eigen::VectorXd>(dx.data(), sys.dim));
  }
  void operator()(const ublas::vector<double>& x, ublas::vector<double>& dx, double t) const {
    ++stats.rhs_evaluations;
    sys.rhs(std::min(t, t_max), Eigen::Map<const Eigen::VectorXd>(&x[0], sys.dim), Eigen::Map<Eigen::VectorXd>(&dx[0], sys.dim));
  }
};

// df/dx and df/dt for Rosenbrock: analytic df/dx when the system has one, else central
// differences; df/dt always by central differences (the system is smooth inside a segment).
struct JacobianOf {
  const OdeSystem& sys;
  IntegrationStats& stats;
  double ta, tb;  // the current segment: df/dt must not look across an input jump at its ends
  void operator()(const ublas::vector<double>& x, ublas::matrix<double>& J, double t, ublas::vector<double>& dfdt) const {
    ++stats.jacobian_evaluations;
    const int n = sys.dim;
    Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(&x[0], n), fp(n), fm(n);
    auto f = [&](double tt, const Eigen::VectorXd& xx, Eigen::VectorXd& out) {
      ++stats.rhs_evaluations;
      sys.rhs(tt, xx, out);
    };
    Eigen::MatrixXd Je(n, n);
    if (sys.jacobian) {
      sys.jacobian(t, xv, Je);
    } else {
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(xv[j]));
        const double xj = xv[j];
        xv[j] = xj + h;
        f(t, xv, fp);
        xv[j] = xj - h;
        f(t, xv, fm);
        xv[j] = xj;
        Je.col(j) = (fp - fm) / (2 * h);
      }
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) J(i, j) = Je(i, j);
    const double ht = 1e-7 * std::max(1.0, std::abs(t));
    const double t_hi = std::min(t + ht, std::nextafter(tb, ta)), t_lo = std::max(t - ht, ta);  // one-sided at the ends
    f(t_hi, xv, fp);
    f(t_lo, xv, fm);
    for (int i = 0; i < n; ++i) dfdt[i] = (fp[i] - fm[i]) / (t_hi - t_lo);
  }
};

// Boost 1.74's default_rosenbrock_coefficients (Hairer & Wanner's RODAS) carry d4 = +0.0362;
// RODAS has gamma_4 = -0.0362 (rodas.f: D4 = -0.3620000000000023D-01). d_i multiplies
// df/dt, so autonomous problems never notice; with time-dependent forcing the wrong sign
// costs an order: on x'' = -100 x - 2 x' + sin 30t + t^2 over 0.2 s at rtol 1e-6 odeint's
// coefficients take 388 steps and miss by 1.7e-6, these take 64 and miss by 4.5e-11
// (tests/integration/integrator_test.cpp). The other coefficients are odeint's.
struct RodasCoefficients : odeint::default_rosenbrock_coefficients<double> {
  const double d4 = -0.3620000000000023e-01;
};

// odeint's Rosenbrock step-size controller with its memory (first step, last error and step,
// last rejection) reset to that of a newly built one.
template <class Stepper>
struct ResettableRosenbrockController : odeint::rosenbrock4_controller<Stepper> {
  using odeint::rosenbrock4_controller<Stepper>::rosenbrock4_controller;
  void reset() {
    this->m_first_step = true;
    this->m_err_old = 0.0;
    this->m_dt_old = 0.0;
    this->m_last_rejected = false;
  }
};

struct Grid {
  const std::vector<double>& times;
  const Observer& observer;
  std::size_t next = 1;  // index 0 is delivered before integrating
  Eigen::VectorXd buffer;
  const OdeSystem* system = nullptr;
  // The system's own validity test after an accepted step; false (with `why`) ends the run.
  bool valid(double t, const double* x, std::size_t n, double& t_fail, std::string& why) const {
    if (!system || !system->check) return true;
    std::string m = system->check(t, Eigen::Map<const Eigen::VectorXd>(x, static_cast<Eigen::Index>(n)));
    if (m.empty()) return true;
    t_fail = t;
    why = std::move(m);
    return false;
  }
};

// Runs a dense-output stepper over [ta, tb], delivering grid points as it passes them.
// Returns false (with `why`) if the state became non-finite or a limit was hit.
template <class Dense, class Sys, class State>
bool runDense(Dense& stepper, Sys sys, State& x, double ta, double tb, const IntegratorOptions& opt,
              IntegrationStats& stats, Grid& grid, double& t_fail, std::string& why) {
  stepper.initialize(x, ta, std::min(opt.step, tb - ta));
  State xo = x;
  // A step aimed at tb can land a few ulp short of it (t + (tb - t) rounds): that is tb.
  const double t_eps = 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(tb));
  while (true) {
    const bool at_end = stepper.current_time() >= tb - t_eps;
    // Deliver every grid point inside the last step.
    while (grid.next < grid.times.size() && grid.times[grid.next] <= (at_end ? tb : stepper.current_time())) {
      stepper.calc_state(grid.times[grid.next], xo);
      grid.buffer = Eigen::Map<const Eigen::VectorXd>(&xo[0], static_cast<Eigen::Index>(x.size()));
      grid.observer(grid.next, grid.times[grid.next], grid.buffer);
      ++grid.next;
    }
    if (at_end) break;
    // Never step across tb: the right-hand side may jump there.
    const double t = stepper.current_time();
    const bool landing = t + stepper.current_time_step() > tb;
    if (landing) {
      const State here = stepper.current_state();  // copy: initialize() overwrites it
      stepper.initialize(here, t, tb - t);
    }
    try {
      stepper.do_step(sys);
    } catch (const odeint::odeint_error& e) {
      t_fail = stepper.current_time();
      why = fmt::format("step size control failed at t = {} s: {}", t_fail, e.what());
      return false;
    }
    ++stats.steps;
    const State& xs = stepper.current_state();
    if (!finite(&xs[0], xs.size())) {
      t_fail = stepper.current_time();
      why = fmt::format("state became non-finite at t = {} s", t_fail);
      return false;
    }
    if (!grid.valid(stepper.current_time(), &xs[0], xs.size(), t_fail, why)) return false;
    // The step actually taken (a landing step may legitimately be short).
    const double taken = stepper.current_time() - t;
    if (!landing && taken < 1e-14 * std::max(1.0, std::abs(t))) {
      t_fail = stepper.current_time();
      why = fmt::format("step size underflow ({} s) at t = {} s", taken, t_fail);
      return false;
    }
    if (stats.steps > opt.max_steps) {
      t_fail = stepper.current_time();
      why = fmt::format("step limit of {} steps reached at t = {} s", opt.max_steps, t_fail);
      return false;
    }
  }
  // Continue the next segment from the exact state at tb.
  stepper.calc_state(tb, xo);
  x = xo;
  return true;
}

bool runRk4(odeint::runge_kutta4<std::vector<double>>& rk4, const Counter& sys, std::vector<double>& x, double ta, double tb,
            const IntegratorOptions& opt, IntegrationStats& stats, Grid& grid, double& t_fail, std::string& why) {
  double t = ta;
  while (t < tb) {
    // Next stop: the next grid point or tb; the step divides that interval exactly.
    double stop = tb;
    if (grid.next < grid.times.size()) stop = std::min(stop, grid.times[grid.next]);
    const long m = std::max(1L, static_cast<long>(std::ceil((stop - t) / opt.step - 1e-9)));
    const double h = (stop - t) / m;
    for (long i = 0; i < m; ++i) {
      rk4.do_step(sys, x, t, h);
      t = (i + 1 == m) ? stop : t + h;
      ++stats.steps;
      if (!finite(x.data(), x.size())) {
        t_fail = t;
        why = fmt::format("state became non-finite at t = {} s", t);
        return false;
      }
      if (!grid.valid(t, x.data(), x.size(), t_fail, why)) return false;
      if (stats.steps > opt.max_steps) {
        t_fail = t;
        why = fmt::format("step limit of {} steps reached at t = {} s", opt.max_steps, t);
        return false;
      }
    }
    if (grid.next < grid.times.size() && grid.times[grid.next] == stop) {
      grid.buffer = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
      grid.observer(grid.next, stop, grid.buffer);
      ++grid.next;
    }
  }
  return true;
}

}  // namespace

// The steppers and state buffers of one Integrator, kept between runs.
struct Integrator::Steppers {
  using Dopri5 = decltype(odeint::make_dense_output(1.0, 1.0, odeint::runge_kutta_dopri5<std::vector<double>>()));
  // The controller is held outside the dense-output stepper (odeint takes it by reference
  // wrapper) so that its step-size memory can be reset at the start of every segment.
  using RosenbrockController = ResettableRosenbrockController<odeint::rosenbrock4<double, RodasCoefficients>>;
  using Rosenbrock = odeint::rosenbrock4_dense_output<std::reference_wrapper<RosenbrockController>>;
  using BulirschStoer = odeint::bulirsch_stoer_dense_out<std::vector<double>>;

  Steppers(const OdeSystem& system, const IntegratorOptions& o)
      : rosenbrock_controller(o.atol, o.rtol), xu(system.dim), buffer(system.dim) {
    switch (o.method) {
      case IntegrationMethod::Dopri5:
        dopri5.emplace(odeint::make_dense_output(o.atol, o.rtol, odeint::runge_kutta_dopri5<std::vector<double>>()));
        break;
      case IntegrationMethod::Rosenbrock4: rosenbrock.emplace(std::ref(rosenbrock_controller)); break;
      case IntegrationMethod::BulirschStoer:
      case IntegrationMethod::Rk4: break;
    }
  }
  std::optional<Dopri5> dopri5;
  RosenbrockController rosenbrock_controller;
  std::optional<Rosenbrock> rosenbrock;
  std::optional<BulirschStoer> bulirsch_stoer;  // rebuilt for every segment
  odeint::runge_kutta4<std::vector<double>> rk4;
  std::vector<double> xs, sorted, ends;
  ublas::vector<double> xu;
  Eigen::VectorXd buffer;  // the observer's argument
};

Integrator::Integrator(const OdeSystem& system, const IntegratorOptions& options) : system_(system), options_(options) {
  options_.validate();
  steppers_ = std::make_unique<Steppers>(system_, options_);
}

Integrator::~Integrator() = default;

IntegrationResult integrate(const OdeSystem& system, const Eigen::VectorXd& x0, const std::vector<double>& times,
                            const IntegratorOptions& options, const Observer& observer, std::vector<double> breakpoints) {
  Integrator integrator(system, options);
  return integrator.run(x0, times, observer, breakpoints);
}

IntegrationResult Integrator::run(const Eigen::VectorXd& x0, const std::vector<double>& times, const Observer& observer,
                                  const std::vector<double>& breakpoints) {
  const OdeSystem& system = system_;
  const IntegratorOptions& options = options_;
  Steppers& st = *steppers_;
  if (x0.size() != system.dim)
    throw std::invalid_argument(fmt::format("x0: expected {} values, got {}", system.dim, x0.size()));
  if (times.empty()) throw std::invalid_argument("times: the output grid is empty");
  for (std::size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) throw std::invalid_argument("times: the output grid must increase strictly");

  IntegrationResult result;
  const auto start = std::chrono::steady_clock::now();
  Grid grid{times, observer, 1, std::move(st.buffer), &system};
  observer(0, times.front(), x0);
  result.outputs = 1;

  // Segments between the breakpoints that fall strictly inside the grid's span.
  const double t0 = times.front(), t1 = times.back();
  st.sorted = breakpoints;
  std::sort(st.sorted.begin(), st.sorted.end());
  std::vector<double>& ends = st.ends;
  ends.clear();
  for (double b : st.sorted)
    if (b > t0 && b < t1 && (ends.empty() || b > ends.back())) ends.push_back(b);
  ends.push_back(t1);

  Counter counter{system, result.stats};
  std::vector<double>& xs = st.xs;
  xs.assign(x0.data(), x0.data() + x0.size());
  ublas::vector<double>& xu = st.xu;
  for (int i = 0; i < system.dim; ++i) xu[i] = x0[i];
  double ta = t0, t_fail = t0;
  bool ok = times.size() == 1 || finite(x0.data(), x0.size());
  if (!ok) result.message = "initial state is not finite (or above 1e100)";
  for (std::size_t s = 0; ok && s < ends.size() && times.size() > 1; ++s) {
    const double tb = ends[s];
    counter.t_max = std::nextafter(tb, ta);
    switch (options.method) {
      case IntegrationMethod::Dopri5:
        // initialize() (in runDense) is a complete restart: the controlled FSAL stepper keeps no
        // step-size memory and the dense output recomputes the derivative.
        ok = runDense(*st.dopri5, counter, xs, ta, tb, options, result.stats, grid, t_fail, result.message);
        break;
      case IntegrationMethod::Rosenbrock4:
        st.rosenbrock_controller.reset();
        ok = runDense(*st.rosenbrock, std::make_pair(counter, JacobianOf{system, result.stats, ta, tb}), xu, ta, tb, options,
                      result.stats, grid, t_fail, result.message);
        break;
      case IntegrationMethod::BulirschStoer:
        st.bulirsch_stoer.emplace(options.atol, options.rtol);
        ok = runDense(*st.bulirsch_stoer, counter, xs, ta, tb, options, result.stats, grid, t_fail, result.message);
        break;
      case IntegrationMethod::Rk4:
        ok = runRk4(st.rk4, counter, xs, ta, tb, options, result.stats, grid, t_fail, result.message);
        break;
    }
    ta = tb;
  }
  st.buffer = std::move(grid.buffer);
  result.outputs = grid.next;
  result.status = ok ? IntegrationStatus::Ok : IntegrationStatus::Diverged;
  result.end_time = ok ? t1 : t_fail;
  result.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace cdcr
