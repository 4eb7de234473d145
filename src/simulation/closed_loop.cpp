#include "cdcr/simulation/closed_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "cdcr/control/continuous_controller.hpp"
#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"
#include "cdcr/model/limits.hpp"

namespace cdcr {

void ClosedLoopScenario::validate() const {
  plant.validate();
  if (!plant.inputs.profiles.empty()) throw InvalidParameter("inputs", "a closed-loop scenario takes its tensions from the controller");
  controller.validate(plant.robot.nq());
  if (controller.sample_time > 0)  // one integrator restart per sample
    limits::require("controller.sample_time", plant.duration / controller.sample_time, limits::kControllerSamples,
                    fmt::format("{} s over {} s: the number of controller samples", controller.sample_time, plant.duration));
  validateGlMemory(controller, plant.duration);
  if (setpoint.size() != plant.robot.nq())
    throw InvalidParameter("reference.theta", fmt::format("expected {} values, got {}", plant.robot.nq(), setpoint.size()));
  if (!setpoint.allFinite()) throw InvalidParameter("reference.theta", "must be finite");
}

namespace {

// The static feedforward: the module torques that hold the plant at rest at theta_d (for cc,
// K(theta_d); for a resolved model, the multipliers of holdingTorques).
Eigen::VectorXd staticFeedforward(Plant& plant, const Eigen::VectorXd& theta_d) {
  const HoldingTorques h = holdingTorques(plant, theta_d, EquilibriumOptions{1e-10, 50});
  if (!h.converged)
    throw InvalidParameter(
        fmt::format("controller.feedforward: no equilibrium of the {} model holds reference.theta (residual {:.3g} "
                    "after {} Newton iterations)",
                    plant.modelName(), h.residual, h.iterations));
  return h.tau;
}

// The path from controller output to cable tensions, shared by both modes: u [N] (plus the
// static feedforward tau_ff, the torques holding theta_d, when enabled) through the allocator.
// The allocator works in module torques; the plant turns the tensions into its own
// generalized forces (B = A^T B_cc, plant.hpp).
struct Actuation {
  TensionAllocator alloc;
  Eigen::VectorXd half_d, tau_ff, tau;  // tau_ff: holding torques of theta_d, or the reference's at the current time
  bool feedforward;
  Actuation(const ClosedLoopScenario& sc, Plant& plant)
      : alloc(sc.plant.robot, sc.controller.allocation), feedforward(sc.controller.feedforward) {
    const Robot& robot = sc.plant.robot;
    const int n = robot.nq();
    half_d.resize(n);
    for (int k = 0; k < n; ++k) half_d[k] = 0.5 * robot.modules[k].cable_distance;
    tau_ff = feedforward && !sc.reference ? staticFeedforward(plant, sc.setpoint) : Eigen::VectorXd::Zero(n);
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
// non-finite: leaving the model's range (where a cable's length would turn negative: cc
// |theta_k| < 2 l_k / d_k, pcc in every segment, Plant::outsideRange) ends the run as
// diverged. Empty when in range.
std::string outOfRange(const Plant& plant, Plant::Vec q, double t) {
  std::string why = plant.outsideRange(q, "left");
  if (!why.empty()) why += fmt::format(" at t = {} s: the closed loop is unstable", t);
  return why;
}

// Keeps the first m samples of every recorded series.
void truncate(ClosedLoopTrajectory& out, Eigen::Index m) {
  out.plant.q.conservativeResize(m, Eigen::NoChange);
  out.plant.qd.conservativeResize(m, Eigen::NoChange);
  if (out.plant.x.size()) {
    out.plant.x.conservativeResize(m, Eigen::NoChange);
    out.plant.xd.conservativeResize(m, Eigen::NoChange);
  }
  out.plant.F.conservativeResize(m, Eigen::NoChange);
  out.integral.conservativeResize(m, Eigen::NoChange);
  out.u.conservativeResize(m, Eigen::NoChange);
}

// The plant of a closed loop and its measured outputs. The loops integrate the model's own
// coordinates q (nq of them) and measure the module angles theta = A q; the recorded
// Trajectory holds theta in q and, for a resolved model (nq > N), the coordinates in x.
struct LoopPlant {
  std::unique_ptr<Plant> plant;
  int nx, n;             // model coordinates, modules
  bool resolved;         // nx != n
  Eigen::MatrixXd B, A;  // Q = B F; theta = A q
  Eigen::VectorXd theta, dtheta;
  explicit LoopPlant(const Robot& robot)
      : plant(makePlant(robot)),
        nx(plant->nq()),
        n(plant->nmodules()),
        resolved(nx != n),
        B(plant->inputMatrix()),
        A(plant->angleMatrix()),
        theta(n),
        dtheta(n) {}
  /// theta and dtheta at the state (q, qd).
  void measure(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) {
    plant->moduleAngles(q, theta);
    plant->moduleRates(q, qd, dtheta);
  }
  void size(Trajectory& tr, Eigen::Index rows) const {
    tr.q.resize(rows, n);
    tr.qd.resize(rows, n);
    if (resolved) {
      tr.x.resize(rows, nx);
      tr.xd.resize(rows, nx);
    }
  }
  /// Records the state (q, qd) in row i.
  void record(Trajectory& tr, Eigen::Index i, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) {
    if (!resolved) {
      tr.q.row(i) = q.transpose();
      tr.qd.row(i) = qd.transpose();
      return;
    }
    tr.x.row(i) = q.transpose();
    tr.xd.row(i) = qd.transpose();
    measure(q, qd);
    tr.q.row(i) = theta.transpose();
    tr.qd.row(i) = dtheta.transpose();
  }
  /// The initial state [q0, qd0] of a scenario given in module angles.
  Eigen::VectorXd initial(const Scenario& sc) const {
    Eigen::VectorXd x0(2 * nx);
    x0 << plant->coordinatesOf(sc.q0), plant->ratesOf(sc.qd0);
    return x0;
  }
};

// Sampled mode: the controller runs every T_s on the measured angles and its output is held
// (zero-order hold) while the plant alone is integrated to the next sample. One SampledLoop
// keeps the laws' memory, the workspaces, the integrator (its stepper restarted at every
// sample, as a fresh one would be) and the output-time buffer for the whole run.
class SampledLoop {
 public:
  explicit SampledLoop(const ClosedLoopScenario& s)
      : sc(s),
        robot(sc.plant.robot),
        ctl(sc.controller),
        n(robot.nq()),
        nc(robot.ncables()),
        laws(buildSampledLaws(ctl, sc.plant.duration)),
        lp(robot),
        nx(lp.nx),
        data(robot),
        act(sc, *lp.plant),
        F(Eigen::VectorXd::Zero(nc)),
        Q(nx),
        u(Eigen::VectorXd::Zero(n)),
        raw(u),
        ref{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)},
        x(2 * nx),
        x1(2 * nx),
        sys{2 * nx, [this](double, OdeSystem::Vec xs, OdeSystem::VecOut dx) { plant(xs, dx); }, {}, {}},
        integrator(sys, sc.plant.integrator) {
    for (const SampledLaw& l : laws) mods.emplace_back(l);
    observer = [this](std::size_t i, double t, const Eigen::VectorXd& xs) { observe(i, t, xs); };
  }
  SampledLoop(const SampledLoop&) = delete;
  SampledLoop& operator=(const SampledLoop&) = delete;

  ClosedLoopTrajectory run() {
    const std::vector<double> grid = sc.plant.outputTimes();
    const double T = sc.plant.duration, Ts = ctl.sample_time;
    const auto rows = static_cast<Eigen::Index>(grid.size());
    lp.size(out.plant, rows);
    out.plant.F.resize(rows, nc);
    out.integral = Eigen::MatrixXd::Constant(rows, n, std::numeric_limits<double>::quiet_NaN());  // not recorded
    out.u.resize(rows, n);
    x = lp.initial(sc.plant);
    std::size_t g = 0;  // next grid point to record
    IntegrationResult& total = out.plant.integration;
    const long samples = static_cast<long>(std::ceil(T / Ts * (1 - 1e-12)));
    for (long s = 0; s < samples; ++s) {
      const double t0 = s * Ts, t1 = std::min((s + 1) * Ts, T);
      control(t0);  // the output held over [t0, t1)
      if (s == 0) record(0.0, x), g = 1;
      // Integrate the plant to t1, recording the grid points in (t0, t1].
      const double tol = 1e-9 * Ts;
      times.clear();
      times.push_back(t0);
      end_on_grid = false;
      end_time = t1;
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
      x1 = x;
      const IntegrationResult r = integrator.run(x, times, observer);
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
      lp.plant->moduleAngles(x.head(nx), lp.theta);
      if (std::string why = outOfRange(*lp.plant, x.head(nx), t1); !why.empty()) {
        total.status = IntegrationStatus::Diverged;
        total.end_time = t1;
        total.message = why;
      }
      if (total.status != IntegrationStatus::Ok) break;
    }
    if (total.status == IntegrationStatus::Ok) total.end_time = T;
    total.outputs = out.plant.t.size();
    truncate(out, static_cast<Eigen::Index>(out.plant.t.size()));
    return std::move(out);
  }

 private:
  static std::vector<SampledLaw> buildSampledLaws(const ControllerSpec& ctl, double duration) {
    std::vector<SampledLaw> laws;
    for (const PidGains& g : ctl.modules)
      laws.emplace_back(g, ctl.sample_time, glMemory(ctl, duration), ctl.derivative_filter,
                        ctl.sampled_oustaloup ? SampledFractionalMethod::Oustaloup : SampledFractionalMethod::GrunwaldLetnikov,
                        ctl.fractional);
    return laws;
  }
  // The controller update at t0 on the measured angles: u and the held tensions F.
  void control(double t0) {
    if (sc.reference) {
      sc.reference(t0, data, ref);
      if (act.feedforward) act.tau_ff = ref.tau_ff;
    }
    lp.plant->moduleAngles(x.head(nx), lp.theta);
    const Eigen::VectorXd& theta = lp.theta;
    for (int k = 0; k < n; ++k) {
      const double e = (sc.reference ? ref.theta[k] : sc.setpoint[k]) - theta[k];
      const double d = ctl.derivative_on_measurement ? -theta[k] : e;
      const bool hold = raw[k] != u[k] && e * (raw[k] - u[k]) > 0;  // saturated at the last sample, pushing further
      raw[k] = step(laws[k], mods[k], e, d, hold);
      u[k] = std::clamp(raw[k], ctl.u_min, ctl.u_max);
      out.saturated = out.saturated || u[k] != raw[k];
    }
    out.saturated = act.apply(u, F) || out.saturated;
  }
  // The plant under the held tensions F.
  void plant(OdeSystem::Vec xs, OdeSystem::VecOut dx) {
    Q.noalias() = lp.B * F;
    dx.head(nx) = xs.tail(nx);
    dx.tail(nx) = lp.plant->forwardDynamics(xs.head(nx), xs.tail(nx), Q);
  }
  // The integrator's output within one sample: the grid points inside it, and its end state.
  void observe(std::size_t i, double t, const Eigen::VectorXd& xs) {
    if (i == 0) return;
    if (i + 1 < times.size()) {
      record(t, xs);
      return;
    }
    x1 = xs;
    if (end_on_grid) record(end_time, xs);
  }
  void record(double t, const Eigen::VectorXd& s) {
    out.plant.t.push_back(t);
    const auto i = static_cast<Eigen::Index>(out.plant.t.size() - 1);
    lp.record(out.plant, i, s.head(nx), s.tail(nx));
    out.plant.F.row(i) = F.transpose();
    out.u.row(i) = u.transpose();
  }

  const ClosedLoopScenario& sc;
  const Robot& robot;
  const ControllerSpec& ctl;
  const int n, nc;
  const std::vector<SampledLaw> laws;
  std::vector<SampledLawState> mods;
  LoopPlant lp;
  const int nx;
  Data data;  // the reference's workspace (cc model)
  Actuation act;
  Eigen::VectorXd F, Q, u, raw;
  ReferenceSample ref;
  Eigen::VectorXd x, x1;  // the state at the current sample; at the end of the interval
  OdeSystem sys;          // the plant under the held tensions F
  Integrator integrator;
  Observer observer;
  std::vector<double> times;  // the current interval's output times
  bool end_on_grid = false;
  double end_time = 0.0;
  ClosedLoopTrajectory out;
};

// Continuous mode as an ODE in x = [q, qd, controller states]: the right-hand side and its
// Jacobian. The Jacobian is assembled from the law's exact derivatives (lawJacobian) and
// central differences of the plant alone in (q, qd) and in u (3n plant evaluations instead
// of 2 (2n + ns) full ones: the Oustaloup filters bring ns to 44 for the paper's FOPID).
// Not copyable: it holds references into its own copy of the scenario.
//
// On a resolved model (coordinates q of size nx, module angles theta = A q) the state is
// [q, qd, controller states], e = theta_d - A q and edot = -A qd: the law's (e, edot)
// columns enter through -A.
struct ContinuousLoop {
  const ClosedLoopScenario sc;  // a copy: closedLoopOde's system outlives its argument
  const Robot& robot;
  const ControllerSpec& ctl;
  int n, nc, ns;
  std::vector<ModuleLaw> laws;
  LoopPlant lp;
  int nx;
  Data data;  // the reference's workspace (cc model)
  Actuation act;
  Eigen::VectorXd e, edot, F, Q, qdd, fp, fm, up;
  LawOutput lo;
  ReferenceSample ref;             // the time-varying reference at the current t (tracking)
  Eigen::MatrixXd du, dc, Pq, Pu;  // law derivatives; plant derivatives in (q, qd) and u

  explicit ContinuousLoop(const ClosedLoopScenario& s)
      : sc(s),
        robot(sc.plant.robot),
        ctl(sc.controller),
        n(robot.nq()),
        nc(robot.ncables()),
        laws(buildLaws(ctl)),
        lp(robot),
        nx(lp.nx),
        data(robot),
        act(sc, *lp.plant) {
    ns = controllerStates(laws);
    e.resize(n), edot.resize(n), F.resize(nc), Q.resize(nx), qdd.resize(nx), fp.resize(nx), fm.resize(nx), up.resize(n);
    lo = LawOutput(n, ns);
    du.resize(n, 2 * n + ns), dc.resize(ns, 2 * n + ns), Pq.resize(nx, 2 * nx), Pu.resize(nx, n);
    ref = ReferenceSample{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  }
  ContinuousLoop(const ContinuousLoop&) = delete;
  ContinuousLoop& operator=(const ContinuousLoop&) = delete;
  int dim() const { return 2 * nx + ns; }

  // The controller and allocation at (t, q, qd, controller states): fills lo and F; true if
  // anything saturated. With a time-varying reference, e = theta_d(t) - q and the D term's
  // de/dt = dtheta_d(t) - qd (on the error) or -qd (on the measurement): in either case
  // d e/d q = d edot/d qd = -I, so the Jacobian below holds unchanged (the reference depends on
  // t only; Rosenbrock's df/dt is taken numerically).
  bool control(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (lp.resolved) {
      lp.measure(x.head(nx), x.segment(nx, nx));
      errors(t, lp.theta, lp.dtheta);
    } else {
      errors(t, x.head(n), x.segment(n, n));
    }
    law(ctl, laws, e, edot, x.tail(ns), lo);
    return act.apply(lo.u, F) || lo.saturated;
  }
  // e and edot at the measured angles and rates.
  template <class Theta, class Rates>
  void errors(double t, const Theta& theta, const Rates& dtheta) {
    if (sc.reference) {
      sc.reference(t, data, ref);
      e = ref.theta - theta;
      if (ctl.derivative_on_measurement)
        edot = -dtheta;
      else
        edot = ref.dtheta - dtheta;
      if (act.feedforward) act.tau_ff = ref.tau_ff;
    } else {
      e = sc.setpoint - theta;
      edot = -dtheta;  // constant set-point: derivative on measurement and on error agree
    }
  }
  const Eigen::VectorXd& plant(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::VectorXd& tensions) {
    Q.noalias() = lp.B * tensions;
    return lp.plant->forwardDynamics(q, qd, Q);
  }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) {
    control(t, x);
    dx.segment(nx, nx) = plant(x.head(nx), x.segment(nx, nx), F);
    dx.head(nx) = x.segment(nx, nx);
    dx.tail(ns) = lo.cdot;
  }
  void jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> J) {
    control(t, x);  // the point's u, F, clip/hold flags (and the reference's feedforward at t)
    lawJacobian(laws, lo, du, dc);
    const Eigen::VectorXd u0 = lo.u, F0 = F;
    Eigen::VectorXd xs = x.head(2 * nx);
    for (int j = 0; j < 2 * nx; ++j) {  // plant in (q, qd) at fixed tensions
      const double h = 1e-6 * std::max(1.0, std::abs(xs[j]));
      xs[j] = x[j] + h;
      fp = plant(xs.head(nx), xs.tail(nx), F0);
      xs[j] = x[j] - h;
      fm = plant(xs.head(nx), xs.tail(nx), F0);
      xs[j] = x[j];
      Pq.col(j) = (fp - fm) / (2 * h);
    }
    for (int j = 0; j < n; ++j) {  // plant in u, through the allocation
      const double h = 1e-6 * std::max(1.0, std::abs(u0[j]));
      up = u0;
      up[j] = u0[j] + h;
      act.apply(up, F);
      fp = plant(x.head(nx), x.segment(nx, nx), F);
      up[j] = u0[j] - h;
      act.apply(up, F);
      fm = plant(x.head(nx), x.segment(nx, nx), F);
      Pu.col(j) = (fp - fm) / (2 * h);
    }
    J.setZero();
    if (lp.resolved) {
      const Eigen::MatrixXd& A = lp.A;
      J.block(0, nx, nx, nx).setIdentity();
      J.block(nx, 0, nx, nx) = Pq.leftCols(nx) - (Pu * du.leftCols(n)) * A;
      J.block(nx, nx, nx, nx) = Pq.rightCols(nx) - (Pu * du.middleCols(n, n)) * A;
      J.block(nx, 2 * nx, nx, ns) = Pu * du.rightCols(ns);
      J.block(2 * nx, 0, ns, nx) = -dc.leftCols(n) * A;
      J.block(2 * nx, nx, ns, nx) = -dc.middleCols(n, n) * A;
      J.block(2 * nx, 2 * nx, ns, ns) = dc.rightCols(ns);
      return;
    }
    J.block(0, n, n, n).setIdentity();
    // e = theta_d - q and edot = -qd: the law's (e, edot) columns enter with a minus sign.
    J.block(n, 0, n, 2 * n) = Pq - Pu * du.leftCols(2 * n);
    J.block(n, 2 * n, n, ns) = Pu * du.rightCols(ns);
    J.block(2 * n, 0, ns, 2 * n) = -dc.leftCols(2 * n);
    J.block(2 * n, 2 * n, ns, ns) = dc.rightCols(ns);
  }
};

// The loop as an OdeSystem (sharing `loop`) and its initial state.
OdeSystem odeOf(const std::shared_ptr<ContinuousLoop>& loop, Eigen::VectorXd& x0) {
  OdeSystem sys;
  sys.dim = loop->dim();
  sys.rhs = [loop](double t, OdeSystem::Vec x, OdeSystem::VecOut dx) { loop->rhs(t, x, dx); };
  sys.jacobian = [loop](double t, OdeSystem::Vec x, Eigen::Ref<Eigen::MatrixXd> J) { loop->jacobian(t, x, J); };
  sys.check = [loop](double t, OdeSystem::Vec x) { return outOfRange(*loop->lp.plant, x.head(loop->nx), t); };
  x0 = Eigen::VectorXd::Zero(loop->dim());
  x0.head(2 * loop->nx) = loop->lp.initial(loop->sc.plant);
  return sys;
}

}  // namespace

OdeSystem closedLoopOde(const ClosedLoopScenario& sc, Eigen::VectorXd& x0) {
  sc.validate();
  if (sc.controller.sample_time > 0)
    throw std::invalid_argument("closedLoopOde: a sampled loop is not an ODE (controller.sample_time > 0)");
  return odeOf(std::make_shared<ContinuousLoop>(sc), x0);
}

ClosedLoopTrajectory simulateClosedLoop(const ClosedLoopScenario& sc) {
  sc.validate();
  if (sc.controller.sample_time > 0) return SampledLoop(sc).run();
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
  probe.lp.size(out.plant, rows);
  out.plant.F.resize(rows, nc);
  out.integral.resize(rows, n);
  out.u.resize(rows, n);
  out.plant.integration = integrate(sys, x0, times, sc.plant.integrator, [&](std::size_t i, double t, const Eigen::VectorXd& x) {
    out.saturated = probe.control(t, x) || out.saturated;
    probe.lp.record(out.plant, static_cast<Eigen::Index>(i), x.head(probe.nx), x.segment(probe.nx, probe.nx));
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
