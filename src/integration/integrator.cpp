#include "cdcr/integration/integrator.hpp"

#include "cdcr/errors.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include "cdcr/model/limits.hpp"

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
    case IntegrationMethod::GeneralizedAlpha: return "generalized_alpha";
  }
  return "?";
}

IntegrationMethod parseIntegrationMethod(const std::string& name) {
  if (name == "dopri5") return IntegrationMethod::Dopri5;
  if (name == "rk4") return IntegrationMethod::Rk4;
  if (name == "rosenbrock4") return IntegrationMethod::Rosenbrock4;
  if (name == "bulirsch_stoer") return IntegrationMethod::BulirschStoer;
  if (name == "generalized_alpha") return IntegrationMethod::GeneralizedAlpha;
  throw InvalidParameter(
      fmt::format("unknown integration method '{}' (expected dopri5, rk4, bulirsch_stoer, rosenbrock4 or generalized_alpha)", name));
}

void IntegratorOptions::validate() const {
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || !(v > 0)) throw InvalidParameter(name, fmt::format("must be a finite number > 0, got {}", v));
  };
  positive("rtol", rtol);
  positive("atol", atol);
  positive("step", step);
  if (max_steps < 1) throw InvalidParameter("max_steps", fmt::format("must be >= 1, got {}", max_steps));
  if (!(rho_inf >= 0 && rho_inf <= 1)) throw InvalidParameter("rho_inf", fmt::format("must be in [0, 1], got {}", rho_inf));
  limits::require("max_steps", static_cast<double>(max_steps), static_cast<double>(limits::kIntegratorSteps), "the step budget");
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

// df/dx of the system at (t, x): analytic when it has one, else central differences.
void systemJacobian(const OdeSystem& sys, IntegrationStats& stats, double t, Eigen::VectorXd& x, Eigen::VectorXd& fp, Eigen::VectorXd& fm,
                    Eigen::MatrixXd& J) {
  ++stats.jacobian_evaluations;
  if (sys.jacobian) {
    sys.jacobian(t, x, J);
    return;
  }
  for (int j = 0; j < sys.dim; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    const double xj = x[j];
    x[j] = xj + h;
    ++stats.rhs_evaluations;
    sys.rhs(t, x, fp);
    x[j] = xj - h;
    ++stats.rhs_evaluations;
    sys.rhs(t, x, fm);
    x[j] = xj;
    J.col(j) = (fp - fm) / (2 * h);
  }
}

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
  bool interrupted = false;  // IntegratorOptions::stop ended the run
  // The system's own validity test after an accepted step; false (with `why`) ends the run.
  bool valid(double t, const double* x, std::size_t n, double& t_fail, std::string& why) const {
    if (!system || !system->check) return true;
    std::string m = system->check(t, Eigen::Map<const Eigen::VectorXd>(x, static_cast<Eigen::Index>(n)));
    if (m.empty()) return true;
    t_fail = t;
    why = std::move(m);
    return false;
  }
  // True (with `why`) once IntegratorOptions::stop asks the run to end.
  bool stopRequested(const IntegratorOptions& opt, double t, double& t_fail, std::string& why) {
    if (!opt.stop || !opt.stop->load(std::memory_order_relaxed)) return false;
    interrupted = true;
    t_fail = t;
    why = fmt::format("interrupted at t = {} s", t);
    return true;
  }
};

const Counter& rhsOf(const Counter& c) { return c; }
template <class J>
const Counter& rhsOf(const std::pair<Counter, J>& p) {
  return p.first;
}

// A segment too short for an adaptive step of its own (an input jump a few ulp after the
// previous one, a duration of 1e-15 s): the steppers' step-size control and dense output are
// undefined there, so one classical RK4 step from ta reaches every grid point inside and tb.
template <class Sys, class State>
bool runShort(Sys sys, State& x, double ta, double tb, IntegrationStats& stats, Grid& grid, double& t_fail, std::string& why) {
  const std::size_t n = x.size();
  std::vector<double> x0(n), xt(n);
  for (std::size_t i = 0; i < n; ++i) x0[i] = x[i];
  odeint::runge_kutta4<std::vector<double>> rk4;
  auto stepTo = [&](double t) {
    xt = x0;
    if (t > ta) rk4.do_step(rhsOf(sys), xt, ta, t - ta);
    ++stats.steps;
    if (!finite(xt.data(), n)) {
      t_fail = t;
      why = fmt::format("state became non-finite at t = {} s", t);
      return false;
    }
    return grid.valid(t, xt.data(), n, t_fail, why);
  };
  while (grid.next < grid.times.size() && grid.times[grid.next] <= tb) {
    const double t = grid.times[grid.next];
    if (!stepTo(t)) return false;
    grid.buffer = Eigen::Map<const Eigen::VectorXd>(xt.data(), static_cast<Eigen::Index>(n));
    grid.observer(grid.next, t, grid.buffer);
    ++grid.next;
  }
  if (!stepTo(tb)) return false;
  for (std::size_t i = 0; i < n; ++i) x[i] = xt[i];
  return true;
}

// Segments shorter than this (relative to max(1, |t|)) take runShort's single step; steps
// shorter than it elsewhere are a step-size underflow.
constexpr double kShortest = 1e-14;

// Runs a dense-output stepper over [ta, tb], delivering grid points as it passes them.
// Returns false (with `why`) if the state became non-finite or a limit was hit.
template <class Dense, class Sys, class State>
bool runDense(Dense& stepper, Sys sys, State& x, double ta, double tb, const IntegratorOptions& opt, IntegrationStats& stats, Grid& grid,
              double& t_fail, std::string& why) {
  if (tb - ta < kShortest * std::max(1.0, std::abs(tb))) return runShort(sys, x, ta, tb, stats, grid, t_fail, why);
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
    if (!landing && taken < kShortest * std::max(1.0, std::abs(t))) {
      t_fail = stepper.current_time();
      why = fmt::format("step size underflow ({} s) at t = {} s", taken, t_fail);
      return false;
    }
    if (stats.steps > opt.max_steps) {
      t_fail = stepper.current_time();
      why = fmt::format("step limit of {} steps reached at t = {} s", opt.max_steps, t_fail);
      return false;
    }
    if (grid.stopRequested(opt, stepper.current_time(), t_fail, why)) return false;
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
    const double steps = std::ceil((stop - t) / opt.step - 1e-9);
    // An interval of more steps than any budget (integrator.max_steps <= 1e9) fails now; this
    // also keeps the cast below defined. Otherwise the step that exceeds the budget is the
    // one that fails, below.
    if (!(steps <= 1e15)) {
      t_fail = t;
      why = fmt::format("step limit of {} steps reached at t = {} s (step {} s)", opt.max_steps, t, opt.step);
      return false;
    }
    const long m = std::max(1L, static_cast<long>(steps));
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
      if (grid.stopRequested(opt, t, t_fail, why)) return false;
    }
    if (grid.next < grid.times.size() && grid.times[grid.next] == stop) {
      grid.buffer = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
      grid.observer(grid.next, stop, grid.buffer);
      ++grid.next;
    }
  }
  return true;
}

// The first-order generalized-alpha method (Jansen, Whiting & Hulbert 2000, Eqs. 2.1-2.3, with
// the parameters of their Eq. 2.20 from the spectral radius at infinity rho_inf):
//   x_{n+1}    = x_n + h [(1 - gamma) v_n + gamma v_{n+1}]
//   v_{n+a_m}  = v_n + a_m (v_{n+1} - v_n),   x_{n+a_f} = x_n + a_f (x_{n+1} - x_n)
//   v_{n+a_m}  = f(t_n + a_f h, x_{n+a_f})
//   a_m = (3 - rho_inf) / (2 (1 + rho_inf)),  a_f = 1 / (1 + rho_inf),  gamma = 1/2 + a_m - a_f,
// second order and unconditionally stable for linear systems; v is the scheme's own rate
// variable, v_0 = f(t_0, x_0). Applied to a mechanical system in first-order form it has the
// accuracy and dissipation of the structural generalized-alpha (Kadapa, Dettmer & Peric 2017).
// The implicit equation for v_{n+1} is solved by a modified Newton method whose iteration
// matrix a_m I - a_f gamma h df/dx is factored once and kept while it converges; a step whose
// iteration fails with a fresh Jacobian is halved.
struct GeneralizedAlpha {
  Eigen::VectorXd x, v, a, xn, xaf, fv, r, da, fp, fm;
  Eigen::MatrixXd J, W;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  double h_lu = -1;    // the step the factorization is for (< 0: none)
  bool fresh = false;  // J was evaluated at the current step's start
  void resize(int n) {
    for (Eigen::VectorXd* w : {&x, &v, &a, &xn, &xaf, &fv, &r, &da, &fp, &fm}) w->resize(n);
    if (J.rows() != n) {
      J.resize(n, n);
      W.resize(n, n);
      h_lu = -1;
    }
  }
};

bool runGeneralizedAlpha(GeneralizedAlpha& ga, const OdeSystem& sys, const Counter& counter, std::vector<double>& xs, double ta, double tb,
                         const IntegratorOptions& opt, IntegrationStats& stats, Grid& grid, double& t_fail, std::string& why) {
  const int n = sys.dim;
  const double rho = opt.rho_inf;
  const double am = 0.5 * (3 - rho) / (1 + rho), af = 1 / (1 + rho), gm = 0.5 + am - af;
  ga.resize(n);
  ga.x = Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
  const auto f = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    ++stats.rhs_evaluations;
    sys.rhs(std::min(t, counter.t_max), x, out);
  };
  // A fresh start at every segment, as the other steppers: the rate variable from f. The
  // iteration matrix is kept from the last segment or run (it only steers the Newton
  // iteration: the step's solution is the same to the iteration's tolerance), so that a loop
  // restarted at every sample does not pay a Jacobian per sample.
  f(ta, ga.x, ga.v);
  ga.fresh = false;
  const auto factor = [&](double t, double h, bool new_jacobian) {
    if (new_jacobian) {
      ga.xaf = ga.x;
      systemJacobian(sys, stats, std::min(t, counter.t_max), ga.xaf, ga.fp, ga.fm, ga.J);
      ga.fresh = true;
    }
    ga.W = -(af * gm * h) * ga.J;
    ga.W.diagonal().array() += am;
    ga.lu.compute(ga.W);
    ga.h_lu = h;
  };
  // One step from (t, x, v) of size h: true and the new x, v if the iteration converged.
  const auto attempt = [&](double t, double h) {
    ga.a = ga.v;  // predictor: the rate held
    double previous = std::numeric_limits<double>::infinity();
    for (int it = 0; it < 12; ++it) {
      ga.xn = ga.x + h * ((1 - gm) * ga.v + gm * ga.a);
      ga.xaf = ga.x + af * (ga.xn - ga.x);
      f(t + af * h, ga.xaf, ga.fv);
      ga.r = (1 - am) * ga.v + am * ga.a - ga.fv;
      ga.da = -ga.lu.solve(ga.r);
      ga.a += ga.da;
      double err = 0;
      for (int i = 0; i < n; ++i)
        err = std::max(err, std::abs(h * gm * ga.da[i]) / (opt.atol + opt.rtol * std::max(std::abs(ga.x[i]), std::abs(ga.xn[i]))));
      if (!std::isfinite(err)) return false;
      if (err <= 1) {
        ga.x += h * ((1 - gm) * ga.v + gm * ga.a);
        ga.v = ga.a;
        ga.fresh = false;
        return true;
      }
      if (it > 1 && err > 0.5 * previous) return false;  // not contracting: a new matrix is due
      previous = err;
    }
    return false;
  };
  // Advances from t by H, halving the step where the iteration fails with a fresh Jacobian.
  const auto advance = [&](double t, double H) {
    double done = 0, h = H;
    while (done < H) {
      h = std::min(h, H - done);
      const double tt = t + done;
      if (h != ga.h_lu) factor(tt, h, !ga.fresh && ga.h_lu < 0);
      bool ok = attempt(tt, h);
      if (!ok && !ga.fresh) {
        factor(tt, h, true);
        ok = attempt(tt, h);
      }
      if (ok) {
        done += h;
        continue;
      }
      h *= 0.5;
      if (h < 1e-14 * std::max(1.0, std::abs(tt))) {
        t_fail = tt;
        why = fmt::format("the implicit iteration failed to converge at t = {} s, down to a step of {} s", tt, 2 * h);
        return false;
      }
    }
    return true;
  };
  double t = ta;
  while (t < tb) {
    double stop = tb;
    if (grid.next < grid.times.size()) stop = std::min(stop, grid.times[grid.next]);
    const long m = std::max(1L, static_cast<long>(std::ceil((stop - t) / opt.step - 1e-9)));
    const double h = (stop - t) / m;
    for (long i = 0; i < m; ++i) {
      const double t_next = (i + 1 == m) ? stop : t + h;
      if (!advance(t, t_next - t)) return false;
      t = t_next;
      ++stats.steps;
      if (!finite(ga.x.data(), static_cast<std::size_t>(n))) {
        t_fail = t;
        why = fmt::format("state became non-finite at t = {} s", t);
        return false;
      }
      if (!grid.valid(t, ga.x.data(), static_cast<std::size_t>(n), t_fail, why)) return false;
      if (stats.steps > opt.max_steps) {
        t_fail = t;
        why = fmt::format("step limit of {} steps reached at t = {} s", opt.max_steps, t);
        return false;
      }
    }
    if (grid.next < grid.times.size() && grid.times[grid.next] == stop) {
      grid.buffer = ga.x;
      grid.observer(grid.next, stop, grid.buffer);
      ++grid.next;
    }
  }
  xs.assign(ga.x.data(), ga.x.data() + n);
  return true;
}

}  // namespace

// The steppers and state buffers of one Integrator, kept between runs.
struct Integrator::Steppers {
  using Dopri5 = decltype(odeint::make_dense_output(1.0, 1.0, odeint::runge_kutta_dopri5<std::vector<double>>()));
  // The controller is held outside the dense-output stepper (odeint takes it by reference
  // wrapper) so that its step-size memory can be reset at the start of every segment.
  using RosenbrockController = ResettableRosenbrockController<odeint::rosenbrock4<double, RodasCoefficients>>;
  // odeint's dense Rosenbrock stepper over a reference to the controller. Derived, so that it
  // has no default constructor: std::optional's traits (in clang's reading) would otherwise
  // instantiate the base's default argument, a default-constructed std::reference_wrapper.
  struct Rosenbrock : odeint::rosenbrock4_dense_output<std::reference_wrapper<RosenbrockController>> {
    explicit Rosenbrock(std::reference_wrapper<RosenbrockController> c)
        : odeint::rosenbrock4_dense_output<std::reference_wrapper<RosenbrockController>>(c) {}
  };
  using BulirschStoer = odeint::bulirsch_stoer_dense_out<std::vector<double>>;

  Steppers(const OdeSystem& system, const IntegratorOptions& o)
      : rosenbrock_controller(o.atol, o.rtol), xu(system.dim), buffer(system.dim) {
    switch (o.method) {
      case IntegrationMethod::Dopri5:
        dopri5.emplace(odeint::make_dense_output(o.atol, o.rtol, odeint::runge_kutta_dopri5<std::vector<double>>()));
        break;
      case IntegrationMethod::Rosenbrock4: rosenbrock.emplace(std::ref(rosenbrock_controller)); break;
      case IntegrationMethod::BulirschStoer:
      case IntegrationMethod::GeneralizedAlpha:
      case IntegrationMethod::Rk4: break;
    }
  }
  std::optional<Dopri5> dopri5;
  RosenbrockController rosenbrock_controller;
  std::optional<Rosenbrock> rosenbrock;
  std::optional<BulirschStoer> bulirsch_stoer;  // rebuilt for every segment
  odeint::runge_kutta4<std::vector<double>> rk4;
  GeneralizedAlpha generalized_alpha;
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
                            const IntegratorOptions& options, const Observer& observer, const std::vector<double>& breakpoints) {
  Integrator integrator(system, options);
  return integrator.run(x0, times, observer, breakpoints);
}

IntegrationResult Integrator::run(const Eigen::VectorXd& x0, const std::vector<double>& times, const Observer& observer,
                                  const std::vector<double>& breakpoints) {
  const OdeSystem& system = system_;
  const IntegratorOptions& options = options_;
  Steppers& st = *steppers_;
  if (x0.size() != system.dim) throw std::invalid_argument(fmt::format("x0: expected {} values, got {}", system.dim, x0.size()));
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
        ok = runDense(*st.rosenbrock, std::make_pair(counter, JacobianOf{system, result.stats, ta, tb}), xu, ta, tb, options, result.stats,
                      grid, t_fail, result.message);
        break;
      case IntegrationMethod::BulirschStoer:
        st.bulirsch_stoer.emplace(options.atol, options.rtol);
        ok = runDense(*st.bulirsch_stoer, counter, xs, ta, tb, options, result.stats, grid, t_fail, result.message);
        break;
      case IntegrationMethod::Rk4: ok = runRk4(st.rk4, counter, xs, ta, tb, options, result.stats, grid, t_fail, result.message); break;
      case IntegrationMethod::GeneralizedAlpha:
        ok = runGeneralizedAlpha(st.generalized_alpha, system, counter, xs, ta, tb, options, result.stats, grid, t_fail, result.message);
        break;
    }
    ta = tb;
  }
  st.buffer = std::move(grid.buffer);
  result.outputs = grid.next;
  result.status = ok ? IntegrationStatus::Ok : grid.interrupted ? IntegrationStatus::Interrupted : IntegrationStatus::Diverged;
  result.end_time = ok ? t1 : t_fail;
  result.stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace cdcr
