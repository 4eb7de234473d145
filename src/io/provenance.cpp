// provenance.json and inputs/ of a run folder (docs/cli.md, "Provenance").
#include "cdcr/io/provenance.hpp"

#include <Eigen/Core>
#include <boost/version.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/kinematics/inverse_kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "yaml_util.hpp"

namespace cdcr::io {

namespace fs = std::filesystem;
using namespace detail;

namespace {

std::string isoUtc(std::chrono::system_clock::time_point t) {
  const auto since = t.time_since_epoch();
  const std::time_t secs = std::chrono::duration_cast<std::chrono::seconds>(since).count();
  const long ms = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(since).count() % 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf, ms);
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) break;
      const auto first = line.find_first_not_of(" \t", colon + 1);
      return first == std::string::npos ? "" : line.substr(first);
    }
  return "unknown";
}

std::string exact(double v) { return fmt::format("{}", v); }  // the shortest text that reads back as v

// Assignments applied to a file after it is written and before it is run (the `set` of a
// comparison's controllers, a tuning file's `set`): a default is written only where each of
// them gives the same on the file as written as on the file as given.
struct LaterSets {
  std::vector<std::string> paths;  ///< the key paths they assign ("controller.preset", ...)

  // Whether the default of `key` may be written: no assignment goes inside it ("key.x": the
  // written value may be a list where the file had a mapping, as for the gains), and none
  // changes what its default is (`depends`: controller.preset for the gains, robot for the
  // per-module lists). An assignment of `key` itself or of a mapping above it replaces the
  // written value, as it would have replaced the default.
  bool allow(const std::string& key, std::initializer_list<const char*> depends = {}) const {
    for (const std::string& p : paths) {
      if (p.rfind(key + ".", 0) == 0) return false;
      for (const std::string d : depends)
        if (p == d || p.rfind(d + ".", 0) == 0 || p.rfind(d + "[", 0) == 0) return false;
    }
    return true;
  }
};

LaterSets laterSets(const YAML::Node& set) {
  LaterSets l;
  for (std::size_t j = 0; set && set.IsSequence() && j < set.size(); ++j)
    if (set[j].IsScalar()) l.paths.push_back(set[j].Scalar().substr(0, set[j].Scalar().find('=')));
  return l;
}

YAML::Node flowNumbers(const Eigen::VectorXd& v) {
  std::vector<std::string> items;
  for (Eigen::Index i = 0; i < v.size(); ++i) items.push_back(exact(v[i]));
  return flowSequence(items);
}

std::string boolText(bool b) { return b ? "true" : "false"; }

// An output limit: the shortest text of a finite value, YAML's .inf and -.inf (which the
// loader reads, docs/scenario-file.md) for the unbounded default.
std::string limitText(double v) { return std::isfinite(v) ? exact(v) : v > 0 ? ".inf" : "-.inf"; }

// The defaults of the run settings, written out where the file leaves them (the values the
// loader used, the shortest text of each that reads back as the same double).
void writeDefaults(YAML::Node& root, const Scenario& sc, const LaterSets& later, bool tracking = false) {
  if (!root["output"] || !root["output"]["dt"]) root["output"]["dt"] = exact(sc.dt_out);
  YAML::Node ig = root["integrator"];
  fillDefault(ig, "method", toString(sc.integrator.method));
  fillDefault(ig, "rtol", exact(sc.integrator.rtol));
  fillDefault(ig, "atol", exact(sc.integrator.atol));
  fillDefault(ig, "step", exact(sc.integrator.step));
  fillDefault(ig, "rho_inf", exact(sc.integrator.rho_inf));
  fillDefault(ig, "max_steps", std::to_string(sc.integrator.max_steps));
  root["integrator"] = ig;
  for (const auto& [key, v] : {std::pair<const char*, const Eigen::VectorXd*>{"q", &sc.q0}, {"qd", &sc.qd0}})
    if ((!root["initial"] || !root["initial"][key]) &&
        (tracking ? later.allow(std::string("initial.") + key, {"robot", "trajectory", "ik"})  // the reference's start
                  : later.allow(std::string("initial.") + key, {"robot"})))
      root["initial"][key] = flowNumbers(*v);
  // The optional numbers of the tension profiles (0 where the file leaves them out).
  if (YAML::Node in = root["inputs"]; in && in.IsSequence())
    for (std::size_t i = 0; i < in.size(); ++i) {
      YAML::Node p = in[i];
      if (!p.IsMap() || !p["type"] || !p["type"].IsScalar()) continue;
      const std::string type = p["type"].Scalar();
      for (const char* key : type == "step"   ? std::vector<const char*>{"before", "t0"}
                             : type == "ramp" ? std::vector<const char*>{"from", "t0"}
                             : type == "sine" ? std::vector<const char*>{"phase"}
                                              : std::vector<const char*>{})
        fillDefault(p, key, "0");
    }
  // The set-point's tensions: 0 for each cable the file leaves out.
  if (YAML::Node r = root["reference"]; r && r.IsMap() && r["equilibrium_of"] && r["equilibrium_of"].IsMap()) {
    YAML::Node eq = r["equilibrium_of"];
    for (int i = 0; i < sc.robot.ncables(); ++i) fillDefault(eq, cableName(i).c_str(), "0");
  }
}

// The controller block as loaded: every module's gains (after its preset) and every setting
// the file leaves out. A tracking file takes no `feedforward` (its mode says).
void writeControllerDefaults(YAML::Node& root, const ControllerSpec& c, const LaterSets& later, bool tracking = false) {
  YAML::Node n = root["controller"];
  if (later.allow("controller.gains", {"controller.preset", "robot"})) {
    YAML::Node gains(YAML::NodeType::Sequence);
    gains.SetStyle(YAML::EmitterStyle::Flow);
    for (const PidGains& g : c.modules) {
      YAML::Node m(YAML::NodeType::Map);
      m.SetStyle(YAML::EmitterStyle::Flow);
      m["kp"] = exact(g.kp), m["ki"] = exact(g.ki), m["kd"] = exact(g.kd), m["lambda"] = exact(g.lambda), m["mu"] = exact(g.mu);
      gains.push_back(m);
    }
    n["gains"] = gains;
  }
  fillDefault(n, "derivative_on", c.derivative_on_measurement ? "measurement" : "error");
  if (!tracking) fillDefault(n, "feedforward", boolText(c.feedforward));
  fillDefault(n, "derivative_filter", exact(c.derivative_filter));
  fillDefault(n, "sample_time", exact(c.sample_time));
  fillDefault(n, "gl_memory", std::to_string(c.gl_memory));
  fillDefault(n, "sampled_fractional", c.sampled_oustaloup ? "oustaloup" : "grunwald_letnikov");
  fillDefault(n, "pretension", exact(c.allocation.pretension));
  fillDefault(n, "max_tension", exact(c.allocation.max_tension));
  fillDefault(n, "u_min", limitText(c.u_min));
  fillDefault(n, "u_max", limitText(c.u_max));
  root["controller"] = n;
}

// A tracking file's own defaults: duration (the reference's end), mode, every ik setting
// (the joint limits of the robot when not given), a path's every setting, workspace.samples.
void writeTrackDefaults(YAML::Node& root, const TrackFile& f, const LaterSets& later) {
  const TrackingScenario& ts = f.scenario;
  if (later.allow("duration", {"trajectory"})) fillDefault(root, "duration", exact(ts.plant.duration));  // the reference's end
  fillDefault(root, "mode", toString(ts.mode));
  YAML::Node ik = root["ik"];
  if (later.allow("ik.weights", {"trajectory"})) fillDefault(ik, "weights", flowNumbers(f.ik.weights));
  if (later.allow("ik.limits", {"robot"}))
    fillDefault(ik, "limits", flowNumbers(f.ik.limits.size() ? f.ik.limits : defaultJointLimits(ts.plant.robot)));
  fillDefault(ik, "tolerance", exact(f.ik.position_tolerance));
  fillDefault(ik, "gradient_tolerance", exact(f.ik.gradient_tolerance));
  fillDefault(ik, "max_iterations", std::to_string(f.ik.max_iterations));
  fillDefault(ik, "multi_start", boolText(f.ik.multi_start));
  fillDefault(ik, "max_starts", std::to_string(f.ik.max_starts));
  root["ik"] = ik;
  if (YAML::Node tr = root["trajectory"]; tr && tr.IsMap() && tr["type"] && tr["type"].Scalar() == "path") {
    const PathShape& p = f.path;
    fillDefault(tr, "shape", p.shape);
    fillDefault(tr, "center", flowNumbers(p.center));
    if (later.allow("trajectory.height", {"robot"})) fillDefault(tr, "height", exact(p.height));
    fillDefault(tr, "radius", exact(p.radius));
    fillDefault(tr, "radius_start", exact(p.radius_start));
    fillDefault(tr, "turns", exact(p.turns));
    fillDefault(tr, "phase", exact(p.phase));
    fillDefault(tr, "duration", exact(p.duration));
    fillDefault(tr, "timing", p.timing);
    fillDefault(tr, "knot_spacing", exact(f.knot_spacing));
  }
  YAML::Node w = root["workspace"];
  fillDefault(w, "samples", std::to_string(f.workspace_samples));
  root["workspace"] = w;
  if (YAML::Node c = root["controller"]; c && c.IsMap()) writeControllerDefaults(root, ts.controller, later, true);
}

std::string emit(const YAML::Node& root, const std::string& header) {
  YAML::Emitter em;
  em.SetDoublePrecision(17);
  em << root;
  return header + em.c_str() + "\n";
}

// The scenario or tracking file at `path` as run: `overrides` applied, the robot as the file
// `robot_file` (beside it), CSV files copied beside it as <stem>.<what>.csv, the name explicit.
// Adds the files to `out` under `folder` and returns the file's text.
std::string resolveScenario(const std::string& path, const std::vector<std::string>& overrides, const Scenario& plant,
                            const std::string& folder, const std::string& stem, const std::string& robot_file, ResolvedInputs& out,
                            const ControllerSpec* controller = nullptr, const LaterSets& later = {}, const TrackFile* track = nullptr) {
  const Robot& robot = plant.robot;
  YAML::Node root = loadDocument(readTextFile(path, "scenario file"), path, "scenario file");
  for (const std::string& o : overrides) applyOverride(root, o);
  const std::string base = fs::path(path).parent_path().string();
  if (!root["name"]) root["name"] = fs::path(path).stem().string();  // the default, written out
  writeDefaults(root, plant, later, track != nullptr);
  if (controller && root["controller"] && root["controller"].IsMap()) writeControllerDefaults(root, *controller, later);
  if (track) writeTrackDefaults(root, *track, later);
  YAML::Node r(YAML::NodeType::Map);
  r["file"] = robot_file;
  root["robot"] = r;
  out.files.push_back({folder + robot_file, robotToYaml(robot)});
  if (YAML::Node in = root["inputs"]; in && in.IsSequence())
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i].IsMap() && in[i]["file"] && in[i]["file"].IsScalar()) {
        const std::string copy = fmt::format("{}.input{}.csv", stem, i);
        out.files.push_back({folder + copy, readInputFile(resolvePath(base, in[i]["file"].Scalar()), "CSV file")});
        in[i]["file"] = copy;
      }
  if (YAML::Node tr = root["trajectory"]; tr && tr.IsMap() && tr["file"] && tr["file"].IsScalar()) {
    const std::string copy = stem + ".trajectory.csv";
    out.files.push_back({folder + copy, readInputFile(resolvePath(base, tr["file"].Scalar()), "CSV file")});
    tr["file"] = copy;
  }
  return emit(root, "# As run by cdcr: overrides applied, every default written out, the robot and CSV files copied beside it.\n");
}

// The scenario files of a comparison or tuning, each resolved under scenarios/: returns
// their names relative to the top file.
std::string nestedScenario(const std::string& file, std::size_t k, ResolvedInputs& out, const LaterSets& later) {
  const ScenarioFile loaded = loadScenario(file);
  // <k>-<stem>; a file already so named (inputs/ being resolved again) keeps its name.
  const std::string prefix = fmt::format("{}-", k + 1), own = fs::path(file).stem().string();
  const std::string stem = own.rfind(prefix, 0) == 0 ? own : prefix + own;
  const std::string text = resolveScenario(file, {}, loaded.plant, "scenarios/", stem, stem + ".robot.yaml", out,
                                           loaded.closed_loop ? &loaded.closed_loop->controller : nullptr, later);
  out.files.push_back({"scenarios/" + stem + ".yaml", text});
  return "scenarios/" + stem + ".yaml";
}

}  // namespace

RunRecord& currentRun() {
  static RunRecord record;
  return record;
}

void beginRun(int argc, const char* const* argv, const std::string& command) {
  RunRecord& r = currentRun();
  r = RunRecord{};
  r.active = true;
  r.command = command;
  for (int i = 0; i < argc; ++i) r.argv.emplace_back(argv[i]);
  std::error_code ec;
  r.working_directory = fs::current_path(ec).string();
  r.start = std::chrono::system_clock::now();
  r.start_steady = std::chrono::steady_clock::now();
}

std::string provenanceJson(const RunRecord& r) {
  const auto end = std::chrono::system_clock::now();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start_steady).count();
  const BuildInfo b = buildInfo();
  nlohmann::ordered_json j;
  j["cdcr"] = {{"version", b.version}, {"revision", b.revision}, {"dirty", b.dirty}};
  j["command"] = r.command;
  j["argv"] = r.argv;
  j["working_directory"] = r.working_directory;
  j["start_time"] = isoUtc(r.start);
  j["end_time"] = isoUtc(end);
  j["wall_time"] = wall;
  j["threads"] = r.threads;
  nlohmann::ordered_json seeds = nlohmann::ordered_json::object();
  for (const auto& [name, value] : r.seeds) seeds[name] = value;
  j["seeds"] = seeds;
  j["host"] = {{"cpu_model", cpuModel()}, {"cores", std::max(1u, std::thread::hardware_concurrency())}};
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) == 0) j["host"]["name"] = std::string(host);
  j["build"] = {{"compiler", b.compiler}, {"build_type", b.build_type}};
  nlohmann::ordered_json libs = {
      {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"boost", fmt::format("{}.{}.{}", BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)},
      {"yaml-cpp", b.yaml_cpp},
      {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
      {"nlohmann-json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)}};
  if (r.command == "tune") libs["pagmo"] = b.pagmo;
  j["libraries"] = libs;
  nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
  for (const auto& f : r.inputs.files) inputs.push_back("inputs/" + f.first);
  j["inputs"] = inputs;
  j["rerun"] = r.inputs.rerun;
  return j.dump(2) + "\n";
}

std::vector<std::pair<std::string, std::string>> provenanceFiles() {
  const RunRecord& r = currentRun();
  if (!r.active) return {};
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& [name, content] : r.inputs.files) files.push_back({"inputs/" + name, content});
  files.push_back({"provenance.json", provenanceJson(r)});
  return files;
}

ResolvedInputs resolvedScenarioInputs(const std::string& command, const std::string& path, const std::vector<std::string>& overrides,
                                      const Scenario& plant, const std::vector<std::string>& extra, const ControllerSpec* controller,
                                      const std::vector<std::string>& later) {
  ResolvedInputs out;
  const std::string stem = command == "track" ? "track" : "scenario";
  const std::string text = resolveScenario(path, overrides, plant, "", stem, "robot.yaml", out, controller, LaterSets{later});
  out.files.insert(out.files.begin(), {stem + ".yaml", text});
  out.rerun = {command, "inputs/" + stem + ".yaml"};
  out.rerun.insert(out.rerun.end(), extra.begin(), extra.end());
  return out;
}

ResolvedInputs resolvedTrackInputs(const std::string& path, const std::vector<std::string>& overrides, const TrackFile& loaded,
                                   const std::vector<std::string>& extra, const std::vector<std::string>& later) {
  ResolvedInputs out;
  const std::string text =
      resolveScenario(path, overrides, loaded.scenario.plant, "", "track", "robot.yaml", out, nullptr, LaterSets{later}, &loaded);
  out.files.insert(out.files.begin(), {"track.yaml", text});
  out.rerun = {"track", "inputs/track.yaml"};
  out.rerun.insert(out.rerun.end(), extra.begin(), extra.end());
  return out;
}

ResolvedInputs resolvedComparisonInputs(const std::string& path, const std::vector<std::string>& overrides,
                                        const std::vector<std::string>& later_sets) {
  ResolvedInputs out;
  YAML::Node root = loadDocument(readTextFile(path, "comparison file"), path, "comparison file");
  for (const std::string& o : overrides) applyOverride(root, o);
  if (!root["name"]) root["name"] = fs::path(path).stem().string();
  const std::string base = fs::path(path).parent_path().string();
  // Every controller's set is applied to every scenario: the defaults they could change stay implicit.
  LaterSets later{later_sets};
  YAML::Node cs = root["controllers"];
  for (std::size_t i = 0; cs && cs.IsSequence() && i < cs.size(); ++i) {
    if (!cs[i].IsMap()) continue;
    const LaterSets own = laterSets(cs[i]["set"]);
    later.paths.insert(later.paths.end(), own.paths.begin(), own.paths.end());
    if (!cs[i]["set"]) cs[i]["set"] = flowSequence({});
  }
  YAML::Node sc = root["scenarios"];
  for (std::size_t k = 0; sc && sc.IsSequence() && k < sc.size(); ++k)
    sc[k] = nestedScenario(resolvePath(base, sc[k].Scalar()), k, out, later);
  out.files.insert(out.files.begin(),
                   {"comparison.yaml", emit(root, "# As run by cdcr compare: every scenario resolved under scenarios/.\n")});
  out.rerun = {"compare", "inputs/comparison.yaml"};
  return out;
}

ResolvedInputs resolvedTuningInputs(const std::string& path, const std::vector<std::string>& overrides,
                                    const std::vector<std::string>& later_sets) {
  ResolvedInputs out;
  YAML::Node root = loadDocument(readTextFile(path, "tuning file"), path, "tuning file");
  for (const std::string& o : overrides) applyOverride(root, o);
  if (!root["name"]) root["name"] = fs::path(path).stem().string();
  const std::string base = fs::path(path).parent_path().string();
  LaterSets later = laterSets(root["set"]);  // applied to every scenario
  later.paths.insert(later.paths.end(), later_sets.begin(), later_sets.end());
  YAML::Node sc = root["scenarios"];
  for (std::size_t k = 0; sc && sc.IsSequence() && k < sc.size(); ++k) {
    if (sc[k].IsMap())
      sc[k]["file"] = nestedScenario(resolvePath(base, sc[k]["file"].Scalar()), k, out, later);
    else
      sc[k] = nestedScenario(resolvePath(base, sc[k].Scalar()), k, out, later);
  }
  out.files.insert(out.files.begin(),
                   {"tuning.yaml", emit(root, "# As run by cdcr tune: overrides applied, every scenario resolved under scenarios/.\n")});
  out.rerun = {"tune", "inputs/tuning.yaml"};
  return out;
}

ResolvedInputs resolvedRobotInputs(const Robot& robot, const std::vector<std::pair<std::string, std::string>>& copies,
                                   std::vector<std::string> args) {
  ResolvedInputs out;
  out.files.push_back({"robot.yaml", robotToYaml(robot)});
  for (const auto& [name, source] : copies) out.files.push_back({name, readInputFile(source, "CSV file")});
  out.rerun = std::move(args);
  return out;
}

std::string robotLabel(const Robot& robot) {
  for (const std::string& name : presets::names())
    if (robot.name == name) {
      // The model (cc, pcc, cosserat and its resolution) is how the robot is computed, not
      // which robot it is: a preset run on another model keeps its name.
      const Robot preset = presets::byName(name);
      Robot same_model = robot;
      same_model.model = preset.model;
      return robotToYaml(same_model) == robotToYaml(preset) ? name : name + " (modified)";
    }
  return robot.name;
}

}  // namespace cdcr::io
