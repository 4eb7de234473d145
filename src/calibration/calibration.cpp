#include "cdcr/calibration/calibration.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <limits>
#include <memory>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/NonLinearOptimization>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace {

// A scalar parameter: which modules' stiffness or mass it sets, or an offset component.
struct Param {
  enum class Kind { Stiffness, Mass, Offset } kind;
  std::vector<int> modules;  // Stiffness, Mass
  int axis = 0;              // Offset
  std::string name;
};

std::vector<Param> parseParams(const Robot& robot, const std::vector<std::string>& names) {
  std::vector<Param> out;
  const int n = robot.nq();
  std::vector<int> all(n);
  for (int k = 0; k < n; ++k) all[k] = k;
  auto moduleOf = [&](const std::string& s, const std::string& prefix) -> int {
    const std::string rest = s.substr(prefix.size());
    if (rest.empty() || rest.find_first_not_of("0123456789") != std::string::npos) return -1;
    const int k = std::stoi(rest);
    if (k < 1 || k > n) throw InvalidParameter("fit", fmt::format("{} names module {}, the robot has 1..{}", s, k, n));
    return k - 1;
  };
  for (const std::string& s : names) {
    for (const Param& p : out)
      if (p.name == s || (s == "offset" && p.kind == Param::Kind::Offset))
        throw InvalidParameter("fit", fmt::format("'{}' given twice", s));
    if (s == "bending_stiffness")
      out.push_back({Param::Kind::Stiffness, all, 0, s});
    else if (s == "mass")
      out.push_back({Param::Kind::Mass, all, 0, s});
    else if (s == "offset")
      for (int a = 0; a < 3; ++a) out.push_back({Param::Kind::Offset, {}, a, std::string("offset_") + "xyz"[a]});
    else if (s.rfind("bending_stiffness", 0) == 0 && moduleOf(s, "bending_stiffness") >= 0)
      out.push_back({Param::Kind::Stiffness, {moduleOf(s, "bending_stiffness")}, 0, s});
    else if (s.rfind("mass", 0) == 0 && moduleOf(s, "mass") >= 0)
      out.push_back({Param::Kind::Mass, {moduleOf(s, "mass")}, 0, s});
    else
      throw InvalidParameter(
          "fit", fmt::format("unknown parameter '{}' (expected bending_stiffness, bending_stiffness<k>, mass, mass<k> or offset)", s));
  }
  // A shared and a per-module parameter on the same quantity would be redundant.
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j)
      if (out[i].kind == out[j].kind && out[i].kind != Param::Kind::Offset)
        for (int a : out[i].modules)
          for (int b : out[j].modules)
            if (a == b) throw InvalidParameter("fit", fmt::format("'{}' and '{}' both set module {}", out[i].name, out[j].name, a + 1));
  if (out.empty()) throw InvalidParameter("fit", "no parameters to fit");
  return out;
}

struct Problem {
  const Robot& base;
  const std::vector<TipMeasurement>& data;
  const std::vector<Param>& params;

  void apply(const Eigen::VectorXd& x, Robot& r, Eigen::Vector3d& offset) const {
    r = base;
    offset.setZero();
    for (std::size_t i = 0; i < params.size(); ++i) {
      const Param& p = params[i];
      if (p.kind == Param::Kind::Stiffness)
        for (int k : p.modules) r.modules[k].bending_stiffness = x[i];
      else if (p.kind == Param::Kind::Mass)
        for (int k : p.modules) {
          // The sheets are part of the module's movable mass: they keep their share of it.
          Module& m = r.modules[k];
          if (m.sheets.count > 0) m.sheets.mass *= x[i] / base.modules[k].mass;
          m.mass = x[i];
        }
      else
        offset[p.axis] = x[i];
    }
  }

  // A resolved model (pcc): the residuals from the plant's statics, their Jacobian by central
  // differences in the parameters (each a full re-solve of every measurement).
  bool residualsOnPlant(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    Robot r;
    Eigen::Vector3d offset;
    apply(x, r, offset);
    for (std::size_t i = 0; i < params.size(); ++i)
      if (params[i].kind != Param::Kind::Offset && !(x[i] > 0)) return false;  // outside the physical domain
    std::unique_ptr<Plant> plant;
    try {
      plant = makePlant(r);
    } catch (const InvalidParameter&) {
      return false;  // e.g. sheets heavier than a fitted mass
    }
    Eigen::VectorXd guess = Eigen::VectorXd::Zero(plant->nq()), theta(r.nq());
    for (std::size_t m = 0; m < data.size(); ++m) {
      const Equilibrium eq = solveEquilibrium(*plant, plant->inputMatrix() * data[m].tensions, Eigen::Vector3d::Zero(), guess);
      if (!eq.converged) return false;
      plant->moduleAngles(eq.q, theta);
      if (!outsideModelRange(r, theta).empty()) return false;  // no equilibrium of the robot
      f.segment<3>(3 * m) = plant->tipPosition(eq.q) + offset - data[m].tip;
      if (!f.segment<3>(3 * m).allFinite()) return false;
      guess = eq.q;
    }
    return true;
  }
  bool evaluateOnPlant(const Eigen::VectorXd& x, Eigen::VectorXd& f, Eigen::MatrixXd* J) const {
    if (!residualsOnPlant(x, f)) return false;
    if (!J) return true;
    Eigen::VectorXd fp(f.size()), fm(f.size()), xp = x;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double h = 1e-6 * std::max(std::abs(x[i]), params[static_cast<std::size_t>(i)].kind == Param::Kind::Offset ? 1e-3 : 1e-9);
      xp[i] = x[i] + h;
      const bool a = residualsOnPlant(xp, fp);
      xp[i] = x[i] - h;
      const bool b = residualsOnPlant(xp, fm);
      xp[i] = x[i];
      if (!a || !b) return false;
      J->col(i) = (fp - fm) / (2 * h);
    }
    return J->allFinite();
  }

  // Residuals (3 per measurement) and, if J != nullptr, their exact Jacobian.
  bool evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& f, Eigen::MatrixXd* J) const {
    if (base.model.type != ModelType::cc) return evaluateOnPlant(x, f, J);
    Robot r;
    Eigen::Vector3d offset;
    apply(x, r, offset);
    for (std::size_t i = 0; i < params.size(); ++i)
      if (params[i].kind != Param::Kind::Offset && !(x[i] > 0)) return false;  // outside the physical domain
    const int n = r.nq();
    Data d(r);
    Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
    for (std::size_t m = 0; m < data.size(); ++m) {
      const Eigen::VectorXd Q = generalizedForce(r, data[m].tensions);
      const Equilibrium eq = solveEquilibrium(r, d, Q, guess);
      if (!eq.converged || !outsideModelRange(r, eq.q).empty()) return false;  // no equilibrium of the robot
      f.segment<3>(3 * m) = tipPose(r, eq.q).position + offset - data[m].tip;
      if (!f.segment<3>(3 * m).allFinite()) return false;  // extreme data (a tip at 1e308 m): no usable residual
      guess = eq.q;                                        // warm start the next row the same way with and without the Jacobian
      if (!J) continue;
      const Eigen::Matrix<double, 6, Eigen::Dynamic> Jt = backboneJacobian(r, eq.q, n - 1, r.modules.back().length);
      // dK/dtheta for every parameter at fixed q.
      computeJacobians(r, d, eq.q);
      const Eigen::MatrixXd dKdq = computeStiffnessMatrix(r, d, eq.q);
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(dKdq);
      for (std::size_t i = 0; i < params.size(); ++i) {
        const Param& p = params[i];
        if (p.kind == Param::Kind::Offset) {
          J->block<3, 1>(3 * m, i) = Eigen::Vector3d::Unit(p.axis);
          continue;
        }
        Eigen::VectorXd dK = Eigen::VectorXd::Zero(n);
        for (int k : p.modules) {
          if (p.kind == Param::Kind::Stiffness) {
            dK[k] += eq.q[k] / r.modules[k].length;  // d(EI/l theta)/dEI
          } else {
            for (int j = 0; j <= k; ++j) dK[j] -= d.com_jacobian[k].col(j).dot(r.gravity);  // d(-m J^T g)/dm
          }
        }
        J->block<3, 1>(3 * m, i) = -Jt.topRows<3>() * lu.solve(dK);
      }
      if (!J->middleRows(3 * m, 3).allFinite()) return false;
    }
    return true;
  }
};

// Eigen's MINPACK interface.
struct Functor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  const Problem& problem;
  int inputs_, values_;
  int inputs() const { return inputs_; }
  int values() const { return values_; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const { return problem.evaluate(x, f, nullptr) ? 0 : -1; }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const {
    Eigen::VectorXd f(values_);
    return problem.evaluate(x, f, &J) ? 0 : -1;
  }
};

}  // namespace

std::vector<std::string> calibrationParameterNames() { return {"bending_stiffness", "bending_stiffness<k>", "mass", "mass<k>", "offset"}; }

CalibrationResult calibrate(const Robot& robot, const std::vector<TipMeasurement>& data, const std::vector<std::string>& names) {
  robot.validate();
  // cc: the exact Jacobian of the closed forms; pcc: the plant's statics with central
  // differences. The cosserat model has no plant in this version.
  if (robot.model.type == ModelType::cosserat) throw InvalidParameter("model.type", "calibration fits the cc or pcc model, got cosserat");
  const std::vector<Param> params = parseParams(robot, names);
  const int p = static_cast<int>(params.size()), m = 3 * static_cast<int>(data.size());
  if (m <= p)
    throw InvalidParameter("data", fmt::format("{} measurements give {} residuals, need more than {} parameters", data.size(), m, p));
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].tensions.size() != robot.ncables())
      throw InvalidParameter(fmt::format("data row {}", i + 1),
                             fmt::format("expected {} tensions, got {}", robot.ncables(), data[i].tensions.size()));
    for (Eigen::Index c = 0; c < data[i].tensions.size(); ++c)
      if (!std::isfinite(data[i].tensions[c]) || data[i].tensions[c] < 0)
        throw InvalidParameter(fmt::format("data row {}", i + 1), fmt::format("tension F{} = {} must be finite and >= 0",
                                                                              cableName(static_cast<int>(c)), data[i].tensions[c]));
    if (!data[i].tip.allFinite()) throw InvalidParameter(fmt::format("data row {}", i + 1), "tip position is not finite");
  }

  const Problem problem{robot, data, params};
  CalibrationResult res;
  for (const Param& q : params) res.names.push_back(q.name);
  Eigen::VectorXd x(p);
  for (int i = 0; i < p; ++i) {
    const Param& q = params[i];
    x[i] = q.kind == Param::Kind::Stiffness ? robot.modules[q.modules[0]].bending_stiffness
           : q.kind == Param::Kind::Mass    ? robot.modules[q.modules[0]].mass
                                            : 0.0;
  }
  res.initial = x;

  Functor functor{problem, p, m};
  Eigen::LevenbergMarquardt<Functor> lm(functor);
  lm.parameters.ftol = 1e-14;
  lm.parameters.xtol = 1e-14;
  lm.parameters.maxfev = 200 * (p + 1);
  const auto status = lm.minimize(x);
  res.evaluations = static_cast<int>(lm.nfev + lm.njev);
  res.converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall || status == Eigen::LevenbergMarquardtSpace::FtolTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::XtolTooSmall || status == Eigen::LevenbergMarquardtSpace::GtolTooSmall;
  res.message = fmt::format("Levenberg-Marquardt status {}", static_cast<int>(status));

  Eigen::VectorXd f(m);
  Eigen::MatrixXd J(m, p);
  if (!x.allFinite() || !problem.evaluate(x, f, &J) || !std::isfinite(f.squaredNorm())) {
    res.converged = false;
    // Name the first measurement the model cannot reproduce (extreme data: a tension of 1e200 N, a tip at 1e308 m).
    std::size_t bad = 0;
    for (; bad < data.size(); ++bad) {
      const std::vector<TipMeasurement> one = {data[bad]};
      Eigen::VectorXd f1(3);
      if (!Problem{robot, one, params}.evaluate(x.allFinite() ? x : res.initial, f1, nullptr) || !std::isfinite(f1.squaredNorm())) break;
    }
    res.message += bad < data.size() ? fmt::format(
                                           "; data row {}: the model has no equilibrium within its range (|theta| < 2 l/d) for "
                                           "these tensions, or no finite residual to this tip",
                                           bad + 1)
                                     : "; the model has no equilibrium (or no finite residual) at the final parameters";
    res.std_errors = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::infinity());
    res.covariance = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::infinity());
    res.residuals = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(data.size()), 3);
    res.rms = std::numeric_limits<double>::infinity();
    problem.apply(x.allFinite() ? x : res.initial, res.robot, res.offset);
    res.values = x;
    return res;
  }
  res.values = x;
  problem.apply(x, res.robot, res.offset);
  res.residuals = Eigen::Map<const Eigen::MatrixXd>(f.data(), 3, static_cast<Eigen::Index>(data.size())).transpose();
  res.rms = std::sqrt(f.squaredNorm() / m);
  const double s2 = f.squaredNorm() / (m - p);
  // Scale-free identifiability check: the correlation form of J^T J must be well conditioned.
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  if (!JtJ.allFinite() || !std::isfinite(s2)) {  // finite but extreme data overflow the normal equations
    res.converged = false;
    res.message = "the data are too extreme for the normal equations (J^T J overflows): check the units of the bench file";
    res.std_errors = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::infinity());
    res.covariance = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::infinity());
    return res;
  }
  const Eigen::VectorXd scale = JtJ.diagonal().cwiseSqrt();
  Eigen::MatrixXd R = JtJ;
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) R(a, b) = scale[a] > 0 && scale[b] > 0 ? JtJ(a, b) / (scale[a] * scale[b]) : 0.0;
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues();
  if (!(scale.minCoeff() > 0) || !(ev.minCoeff() > 1e-10 * ev.maxCoeff())) {
    res.converged = false;
    res.message = "the data do not determine these parameters (J^T J is singular): measure other tensions or fit fewer";
    res.std_errors = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::infinity());
    res.covariance = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::infinity());
    return res;
  }
  res.covariance = s2 * JtJ.inverse();
  res.std_errors = res.covariance.diagonal().cwiseSqrt();
  return res;
}

}  // namespace cdcr
