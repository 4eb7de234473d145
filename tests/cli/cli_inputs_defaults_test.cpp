// Every default is written out in a run folder's inputs/ (docs/cli.md, "Provenance"): for
// each command, every mapping of every file of inputs/ holds every key its loader accepts
// there, but for the few keys that have no default (listed below, each with its reason), and
// loading inputs/ gives the same objects as loading the original with its overrides.
//
// The accepted keys are the loader's own, not a copy: a copy of the file with a probe key
// added at the mapping is loaded, and the loader's "unknown key (expected one of: ...)"
// lists them (as in tests/io/unknown_keys_test.cpp).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "cdcr/io/comparison.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "cdcr/kinematics/inverse_kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "support/cli.hpp"

namespace cdcr_inputs_defaults_test {

namespace fs = std::filesystem;
using namespace cdcr;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kExamples = std::string(CDCR_SOURCE_DIR) + "/examples/";

std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_defaults_" + name;
  fs::remove_all(d);
  fs::remove_all(d + ".rerun");
  return d;
}

using Loader = std::function<void(const std::string& file)>;
// Normalised key path of a mapping ("" the top level, "controller.gains[]") -> its keys
// that have no default, so that inputs/ may leave them out.
using NoDefault = std::map<std::string, std::set<std::string>>;

struct Walk {
  std::vector<std::string> missing;  ///< "path: key", accepted there but not written
  std::set<std::string> levels;      ///< normalised paths of the mappings whose keys were listed
};

class DefaultsWalker {
 public:
  DefaultsWalker(std::string file, Loader load, NoDefault no_default)
      : file_(std::move(file)), load_(std::move(load)), no_default_(std::move(no_default)) {}

  Walk run() {
    const YAML::Node doc = YAML::LoadFile(file_);
    EXPECT_EQ(error(doc), "") << file_ << " must load as written";
    walk(doc, doc, "", "");
    return result_;
  }

 private:
  // The loader's message for `doc` written beside the file (relative names still resolve).
  std::string error(const YAML::Node& doc) {
    const std::string probe = (fs::path(file_).parent_path() / ("zz_probe_" + fs::path(file_).filename().string())).string();
    {
      YAML::Emitter em;
      em << doc;
      std::ofstream(probe) << em.c_str() << "\n";
    }
    std::string message;
    try {
      load_(probe);
    } catch (const InvalidParameter& e) {
      message = e.what();
    }
    fs::remove(probe);
    return message;
  }

  static std::optional<std::vector<std::string>> accepted(const std::string& message, const std::string& path) {
    const std::string marker = ": " + path + ": unknown key (expected one of: ";
    const auto a = message.find(marker);
    if (a == std::string::npos) return std::nullopt;
    const auto b = message.find(')', a + marker.size());
    std::vector<std::string> keys;
    std::stringstream ss(message.substr(a + marker.size(), b - a - marker.size()));
    for (std::string k; std::getline(ss, k, ',');) keys.push_back(k.substr(k.find_first_not_of(' ')));
    return keys;
  }

  // Visits the mapping `node` of `doc` at key path `path` (normalised: `norm`).
  void walk(const YAML::Node& doc, YAML::Node node, const std::string& path, const std::string& norm) {
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) walk(doc, node[i], fmt::format("{}[{}]", path, i), norm + "[]");
      return;
    }
    if (!node.IsMap() || node.size() == 0) return;
    const std::string probe_path = path.empty() ? "zz_probe" : path + ".zz_probe";
    node["zz_probe"] = YAML::Clone(node.begin()->second);  // a sibling's value: only the name is wrong
    const std::string message = error(doc);
    node.remove("zz_probe");
    if (const auto keys = accepted(message, probe_path)) {
      result_.levels.insert(norm);
      const std::set<std::string>& exempt = no_default_[norm];
      for (const std::string& k : *keys)
        if (!node[k] && !exempt.count(k)) result_.missing.push_back((path.empty() ? "(top level)" : path) + ": " + k);
    }
    std::vector<std::string> children;
    for (const auto& kv : node) children.push_back(kv.first.Scalar());
    for (const std::string& k : children) walk(doc, node[k], path.empty() ? k : path + "." + k, norm.empty() ? k : norm + "." + k);
  }

  std::string file_;
  Loader load_;
  NoDefault no_default_;
  Walk result_;
};

// Walks `file` of inputs/; every default present, and at least the mappings `levels` walked.
void expectEveryDefault(const std::string& file, const Loader& load, const NoDefault& no_default, const std::set<std::string>& levels) {
  SCOPED_TRACE(file);
  const Walk w = DefaultsWalker(file, load, no_default).run();
  for (const std::string& m : w.missing) ADD_FAILURE() << "not written: " << m << "\n" << slurp(file);
  for (const std::string& l : levels) EXPECT_TRUE(w.levels.count(l)) << "mapping '" << l << "' not walked";
}

// The keys without a default. Scenario and tracking files: `description` (free text), `model`
// (the robot file of inputs/ carries the robot's model; the key only replaces it), a
// controller's `preset` (its gains are written), `reference`'s theta or equilibrium_of
// (alternatives), and of an open loop the closed loop's blocks and of a closed loop `inputs`.
const NoDefault kScenarioNoDefault = {{"", {"description", "model", "inputs", "controller", "reference"}},
                                      {"controller", {"preset"}},
                                      {"reference", {"theta", "equilibrium_of"}}};
// A tracking file: as a scenario file, and `controller.feedforward`, which the shared controller
// block lists but a tracking file refuses (its `mode` says); a waypoint list or a CSV file.
const NoDefault kTrackNoDefault = {
    {"", {"description", "model"}}, {"controller", {"preset", "feedforward"}}, {"trajectory", {"points", "file"}}};
const NoDefault kComparisonNoDefault = {{"", {"description"}}};
// A tuning file: `island_algorithms` (none: every island runs `algorithm`).
const NoDefault kTuningNoDefault = {{"", {"description", "island_algorithms"}}};
// A robot file: its modules are given (module_defaults and uniform are other ways to give
// them), angles in radians (plane_angle_deg), the bending stiffness as E I (youngs_modulus,
// area_moment) and the three stiffnesses as numbers (backbone, the strip's geometry, is another
// spelling of them); `sheets` describes sheets where there are some, and their positions are
// evenly spaced unless listed. inertia_z is left out where it is the thin-plate rule's
// I_x + I_y: a derived default, which written out would stay fixed when I_x or I_y changes.
// `routes` (the cosserat model's cable routes) are written where a module has some; none is
// every cable straight.
const NoDefault kRobotNoDefault = {
    {"", {"module_defaults", "uniform"}},
    {"modules[]", {"plane_angle_deg", "youngs_modulus", "area_moment", "backbone", "sheets", "inertia_z", "routes"}},
    {"modules[].sheets", {"positions", "inertia_z"}}};

const Loader kLoadScenario = [](const std::string& f) { io::loadScenario(f); };
const Loader kLoadTrack = [](const std::string& f) { io::loadTrackFile(f); };
const Loader kLoadComparison = [](const std::string& f) { io::loadComparisonFile(f); };
const Loader kLoadTuning = [](const std::string& f) { io::loadTuningFile(f); };
const Loader kLoadRobot = [](const std::string& f) { io::loadRobotFile(f); };

// `sheets`: the robot has some (the dcm-cdcr's 15 per module), so that their level is walked too.
void expectRobotDefaults(const std::string& file, bool sheets = true) {
  std::set<std::string> levels = {"", "model", "modules[]"};
  if (sheets) levels.insert("modules[].sheets");
  expectEveryDefault(file, kLoadRobot, kRobotNoDefault, levels);
}

// The walk itself: a file that leaves defaults out has each named, in the loader's order.
TEST(InputsDefaults, TheWalkNamesEveryLeftOutDefault) {
  const std::string dir = fresh("walk");
  fs::create_directories(dir);
  std::ofstream(dir + "/s.yaml") << "robot: dcm-cdcr\nduration: 0.1\nintegrator: {method: dopri5}\n";
  const Walk w = DefaultsWalker(dir + "/s.yaml", kLoadScenario, kScenarioNoDefault).run();
  EXPECT_EQ(w.missing, (std::vector<std::string>{"(top level): name", "(top level): initial", "(top level): output", "integrator: rtol",
                                                 "integrator: atol", "integrator: step", "integrator: max_steps", "integrator: rho_inf"}));
  EXPECT_EQ(w.levels, (std::set<std::string>{"", "integrator"}));
}

// --- the same objects ------------------------------------------------------------------

void expectSameController(const ControllerSpec& a, const ControllerSpec& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.modules.size(), b.modules.size());
  for (std::size_t k = 0; k < a.modules.size(); ++k) {
    EXPECT_EQ(a.modules[k].kp, b.modules[k].kp) << k;
    EXPECT_EQ(a.modules[k].ki, b.modules[k].ki) << k;
    EXPECT_EQ(a.modules[k].kd, b.modules[k].kd) << k;
    EXPECT_EQ(a.modules[k].lambda, b.modules[k].lambda) << k;
    EXPECT_EQ(a.modules[k].mu, b.modules[k].mu) << k;
  }
  EXPECT_EQ(a.derivative_on_measurement, b.derivative_on_measurement);
  EXPECT_EQ(a.derivative_filter, b.derivative_filter);
  EXPECT_EQ(a.u_min, b.u_min);
  EXPECT_EQ(a.u_max, b.u_max);
  EXPECT_EQ(a.feedforward, b.feedforward);
  EXPECT_EQ(a.allocation.pretension, b.allocation.pretension);
  EXPECT_EQ(a.allocation.max_tension, b.allocation.max_tension);
  EXPECT_EQ(a.sample_time, b.sample_time);
  EXPECT_EQ(a.gl_memory, b.gl_memory);
  EXPECT_EQ(a.sampled_oustaloup, b.sampled_oustaloup);
}

void expectSamePlant(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(io::robotToYaml(a.robot), io::robotToYaml(b.robot));
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.dt_out, b.dt_out);
  EXPECT_EQ(a.q0, b.q0);
  EXPECT_EQ(a.qd0, b.qd0);
  EXPECT_EQ(a.integrator.method, b.integrator.method);
  EXPECT_EQ(a.integrator.rtol, b.integrator.rtol);
  EXPECT_EQ(a.integrator.atol, b.integrator.atol);
  EXPECT_EQ(a.integrator.step, b.integrator.step);
  EXPECT_EQ(a.integrator.max_steps, b.integrator.max_steps);
  EXPECT_EQ(a.integrator.rho_inf, b.integrator.rho_inf);
  ASSERT_EQ(a.inputs.profiles.size(), b.inputs.profiles.size());
  for (std::size_t i = 0; i < a.inputs.profiles.size(); ++i) {
    const TensionProfile &p = a.inputs.profiles[i], &q = b.inputs.profiles[i];
    EXPECT_EQ(p.kind, q.kind) << i;
    EXPECT_EQ(p.cable, q.cable) << i;
    for (const auto& [x, y] : {std::pair{p.value, q.value},
                               {p.before, q.before},
                               {p.t0, q.t0},
                               {p.t1, q.t1},
                               {p.from, q.from},
                               {p.to, q.to},
                               {p.offset, q.offset},
                               {p.amplitude, q.amplitude},
                               {p.frequency, q.frequency},
                               {p.phase, q.phase}})
      EXPECT_EQ(x, y) << i;
    EXPECT_EQ(p.times, q.times) << i;
    EXPECT_EQ(p.values, q.values) << i;
  }
}

void expectSameClosedLoop(const ClosedLoopScenario& a, const ClosedLoopScenario& b) {
  expectSamePlant(a.plant, b.plant);
  expectSameController(a.controller, b.controller);
  EXPECT_EQ(a.setpoint, b.setpoint);
}

// --- simulate --------------------------------------------------------------------------

TEST(InputsDefaults, SimulateOpenLoopWritesEveryDefault) {
  const std::string dir = fresh("sim_in");
  fs::create_directories(dir);
  std::ofstream(dir + "/open.yaml") << "robot: dcm-cdcr\nduration: 0.05\ninputs:\n"
                                       "  - {cable: 1_1, type: step, value: 2}\n"
                                       "  - {cable: 1_2, type: ramp, to: 1, t1: 0.02}\n"
                                       "  - {cable: 2_1, type: sine, offset: 1, amplitude: 0.5, frequency: 5}\n"
                                       "  - {cable: 2_2, type: constant, value: 0.5}\n";
  const std::string out = fresh("sim");
  const CliRun r = runCli("simulate " + dir + "/open.yaml --out " + out + " --set integrator.rtol=1e-9");
  ASSERT_EQ(r.code, 0) << r.err;
  expectEveryDefault(out + "/inputs/scenario.yaml", kLoadScenario, kScenarioNoDefault,
                     {"", "robot", "initial", "output", "integrator", "inputs[]"});
  expectRobotDefaults(out + "/inputs/robot.yaml");
  expectSamePlant(io::loadScenarioFile(dir + "/open.yaml", {"integrator.rtol=1e-9"}), io::loadScenarioFile(out + "/inputs/scenario.yaml"));
}

TEST(InputsDefaults, SimulateClosedLoopWritesEveryDefaultInfiniteLimitsToo) {
  const std::string paper = kExamples + "paper/fig15c_both.yaml";
  const std::string out = fresh("sim_cl");
  const CliRun r = runCli("simulate " + paper + " --out " + out + " --set duration=0.02");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string file = out + "/inputs/scenario.yaml";
  expectEveryDefault(file, kLoadScenario, kScenarioNoDefault,
                     {"", "controller", "controller.gains[]", "reference", "reference.equilibrium_of", "initial", "integrator"});
  const std::string text = slurp(file);
  EXPECT_NE(text.find("u_min: -.inf"), std::string::npos) << text;
  EXPECT_NE(text.find("u_max: .inf"), std::string::npos) << text;
  const io::ScenarioFile a = io::loadScenario(paper, {"duration=0.02"}), b = io::loadScenario(file);
  ASSERT_TRUE(a.closed_loop && b.closed_loop);
  expectSameClosedLoop(*a.closed_loop, *b.closed_loop);
}

// --- track -----------------------------------------------------------------------------

void expectSameTrack(const io::TrackFile& a, const io::TrackFile& b) {
  expectSamePlant(a.scenario.plant, b.scenario.plant);
  expectSameController(a.scenario.controller, b.scenario.controller);
  EXPECT_EQ(a.scenario.mode, b.scenario.mode);
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.ik.weights, b.ik.weights);
  // An empty list is the robot's range (defaultJointLimits): inputs/ writes it out.
  const Robot& robot = a.scenario.plant.robot;
  EXPECT_EQ(a.ik.limits.size() ? a.ik.limits : defaultJointLimits(robot), b.ik.limits.size() ? b.ik.limits : defaultJointLimits(robot));
  EXPECT_EQ(a.ik.position_tolerance, b.ik.position_tolerance);
  EXPECT_EQ(a.ik.gradient_tolerance, b.ik.gradient_tolerance);
  EXPECT_EQ(a.ik.max_iterations, b.ik.max_iterations);
  EXPECT_EQ(a.ik.multi_start, b.ik.multi_start);
  EXPECT_EQ(a.ik.max_starts, b.ik.max_starts);
  EXPECT_EQ(a.path.shape, b.path.shape);
  EXPECT_EQ(a.path.center, b.path.center);
  for (const auto& [x, y] : {std::pair{a.path.height, b.path.height},
                             {a.path.radius, b.path.radius},
                             {a.path.radius_start, b.path.radius_start},
                             {a.path.turns, b.path.turns},
                             {a.path.phase, b.path.phase},
                             {a.path.duration, b.path.duration},
                             {a.knot_spacing, b.knot_spacing}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(a.path.timing, b.path.timing);
  EXPECT_EQ(a.workspace_samples, b.workspace_samples);
  // The reference built from them, knot for knot.
  EXPECT_EQ(a.scenario.reference.times(), b.scenario.reference.times());
  EXPECT_TRUE(a.scenario.reference.knotTheta() == b.scenario.reference.knotTheta());
  EXPECT_TRUE(a.scenario.reference.knotRate() == b.scenario.reference.knotRate());
}

TEST(InputsDefaults, TrackPathWritesEveryDefaultAndRerunReproduces) {
  const std::string file = kExamples + "paper/track_spatial.yaml";
  const std::vector<std::string> sets = {"duration=0.1", "trajectory.duration=0.5", "workspace.samples=3"};
  const std::string out = fresh("track_path");
  std::string args = "track " + file + " --out " + out + " --workspace";
  for (const std::string& s : sets) args += " --set " + s;
  const CliRun r = runCli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  expectEveryDefault(out + "/inputs/track.yaml", kLoadTrack, kTrackNoDefault,
                     {"", "trajectory", "ik", "controller", "controller.gains[]", "initial", "output", "integrator", "workspace"});
  expectRobotDefaults(out + "/inputs/robot.yaml");
  expectSameTrack(io::loadTrackFile(file, sets), io::loadTrackFile(out + "/inputs/track.yaml"));
  const CliRun rr = runCli("rerun " + out);
  EXPECT_EQ(rr.code, 0) << rr.out << rr.err;
}

TEST(InputsDefaults, TrackWaypointsWritesEveryDefault) {
  const std::string file = kExamples + "paper/track_p2p.yaml";
  const std::string out = fresh("track_p2p");
  const CliRun r = runCli("track " + file + " --out " + out + " --set duration=0.2 --set controller.u_max=3");
  ASSERT_EQ(r.code, 0) << r.err;
  expectEveryDefault(out + "/inputs/track.yaml", kLoadTrack, kTrackNoDefault,
                     {"", "trajectory", "trajectory.points[]", "ik", "controller"});
  EXPECT_NE(slurp(out + "/inputs/track.yaml").find("limits: [1.5, 1.5]"), std::string::npos);  // given: kept
  expectSameTrack(io::loadTrackFile(file, {"duration=0.2", "controller.u_max=3"}), io::loadTrackFile(out + "/inputs/track.yaml"));
}

// --- compare ---------------------------------------------------------------------------

void expectSameStudy(const ComparisonStudy& a, const ComparisonStudy& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.controllers, b.controllers);
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a.cases[i].controller, b.cases[i].controller);
    expectSameClosedLoop(a.cases[i].scenario, b.cases[i].scenario);
  }
}

TEST(InputsDefaults, CompareWritesEveryDefaultThatNoControllerSetChanges) {
  const std::string dir = fresh("compare_in");
  fs::create_directories(dir);
  // One controller changes every module's kp through a mapping, one the output limit: the
  // gains' default is then not written (a list there would refuse controller.gains.kp), the
  // limit's is (the set replaces it).
  std::ofstream(dir + "/cmp.yaml") << "scenarios: [" << kExamples << "paper/fig15a_module1.yaml, " << kExamples
                                   << "paper/fig15c_both.yaml]\ncontrollers:\n"
                                      "  - {label: PID}\n"
                                      "  - {label: soft, set: [controller.gains.kp=3, duration=0.03]}\n"
                                      "  - {label: clipped, set: [controller.u_max=1.5, duration=0.03]}\n";
  const std::string out = fresh("compare");
  const CliRun r = runCli("compare " + dir + "/cmp.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  expectEveryDefault(out + "/inputs/comparison.yaml", kLoadComparison, kComparisonNoDefault, {"", "controllers[]"});
  // The gains: not written, because of controllers[1]; everything else is.
  NoDefault nested = kScenarioNoDefault;
  nested["controller"].insert("gains");
  for (const char* s : {"1-fig15a_module1", "2-fig15c_both"}) {
    const std::string f = out + "/inputs/scenarios/" + s + ".yaml";
    expectEveryDefault(f, kLoadScenario, nested, {"", "controller", "reference", "reference.equilibrium_of", "integrator", "initial"});
    EXPECT_EQ(slurp(f).find("gains"), std::string::npos) << slurp(f);
    expectRobotDefaults(out + "/inputs/scenarios/" + s + ".robot.yaml");
  }
  expectSameStudy(io::loadComparisonFile(dir + "/cmp.yaml"), io::loadComparisonFile(out + "/inputs/comparison.yaml"));
  const CliRun rr = runCli("rerun " + out);
  EXPECT_EQ(rr.code, 0) << rr.out << rr.err;
}

// --- tune ------------------------------------------------------------------------------

void expectSameTuning(const io::TuningFile& a, const io::TuningFile& b) {
  const tuning::TuningSpec &x = a.spec, &y = b.spec;
  EXPECT_EQ(x.name, y.name);
  ASSERT_EQ(x.parameters.size(), y.parameters.size());
  for (std::size_t i = 0; i < x.parameters.size(); ++i) {
    EXPECT_EQ(x.parameters[i].name, y.parameters[i].name);
    EXPECT_EQ(x.parameters[i].lower, y.parameters[i].lower);
    EXPECT_EQ(x.parameters[i].upper, y.parameters[i].upper);
    EXPECT_EQ(x.parameters[i].log_scale, y.parameters[i].log_scale);
  }
  EXPECT_EQ(x.cost.metric, y.cost.metric);
  for (const auto& [p, q] : {std::pair{x.cost.overshoot, y.cost.overshoot},
                             {x.cost.settling_time, y.cost.settling_time},
                             {x.cost.peak_tension, y.cost.peak_tension},
                             {x.cost.control_effort, y.cost.control_effort},
                             {x.cost.diverged, y.cost.diverged}})
    EXPECT_EQ(p, q);
  EXPECT_EQ(x.objectives, y.objectives);
  auto same_algorithm = [](const tuning::AlgorithmSpec& s, const tuning::AlgorithmSpec& t) {
    EXPECT_EQ(s.kind, t.kind);
    EXPECT_EQ(s.population, t.population);
    for (const auto& [p, q] : {std::pair{s.pso.omega, t.pso.omega},
                               {s.pso.eta1, t.pso.eta1},
                               {s.pso.eta2, t.pso.eta2},
                               {s.pso.max_vel, t.pso.max_vel},
                               {s.cmaes.sigma0, t.cmaes.sigma0},
                               {s.de.F, t.de.F},
                               {s.de.CR, t.de.CR},
                               {s.nsga2.cr, t.nsga2.cr},
                               {s.nsga2.eta_c, t.nsga2.eta_c},
                               {s.nsga2.m, t.nsga2.m},
                               {s.nsga2.eta_m, t.nsga2.eta_m}})
      EXPECT_EQ(p, q);
    EXPECT_EQ(s.pso.variant, t.pso.variant);
    EXPECT_EQ(s.pso.neighbourhood, t.pso.neighbourhood);
    EXPECT_EQ(s.pso.neighbourhood_size, t.pso.neighbourhood_size);
    EXPECT_EQ(s.de.variant, t.de.variant);
  };
  same_algorithm(x.algorithm, y.algorithm);
  EXPECT_EQ(x.islands, y.islands);
  ASSERT_EQ(x.island_algorithms.size(), y.island_algorithms.size());
  for (std::size_t i = 0; i < x.island_algorithms.size(); ++i) {
    SCOPED_TRACE(fmt::format("island_algorithms[{}]", i));
    same_algorithm(x.island_algorithms[i], y.island_algorithms[i]);
  }
  EXPECT_EQ(x.budget.generations, y.budget.generations);
  EXPECT_EQ(x.budget.evaluations, y.budget.evaluations);
  EXPECT_EQ(x.budget.wall_time, y.budget.wall_time);
  EXPECT_EQ(x.seed, y.seed);
  EXPECT_EQ(x.threads, y.threads);
  EXPECT_EQ(a.set, b.set);
  ASSERT_EQ(x.scenarios.size(), y.scenarios.size());
  for (std::size_t i = 0; i < x.scenarios.size(); ++i) {
    EXPECT_EQ(x.scenarios[i].name, y.scenarios[i].name);
    EXPECT_EQ(x.scenarios[i].weight, y.scenarios[i].weight);
    expectSameClosedLoop(x.scenarios[i].scenario, y.scenarios[i].scenario);
  }
}

TEST(InputsDefaults, TuneWritesEveryDefaultAndRerunReproduces) {
  const std::string dir = fresh("tune_in");
  fs::create_directories(dir);
  // The set changes the preset: the scenarios' gains stay implicit (they are the preset's).
  std::ofstream(dir + "/t.yaml") << "scenarios: [" << kExamples << "paper/fig15a_module1.yaml, {file: " << kExamples
                                 << "paper/fig15c_both.yaml, weight: 2}]\nset: [controller.preset=OPID, duration=0.03]\n"
                                    "parameters: {kp: [1, 10], ki: {min: 0.1, max: 5, scale: log}}\n"
                                    "algorithm: {population: 4}\nbudget: {generations: 1}\n";
  const std::string out = fresh("tune");
  const CliRun r = runCli("tune " + dir + "/t.yaml --out " + out + " --threads 1 --set cost.penalties.overshoot=0.5");
  ASSERT_EQ(r.code, 0) << r.err;
  expectEveryDefault(out + "/inputs/tuning.yaml", kLoadTuning, kTuningNoDefault,
                     {"", "scenarios[]", "parameters.kp", "parameters.ki", "cost", "cost.penalties", "algorithm", "algorithm.pso",
                      "algorithm.cmaes", "algorithm.de", "algorithm.nsga2", "budget"});
  NoDefault nested = kScenarioNoDefault;
  nested["controller"].insert("gains");
  for (const char* s : {"1-fig15a_module1", "2-fig15c_both"})
    expectEveryDefault(out + "/inputs/scenarios/" + s + ".yaml", kLoadScenario, nested, {"", "controller", "integrator"});
  expectSameTuning(io::loadTuningFile(dir + "/t.yaml", {"threads=1", "cost.penalties.overshoot=0.5"}),
                   io::loadTuningFile(out + "/inputs/tuning.yaml"));
  const CliRun rr = runCli("rerun " + out);
  EXPECT_EQ(rr.code, 0) << rr.out << rr.err;
}

// Each entry of island_algorithms is written whole (what it took from `algorithm` too), and
// the run folder reruns to the same result; a --set of an entry's name is in the inputs.
TEST(InputsDefaults, TuneWritesEachIslandAlgorithmWholeAndRerunReproduces) {
  const std::string dir = fresh("tune_islands_in");
  fs::create_directories(dir);
  std::ofstream(dir + "/t.yaml") << "scenarios: [" << kExamples
                                 << "paper/fig15a_module1.yaml]\nset: [controller.preset=PID, duration=0.03]\n"
                                 << "parameters: {kp: [1, 10], kd: [0.5, 5]}\nalgorithm: {population: 5, de: {F: 0.6}}\n"
                                    "budget: {generations: 1}\nislands: 3\n"
                                    "island_algorithms: [{name: pso}, {name: cmaes, cmaes: {sigma0: 0.2}}]\n";
  const std::string out = fresh("tune_islands");
  const std::vector<std::string> set = {"island_algorithms[0].name=de"};
  const CliRun r = runCli("tune " + dir + "/t.yaml --out " + out + " --threads 1 --set " + set[0]);
  ASSERT_EQ(r.code, 0) << r.err;
  expectEveryDefault(out + "/inputs/tuning.yaml", kLoadTuning, kTuningNoDefault,
                     {"", "algorithm", "island_algorithms[]", "island_algorithms[].pso", "island_algorithms[].cmaes",
                      "island_algorithms[].de", "island_algorithms[].nsga2"});
  const io::TuningFile written = io::loadTuningFile(out + "/inputs/tuning.yaml");
  ASSERT_EQ(written.spec.island_algorithms.size(), 2u);
  EXPECT_EQ(written.spec.island_algorithms[0].kind, tuning::Algorithm::De);
  EXPECT_EQ(written.spec.island_algorithms[0].de.F, 0.6);
  expectSameTuning(io::loadTuningFile(dir + "/t.yaml", {"threads=1", set[0]}), written);
  // The entries no longer depend on `algorithm`: a rerun that changes it changes none of them.
  const io::TuningFile changed = io::loadTuningFile(out + "/inputs/tuning.yaml", {"algorithm.population=9", "algorithm.de.F=0.9"});
  EXPECT_EQ(changed.spec.island_algorithms[0].population, 5);
  EXPECT_EQ(changed.spec.island_algorithms[0].de.F, 0.6);
  const auto best = nlohmann::json::parse(slurp(out + "/best.json"));
  ASSERT_EQ(best["islands"].size(), 3u);
  EXPECT_EQ(best["islands"][0]["algorithm"], "de");
  EXPECT_EQ(best["islands"][1]["algorithm"], "cmaes");
  EXPECT_EQ(best["islands"][2]["algorithm"], "de");
  const CliRun rr = runCli("rerun " + out);
  EXPECT_EQ(rr.code, 0) << rr.out << rr.err;
  EXPECT_NE(rr.out.find("rerun: equal"), std::string::npos) << rr.out << rr.err;
}

// A set that does not touch the controller leaves the gains to be written out.
TEST(InputsDefaults, TuneWithoutAPresetSetWritesTheGains) {
  const std::string dir = fresh("tune_gains_in");
  fs::create_directories(dir);
  std::ofstream(dir + "/t.yaml") << "scenarios: [" << kExamples << "paper/fig15a_module1.yaml]\nset: [duration=0.03]\n"
                                 << "parameters: {kp: [1, 10]}\nalgorithm: {name: de, population: 5}\nbudget: {generations: 1}\n";
  const std::string out = fresh("tune_gains");
  const CliRun r = runCli("tune " + dir + "/t.yaml --out " + out + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string f = out + "/inputs/scenarios/1-fig15a_module1.yaml";
  expectEveryDefault(f, kLoadScenario, kScenarioNoDefault, {"", "controller", "controller.gains[]"});
  expectSameTuning(io::loadTuningFile(dir + "/t.yaml", {"threads=1"}), io::loadTuningFile(out + "/inputs/tuning.yaml"));
}

// --- static, calibrate -----------------------------------------------------------------

TEST(InputsDefaults, StaticAndCalibrateWriteEveryRobotDefault) {
  const std::string st = fresh("static");
  ASSERT_EQ(runCli("static --cables 1_1 --tension 0:2:1 --out " + st).code, 0);
  expectRobotDefaults(st + "/inputs/robot.yaml");
  EXPECT_EQ(io::robotToYaml(io::loadRobotFile(st + "/inputs/robot.yaml")), io::robotToYaml(presets::dcmCdcr()));
  const std::string cal = fresh("calibrate");
  const CliRun r = runCli("calibrate --robot " + kExamples + "calibration/true_robot.yaml --data " + kExamples +
                          "calibration/bench_synthetic.csv --fit bending_stiffness --out " + cal);
  ASSERT_EQ(r.code, 0) << r.err;
  expectRobotDefaults(cal + "/inputs/robot.yaml", false);
  EXPECT_EQ(io::robotToYaml(io::loadRobotFile(cal + "/inputs/robot.yaml")),
            io::robotToYaml(io::loadRobotFile(kExamples + "calibration/true_robot.yaml")));
}

}  // namespace cdcr_inputs_defaults_test
