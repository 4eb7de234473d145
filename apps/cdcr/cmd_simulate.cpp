// cdcr simulate: run a scenario file, write DIR/timeseries.csv and DIR/summary.json.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/geometry_json.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/results.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

/// The printed line of summary.json's metrics (the same numbers, 4 significant digits).
std::string resultLine(const ControlMetrics& m) {
  return fmt::format(
      "ITAE {:.4g} rad s^2, IAE {:.4g} rad s, overshoot {:.4g} %, rise {:.4g} s, settling {:.4g} s, "
      "steady-state error {:.4g} rad, peak tension {:.4g} N",
      m.itae, m.iae, m.overshoot, m.rise_time, m.settling_time, m.steady_state_error, m.peak_tension);
}

std::string resultLine(const RunSummary& s) {
  std::string line;
  for (std::size_t k = 0; k < s.peak_angle.size(); ++k)
    line += fmt::format("{}module {}: peak |theta| {:.4g} rad at {:.4g} s, dominant frequency {:.4g} Hz", k ? "; " : "", k + 1,
                        s.peak_angle[k], s.peak_time[k], s.dominant_frequency[k]);
  return line;
}

struct SimulateOptions {
  std::string scenario, out, duration, dt_out;
  bool duration_given = false, dt_out_given = false;  // an empty value is an error, not "unset"
  std::vector<std::string> sets;
};

int runSimulate(const SimulateOptions& o) {
  std::vector<std::string> overrides = o.sets;
  if (o.duration_given) overrides.push_back("duration=" + formatNumber(parseNumberOption("--duration", o.duration)));
  if (o.dt_out_given) overrides.push_back("output.dt=" + formatNumber(parseNumberOption("--dt-out", o.dt_out)));
  io::ScenarioFile file;
  try {
    file = io::loadScenario(o.scenario, overrides);
    io::currentRun().inputs = io::resolvedScenarioInputs("simulate", o.scenario, overrides, file.plant, {},
                                                         file.closed_loop ? &file.closed_loop->controller : nullptr);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  io::OutputDir out("--out", o.out);  // checked and prepared before the run
  const Scenario& sc = file.plant;
  Trajectory tr;
  Table series;
  RunSummary summary;
  std::string json, metrics;
  if (file.closed_loop) {
    const ClosedLoopTrajectory cl = simulateClosedLoop(*file.closed_loop);
    tr = cl.plant;
    series = closedLoopSeries(*file.closed_loop, cl);
    summary = summarize(*file.closed_loop, series);
    json = io::simulationSummaryJson(*file.closed_loop, cl, summary);
    metrics = resultLine(controlMetrics(*file.closed_loop, cl));
  } else {
    tr = simulate(sc);
    series = timeSeries(sc.robot, tr);
    summary = summarize(sc, series);
    json = io::simulationSummaryJson(sc, tr, summary);
    metrics = resultLine(summary);
  }
  out.commit({{"timeseries.csv", io::formatCsv(series)}, {"geometry.json", io::geometryJson(sc.robot)}, {"summary.json", json}});
  const auto& st = tr.integration.stats;
  const std::vector<std::string> warnings =
      file.closed_loop ? memoryWarnings(file.closed_loop->controller, sc.duration) : std::vector<std::string>{};
  if (tr.integration.status != IntegrationStatus::Ok) {
    std::cerr << fmt::format("cdcr: {}: diverged: {} (results up to then in {})\n", sc.name, tr.integration.message, o.out);
    for (const std::string& w : warnings) std::cerr << fmt::format("cdcr: warning: {}\n", w);
    return kFailure;
  }
  std::cout << fmt::format("{}: ok{}, {} samples over {} s, {} steps, {} evaluations, {:.3f} ms -> {}\n  {}\n", sc.name,
                           warningCount(warnings), tr.t.size(), sc.duration, st.steps, st.rhs_evaluations, st.wall_time * 1e3, o.out,
                           metrics);
  for (const std::string& w : warnings) std::cout << fmt::format("  warning: {}\n", w);
  return kOk;
}

}  // namespace

Command addSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "Run a scenario file; write timeseries.csv and summary.json");
  sub->add_option("scenario", o->scenario, "Scenario file (YAML, see docs/scenario-file.md)")->required();
  sub->add_option("--out", o->out, "Output folder (created if missing)")->required();
  sub->add_option("--duration", o->duration, "Override the duration [s]")->each([o](const std::string&) { o->duration_given = true; });
  sub->add_option("--dt-out", o->dt_out, "Override the output grid spacing [s]")->each([o](const std::string&) { o->dt_out_given = true; });
  sub->add_option("--set", o->sets, "Override any key: key.path=value (repeatable), e.g. integrator.rtol=1e-8");
  return {sub, [o] { return runSimulate(*o); }};
}

}  // namespace cdcr::cli
