// cdcr eval: the model's quantities at one state, as JSON or as a table.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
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
  // The terms printed are the cc model's (one angle per module): a pcc robot must not be
  // evaluated with them silently.
  if (robot.model.type != ModelType::cc)
    throw UsageError("model.type: cdcr eval prints the cc model's terms (one angle per module), got pcc "
                     "(simulate, static, info and verify run every model)");
  const int n = robot.nq();
  const Eigen::VectorXd q = parseList("--q", o.q);
  if (q.size() != n) throw UsageError(fmt::format("--q: expected {} values (one per module), got {}", n, q.size()));
  const Eigen::VectorXd qd = o.qd.empty() ? Eigen::VectorXd::Zero(n) : parseList("--qd", o.qd);
  if (qd.size() != n) throw UsageError(fmt::format("--qd: expected {} values (one per module), got {}", n, qd.size()));
  const Eigen::VectorXd F = o.tensions.empty() ? Eigen::VectorXd::Zero(2 * n) : parseList("--tensions", o.tensions);
  if (F.size() != 2 * n)
    throw UsageError(fmt::format("--tensions: expected {} values (F1_1,F1_2,...: two per module), got {}", 2 * n, F.size()));
  for (Eigen::Index i = 0; i < F.size(); ++i)
    if (F[i] < 0.0) throw UsageError(fmt::format("--tensions: cable {} has {} N, but cables can only pull (>= 0)", cableName(static_cast<int>(i)), F[i]));

  if (const std::string why = outsideModelRange(robot, q); !why.empty())
    std::cerr << "cdcr: warning: " << why << ": a cable length is negative, the numbers describe no robot\n";
  Data data(robot);
  const Eigen::VectorXd Q = generalizedForce(robot, F);
  const Eigen::VectorXd qdd = forwardDynamics(robot, data, q, qd, Q);  // also fills M, c, K
  const Eigen::MatrixXd M = data.M;
  const Eigen::VectorXd c = data.c, K = data.K;
  const double T = kineticEnergy(robot, data, q, qd);
  const double U = potentialEnergy(robot, data, q);
  const Pose tip = tipPose(robot, q);
  const Eigen::VectorXd L = cableLengths(robot, q);

  if (o.json) {
    nlohmann::ordered_json j;
    j["robot"] = robot.name;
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
    j["tip"] = toJson(Eigen::VectorXd(tip.position));
    j["cable_lengths"] = toJson(L);
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (int i = 0; i < 2 * n; ++i) names.push_back(cableName(i));
    j["cables"] = names;
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::cout << fmt::format("robot {} ({} modules), SI units\n", robot.name, n);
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
  std::cout << fmt::format("{:<28}{}\n", "tip (x, y, z) [m]", row(tip.position));
  std::string names;
  for (int i = 0; i < 2 * n; ++i) names += fmt::format("{:>16}", fmt::format("L{}", cableName(i)));
  std::cout << fmt::format("{:<28}{}\n", "cables", names);
  std::cout << fmt::format("{:<28}{}\n", "cable lengths [m]", row(L));
  return kOk;
}

}  // namespace

Command addEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate M, c, K, Q, qdd, energies, tip and cable lengths at one state");
  o->robot.add(*sub);
  sub->add_option("--q", o->q, "Bending angles theta_1..theta_N [rad], comma-separated")->required();
  sub->add_option("--qd", o->qd, "Bending rates [rad/s], comma-separated (default 0)");
  sub->add_option("--tensions", o->tensions, "Cable tensions F1_1,F1_2,F2_1,... [N] (default 0)");
  sub->add_flag("--json", o->json, "Print one JSON object instead of a table");
  return {sub, [o] { return runEval(*o); }};
}

}  // namespace cdcr::cli
