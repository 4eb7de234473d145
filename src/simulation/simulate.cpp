#include "cdcr/simulation/simulate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/model/limits.hpp"
#include "cdcr/plant/plant.hpp"

namespace cdcr {

void Scenario::validate() const {
  robot.validate();
  const int n = robot.nq();
  if (q0.size() != n) throw InvalidParameter("initial.q", fmt::format("expected {} values (one per module), got {}", n, q0.size()));
  if (qd0.size() != n) throw InvalidParameter("initial.qd", fmt::format("expected {} values (one per module), got {}", n, qd0.size()));
  for (int i = 0; i < n; ++i) {  // 1e100: the integrator's divergence bound
    if (!(std::abs(q0[i]) < 1e100)) throw InvalidParameter(fmt::format("initial.q[{}]", i), fmt::format("must be finite, got {}", q0[i]));
    if (!(std::abs(qd0[i]) < 1e100))
      throw InvalidParameter(fmt::format("initial.qd[{}]", i), fmt::format("must be finite, got {}", qd0[i]));
    if (!(std::abs(q0[i]) < modelRange(robot, i)))
      throw InvalidParameter(
          fmt::format("initial.q[{}]", i),
          fmt::format("{} rad is outside the model's range (|theta| < 2 l/d = {:.4g} rad)", q0[i], modelRange(robot, i)));
  }
  if (!std::isfinite(duration) || !(duration > 0))
    throw InvalidParameter("duration", fmt::format("must be a finite number > 0 [s], got {}", duration));
  if (!std::isfinite(dt_out) || !(dt_out > 0))
    throw InvalidParameter("output.dt", fmt::format("must be a finite number > 0 [s], got {}", dt_out));
  // The time series is held in memory: samples x columns (at most 11 N + 6 with a controller).
  limits::require("output.dt", (duration / dt_out + 2) * (11.0 * n + 6), limits::kOutputValues,
                  fmt::format("{} s over {} s: the time series (samples x columns)", dt_out, duration));
  if (inputs.ncables != robot.ncables())
    throw InvalidParameter("inputs", fmt::format("schedule has {} cables, the robot {}", inputs.ncables, robot.ncables()));
  for (std::size_t i = 0; i < inputs.profiles.size(); ++i) inputs.profiles[i].validate(fmt::format("inputs[{}]", i), inputs.ncables);
  try {
    integrator.validate();
  } catch (const InvalidParameter& e) {
    if (e.key().empty()) throw InvalidParameter(std::string("integrator.") + e.what());
    throw InvalidParameter("integrator." + e.key(), e.problem());
  }
}

std::vector<double> Scenario::outputTimes() const {
  const long n = static_cast<long>(std::floor(duration / dt_out * (1 + 1e-12)));
  std::vector<double> t;
  t.reserve(n + 2);
  for (long i = 0; i <= n; ++i) t.push_back(i * dt_out);  // i * dt, not a running sum: no drift
  if (t.size() == 1 || duration - t.back() > 1e-9 * dt_out)
    t.push_back(duration);  // never relabel t = 0
  else
    t.back() = duration;
  return t;
}

Trajectory simulate(const Scenario& sc) {
  sc.validate();
  const Robot& robot = sc.robot;
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const int n = plant->nq(), N = plant->nmodules();
  const Eigen::MatrixXd& B = plant->inputMatrix();  // Q = B F
  Eigen::VectorXd F(robot.ncables()), Q(n);

  OdeSystem sys;
  sys.dim = 2 * n;
  sys.rhs = [&](double t, OdeSystem::Vec x, OdeSystem::VecOut dx) {
    sc.inputs.tensions(t, F);
    Q.noalias() = B * F;
    const Eigen::VectorXd& qdd = plant->forwardDynamics(x.head(n), x.tail(n), Q);
    dx.head(n) = x.tail(n);
    dx.tail(n) = qdd;
  };
  // Beyond the model's range a cable length turns negative (cc: |theta_k| = 2 l_k / d_k; pcc:
  // in any one segment): the run ends there (as a closed loop's does) instead of reporting a
  // state of no robot as ok.
  sys.check = [&](double t, OdeSystem::Vec x) {
    std::string why = plant->outsideRange(x.head(n));
    if (!why.empty()) why += fmt::format(" at t = {} s", t);
    return why;
  };

  const std::vector<double> times = sc.outputTimes();
  const bool resolved = n != N;  // the model has more coordinates than the module angles
  Trajectory tr;
  tr.q.resize(static_cast<Eigen::Index>(times.size()), N);
  tr.qd.resize(tr.q.rows(), N);
  if (resolved) {
    tr.x.resize(tr.q.rows(), n);
    tr.xd.resize(tr.q.rows(), n);
  }
  tr.F.resize(tr.q.rows(), robot.ncables());
  Eigen::VectorXd x0(2 * n);
  x0 << plant->coordinatesOf(sc.q0), plant->ratesOf(sc.qd0);
  Eigen::VectorXd Fo(robot.ncables()), theta(N), dtheta(N);
  tr.integration = integrate(
      sys, x0, times, sc.integrator,
      [&](std::size_t i, double t, const Eigen::VectorXd& x) {
        if (resolved) {
          tr.x.row(i) = x.head(n).transpose();
          tr.xd.row(i) = x.tail(n).transpose();
          plant->moduleAngles(x.head(n), theta);
          plant->moduleRates(x.head(n), x.tail(n), dtheta);
          tr.q.row(i) = theta.transpose();
          tr.qd.row(i) = dtheta.transpose();
        } else {
          tr.q.row(i) = x.head(n).transpose();
          tr.qd.row(i) = x.tail(n).transpose();
        }
        sc.inputs.tensions(t, Fo);
        tr.F.row(i) = Fo.transpose();
      },
      sc.inputs.breakpoints());
  const auto m = static_cast<Eigen::Index>(tr.integration.outputs);
  tr.t.assign(times.begin(), times.begin() + m);
  tr.q.conservativeResize(m, N);
  tr.qd.conservativeResize(m, N);
  if (resolved) {
    tr.x.conservativeResize(m, n);
    tr.xd.conservativeResize(m, n);
  }
  tr.F.conservativeResize(m, robot.ncables());
  return tr;
}

Eigen::Index Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<Eigen::Index>(i);
  return -1;
}

Table timeSeries(const Robot& robot, const Trajectory& tr) {
  const int n = robot.nq(), nc = robot.ncables();
  Table table;
  table.names.push_back("t");
  for (int k = 1; k <= n; ++k) table.names.push_back(fmt::format("theta{}", k));
  for (int k = 1; k <= n; ++k) table.names.push_back(fmt::format("dtheta{}", k));
  for (int c = 0; c < nc; ++c) table.names.push_back(fmt::format("F{}", cableName(c)));
  for (int c = 0; c < nc; ++c) table.names.push_back(fmt::format("L{}", cableName(c)));
  for (const char* a : {"tip_x", "tip_y", "tip_z"}) table.names.push_back(a);
  for (int k = 1; k <= n; ++k)
    for (const char* a : {"x", "y", "z"}) table.names.push_back(fmt::format("tip{}_{}", k, a));
  table.names.push_back("T");
  table.names.push_back("U");
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const int nx = plant->nq();
  const bool resolved = nx != n;
  if (resolved)  // the model's own coordinates, for the shape (q<k>_<j>)
    for (const std::string& c : plant->stateColumns()) table.names.push_back(c);

  const auto rows = static_cast<Eigen::Index>(tr.t.size());
  table.values.resize(rows, static_cast<Eigen::Index>(table.names.size()));
  if (resolved && (tr.x.rows() != rows || tr.x.cols() != nx))
    throw std::invalid_argument(fmt::format("timeSeries: the {} model needs the trajectory's {} coordinates", plant->modelName(), nx));
  const Eigen::MatrixXd dL = -plant->inputMatrix().transpose();
  Eigen::VectorXd rest(nc);
  plant->cableLengths(Eigen::VectorXd::Zero(nx), rest);
  std::vector<Eigen::Vector3d> ends;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Eigen::VectorXd q = tr.q.row(i).transpose(), qd = tr.qd.row(i).transpose();
    const Eigen::VectorXd x = resolved ? Eigen::VectorXd(tr.x.row(i).transpose()) : q;
    const Eigen::VectorXd xd = resolved ? Eigen::VectorXd(tr.xd.row(i).transpose()) : qd;
    plant->moduleEnds(x, ends);
    Eigen::Index c = 0;
    auto put = [&](double v) { table.values(i, c++) = v; };
    put(tr.t[i]);
    for (int k = 0; k < n; ++k) put(q[k]);
    for (int k = 0; k < n; ++k) put(qd[k]);
    for (int j = 0; j < nc; ++j) put(tr.F(i, j));
    const Eigen::VectorXd L = rest + dL * x;
    for (int j = 0; j < nc; ++j) put(L[j]);
    for (int a = 0; a < 3; ++a) put(ends[static_cast<std::size_t>(n - 1)][a]);
    for (int k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) put(ends[static_cast<std::size_t>(k)][a]);
    put(plant->kineticEnergy(x, xd));
    put(plant->potentialEnergy(x));
    if (resolved)
      for (int j = 0; j < nx; ++j) put(x[j]);
  }
  return table;
}

namespace {

/// The dominant frequency of a uniformly sampled signal [Hz] (RunSummary::dominant_frequency).
double dominantFrequency(const Eigen::VectorXd& x, double dt) {
  const Eigen::Index n = x.size();
  if (n < 4 || !(dt > 0)) return 0.0;
  const Eigen::VectorXd d = x.array() - x.mean();
  if (d.cwiseAbs().maxCoeff() < 1e-12) return 0.0;
  Eigen::Index padded = 1;
  while (padded < 8 * n) padded *= 2;
  std::vector<double> w(static_cast<std::size_t>(padded), 0.0);
  for (Eigen::Index i = 0; i < n; ++i)
    w[static_cast<std::size_t>(i)] = d[i] * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * double(i) / double(n - 1)));
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, w);
  std::size_t best = 1;
  for (std::size_t j = 1; j < spectrum.size(); ++j)
    if (std::abs(spectrum[j]) > std::abs(spectrum[best])) best = j;
  double shift = 0.0;
  if (best + 1 < spectrum.size()) {
    const double a = std::abs(spectrum[best - 1]), b = std::abs(spectrum[best]), c = std::abs(spectrum[best + 1]);
    const double den = a - 2.0 * b + c;
    if (den < 0) shift = 0.5 * (a - c) / den;
  }
  return (double(best) + shift) / (double(padded) * dt);
}

}  // namespace

RunSummary summarize(const Scenario& sc, const Table& series) {
  const int n = sc.robot.nq();
  RunSummary r;
  const Eigen::Index rows = series.values.rows();
  for (int k = 1; k <= n; ++k) {
    const Eigen::Index cx = series.column(fmt::format("tip{}_x", k));
    const Eigen::MatrixXd tips = series.values.middleCols(cx, 3);
    double worst = 0;
    for (Eigen::Index i = 0; i < rows; ++i) worst = std::max(worst, (tips.row(i) - tips.row(0)).norm());
    r.tip_max_displacement.push_back(worst);
    r.tip_final.push_back(rows ? Eigen::Vector3d(tips.row(rows - 1).transpose()) : Eigen::Vector3d::Zero());
  }
  const Eigen::VectorXd E = series.values.col(series.column("T")) + series.values.col(series.column("U"));
  if (rows) {
    r.energy_initial = E[0];
    r.energy_final = E[rows - 1];
    r.energy_max_drift = (E.array() - E[0]).abs().maxCoeff();
  }
  bool damped = false;
  for (const Module& m : sc.robot.modules) damped = damped || m.damping > 0;
  r.conservative = sc.inputs.profiles.empty() && !damped;
  const Eigen::Index ct = series.column("t");
  for (int k = 1; k <= n; ++k) {
    const Eigen::VectorXd theta = series.values.col(series.column(fmt::format("theta{}", k)));
    double peak = 0.0, when = 0.0;
    for (Eigen::Index i = 0; i < rows; ++i)
      if (std::abs(theta[i]) > peak) peak = std::abs(theta[i]), when = series.values(i, ct);
    r.peak_angle.push_back(peak);
    r.peak_time.push_back(when);
    const double dt = rows > 1 ? (series.values(rows - 1, ct) - series.values(0, ct)) / double(rows - 1) : 0.0;
    r.dominant_frequency.push_back(dominantFrequency(theta, dt));
  }
  return r;
}

}  // namespace cdcr
