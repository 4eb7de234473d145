#include "cdcr/io/comparison.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cdcr/io/files.hpp"
#include "cdcr/io/geometry_json.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/results.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/status.hpp"
#include "summary_json.hpp"
#include "yaml_util.hpp"

namespace cdcr::io {
namespace {
using namespace detail;
namespace fs = std::filesystem;

ClosedLoopScenario loadClosedLoop(const std::string& file, const std::vector<std::string>& overrides) {
  ScenarioFile f = loadScenario(file, overrides);
  if (!f.closed_loop) throw InvalidParameter(fmt::format("{}: not a closed-loop scenario (no controller block)", file));
  return *f.closed_loop;
}

// One controller of a comparison file: its label and the --set style assignments applied to
// every scenario.
struct ComparisonController {
  std::string label;
  std::vector<std::string> overrides;
};

std::string num(double v) { return std::isnan(v) ? "nan" : fmt::format("{:.6g}", v); }

// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csvField(const std::string& v) {
  if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
  std::string q = "\"";
  for (const char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// A Markdown table cell: '|' would end it.
std::string mdCell(const std::string& v) {
  std::string out;
  for (const char ch : v) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

}  // namespace

ComparisonStudy loadComparisonFile(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = loadDocument(readTextFile(path, "comparison file"), path, "comparison file");
  Ctx ctx{path, {}};
  for (const std::string& o : overrides) {
    applyOverride(root, o);
    ctx.overridden.push_back(o.substr(0, o.find('=')));
  }
  const std::string base = fs::path(path).parent_path().string();
  return locatedYamlErrors(path, [&] {
    rejectUnknownKeys(ctx, root, "", {"name", "description", "scenarios", "controllers"});
    ComparisonStudy study;
    std::vector<std::string> scenarios;  // resolved paths
    std::vector<ComparisonController> controllers;
    study.name = root["name"] ? text(ctx, root["name"], "name") : fs::path(path).stem().string();
    const YAML::Node sc = root["scenarios"];
    if (!sc || !sc.IsSequence() || sc.size() == 0) ctx.fail(sc ? sc : root, "scenarios", "expected a non-empty list of scenario files");
    for (std::size_t i = 0; i < sc.size(); ++i) {
      const std::string f = text(ctx, sc[i], fmt::format("scenarios[{}]", i));
      scenarios.push_back(resolvePath(base, f));
    }
    const YAML::Node cs = root["controllers"];
    if (!cs || !cs.IsSequence() || cs.size() == 0) ctx.fail(cs ? cs : root, "controllers", "expected a non-empty list of {label, set}");
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string p = fmt::format("controllers[{}]", i);
      rejectUnknownKeys(ctx, cs[i], p, {"label", "set"});
      if (!cs[i]["label"]) ctx.fail(cs[i], p + ".label", "missing");
      ComparisonController c;
      c.label = text(ctx, cs[i]["label"], p + ".label");
      try {
        checkPathName(p + ".label", c.label);  // it names the folder runs/<label>
      } catch (const InvalidParameter& e) {
        ctx.failAt(cs[i]["label"], e.what());
      }
      for (const ComparisonController& other : controllers)
        if (other.label == c.label) ctx.fail(cs[i]["label"], p + ".label", fmt::format("'{}' is used twice", c.label));
      if (const YAML::Node set = cs[i]["set"]) {
        if (!set.IsSequence()) ctx.fail(set, p + ".set", "expected a list of key.path=value assignments");
        for (std::size_t j = 0; j < set.size(); ++j) c.overrides.push_back(text(ctx, set[j], fmt::format("{}.set[{}]", p, j)));
      }
      controllers.push_back(c);
    }
    // Every combination now, so that a typo fails before hours of runs.
    for (const ComparisonController& c : controllers) {
      study.controllers.push_back(c.label);
      std::vector<std::string> names;  // each run's series goes to runs/<label>/<scenario name>/
      for (std::size_t i = 0; i < scenarios.size(); ++i) {
        const std::string& f = scenarios[i];
        std::string name;
        try {
          study.cases.push_back({c.label, loadClosedLoop(f, c.overrides)});
          name = study.cases.back().scenario.plant.name;
          checkPathName("name", name);
        } catch (const InvalidParameter& e) {
          throw InvalidParameter(fmt::format("{}: controller '{}': {}", path, c.label, e.what()));
        }
        for (std::size_t j = 0; j < names.size(); ++j)
          if (names[j] == name)
            ctx.fail(sc[i], fmt::format("scenarios[{}]", i),
                     fmt::format("its name '{}' is also that of scenarios[{}] (the runs would share runs/{}/{}/)", name, j, c.label, name));
        names.push_back(name);
      }
    }
    return study;
  });
}

std::vector<std::pair<std::string, std::string>> comparisonFiles(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const ComparisonRow& r : rows) {  // every run's time series, for plots
    const std::string dir = fmt::format("runs/{}/{}", r.controller, r.scenario);
    const Table series = closedLoopSeries(r.setup, r.run);
    const RunSummary s = summarize(r.setup, series);
    files.push_back({dir + "/timeseries.csv", formatCsv(series)});
    files.push_back({dir + "/geometry.json", geometryJson(r.setup.plant.robot)});
    files.push_back({dir + "/summary.json", simulationSummaryJson(r.setup, r.run, s)});
  }
  files.push_back({"comparison.csv", comparisonCsv(rows)});
  files.push_back({"comparison.md", comparisonMarkdown(study, rows)});
  files.push_back({"comparison.json", comparisonJson(study, rows)});
  return files;
}

std::string comparisonCsv(const std::vector<ComparisonRow>& rows) {
  std::string out =
      "controller,scenario,status,IAE,ISE,ITAE,overshoot,rise_time,settling_time,steady_state_error,peak_tension,"
      "control_effort,wall_time\n";
  for (const ComparisonRow& r : rows) {
    const ControlMetrics& m = r.metrics;
    out += fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.6g}\n", csvField(r.controller),
                       csvField(r.scenario), toString(r.status), m.iae, m.ise, m.itae, m.overshoot,
                       std::isnan(m.rise_time) ? "nan" : fmt::format("{:.17g}", m.rise_time),
                       std::isnan(m.settling_time) ? "nan" : fmt::format("{:.17g}", m.settling_time), m.steady_state_error, m.peak_tension,
                       m.control_effort, r.wall_time);
  }
  return out;
}

std::string comparisonMarkdown(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows) {
  std::string out = fmt::format("# {}\n\n", study.name);
  out +=
      "| controller | scenario | status | IAE [rad s] | ISE [rad² s] | ITAE [rad s²] | overshoot [%] | rise [s] | "
      "settling 2 % [s] | steady-state error [rad] | peak tension [N] | effort [N² s] |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ComparisonRow& r : rows) {
    const ControlMetrics& m = r.metrics;
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", mdCell(r.controller), mdCell(r.scenario),
                       toString(r.status), num(m.iae), num(m.ise), num(m.itae), num(m.overshoot), num(m.rise_time), num(m.settling_time),
                       num(m.steady_state_error), num(m.peak_tension), num(m.control_effort));
  }
  out += "\nNaN: the response never reached 90 % (rise) or did not stay within 2 % by the end (settling).\n";
  return out;
}

std::string comparisonJson(const ComparisonStudy& study, const std::vector<ComparisonRow>& rows) {
  nlohmann::ordered_json j;
  j["study"] = study.name;
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const ComparisonRow& r : rows) {
    nlohmann::ordered_json row = {{"controller", r.controller}, {"scenario", r.scenario}, {"status", toString(r.status)}};
    putMetrics(row, r.metrics);
    row["wall_time"] = r.wall_time;
    arr.push_back(row);
  }
  j["rows"] = arr;
  return j.dump(2) + "\n";
}

}  // namespace cdcr::io
