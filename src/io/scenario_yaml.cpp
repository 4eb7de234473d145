#include "cdcr/io/scenario_yaml.hpp"

#include <cctype>
#include <climits>
#include <filesystem>
#include <optional>
#include <fstream>

#include "cdcr/io/files.hpp"
#include "cdcr/io/input_file.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/statics/equilibrium.hpp"
#include "scenario_parts.hpp"
#include "yaml_util.hpp"

namespace cdcr::io {
namespace {

using namespace detail;
namespace fs = std::filesystem;

const std::vector<std::string> kScenarioKeys = {"name",   "description", "robot",      "initial",   "inputs", "duration",
                                                "output", "integrator",  "controller", "reference", "model"};
const std::vector<std::string> kGainKeys = {"kp", "ki", "kd", "lambda", "mu"};

int cableIndex(const Ctx& ctx, const YAML::Node& n, const std::string& path, int ncables) {
  const std::string s = text(ctx, n, path);
  const int c = cableIndexOf(s);
  if (c < 0 || c >= ncables)
    ctx.fail(n, path, fmt::format("expected a cable name <module>_<1|2> between 1_1 and {}_2, got '{}'", ncables / 2, s));
  return c;
}

std::vector<TensionProfile> parseInput(const Ctx& ctx, const YAML::Node& n, const std::string& path, int ncables,
                                       const std::string& base_dir) {
  if (!n.IsMap()) ctx.fail(n, path, fmt::format("expected a mapping, got {}", describe(n)));
  if (!n["type"]) ctx.fail(n, path + ".type", "missing (constant, step, ramp, sine or csv)");
  const std::string type = text(ctx, n["type"], path + ".type");
  auto num = [&](const char* key, std::optional<double> fallback = std::nullopt) {
    if (!n[key]) {
      if (fallback) return *fallback;
      ctx.fail(n, join(path, key), "missing (a number)");
    }
    return number(ctx, n[key], join(path, key));
  };
  TensionProfile p;
  auto withCable = [&](std::vector<std::string> keys) {
    keys.insert(keys.begin(), {"type", "cable"});
    rejectUnknownKeys(ctx, n, path, keys);
    if (!n["cable"]) ctx.fail(n, path + ".cable", "missing (a cable name such as 1_1)");
    p.cable = cableIndex(ctx, n["cable"], path + ".cable", ncables);
  };
  if (type == "constant") {
    withCable({"value"});
    p.kind = TensionProfile::Kind::Constant;
    p.value = num("value");
  } else if (type == "step") {
    withCable({"value", "before", "t0"});
    p.kind = TensionProfile::Kind::Step;
    p.value = num("value");
    p.before = num("before", 0.0);
    p.t0 = num("t0", 0.0);
  } else if (type == "ramp") {
    withCable({"from", "to", "t0", "t1"});
    p.kind = TensionProfile::Kind::Ramp;
    p.from = num("from", 0.0);
    p.to = num("to");
    p.t0 = num("t0", 0.0);
    p.t1 = num("t1");
  } else if (type == "sine") {
    withCable({"offset", "amplitude", "frequency", "phase"});
    p.kind = TensionProfile::Kind::Sine;
    p.offset = num("offset");
    p.amplitude = num("amplitude");
    p.frequency = num("frequency");
    p.phase = num("phase", 0.0);
  } else if (type == "csv") {
    rejectUnknownKeys(ctx, n, path, {"type", "file"});
    if (!n["file"]) ctx.fail(n, path + ".file", "missing (a CSV file with columns t, F1_1, ...)");
    const std::string file = resolvePath(base_dir, text(ctx, n["file"], path + ".file"));
    CsvData csv;
    try {
      csv = readCsv(file);
    } catch (const InvalidParameter& e) {
      ctx.fail(n["file"], path + ".file", e.what());
    }
    const int tcol = csv.column("t");
    if (tcol < 0) ctx.fail(n["file"], path + ".file", fmt::format("{}: no column 't' (time [s])", file));
    std::vector<TensionProfile> out;
    for (std::size_t j = 0; j < csv.header.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i)
        if (csv.header[i] == csv.header[j])
          ctx.fail(n["file"], path + ".file", fmt::format("{}: column '{}' appears twice", file, csv.header[j]));
      if (static_cast<int>(j) == tcol) continue;
      const std::string& h = csv.header[j];
      int cable = -1;
      for (int c = 0; c < ncables; ++c)
        if (h == fmt::format("F{}", cableName(c))) cable = c;
      if (cable < 0)
        ctx.fail(n["file"], path + ".file",
                 fmt::format("{}: column '{}' is not a cable tension (expected t and F1_1 .. F{}_2)", file, h, ncables / 2));
      TensionProfile q;
      q.kind = TensionProfile::Kind::Table;
      q.cable = cable;
      q.times = csv.columns[tcol];
      q.values = csv.columns[j];
      out.push_back(q);
    }
    if (out.empty()) ctx.fail(n["file"], path + ".file", fmt::format("{}: no tension column (F1_1 .. F{}_2)", file, ncables / 2));
    return out;
  } else {
    ctx.fail(n["type"], path + ".type", fmt::format("unknown input type '{}' (expected constant, step, ramp, sine or csv)", type));
  }
  return {p};
}

}  // namespace

namespace detail {

Eigen::VectorXd vectorOr(const Ctx& ctx, const YAML::Node& parent, const char* key, const std::string& path, int n) {
  if (!parent || !parent[key]) return Eigen::VectorXd::Zero(n);
  const std::vector<double> v = numbers(ctx, parent[key], join(path, key));
  if (static_cast<int>(v.size()) != n)
    ctx.fail(parent[key], join(path, key), fmt::format("expected {} values (one per module), got {}", n, v.size()));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

IntegratorOptions parseIntegrator(const Ctx& ctx, const YAML::Node& ig, IntegratorOptions out) {
  rejectUnknownKeys(ctx, ig, "integrator", {"method", "rtol", "atol", "step", "max_steps", "rho_inf"});
  if (ig["method"]) {
    try {
      out.method = parseIntegrationMethod(text(ctx, ig["method"], "integrator.method"));
    } catch (const std::invalid_argument& e) {
      ctx.fail(ig["method"], "integrator.method", e.what());
    }
  }
  if (ig["rtol"]) out.rtol = number(ctx, ig["rtol"], "integrator.rtol");
  if (ig["atol"]) out.atol = number(ctx, ig["atol"], "integrator.atol");
  if (ig["step"]) out.step = number(ctx, ig["step"], "integrator.step");
  if (ig["max_steps"]) out.max_steps = integer(ctx, ig["max_steps"], "integrator.max_steps");
  if (ig["rho_inf"]) out.rho_inf = number(ctx, ig["rho_inf"], "integrator.rho_inf");
  return out;
}

void applyModelKey(const Ctx& ctx, const YAML::Node& root, Robot& robot) {
  const YAML::Node mdl = root["model"];
  if (!mdl) return;
  robot.model = modelFromYaml(mdl, ctx.source, "model", robot.model);
  try {
    robot.validate();
  } catch (const InvalidParameter& e) {
    ctx.fail(mdl, "model", e.what());
  }
}

}  // namespace detail

Robot robotFromScenarioNode(const YAML::Node& node, const std::string& source, const std::string& base_dir, const std::string& key_path) {
  const Ctx ctx{source};
  try {
    if (node.IsScalar()) return presets::byName(node.Scalar());
    if (node.IsMap() && node["preset"]) {
      rejectUnknownKeys(ctx, node, key_path, {"preset"});
      return presets::byName(text(ctx, node["preset"], key_path + ".preset"));
    }
    if (node.IsMap() && node["file"]) {
      rejectUnknownKeys(ctx, node, key_path, {"file"});
      return loadRobotFile(resolvePath(base_dir, text(ctx, node["file"], key_path + ".file")));
    }
  } catch (const InvalidParameter& e) {
    if (std::string(e.what()).rfind(source, 0) == 0) throw;  // already located
    ctx.fail(node, key_path, e.what());
  }
  if (node.IsMap()) return robotFromYaml(node, source, key_path);
  ctx.fail(node, key_path,
           fmt::format("expected a preset name, {{preset: NAME}}, {{file: PATH}} or a robot mapping, got {}", describe(node)));
}

void applyOverride(YAML::Node& root, const std::string& assignment) {
  requireText(assignment, "--set");
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InvalidParameter(fmt::format("--set '{}': expected key.path=value", assignment));
  const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  // Every key of the path is a name ([A-Za-z0-9_-], as in the schemas) and none is empty:
  // "duration.=1" or "a..b=1" are typos, not other keys.
  if (path.back() == '.') throw InvalidParameter(fmt::format("--set {}: empty key in the path", path));
  for (const char c : path)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '[' || c == ']')) {
      // Named whole: a byte of a multi-byte character quoted alone would not be text.
      const auto u = static_cast<unsigned char>(c);
      const std::string what = u >= 0x80               ? "a non-ASCII character"
                               : u < 0x20 || u == 0x7F ? fmt::format("byte 0x{:02X}", u)
                                                       : fmt::format("'{}'", c);
      throw InvalidParameter(printable(fmt::format("--set {}: {} cannot be part of a key path (names, '.' and [index] only)", path, what)));
    }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(printable(fmt::format("--set {}: value '{}' is not valid YAML: {}", path, value, e.msg)));
  }
  YAML::Node cur;
  cur.reset(root);
  std::string walked;
  std::size_t pos = 0;
  while (pos < path.size()) {
    const std::size_t dot = path.find('.', pos);
    const std::string token = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    pos = dot == std::string::npos ? path.size() : dot + 1;
    const std::size_t br = token.find('[');
    const std::string key = token.substr(0, br);
    if (key.empty()) throw InvalidParameter(fmt::format("--set {}: empty key in the path", path));
    if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
      throw InvalidParameter(fmt::format("--set {}: {} is not a mapping", path, walked.empty() ? "(top level)" : walked));
    walked = join(walked, key);
    const bool last_key = pos >= path.size() && br == std::string::npos;
    if (last_key) {
      cur[key] = parsed;
      return;
    }
    if (!cur[key]) cur[key] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[key];
    cur.reset(next);
    std::size_t b = br;
    while (b != std::string::npos) {
      const std::size_t close = token.find(']', b);
      if (close == std::string::npos) throw InvalidParameter(fmt::format("--set {}: unclosed '['", path));
      const std::string digits = token.substr(b + 1, close - b - 1);
      if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos ||
          (close + 1 < token.size() && token[close + 1] != '['))
        throw InvalidParameter(fmt::format("--set {}: '{}' is not a valid [index]", path, token.substr(b)));
      const std::size_t idx = std::stoul(digits);
      if (!cur.IsSequence() || idx >= cur.size())
        throw InvalidParameter(fmt::format("--set {}: {} has no element [{}]", path, walked, idx));
      walked += fmt::format("[{}]", idx);
      const bool last = pos >= path.size() && token.find('[', close) == std::string::npos;
      if (last) {
        cur[idx] = parsed;
        return;
      }
      YAML::Node elem = cur[idx];
      cur.reset(elem);
      b = token.find('[', close);
    }
  }
}

namespace {

PidGains parseGains(const Ctx& ctx, const YAML::Node& n, const std::string& path, PidGains g) {
  rejectUnknownKeys(ctx, n, path, kGainKeys);
  if (n["kp"]) g.kp = number(ctx, n["kp"], path + ".kp");
  if (n["ki"]) g.ki = number(ctx, n["ki"], path + ".ki");
  if (n["kd"]) g.kd = number(ctx, n["kd"], path + ".kd");
  if (n["lambda"]) g.lambda = number(ctx, n["lambda"], path + ".lambda");
  if (n["mu"]) g.mu = number(ctx, n["mu"], path + ".mu");
  return g;
}

}  // namespace

namespace detail {

ControllerSpec parseController(const Ctx& ctx, const YAML::Node& c, int n) {
  rejectUnknownKeys(ctx, c, "controller",
                    {"preset", "gains", "derivative_on", "u_min", "u_max", "feedforward", "pretension", "max_tension", "sample_time",
                     "gl_memory", "derivative_filter", "sampled_fractional"});
  ControllerSpec spec;
  spec.modules.assign(n, PidGains{});
  if (c["preset"]) {
    try {
      spec = paperController(text(ctx, c["preset"], "controller.preset"), n);
    } catch (const std::invalid_argument& e) {
      ctx.fail(c["preset"], "controller.preset", e.what());
    }
  }
  if (const YAML::Node g = c["gains"]) {
    if (g.IsSequence()) {
      if (static_cast<int>(g.size()) != n)
        ctx.fail(g, "controller.gains", fmt::format("expected {} entries (one per module), got {}", n, g.size()));
      for (int k = 0; k < n; ++k) spec.modules[k] = parseGains(ctx, g[k], fmt::format("controller.gains[{}]", k), spec.modules[k]);
    } else {
      for (int k = 0; k < n; ++k) spec.modules[k] = parseGains(ctx, g, "controller.gains", spec.modules[k]);
    }
  } else if (!c["preset"]) {
    ctx.fail(c, "controller", "give a preset (PID, OPID, FOPID: Table 2) or gains {kp, ki, kd}");
  }
  if (c["derivative_on"]) {
    const std::string d = text(ctx, c["derivative_on"], "controller.derivative_on");
    if (d != "measurement" && d != "error")
      ctx.fail(c["derivative_on"], "controller.derivative_on", fmt::format("expected measurement or error, got '{}'", d));
    spec.derivative_on_measurement = d == "measurement";
  }
  if (c["u_min"]) spec.u_min = numberOrInfinity(ctx, c["u_min"], "controller.u_min");
  if (c["u_max"]) spec.u_max = numberOrInfinity(ctx, c["u_max"], "controller.u_max");
  if (c["feedforward"]) {
    bool b = false;
    if (!c["feedforward"].IsScalar() || !YAML::convert<bool>::decode(c["feedforward"], b))
      ctx.fail(c["feedforward"], "controller.feedforward", fmt::format("expected true or false, got {}", describe(c["feedforward"])));
    spec.feedforward = b;
  }
  if (c["derivative_filter"]) spec.derivative_filter = number(ctx, c["derivative_filter"], "controller.derivative_filter");
  if (c["sampled_fractional"]) {
    const std::string m = text(ctx, c["sampled_fractional"], "controller.sampled_fractional");
    if (m != "grunwald_letnikov" && m != "oustaloup")
      ctx.fail(c["sampled_fractional"], "controller.sampled_fractional",
               fmt::format("expected grunwald_letnikov or oustaloup, got '{}'", m));
    spec.sampled_oustaloup = m == "oustaloup";
  }
  if (c["sample_time"]) spec.sample_time = number(ctx, c["sample_time"], "controller.sample_time");
  if (c["gl_memory"]) spec.gl_memory = static_cast<int>(integerIn(ctx, c["gl_memory"], "controller.gl_memory", INT_MIN, INT_MAX));
  if (c["pretension"]) spec.allocation.pretension = number(ctx, c["pretension"], "controller.pretension");
  if (c["max_tension"]) spec.allocation.max_tension = number(ctx, c["max_tension"], "controller.max_tension");

  return spec;
}

}  // namespace detail

namespace {

ClosedLoopScenario parseClosedLoop(const Ctx& ctx, const YAML::Node& root, const Scenario& plant) {
  const int n = plant.robot.nq();
  const YAML::Node c = root["controller"];
  ClosedLoopScenario cl;
  cl.plant = plant;
  cl.controller = parseController(ctx, c, n);
  const YAML::Node r = root["reference"];
  if (!r) ctx.fail(root, "reference", "missing (theta: [...] or equilibrium_of: {1_1: 2.0})");
  rejectUnknownKeys(ctx, r, "reference", {"theta", "equilibrium_of"});
  if (r["theta"] && r["equilibrium_of"]) ctx.fail(r, "reference", "give theta or equilibrium_of, not both");
  if (r["theta"]) {
    cl.setpoint = vectorOr(ctx, r, "theta", "reference", n);
  } else if (const YAML::Node eqn = r["equilibrium_of"]) {
    // The set-point of Fig. 15: the static equilibrium that constant tensions produce.
    rejectUnknownKeys(ctx, eqn, "reference.equilibrium_of", [&] {
      std::vector<std::string> names;
      names.reserve(static_cast<std::size_t>(plant.robot.ncables()));
      for (int i = 0; i < plant.robot.ncables(); ++i) names.push_back(cableName(i));
      return names;
    }());
    Eigen::VectorXd F = Eigen::VectorXd::Zero(plant.robot.ncables());
    for (int i = 0; i < plant.robot.ncables(); ++i)
      if (eqn[cableName(i)]) {
        F[i] = number(ctx, eqn[cableName(i)], "reference.equilibrium_of." + cableName(i));
        if (F[i] < 0)
          ctx.fail(eqn[cableName(i)], "reference.equilibrium_of." + cableName(i), fmt::format("must be >= 0 [N], got {}", F[i]));
      }
    Data d(plant.robot);
    const Equilibrium eq = solveEquilibrium(plant.robot, d, generalizedForce(plant.robot, F), Eigen::VectorXd::Zero(n));
    if (!eq.converged) ctx.fail(eqn, "reference.equilibrium_of", "no equilibrium found for these tensions");
    cl.setpoint = eq.q;
  } else {
    ctx.fail(r, "reference", "give theta: [...] or equilibrium_of: {1_1: 2.0}");
  }
  if (!plant.inputs.profiles.empty()) ctx.fail(root["inputs"], "inputs", "a closed-loop scenario takes its tensions from the controller");
  try {
    cl.validate();
  } catch (const std::invalid_argument& e) {
    ctx.failAt(c, e.what());
  }
  return cl;
}

}  // namespace

ScenarioFile parseScenarioFileYaml(const std::string& text_in, const std::string& source, const std::string& base_dir,
                                   const std::vector<std::string>& overrides) {
  YAML::Node root = loadDocument(text_in, source, "scenario file");
  Ctx ctx{source, {}};
  for (const std::string& o : overrides) {
    applyOverride(root, o);
    ctx.overridden.push_back(o.substr(0, o.find('=')));
  }
  rejectUnknownKeys(ctx, root, "", kScenarioKeys);

  Scenario sc;
  sc.name = root["name"] ? text(ctx, root["name"], "name") : fs::path(source).stem().string();
  if (!root["robot"]) ctx.fail(root, "robot", "missing (a preset name such as dcm-cdcr, {file: PATH} or a robot mapping)");
  sc.robot = robotFromScenarioNode(root["robot"], source, base_dir, "robot");
  applyModelKey(ctx, root, sc.robot);
  const int n = sc.robot.nq();

  const YAML::Node init = root["initial"];
  if (init) rejectUnknownKeys(ctx, init, "initial", {"q", "qd"});
  sc.q0 = vectorOr(ctx, init, "q", "initial", n);
  sc.qd0 = vectorOr(ctx, init, "qd", "initial", n);

  sc.inputs.ncables = sc.robot.ncables();
  if (const YAML::Node in = root["inputs"]) {
    if (!in.IsSequence()) ctx.fail(in, "inputs", fmt::format("expected a list of inputs, got {}", describe(in)));
    for (std::size_t i = 0; i < in.size(); ++i) {
      const std::string path = fmt::format("inputs[{}]", i);
      for (TensionProfile& p : parseInput(ctx, in[i], path, sc.inputs.ncables, base_dir)) {
        try {
          p.validate(path, sc.inputs.ncables);
        } catch (const std::invalid_argument& e) {
          ctx.failAt(in[i], e.what());
        }
        sc.inputs.profiles.push_back(p);
      }
    }
  }

  if (!root["duration"]) ctx.fail(root, "duration", "missing (a number of seconds > 0)");
  sc.duration = number(ctx, root["duration"], "duration");
  if (!(sc.duration > 0)) ctx.fail(root["duration"], "duration", fmt::format("must be > 0 [s], got {}", sc.duration));
  if (const YAML::Node out = root["output"]) {
    rejectUnknownKeys(ctx, out, "output", {"dt"});
    if (out["dt"]) sc.dt_out = number(ctx, out["dt"], "output.dt");
  }
  if (!(sc.dt_out > 0)) ctx.fail(root["output"]["dt"], "output.dt", fmt::format("must be > 0 [s], got {}", sc.dt_out));

  if (const YAML::Node ig = root["integrator"]) sc.integrator = parseIntegrator(ctx, ig, sc.integrator);
  try {
    sc.validate();
  } catch (const std::invalid_argument& e) {
    throw InvalidParameter(fmt::format("{}: {}", source, e.what()));
  }
  ScenarioFile file;
  file.plant = sc;
  if (root["controller"])
    file.closed_loop = parseClosedLoop(ctx, root, sc);
  else if (root["reference"])
    ctx.fail(root["reference"], "reference", "needs a controller block");
  return file;
}

Scenario parseScenarioYaml(const std::string& text, const std::string& source, const std::string& base_dir,
                           const std::vector<std::string>& overrides) {
  ScenarioFile f = parseScenarioFileYaml(text, source, base_dir, overrides);
  if (f.closed_loop) throw InvalidParameter(fmt::format("{}: controller: a closed-loop scenario; load it with loadScenario()", source));
  return f.plant;
}

ScenarioFile loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = readTextFile(path, "scenario file");
  return locatedYamlErrors(path, [&] { return parseScenarioFileYaml(text, path, fs::path(path).parent_path().string(), overrides); });
}

Scenario loadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = readTextFile(path, "scenario file");
  return locatedYamlErrors(path, [&] { return parseScenarioYaml(text, path, fs::path(path).parent_path().string(), overrides); });
}

}  // namespace cdcr::io
