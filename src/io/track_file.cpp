#include "cdcr/io/track_file.hpp"

#include <chrono>
#include <climits>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/model/limits.hpp"
#include "scenario_parts.hpp"
#include "summary_json.hpp"
#include "yaml_util.hpp"

namespace cdcr::io {
namespace {

using namespace detail;
namespace fs = std::filesystem;

const std::vector<std::string> kTrackKeys = {"name",    "description", "robot",  "trajectory", "ik",        "mode", "controller",
                                             "initial", "duration",    "output", "integrator", "workspace", "model"};
const std::vector<std::string> kPathKeys = {"type",  "shape", "center",   "height", "radius",      "radius_start",
                                            "turns", "phase", "duration", "timing", "knot_spacing"};

// A validate() message "<prefix>.<key>[i]: what" located at map[key] (and honouring --set).
[[noreturn]] void failAtKey(const Ctx& ctx, const YAML::Node& map, const std::string& prefix, const std::string& path,
                            const std::string& what) {
  if (path.rfind(prefix + ".", 0) == 0 && map.IsMap()) {
    const std::string key =
        path.substr(prefix.size() + 1, path.find('[') == std::string::npos ? std::string::npos : path.find('[') - prefix.size() - 1);
    if (map[key]) ctx.fail(map[key], path, what);
  }
  ctx.fail(map, path, what);
}

// A message without a key of its own: "<path>: what" read from the text.
[[noreturn]] void failValidation(const Ctx& ctx, const YAML::Node& map, const std::string& prefix, const std::string& message) {
  const auto colon = message.find(": ");
  const std::string path = colon == std::string::npos ? prefix : message.substr(0, colon);
  const std::string what = colon == std::string::npos ? message : message.substr(colon + 2);
  failAtKey(ctx, map, prefix, path, what);
}

// The library's InvalidParameter carries its key path: used as is when it lies under `prefix`.
[[noreturn]] void failValidation(const Ctx& ctx, const YAML::Node& map, const std::string& prefix, const std::invalid_argument& e) {
  const auto* p = dynamic_cast<const InvalidParameter*>(&e);
  if (p && (p->key() == prefix || p->key().rfind(prefix + ".", 0) == 0)) failAtKey(ctx, map, prefix, p->key(), p->problem());
  const std::string what = e.what();
  failValidation(ctx, map, prefix, what.rfind(prefix, 0) == 0 ? what : prefix + ": " + what);
}

bool boolean(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) ctx.fail(n, path, fmt::format("expected true or false, got {}", describe(n)));
  return b;
}

Eigen::VectorXd fixedNumbers(const Ctx& ctx, const YAML::Node& n, const std::string& path, int count, const char* what) {
  const std::vector<double> v = numbers(ctx, n, path);
  if (static_cast<int>(v.size()) != count) ctx.fail(n, path, fmt::format("expected {} values ({}), got {}", count, what, v.size()));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), count);
}

IkOptions parseIk(const Ctx& ctx, const YAML::Node& n, int nq, IkOptions o) {
  if (!n) return o;
  rejectUnknownKeys(ctx, n, "ik", {"weights", "limits", "tolerance", "gradient_tolerance", "max_iterations", "multi_start", "max_starts"});
  if (n["weights"]) o.weights = fixedNumbers(ctx, n["weights"], "ik.weights", 3, "w_x, w_y, w_z");
  if (n["limits"]) o.limits = fixedNumbers(ctx, n["limits"], "ik.limits", nq, "one per module [rad]");
  if (n["tolerance"]) o.position_tolerance = number(ctx, n["tolerance"], "ik.tolerance");
  if (n["gradient_tolerance"]) o.gradient_tolerance = number(ctx, n["gradient_tolerance"], "ik.gradient_tolerance");
  if (n["max_iterations"]) o.max_iterations = static_cast<int>(integerIn(ctx, n["max_iterations"], "ik.max_iterations", INT_MIN, INT_MAX));
  if (n["multi_start"]) o.multi_start = boolean(ctx, n["multi_start"], "ik.multi_start");
  if (n["max_starts"]) o.max_starts = static_cast<int>(integerIn(ctx, n["max_starts"], "ik.max_starts", INT_MIN, INT_MAX));
  try {
    o.validate(nq);
  } catch (const std::invalid_argument& e) {
    failValidation(ctx, n, "ik", e);
  }
  return o;
}

// Waypoints: a list of {t, theta} or {t, tip}, or a CSV file with t and theta1..N or tip_x, tip_y, tip_z.
struct Waypoints {
  std::vector<double> t;
  Eigen::MatrixXd values;  // rows: waypoints; N angles or 3 tip coordinates
  bool tip = false;
};

Waypoints parseWaypoints(const Ctx& ctx, const YAML::Node& tr, int nq, const std::string& base_dir) {
  rejectUnknownKeys(ctx, tr, "trajectory", {"type", "points", "file"});
  Waypoints w;
  if (tr["points"] && tr["file"]) ctx.fail(tr, "trajectory", "give points or file, not both");
  if (const YAML::Node pts = tr["points"]) {
    if (!pts.IsSequence() || pts.size() < 2)
      ctx.fail(pts, "trajectory.points", fmt::format("expected a list of at least 2 waypoints, got {}", describe(pts)));
    w.tip = pts[0].IsMap() && pts[0]["tip"];
    const int cols = w.tip ? 3 : nq;
    w.values.resize(static_cast<Eigen::Index>(pts.size()), cols);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string path = fmt::format("trajectory.points[{}]", i);
      const YAML::Node p = pts[i];
      rejectUnknownKeys(ctx, p, path, {"t", w.tip ? "tip" : "theta"});
      if (!p["t"]) ctx.fail(p, path + ".t", "missing (the time the waypoint is reached [s])");
      const double t = number(ctx, p["t"], path + ".t");
      if (!w.t.empty() && !(t > w.t.back()))
        ctx.fail(p["t"], path + ".t", fmt::format("must be later than the previous waypoint's {} s, got {}", w.t.back(), t));
      if (w.t.empty() && t != 0.0) ctx.fail(p["t"], path + ".t", fmt::format("the first waypoint must be at t = 0, got {}", t));
      w.t.push_back(t);
      const char* key = w.tip ? "tip" : "theta";
      if (!p[key])
        ctx.fail(p, path + "." + key, w.tip ? "missing (tip position [x, y, z] in m)" : "missing (angles [rad], one per module)");
      w.values.row(static_cast<Eigen::Index>(i)) =
          fixedNumbers(ctx, p[key], path + "." + key, cols, w.tip ? "x, y, z [m]" : "one per module [rad]").transpose();
    }
    return w;
  }
  if (!tr["file"]) ctx.fail(tr, "trajectory.points", "missing (a list of {t, theta} or {t, tip} waypoints, or file: CSV)");
  const std::string file = resolvePath(base_dir, text(ctx, tr["file"], "trajectory.file"));
  CsvData csv;
  try {
    csv = readCsv(file);
  } catch (const InvalidParameter& e) {
    ctx.fail(tr["file"], "trajectory.file", e.what());
  }
  const int tc = csv.column("t");
  if (tc < 0) ctx.fail(tr["file"], "trajectory.file", fmt::format("{}: no column 't' (time [s])", file));
  std::vector<int> cols;
  w.tip = csv.column("tip_x") >= 0;
  if (w.tip) {
    for (const char* c : {"tip_x", "tip_y", "tip_z"}) cols.push_back(csv.column(c));
  } else {
    for (int k = 1; k <= nq; ++k) cols.push_back(csv.column(fmt::format("theta{}", k)));
  }
  for (int c : cols)
    if (c < 0)
      ctx.fail(tr["file"], "trajectory.file",
               fmt::format("{}: expected columns t and theta1..theta{} [rad], or t, tip_x, tip_y, tip_z [m]", file, nq));
  if (csv.header.size() != cols.size() + 1)
    ctx.fail(tr["file"], "trajectory.file",
             fmt::format("{}: {} columns, expected {} (t and the waypoint's values)", file, csv.header.size(), cols.size() + 1));
  const std::size_t rows = csv.columns[tc].size();
  if (rows < 2) ctx.fail(tr["file"], "trajectory.file", fmt::format("{}: needs at least 2 waypoints, got {}", file, rows));
  w.values.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = csv.columns[tc][i];
    if (i == 0 && t != 0.0)
      ctx.fail(tr["file"], "trajectory.file", fmt::format("{}: the first waypoint must be at t = 0, got {}", file, t));
    if (i > 0 && !(t > w.t.back()))
      ctx.fail(tr["file"], "trajectory.file", fmt::format("{}: row {}: t = {} is not after {}", file, i + 1, t, w.t.back()));
    w.t.push_back(t);
    for (std::size_t j = 0; j < cols.size(); ++j)
      w.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = csv.columns[cols[j]][i];
  }
  return w;
}

PathShape parsePath(const Ctx& ctx, const YAML::Node& tr, double default_height, double& knot_spacing) {
  rejectUnknownKeys(ctx, tr, "trajectory", kPathKeys);
  PathShape s;
  s.height = default_height;
  if (tr["shape"]) s.shape = text(ctx, tr["shape"], "trajectory.shape");
  if (tr["center"]) s.center = fixedNumbers(ctx, tr["center"], "trajectory.center", 2, "x, y [m]");
  if (tr["height"]) s.height = number(ctx, tr["height"], "trajectory.height");
  if (tr["radius"]) s.radius = number(ctx, tr["radius"], "trajectory.radius");
  if (tr["radius_start"]) s.radius_start = number(ctx, tr["radius_start"], "trajectory.radius_start");
  if (tr["turns"]) s.turns = number(ctx, tr["turns"], "trajectory.turns");
  if (tr["phase"]) s.phase = number(ctx, tr["phase"], "trajectory.phase");
  if (tr["duration"]) s.duration = number(ctx, tr["duration"], "trajectory.duration");
  if (tr["timing"]) s.timing = text(ctx, tr["timing"], "trajectory.timing");
  if (tr["knot_spacing"]) knot_spacing = number(ctx, tr["knot_spacing"], "trajectory.knot_spacing");
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    failValidation(ctx, tr, "trajectory", e);
  }
  return s;
}

}  // namespace

TrackFile parseTrackYaml(const std::string& text_in, const std::string& source, const std::string& base_dir,
                         const std::vector<std::string>& overrides) {
  YAML::Node root = loadDocument(text_in, source, "tracking file");
  Ctx ctx{source, {}};
  for (const std::string& o : overrides) {
    applyOverride(root, o);
    ctx.overridden.push_back(o.substr(0, o.find('=')));
  }
  rejectUnknownKeys(ctx, root, "", kTrackKeys);
  TrackFile file;
  TrackingScenario& ts = file.scenario;
  Scenario& sc = ts.plant;
  sc.name = root["name"] ? text(ctx, root["name"], "name") : fs::path(source).stem().string();
  if (!root["robot"]) ctx.fail(root, "robot", "missing (a preset name such as dcm-cdcr, {file: PATH} or a robot mapping)");
  sc.robot = robotFromScenarioNode(root["robot"], source, base_dir, "robot");
  applyModelKey(ctx, root, sc.robot);  // the plant's model (the reference is planned on cc)
  const int n = sc.robot.nq();
  sc.inputs.ncables = sc.robot.ncables();

  // The reference.
  const YAML::Node tr = root["trajectory"];
  if (!tr) ctx.fail(root, "trajectory", "missing (type: path or type: waypoints)");
  if (!tr.IsMap()) ctx.fail(tr, "trajectory", fmt::format("expected a mapping, got {}", describe(tr)));
  if (!tr["type"]) ctx.fail(tr, "trajectory.type", "missing (path or waypoints)");
  const std::string type = text(ctx, tr["type"], "trajectory.type");
  const auto t0 = std::chrono::steady_clock::now();
  double height = 0;
  for (const Module& m : sc.robot.modules) height += m.length;
  try {
    if (type == "path") {
      file.path = parsePath(ctx, tr, height, file.knot_spacing);
      IkOptions def;
      def.weights = Eigen::Vector3d(1, 1, 0);
      file.ik = parseIk(ctx, root["ik"], n, def);
      file.trajectory = "path " + file.path.shape;
      ts.reference = followPath(sc.robot, builtInPath(file.path), file.ik, file.knot_spacing, &file.ik_report);
    } else if (type == "waypoints") {
      const Waypoints w = parseWaypoints(ctx, tr, n, base_dir);
      file.ik = parseIk(ctx, root["ik"], n, IkOptions{});
      if (w.tip) {
        file.trajectory = "waypoints tip";
        ts.reference = pointToPointTask(sc.robot, w.t, w.values, file.ik, &file.ik_report);
      } else {
        file.trajectory = "waypoints joint";
        ts.reference = pointToPoint(w.t, w.values);
      }
    } else {
      ctx.fail(tr["type"], "trajectory.type", fmt::format("expected path or waypoints, got '{}'", type));
    }
  } catch (const InvalidParameter& e) {
    if (e.key().empty()) throw;  // the file's own checks: located already
    failValidation(ctx, tr, "trajectory", e);
  } catch (const std::invalid_argument& e) {
    failValidation(ctx, tr, "trajectory", e);
  }
  file.build_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Mode and controller (derivative on the error by default: the reference moves).
  if (root["mode"]) {
    try {
      ts.mode = parseTrackingMode(text(ctx, root["mode"], "mode"));
    } catch (const InvalidParameter& e) {
      ctx.fail(root["mode"], "mode", e.problem());
    }
  }
  if (const YAML::Node c = root["controller"]) {
    ts.controller = parseController(ctx, c, n);
    if (c.IsMap() && !c["derivative_on"]) ts.controller.derivative_on_measurement = false;
    if (c.IsMap() && c["feedforward"])
      ctx.fail(c["feedforward"], "controller.feedforward",
               "not used by tracking files: set mode (feedforward_feedback, feedback, feedforward)");
  } else if (ts.mode != TrackingMode::Feedforward) {
    ctx.fail(root, "controller", fmt::format("missing (mode {} needs a controller: preset PID, OPID, FOPID or gains)", toString(ts.mode)));
  } else {
    ts.controller.modules.assign(n, PidGains{});
  }

  // Run settings: the initial state defaults to the reference's start, the duration to its end.
  Eigen::VectorXd q(n), qd(n), qdd(n);
  ts.reference.evaluate(ts.reference.startTime(), q, qd, qdd);
  const YAML::Node init = root["initial"];
  if (init) rejectUnknownKeys(ctx, init, "initial", {"q", "qd"});
  sc.q0 = init && init["q"] ? vectorOr(ctx, init, "q", "initial", n) : q;
  sc.qd0 = init && init["qd"] ? vectorOr(ctx, init, "qd", "initial", n) : qd;
  sc.duration = ts.reference.endTime();
  if (root["duration"]) {
    sc.duration = number(ctx, root["duration"], "duration");
    if (!(sc.duration > 0)) ctx.fail(root["duration"], "duration", fmt::format("must be > 0 [s], got {}", sc.duration));
  }
  if (const YAML::Node out = root["output"]) {
    rejectUnknownKeys(ctx, out, "output", {"dt"});
    if (out["dt"]) {
      sc.dt_out = number(ctx, out["dt"], "output.dt");
      if (!(sc.dt_out > 0)) ctx.fail(out["dt"], "output.dt", fmt::format("must be > 0 [s], got {}", sc.dt_out));
    }
  }
  if (const YAML::Node ig = root["integrator"]) sc.integrator = parseIntegrator(ctx, ig, sc.integrator);
  if (const YAML::Node w = root["workspace"]) {
    rejectUnknownKeys(ctx, w, "workspace", {"samples"});
    if (w["samples"]) {
      const long samples = integer(ctx, w["samples"], "workspace.samples");
      if (samples < 2 || samples > 100000)
        ctx.fail(w["samples"], "workspace.samples", fmt::format("must be in 2..100000 per module, got {}", samples));
      file.workspace_samples = static_cast<int>(samples);
      try {  // checked now: the grid is computed after the run (--workspace)
        limits::require("workspace.samples", std::pow(static_cast<double>(samples), n), limits::kWorkspacePoints,
                        fmt::format("{} per module, for {} modules: the number of grid points", samples, n));
      } catch (const std::invalid_argument& e) {
        ctx.failAt(w["samples"], e.what());
      }
    }
  }
  try {
    ts.validate();
  } catch (const std::invalid_argument& e) {
    throw InvalidParameter(fmt::format("{}: {}", source, e.what()));
  }
  return file;
}

TrackFile loadTrackFile(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = readTextFile(path, "tracking file");
  return locatedYamlErrors(path, [&] { return parseTrackYaml(text, path, fs::path(path).parent_path().string(), overrides); });
}

std::string trackingSummaryJson(const TrackFile& f, const TrackingRun& run, const TrackingSummary& s) {
  using json = nlohmann::ordered_json;
  const TrackingScenario& ts = f.scenario;
  const Scenario& sc = ts.plant;
  const Trajectory& tr = run.run.plant;
  json j;
  detail::putRunStatus(j, sc, tr.integration);
  j["warnings"] = ts.mode == TrackingMode::Feedforward ? std::vector<std::string>{} : memoryWarnings(ts.controller, sc.duration);
  j["mode"] = toString(ts.mode);
  j["tip_rms_error"] = s.tip_rms_error;
  j["tip_max_error"] = s.tip_max_error;
  j["tip_final_error"] = s.tip_final_error;
  j["joint_rms_error"] = s.joint_rms_error;
  j["joint_max_error"] = s.joint_max_error;
  j["peak_tension"] = s.peak_tension;
  j["peak_required_tension"] = s.peak_required_tension;
  j["min_tension"] = s.min_tension;
  j["cable_length_min"] = s.cable_length_min;
  j["cable_length_max"] = s.cable_length_max;
  j["saturated"] = run.run.saturated;
  j["trajectory"] = {{"kind", f.trajectory},
                     {"knots", ts.reference.times().size()},
                     {"start", ts.reference.startTime()},
                     {"end", ts.reference.endTime()},
                     {"build_time", f.build_time},
                     {"ik",
                      {{"points", f.ik_report.points},
                       {"max_distance", f.ik_report.max_distance},
                       {"nearest_points", f.ik_report.nearest_points},
                       {"iterations", f.ik_report.iterations},
                       {"weights", {f.ik.weights.x(), f.ik.weights.y(), f.ik.weights.z()}}}}};
  const json gains = detail::gainsJson(ts.controller);
  j["controller"] = {{"name", ts.mode == TrackingMode::Feedforward ? "none" : ts.controller.name},
                     {"mode", ts.controller.sample_time > 0 ? "sampled" : "continuous"},
                     {"sample_time", ts.controller.sample_time},
                     {"derivative_on", ts.controller.derivative_on_measurement ? "measurement" : "error"},
                     {"gains", gains},
                     {"pretension", ts.controller.allocation.pretension},
                     {"max_tension", ts.controller.allocation.max_tension}};
  detail::putRunStats(j, sc, tr);
  return j.dump(2) + "\n";
}

Table workspaceTable(const Robot& robot, const WorkspaceSample& w) {
  Table t;
  for (int k = 1; k <= robot.nq(); ++k) t.names.push_back(fmt::format("theta{}", k));
  for (const char* a : {"tip_x", "tip_y", "tip_z"}) t.names.push_back(a);
  t.values.resize(w.theta.rows(), robot.nq() + 3);
  t.values << w.theta, w.tip;
  return t;
}

}  // namespace cdcr::io
