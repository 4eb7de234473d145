// cdcr eval: the model's quantities at one state, as JSON or as a table.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct EvalOptions {
  RobotOptions robot;
  std::string q, qd, tensions;
  bool json = false;
};

nlohmann::ordered_json toJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

nlohmann::ordered_json toJson(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(toJson(Eigen::VectorXd(m.row(i).transpose())));
  return rows;
}

std::string row(const Eigen::VectorXd& v) {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{:>16.9g}", v[i]);
  return s;
}

int runEval(const EvalOptions& o) {
  const Robot robot = o.robot.load();
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const int N = plant->nmodules(), n = plant->nq();
  // --q and --qd: the model's own coordinates, or (for a resolved model) the module angles of
  // the pose in which every module is one arc.
  const auto state = [&](const char* flag, const std::string& text, bool rates) -> Eigen::VectorXd {
    Eigen::VectorXd v = parseList(flag, text);
    if (v.size() == n) return v;
    if (v.size() == N) return rates ? plant->ratesOf(v) : plant->coordinatesOf(v);
    throw UsageError(n == N ? fmt::format("{}: expected {} values (one per module), got {}", flag, N, v.size())
                            : fmt::format("{}: expected {} module angles or the {} model's {} coordinates, got {}", flag, N,
                                          plant->modelName(), n, v.size()));
  };
  const Eigen::VectorXd q = state("--q", o.q, false);
  const Eigen::VectorXd qd = o.qd.empty() ? Eigen::VectorXd::Zero(n) : state("--qd", o.qd, true);
  const Eigen::VectorXd F = o.tensions.empty() ? Eigen::VectorXd::Zero(2 * N) : parseList("--tensions", o.tensions);
  if (F.size() != 2 * N)
    throw UsageError(fmt::format("--tensions: expected {} values (F1_1,F1_2,...: two per module), got {}", 2 * N, F.size()));
  for (Eigen::Index i = 0; i < F.size(); ++i)
    if (F[i] < 0.0)
      throw UsageError(fmt::format("--tensions: cable {} has {} N, but cables can only pull (>= 0)", cableName(static_cast<int>(i)), F[i]));

  const Eigen::VectorXd Q = plant->inputMatrix() * F;
  const Eigen::VectorXd qdd = plant->forwardDynamics(q, qd, Q);
  const Eigen::MatrixXd M = plant->massMatrix(q);
  const Eigen::VectorXd c = plant->coriolisForces(q, qd);
  const Eigen::VectorXd K = plant->potentialForces(q, Eigen::Vector3d::Zero());
  const double T = plant->kineticEnergy(q, qd);
  const double U = plant->potentialEnergy(q);
  const Eigen::Vector3d tip = plant->tipPosition(q);
  Eigen::VectorXd L(2 * N), theta(N);
  plant->cableLengths(q, L);
  plant->moduleAngles(q, theta);
  if (const std::string why = outsideModelRange(robot, theta); !why.empty())
    std::cerr << "cdcr: warning: " << why << ": a cable length is negative, the numbers describe no robot\n";

  if (o.json) {
    nlohmann::ordered_json j;
    j["robot"] = robot.name;
    j["model"] = plant->modelName();
    j["theta"] = toJson(theta);
    j["q"] = toJson(q);
    j["qd"] = toJson(qd);
    j["tensions"] = toJson(F);
    j["M"] = toJson(M);
    j["c"] = toJson(c);
    j["K"] = toJson(K);
    j["Q"] = toJson(Q);
    j["qdd"] = toJson(qdd);
    j["T"] = T;
    j["U"] = U;
    j["tip"] = toJson(Eigen::VectorXd(tip));
    j["cable_lengths"] = toJson(L);
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (int i = 0; i < 2 * N; ++i) names.push_back(cableName(i));
    j["cables"] = names;
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::cout << fmt::format("robot {} ({} modules, model {}, {} coordinates), SI units\n", robot.name, N, plant->modelName(), n);
  if (n != N) std::cout << fmt::format("{:<28}{}\n", "theta [rad]", row(theta));
  std::cout << fmt::format("{:<28}{}\n", "q [rad]", row(q));
  std::cout << fmt::format("{:<28}{}\n", "qd [rad/s]", row(qd));
  std::cout << fmt::format("{:<28}{}\n", "tensions F [N]", row(F));
  for (int i = 0; i < n; ++i)
    std::cout << fmt::format("{:<28}{}\n", i == 0 ? "M [kg m^2]" : "", row(Eigen::VectorXd(M.row(i).transpose())));
  std::cout << fmt::format("{:<28}{}\n", "c [N m]", row(c));
  std::cout << fmt::format("{:<28}{}\n", "K [N m]", row(K));
  std::cout << fmt::format("{:<28}{}\n", "Q [N m]", row(Q));
  std::cout << fmt::format("{:<28}{}\n", "qdd [rad/s^2]", row(qdd));
  std::cout << fmt::format("{:<28}{:>16.9g}\n", "T [J]", T);
  std::cout << fmt::format("{:<28}{:>16.9g}\n", "U [J]", U);
  std::cout << fmt::format("{:<28}{}\n", "tip (x, y, z) [m]", row(tip));
  std::string names;
  for (int i = 0; i < 2 * N; ++i) names += fmt::format("{:>16}", fmt::format("L{}", cableName(i)));
  std::cout << fmt::format("{:<28}{}\n", "cables", names);
  std::cout << fmt::format("{:<28}{}\n", "cable lengths [m]", row(L));
  return kOk;
}

}  // namespace

Command addEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate M, c, K, Q, qdd, energies, tip and cable lengths at one state");
  o->robot.add(*sub);
  sub->add_option("--q", o->q,
                  "The model's coordinates [rad], comma-separated (cc: theta_1..theta_N; pcc: the N n segment "
                  "angles, or N module angles for uniform arcs)")
      ->required();
  sub->add_option("--qd", o->qd, "Their rates [rad/s], comma-separated (default 0)");
  sub->add_option("--tensions", o->tensions, "Cable tensions F1_1,F1_2,F2_1,... [N] (default 0)");
  sub->add_flag("--json", o->json, "Print one JSON object instead of a table");
  return {sub, [o] { return runEval(*o); }};
}

}  // namespace cdcr::cli
