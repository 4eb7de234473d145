// cdcr calibrate: fit model parameters to measured static tip positions.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cdcr/calibration/calibration.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct CalibrateOptions {
  RobotOptions robot;
  std::string data, fit = "bending_stiffness", out;
};

std::vector<TipMeasurement> readBench(const std::string& path, const Robot& robot) {
  io::CsvData csv;
  try {
    csv = io::readCsv(path);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  const int nc = robot.ncables();
  std::vector<int> cable_col(nc, -1);
  int tip_col[3] = {-1, -1, -1};
  for (std::size_t j = 0; j < csv.header.size(); ++j) {
    const std::string& h = csv.header[j];
    bool known = false;
    for (int a = 0; a < 3; ++a)
      if (h == fmt::format("tip_{}", "xyz"[a])) tip_col[a] = static_cast<int>(j), known = true;
    for (int c = 0; c < nc; ++c)
      if (h == fmt::format("F{}", cableName(c))) cable_col[c] = static_cast<int>(j), known = true;
    if (!known) throw UsageError(fmt::format("{}: column '{}' is neither a tension F1_1..F{}_2 nor tip_x/tip_y/tip_z", path, h, nc / 2));
  }
  for (int a = 0; a < 3; ++a)
    if (tip_col[a] < 0) throw UsageError(fmt::format("{}: missing column tip_{} (measured tip [m])", path, "xyz"[a]));
  std::vector<TipMeasurement> rows(csv.columns[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].tensions = Eigen::VectorXd::Zero(nc);
    for (int c = 0; c < nc; ++c)
      if (cable_col[c] >= 0) rows[i].tensions[c] = csv.columns[cable_col[c]][i];
    for (int a = 0; a < 3; ++a) rows[i].tip[a] = csv.columns[tip_col[a]][i];
  }
  return rows;
}

std::vector<std::string> splitNames(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

int runCalibrate(const CalibrateOptions& o) {
  const Robot robot = o.robot.load();
  const std::vector<TipMeasurement> data = readBench(o.data, robot);
  io::currentRun().inputs = io::resolvedRobotInputs(
      robot, {{"data.csv", o.data}}, {"calibrate", "--robot", "inputs/robot.yaml", "--data", "inputs/data.csv", "--fit", o.fit});
  io::OutputDir out("--out", o.out);  // checked and prepared before the fit
  CalibrationResult r;
  try {
    r = calibrate(robot, data, splitNames(o.fit));
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  nlohmann::ordered_json j;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["measurements"] = data.size();
  j["evaluations"] = r.evaluations;
  j["rms_residual"] = r.rms;
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.names.size(); ++i)
    params.push_back({{"name", r.names[i]}, {"initial", r.initial[i]}, {"value", r.values[i]}, {"std_error", r.std_errors[i]}});
  j["parameters"] = params;
  nlohmann::ordered_json cov = nlohmann::ordered_json::array();
  for (Eigen::Index a = 0; a < r.covariance.rows(); ++a) {
    std::vector<double> row(r.covariance.cols());
    for (Eigen::Index b = 0; b < r.covariance.cols(); ++b) row[b] = r.covariance(a, b);
    cov.push_back(row);
  }
  j["covariance"] = cov;
  std::string res = "row,residual_x,residual_y,residual_z,residual_norm\n";
  for (Eigen::Index i = 0; i < r.residuals.rows(); ++i)
    res += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g}\n", i + 1, r.residuals(i, 0), r.residuals(i, 1), r.residuals(i, 2),
                       r.residuals.row(i).norm());
  std::vector<std::pair<std::string, std::string>> files = {{"calibration.json", j.dump(2) + "\n"}, {"residuals.csv", res}};
  if (r.converged) files.push_back({"robot.yaml", io::robotToYaml(r.robot)});
  out.commit(files);

  std::cout << fmt::format("calibration on {} measurements: {}, rms residual {:.4g} m\n", data.size(),
                           r.converged ? "converged" : "NOT converged", r.rms);
  for (std::size_t i = 0; i < r.names.size(); ++i)
    std::cout << fmt::format("  {:<22} {:>14.6g} +- {:<12.3g} (from {:.6g})\n", r.names[i], r.values[i], r.std_errors[i], r.initial[i]);
  if (!r.converged) {
    std::cerr << "cdcr: calibration did not converge: " << r.message << "\n";
    return kFailure;
  }
  return kOk;
}

}  // namespace

Command addCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* sub = app.add_subcommand("calibrate", "Fit stiffness, mass and a frame offset to measured static tip positions");
  o->robot.add(*sub);
  sub->add_option("--data", o->data, "CSV with tension columns F1_1.. (missing = 0 N) and measured tip_x, tip_y, tip_z [m]")->required();
  sub->add_option("--fit", o->fit, "Parameters: bending_stiffness, bending_stiffness<k>, mass, mass<k>, offset")->capture_default_str();
  sub->add_option("--out", o->out, "Output folder: calibration.json, residuals.csv, robot.yaml")->required();
  return {sub, [o] { return runCalibrate(*o); }};
}

}  // namespace cdcr::cli
