// cdcr static: equilibria under a sweep of cable tensions (the analogue of Figs. 13-14).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "cdcr/io/files.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/io/geometry_json.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/statics/equilibrium.hpp"
#include "cdcr/plant/plant.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct StaticOptions {
  RobotOptions robot;
  std::string cables, tension, out, tip_force;
};

// One piece: "a:b:h" from a towards b (up or down) in steps of h > 0, inclusive of b up to
// rounding, or a single value.
void appendRange(const std::string& flag, const std::string& text, std::vector<double>& v) {
  const auto c1 = text.find(':');
  if (c1 == std::string::npos) {
    const Eigen::VectorXd x = parseList(flag, text);
    v.insert(v.end(), x.data(), x.data() + x.size());
    return;
  }
  const auto c2 = text.find(':', c1 + 1);
  if (c2 == std::string::npos) throw UsageError(fmt::format("{}: expected start:stop:step, got '{}'", flag, text));
  const double a = parseList(flag, text.substr(0, c1))[0], b = parseList(flag, text.substr(c1 + 1, c2 - c1 - 1))[0],
               h = parseList(flag, text.substr(c2 + 1))[0];
  if (!(h > 0)) throw UsageError(fmt::format("{}: need step > 0 (the range runs from start to stop, up or down), got '{}'", flag, text));
  const double count = std::floor(std::abs(b - a) / h * (1 + 1e-12) + 1e-9) + 1;
  if (!(count + static_cast<double>(v.size()) <= 1e6))
    throw UsageError(fmt::format("{}: '{}' gives {:g} points (at most 1e6 in all)", flag, text, count));
  const long n = static_cast<long>(count);
  const double signed_h = b < a ? -h : h;
  for (long i = 0; i < n; ++i) v.push_back(a + i * signed_h);
}

// A comma-separated list of pieces (appendRange): "0:40:0.5,39.5:0:0.5" pulls up, then releases.
std::vector<double> parseRange(const std::string& flag, const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    appendRange(flag, text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

int runStatic(const StaticOptions& o) {
  const Robot robot = o.robot.load();
  if (o.cables.empty() != o.tension.empty())
    throw UsageError("--cables and --tension: give both (the cables to pull and their tensions), or neither");
  if (o.cables.empty() && o.tip_force.empty()) throw UsageError("give --cables with --tension, or --tip-force, or both");
  const std::vector<int> cables = o.cables.empty() ? std::vector<int>{} : parseCables("--cables", o.cables, robot.ncables());
  const std::vector<double> tensions = o.tension.empty() ? std::vector<double>{0.0} : parseRange("--tension", o.tension);
  for (double t : tensions)
    if (t < 0) throw UsageError(fmt::format("--tension: {} N is negative, but cables can only pull", t));
  Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();
  if (!o.tip_force.empty()) {
    const Eigen::VectorXd f = parseList("--tip-force", o.tip_force);
    if (f.size() != 3) throw UsageError(fmt::format("--tip-force: expected FX,FY,FZ [N], got '{}'", o.tip_force));
    tip_force = f;
  }
  std::vector<std::string> rerun = {"static", "--robot", "inputs/robot.yaml"};
  if (!o.cables.empty()) rerun.insert(rerun.end(), {"--cables", o.cables, "--tension", o.tension});
  if (!o.tip_force.empty()) rerun.insert(rerun.end(), {"--tip-force", o.tip_force});
  io::currentRun().inputs = io::resolvedRobotInputs(robot, {}, rerun);
  io::OutputDir out("--out", o.out);  // checked and prepared before the sweep
  const std::vector<SweepPoint> sweep = staticSweep(robot, cables, tensions, {}, tip_force);

  const int n = robot.nq();
  // A resolved model's coordinates follow the status column (q<k>_<j>, the shape).
  const bool cosserat = robot.model.type == ModelType::cosserat;
  const std::vector<std::string> coords = cosserat ? std::vector<std::string>{} : makePlant(robot)->stateColumns();
  const bool resolved = !cosserat && static_cast<int>(coords.size()) != n;
  std::string csv = "tension";
  for (int k = 1; k <= n; ++k) csv += fmt::format(",theta{}", k);
  csv += ",tip_x,tip_y,tip_z,residual,iterations,stable,status";
  if (cosserat)  // the rod's twist of every module [rad]
    for (int k = 1; k <= n; ++k) csv += fmt::format(",twist{}", k);
  if (resolved)
    for (const std::string& c : coords) csv += "," + c;
  csv += "\n";
  int flagged = 0;
  for (const SweepPoint& p : sweep) {
    csv += fmt::format("{:.17g}", p.tension);
    for (int k = 0; k < n; ++k) csv += fmt::format(",{:.17g}", p.theta[k]);
    csv += fmt::format(",{:.17g},{:.17g},{:.17g},{:.3g},{},{},{}", p.tip.x(), p.tip.y(), p.tip.z(), p.equilibrium.residual,
                       p.equilibrium.iterations, p.equilibrium.stable ? 1 : 0, io::toString(p.status));
    if (resolved)
      for (Eigen::Index j = 0; j < p.equilibrium.q.size(); ++j) csv += fmt::format(",{:.17g}", p.equilibrium.q[j]);
    if (cosserat)
      for (int k = 0; k < n; ++k) csv += fmt::format(",{:.17g}", p.twist[k]);
    csv += "\n";
    if (p.status != SweepStatus::Ok) {
      ++flagged;
      std::cerr << fmt::format("cdcr: tension {} N: {}\n", p.tension, io::toString(p.status));
    }
  }
  out.commit({{"static.csv", csv}, {"geometry.json", io::geometryJson(robot, cables, false)}});
  std::cout << fmt::format("static: {} points, {} flagged -> {}/static.csv\n", sweep.size(), flagged, o.out);
  return kOk;
}

}  // namespace

Command addStaticCommand(CLI::App& app) {
  auto o = std::make_shared<StaticOptions>();
  CLI::App* sub = app.add_subcommand("static", "Equilibria under a sweep of cable tensions; write static.csv");
  o->robot.add(*sub);
  sub->add_option("--cables", o->cables, "Cables to pull, e.g. 1_1 or 1_1,2_1 (all get the same tension)");
  sub->add_option("--tension", o->tension,
                  "Tension [N]: values and start:stop:step ranges (up or down), comma-separated, e.g. 0:40:0.5,39.5:0:0.5");
  sub->add_option("--out", o->out, "Output folder (created if missing)")->required();
  sub->add_option("--tip-force", o->tip_force, "A constant dead load FX,FY,FZ [N] in the base frame at the robot's tip");
  return {sub, [o] { return runStatic(*o); }};
}

}  // namespace cdcr::cli
