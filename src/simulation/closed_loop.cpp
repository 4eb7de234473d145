#include "cdcr/simulation/closed_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "cdcr/control/fractional.hpp"
#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/model/limits.hpp"

namespace cdcr {

void ClosedLoopScenario::validate() const {
  plant.validate();
  if (!plant.inputs.profiles.empty()) throw std::invalid_argument("inputs: a closed-loop scenario takes its tensions from the controller");
  controller.validate(plant.robot.nq());
  if (controller.sample_time > 0)  // one integrator restart per sample
    limits::require("controller.sample_time", plant.duration / controller.sample_time, limits::kControllerSamples,
                    fmt::format("{} s over {} s: the number of controller samples", controller.sample_time, plant.duration));
  if (setpoint.size() != plant.robot.nq())
    throw std::invalid_argument(fmt::format("reference.theta: expected {} values, got {}", plant.robot.nq(), setpoint.size()));
  if (!setpoint.allFinite()) throw std::invalid_argument("reference.theta: must be finite");
}

namespace {

// One module's Eq. (17) in continuous mode: which operators are exact and which are
// Oustaloup filters, and where its states sit in the controller state vector.
struct ModuleLaw {
  PidGains g;
  bool exact_integrator = false;  // lambda >= 1: z' = e
  bool integral_filter = false;   // lambda != 1: Oustaloup on e (lambda < 1) or on z (lambda > 1)
  bool derivative_filter = false; // mu != 1: Oustaloup s^(mu-1) on de/dt
  StateSpace fi, fd;
  double tf = 0.0;                // derivative low-pass time constant (0: none); one state, last
  int offset = 0;                 // first state of this module
  int integral_states() const { return (exact_integrator ? 1 : 0) + (integral_filter ? fi.states() : 0); }
  int states() const { return integral_states() + (derivative_filter ? fd.states() : 0) + (tf > 0 ? 1 : 0); }
};

std::vector<ModuleLaw> buildLaws(const ControllerSpec& c) {
  std::vector<ModuleLaw> laws;
  int offset = 0;
  for (const PidGains& g : c.modules) {
    ModuleLaw m;
    m.g = g;
    m.exact_integrator = g.lambda >= 1.0;
    m.integral_filter = g.lambda != 1.0;
    if (m.integral_filter) m.fi = realize(Oustaloup(g.lambda < 1.0 ? -g.lambda : 1.0 - g.lambda, c.fractional));
    m.derivative_filter = g.mu != 1.0;
    if (m.derivative_filter) m.fd = realize(Oustaloup(g.mu - 1.0, c.fractional));
    m.tf = c.derivative_filter;
    m.offset = offset;
    offset += m.states();
    laws.push_back(m);
  }
  return laws;
}

// The control law at one state: u after limits, whether it saturated, the controller
// state rates (integral states held while saturated in the direction the error pushes),
// and the integral term I (for the record).
struct LawOutput {
  Eigen::VectorXd u, integral, cdot;
  bool saturated = false;
  std::vector<char> clipped, held;  // per module: output clipped; integral states held
};

void law(const ControllerSpec& c, const std::vector<ModuleLaw>& laws, const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
         const Eigen::Ref<const Eigen::VectorXd>& cs, LawOutput& out) {
  out.saturated = false;
  for (std::size_t k = 0; k < laws.size(); ++k) {
    const ModuleLaw& m = laws[k];
    int at = m.offset;
    // Integral term D^-lambda e and the rates of its states.
    double I = 0.0, z = 0.0;
    if (m.exact_integrator) z = cs[at];
    const int zi = at;
    if (m.exact_integrator) ++at;
    const int xi = at;
    if (m.integral_filter) {
      const double in = m.exact_integrator ? z : e[k];
      const auto x = cs.segment(xi, m.fi.states());
      I = m.fi.C.dot(x) + m.fi.D * in;
      auto rate = out.cdot.segment(xi, m.fi.states());  // no temporaries: this runs at every evaluation
      rate.noalias() = m.fi.A * x;
      rate += m.fi.B * in;
      at += m.fi.states();
    } else {
      I = z;
    }
    // Derivative term D^mu e.
    double Dt = edot[k];
    if (m.derivative_filter) {
      const auto y = cs.segment(at, m.fd.states());
      Dt = m.fd.C.dot(y) + m.fd.D * edot[k];
      auto rate = out.cdot.segment(at, m.fd.states());
      rate.noalias() = m.fd.A * y;
      rate += m.fd.B * edot[k];
      at += m.fd.states();
    }
    if (m.tf > 0) {  // first-order low-pass on the D term
      const double y = cs[at];
      out.cdot[at] = (Dt - y) / m.tf;
      Dt = y;
    }
    const double raw = m.g.kp * e[k] + m.g.ki * I + m.g.kd * Dt;  // Eq. 17
    const double u = std::clamp(raw, c.u_min, c.u_max);
    out.u[k] = u;
    out.integral[k] = I;
    const bool clipped = u != raw;
    out.saturated = out.saturated || clipped;
    // Conditional integration: hold every integral state while the output is clipped and
    // the error would drive it further into the limit.
    const bool hold = clipped && e[k] * (raw - u) > 0;
    out.clipped[k] = clipped;
    out.held[k] = hold;
    if (m.exact_integrator) out.cdot[zi] = hold ? 0.0 : e[k];
    if (hold && m.integral_filter) out.cdot.segment(xi, m.fi.states()).setZero();
  }
}

// The derivatives of law() at the point it was last evaluated (its clip and hold flags in
// `lo`): the law is linear between the kinks of the limits and the anti-windup switch, so
// these are exact there. du: n x (2n + ns) over (e, edot, controller states); dc: ns x (2n + ns).
void lawJacobian(const std::vector<ModuleLaw>& laws, const LawOutput& lo, Eigen::Ref<Eigen::MatrixXd> du,
                 Eigen::Ref<Eigen::MatrixXd> dc) {
  const int n = static_cast<int>(laws.size());
  du.setZero();
  dc.setZero();
  const int zoff = 2 * n;  // controller states start here among the inputs
  for (int k = 0; k < n; ++k) {
    const ModuleLaw& m = laws[k];
    const int ie = k, ied = n + k;
    int at = m.offset;
    // The integral term I and the rates of its states.
    Eigen::RowVectorXd dI = Eigen::RowVectorXd::Zero(du.cols());
    const bool hold = lo.held[k];
    const int zi = at;
    if (m.exact_integrator) {
      if (!hold) dc(zi, ie) = 1.0;
      ++at;
    }
    if (m.integral_filter) {
      const int xs = m.fi.states();
      const int in_col = m.exact_integrator ? zoff + zi : ie;  // the filter's input: z or e
      if (!hold) {
        dc.block(at, zoff + at, xs, xs) = m.fi.A;
        dc.block(at, in_col, xs, 1) = m.fi.B;
      }
      dI.segment(zoff + at, xs) = m.fi.C;
      dI[in_col] += m.fi.D;
      at += xs;
    } else {
      dI[zoff + zi] = 1.0;
    }
    // The derivative term.
    Eigen::RowVectorXd dD = Eigen::RowVectorXd::Zero(du.cols());
    if (m.derivative_filter) {
      const int ys = m.fd.states();
      dc.block(at, zoff + at, ys, ys) = m.fd.A;
      dc.block(at, ied, ys, 1) = m.fd.B;
      dD.segment(zoff + at, ys) = m.fd.C;
      dD[ied] += m.fd.D;
      at += ys;
    } else {
      dD[ied] = 1.0;
    }
    if (m.tf > 0) {  // w' = (D - w) / T_f, and the law uses w
      dc.row(at) = dD / m.tf;
      dc(at, zoff + at) -= 1.0 / m.tf;
      dD.setZero();
      dD[zoff + at] = 1.0;
    }
    if (!lo.clipped[k]) {
      du.row(k) = m.g.ki * dI + m.g.kd * dD;
      du(k, ie) += m.g.kp;
    }
  }
}

}  // namespace

namespace {

// The path from controller output to cable tensions, shared by both modes: u [N] (plus the
// static feedforward tau_ff = K(theta_d) when enabled) through the allocator.
struct Actuation {
  TensionAllocator alloc;
  Eigen::VectorXd half_d, tau_ff, tau;  // tau_ff: K(theta_d), or the reference's at the current time
  bool feedforward;
  Actuation(const ClosedLoopScenario& sc)
      : alloc(sc.plant.robot, sc.controller.allocation), feedforward(sc.controller.feedforward) {
    const Robot& robot = sc.plant.robot;
    const int n = robot.nq();
    half_d.resize(n);
    for (int k = 0; k < n; ++k) half_d[k] = 0.5 * robot.modules[k].cable_distance;
    Data ffdata(robot);
    tau_ff = feedforward ? Eigen::VectorXd(computePotentialForces(robot, ffdata, sc.setpoint)) : Eigen::VectorXd::Zero(n);
    tau.resize(n);
  }
  /// Tensions for u into F; true if the allocation clipped.
  bool apply(const Eigen::VectorXd& u, Eigen::VectorXd& F) {
    if (!feedforward) return alloc.allocate(u, F);
    tau = tau_ff + half_d.cwiseProduct(u);
    return alloc.allocateForce(tau, F);
  }
};

// An unstable loop can drive the angles to absurd values without any number becoming
// non-finite: leaving the model's range |theta_k| < 2 l_k / d_k (where the inner cable's
// length would turn negative) ends the run as diverged. Empty when in range.
std::string outOfRange(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, double t) {
  for (int k = 0; k < robot.nq(); ++k) {
    const double range = 2.0 * robot.modules[k].length / robot.modules[k].cable_distance;
    if (std::abs(q[k]) > range)
      return fmt::format("theta{} = {:.4g} rad left the model's range (|theta| < 2 l/d = {:.4g} rad) at t = {} s: "
                         "the closed loop is unstable", k + 1, q[k], range, t);
  }
  return {};
}

// Keeps the first m samples of every recorded series.
void truncate(ClosedLoopTrajectory& out, Eigen::Index m) {
  out.plant.q.conservativeResize(m, Eigen::NoChange);
  out.plant.qd.conservativeResize(m, Eigen::NoChange);
  out.plant.F.conservativeResize(m, Eigen::NoChange);
  out.integral.conservativeResize(m, Eigen::NoChange);
  out.u.conservativeResize(m, Eigen::NoChange);
}

ClosedLoopTrajectory simulateSampled(const ClosedLoopScenario& sc) {
  const Robot& robot = sc.plant.robot;
  const ControllerSpec& ctl = sc.controller;
  const int n = robot.nq(), nc = robot.ncables();
  const double Ts = ctl.sample_time;
  std::vector<SampledLaw> laws;
  for (const PidGains& g : ctl.modules)
    laws.emplace_back(g, Ts, ctl.gl_memory, ctl.derivative_filter,
                      ctl.sampled_oustaloup ? SampledFractionalMethod::Oustaloup : SampledFractionalMethod::GrunwaldLetnikov,
                      ctl.fractional);
  std::vector<SampledLawState> mods;
  for (const SampledLaw& l : laws) mods.emplace_back(l);
  Data data(robot);
  Actuation act(sc);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(nc), Q(n), u = Eigen::VectorXd::Zero(n), raw = u;
  ReferenceSample ref{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};

  OdeSystem sys;  // the plant under the held tensions F
  sys.dim = 2 * n;
  sys.rhs = [&](double, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    Q.noalias() = act.alloc.B() * F;
    dx.head(n) = x.tail(n);
    dx.tail(n) = forwardDynamics(robot, data, x.head(n), x.tail(n), Q);
  };

  const std::vector<double> grid = sc.plant.outputTimes();
  const double T = sc.plant.duration;
  ClosedLoopTrajectory out;
  const auto rows = static_cast<Eigen::Index>(grid.size());
  out.plant.q.resize(rows, n);
  out.plant.qd.resize(rows, n);
  out.plant.F.resize(rows, nc);
  out.integral = Eigen::MatrixXd::Constant(rows, n, std::numeric_limits<double>::quiet_NaN());  // not recorded
  out.u.resize(rows, n);
  Eigen::VectorXd x(2 * n);
  x << sc.plant.q0, sc.plant.qd0;
  std::size_t g = 0;  // next grid point to record
  auto record = [&](double t, const Eigen::VectorXd& s) {
    out.plant.t.push_back(t);
    const auto i = static_cast<Eigen::Index>(out.plant.t.size() - 1);
    out.plant.q.row(i) = s.head(n).transpose();
    out.plant.qd.row(i) = s.tail(n).transpose();
    out.plant.F.row(i) = F.transpose();
    out.u.row(i) = u.transpose();
  };
  IntegrationResult& total = out.plant.integration;
  const long samples = static_cast<long>(std::ceil(T / Ts * (1 - 1e-12)));
  for (long s = 0; s < samples; ++s) {
    const double t0 = s * Ts, t1 = std::min((s + 1) * Ts, T);
    // Controller update at t0 on the measured angles, output held over [t0, t1).
    if (sc.reference) {
      sc.reference(t0, data, ref);
      if (act.feedforward) act.tau_ff = ref.tau_ff;
    }
    for (int k = 0; k < n; ++k) {
      const double e = (sc.reference ? ref.theta[k] : sc.setpoint[k]) - x[k];
      const double d = ctl.derivative_on_measurement ? -x[k] : e;
      const bool hold = raw[k] != u[k] && e * (raw[k] - u[k]) > 0;  // saturated at the last sample, pushing further
      raw[k] = step(laws[k], mods[k], e, d, hold);
      u[k] = std::clamp(raw[k], ctl.u_min, ctl.u_max);
      out.saturated = out.saturated || u[k] != raw[k];
    }
    out.saturated = act.apply(u, F) || out.saturated;
    if (s == 0) record(0.0, x), g = 1;
    // Integrate the plant to t1, recording the grid points in (t0, t1].
    const double tol = 1e-9 * Ts;
    std::vector<double> times = {t0};
    bool end_on_grid = false;
    double end_time = t1;
    while (g < grid.size() && grid[g] <= t1 + tol) {
      if (grid[g] >= t1 - tol) {
        end_on_grid = true;
        end_time = grid[g];
        ++g;
        break;
      }
      if (grid[g] > t0 + tol) times.push_back(grid[g]);
      ++g;
    }
    times.push_back(t1);
    Eigen::VectorXd x1 = x;
    const IntegrationResult r = integrate(sys, x, times, sc.plant.integrator, [&](std::size_t i, double t, const Eigen::VectorXd& xs) {
      if (i == 0) return;
      if (i + 1 < times.size()) {
        record(t, xs);
        return;
      }
      x1 = xs;
      if (end_on_grid) record(end_time, xs);
    });
    total.stats.steps += r.stats.steps;
    total.stats.rhs_evaluations += r.stats.rhs_evaluations;
    total.stats.jacobian_evaluations += r.stats.jacobian_evaluations;
    total.stats.wall_time += r.stats.wall_time;
    if (r.status != IntegrationStatus::Ok) {
      total.status = r.status;
      total.end_time = r.end_time;
      total.message = r.message;
      break;
    }
    x = x1;
    if (std::string why = outOfRange(robot, x.head(n), t1); !why.empty()) {
      total.status = IntegrationStatus::Diverged;
      total.end_time = t1;
      total.message = why;
    }
    if (total.status != IntegrationStatus::Ok) break;
  }
  if (total.status == IntegrationStatus::Ok) total.end_time = T;
  total.outputs = out.plant.t.size();
  const auto m = static_cast<Eigen::Index>(out.plant.t.size());
  truncate(out, m);
  return out;
}

}  // namespace

namespace {

// Continuous mode as an ODE in x = [q, dq, controller states]: the right-hand side and its
// Jacobian. The Jacobian is assembled from the law's exact derivatives (lawJacobian) and
// central differences of the plant alone in (q, dq) and in u (3n plant evaluations instead
// of 2 (2n + ns) full ones: the Oustaloup filters bring ns to 44 for the paper's FOPID).
struct ContinuousLoop {
  const ClosedLoopScenario sc;  // a copy: closedLoopOde's system outlives its argument
  const Robot& robot;
  const ControllerSpec& ctl;
  int n, nc, ns;
  std::vector<ModuleLaw> laws;
  Data data;
  Actuation act;
  Eigen::VectorXd e, edot, F, Q, qdd, fp, fm, up;
  LawOutput lo;
  ReferenceSample ref;  // the time-varying reference at the current t (tracking)
  Eigen::MatrixXd du, dc, Pq, Pu;  // law derivatives; plant derivatives in (q, dq) and u

  explicit ContinuousLoop(const ClosedLoopScenario& s)
      : sc(s), robot(sc.plant.robot), ctl(sc.controller), n(robot.nq()), nc(robot.ncables()), laws(buildLaws(ctl)),
        data(robot), act(sc) {
    ns = laws.empty() ? 0 : laws.back().offset + laws.back().states();
    e.resize(n), edot.resize(n), F.resize(nc), Q.resize(n), qdd.resize(n), fp.resize(n), fm.resize(n), up.resize(n);
    lo = LawOutput{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd::Zero(ns), false,
                   std::vector<char>(static_cast<std::size_t>(n)), std::vector<char>(static_cast<std::size_t>(n))};
    du.resize(n, 2 * n + ns), dc.resize(ns, 2 * n + ns), Pq.resize(n, 2 * n), Pu.resize(n, n);
    ref = ReferenceSample{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  }
  int dim() const { return 2 * n + ns; }

  // The controller and allocation at (t, q, dq, controller states): fills lo and F; true if
  // anything saturated. With a time-varying reference, e = theta_d(t) - q and the D term's
  // de/dt = dtheta_d(t) - dq (on the error) or -dq (on the measurement): in either case
  // d e/d q = d edot/d dq = -I, so the Jacobian below holds unchanged (the reference depends on
  // t only; Rosenbrock's df/dt is taken numerically).
  bool control(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (sc.reference) {
      sc.reference(t, data, ref);  // may use `data` as scratch: plant() recomputes it
      e = ref.theta - x.head(n);
      if (ctl.derivative_on_measurement)
        edot = -x.segment(n, n);
      else
        edot = ref.dtheta - x.segment(n, n);
      if (act.feedforward) act.tau_ff = ref.tau_ff;
    } else {
      e = sc.setpoint - x.head(n);
      edot = -x.segment(n, n);  // constant set-point: derivative on measurement and on error agree
    }
    law(ctl, laws, e, edot, x.tail(ns), lo);
    return act.apply(lo.u, F) || lo.saturated;
  }
  const Eigen::VectorXd& plant(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::VectorXd& tensions) {
    Q.noalias() = act.alloc.B() * tensions;
    return forwardDynamics(robot, data, q, qd, Q);
  }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) {
    control(t, x);
    dx.segment(n, n) = plant(x.head(n), x.segment(n, n), F);
    dx.head(n) = x.segment(n, n);
    dx.tail(ns) = lo.cdot;
  }
  void jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> J) {
    control(t, x);  // the point's u, F, clip/hold flags (and the reference's feedforward at t)
    lawJacobian(laws, lo, du, dc);
    const Eigen::VectorXd u0 = lo.u, F0 = F;
    Eigen::VectorXd xs = x.head(2 * n);
    for (int j = 0; j < 2 * n; ++j) {  // plant in (q, dq) at fixed tensions
      const double h = 1e-6 * std::max(1.0, std::abs(xs[j]));
      xs[j] = x[j] + h;
      fp = plant(xs.head(n), xs.tail(n), F0);
      xs[j] = x[j] - h;
      fm = plant(xs.head(n), xs.tail(n), F0);
      xs[j] = x[j];
      Pq.col(j) = (fp - fm) / (2 * h);
    }
    for (int j = 0; j < n; ++j) {  // plant in u, through the allocation
      const double h = 1e-6 * std::max(1.0, std::abs(u0[j]));
      up = u0;
      up[j] = u0[j] + h;
      act.apply(up, F);
      fp = plant(x.head(n), x.segment(n, n), F);
      up[j] = u0[j] - h;
      act.apply(up, F);
      fm = plant(x.head(n), x.segment(n, n), F);
      Pu.col(j) = (fp - fm) / (2 * h);
    }
    const int m = dim();
    J.setZero();
    J.block(0, n, n, n).setIdentity();
    // e = theta_d - q and edot = -dq: the law's (e, edot) columns enter with a minus sign.
    J.block(n, 0, n, 2 * n) = Pq - Pu * du.leftCols(2 * n);
    J.block(n, 2 * n, n, ns) = Pu * du.rightCols(ns);
    J.block(2 * n, 0, ns, 2 * n) = -dc.leftCols(2 * n);
    J.block(2 * n, 2 * n, ns, ns) = dc.rightCols(ns);
    (void)m;
  }
};

}  // namespace

namespace {

// The loop as an OdeSystem (sharing `loop`) and its initial state.
OdeSystem odeOf(const std::shared_ptr<ContinuousLoop>& loop, Eigen::VectorXd& x0) {
  OdeSystem sys;
  sys.dim = loop->dim();
  sys.rhs = [loop](double t, OdeSystem::Vec x, OdeSystem::VecOut dx) { loop->rhs(t, x, dx); };
  sys.jacobian = [loop](double t, OdeSystem::Vec x, Eigen::Ref<Eigen::MatrixXd> J) { loop->jacobian(t, x, J); };
  sys.check = [loop](double t, OdeSystem::Vec x) { return outOfRange(loop->robot, x.head(loop->n), t); };
  x0 = Eigen::VectorXd::Zero(loop->dim());
  x0.head(loop->n) = loop->sc.plant.q0;
  x0.segment(loop->n, loop->n) = loop->sc.plant.qd0;
  return sys;
}

}  // namespace

OdeSystem closedLoopOde(const ClosedLoopScenario& sc, Eigen::VectorXd& x0) {
  sc.validate();
  if (sc.controller.sample_time > 0) throw std::invalid_argument("closedLoopOde: a sampled loop is not an ODE (controller.sample_time > 0)");
  return odeOf(std::make_shared<ContinuousLoop>(sc), x0);
}

ClosedLoopTrajectory simulateClosedLoop(const ClosedLoopScenario& sc) {
  sc.validate();
  if (sc.controller.sample_time > 0) return simulateSampled(sc);
  const int n = sc.plant.robot.nq(), nc = sc.plant.robot.ncables();
  // One loop serves the integrator and, between its steps, the observer (u, F and the
  // integral term at the output samples): every evaluation recomputes all of its scratch.
  const auto loop = std::make_shared<ContinuousLoop>(sc);
  ContinuousLoop& probe = *loop;
  Eigen::VectorXd x0;
  const OdeSystem sys = odeOf(loop, x0);

  const std::vector<double> times = sc.plant.outputTimes();
  const auto rows = static_cast<Eigen::Index>(times.size());
  ClosedLoopTrajectory out;
  out.plant.q.resize(rows, n);
  out.plant.qd.resize(rows, n);
  out.plant.F.resize(rows, nc);
  out.integral.resize(rows, n);
  out.u.resize(rows, n);
  out.plant.integration = integrate(sys, x0, times, sc.plant.integrator, [&](std::size_t i, double t, const Eigen::VectorXd& x) {
    out.saturated = probe.control(t, x) || out.saturated;
    out.plant.q.row(i) = x.head(n).transpose();
    out.plant.qd.row(i) = x.segment(n, n).transpose();
    out.integral.row(i) = probe.lo.integral.transpose();
    out.u.row(i) = probe.lo.u.transpose();
    out.plant.F.row(i) = probe.F.transpose();
  });
  const auto m = static_cast<Eigen::Index>(out.plant.integration.outputs);
  out.plant.t.assign(times.begin(), times.begin() + m);
  truncate(out, m);
  return out;
}

Table closedLoopSeries(const ClosedLoopScenario& sc, const ClosedLoopTrajectory& tr) {
  Table t = timeSeries(sc.plant.robot, tr.plant);
  const int n = sc.plant.robot.nq();
  const Eigen::Index old = t.values.cols();
  t.values.conservativeResize(Eigen::NoChange, old + 2 * n);
  for (int k = 0; k < n; ++k) {
    t.names.push_back(fmt::format("theta{}_d", k + 1));
    t.values.col(old + k).setConstant(sc.setpoint[k]);
  }
  if (sc.reference) {
    Data data(sc.plant.robot);
    ReferenceSample ref{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
    for (Eigen::Index i = 0; i < t.values.rows(); ++i) {
      sc.reference(tr.plant.t[static_cast<std::size_t>(i)], data, ref);
      t.values.row(i).segment(old, n) = ref.theta.transpose();
    }
  }
  for (int k = 0; k < n; ++k) {
    t.names.push_back(fmt::format("u{}", k + 1));
    t.values.col(old + n + k) = tr.u.col(k);
  }
  return t;
}

RunSummary summarize(const ClosedLoopScenario& sc, const Table& series) {
  RunSummary s = summarize(sc.plant, series);
  s.conservative = false;
  return s;
}

}  // namespace cdcr
