// Unknown and misspelled keys are errors at every nesting level of every file kind.
//
// The schema is not copied here: the loaders state it. For each file kind a few valid
// documents hold every mapping level (a test below fails if they miss one); the walk visits
// every mapping in them and
//   - adds a key `zz_unknown`: the loader must reject it naming its full key path, and its
//     message lists the level's accepted keys ("unknown key (expected one of: ...)");
//   - renames each key present to near misses (last letter dropped, first two swapped,
//     capitalised, plural), and adds near misses of each accepted key not present: each
//     must be rejected as unknown, or (for a required key renamed) reported missing;
//   - puts a mapping {zz_probe: 1} (and a list of one) under every accepted key whose value
//     is not already a mapping: if the loader then reports `key.zz_probe` unknown, that key
//     opens a mapping level, and some document of the kind must hold it, so that it is walked.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>

#include <unistd.h>

#include "cdcr/io/comparison.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/io/tuning_yaml.hpp"

namespace cdcr::io {
namespace {

namespace fs = std::filesystem;

// A position in a document: map keys and sequence indices from the root.
struct Step {
  std::string key;
  std::optional<std::size_t> index;
};
using Loc = std::vector<Step>;

std::string pathOf(const Loc& loc, bool normalised = false) {
  std::string p;
  for (const Step& s : loc) {
    if (s.index) {
      p += normalised ? "[]" : fmt::format("[{}]", *s.index);
    } else {
      p += (p.empty() ? "" : ".") + s.key;
    }
  }
  return p;
}

std::string childPath(const Loc& loc, const std::string& key) {
  const std::string p = pathOf(loc);
  return p.empty() ? key : p + "." + key;
}

YAML::Node at(const YAML::Node& root, const Loc& loc) {
  YAML::Node n;
  n.reset(root);
  for (const Step& s : loc) {
    YAML::Node c = s.index ? n[*s.index] : n[s.key];
    n.reset(c);
  }
  return n;
}

std::vector<std::string> keysOf(const YAML::Node& map) {
  std::vector<std::string> k;
  for (const auto& kv : map) k.push_back(kv.first.Scalar());
  return k;
}

// The keys of the mapping at `loc` rebuilt in order, `from` renamed to `to` (or, with
// `from` empty, `to` appended with `value`).
YAML::Node edited(const YAML::Node& doc, const Loc& loc, const std::string& from, const std::string& to, const YAML::Node& value) {
  YAML::Node copy = YAML::Clone(doc);
  YAML::Node map = at(copy, loc);
  std::vector<std::pair<std::string, YAML::Node>> entries;
  for (const auto& kv : map) entries.emplace_back(kv.first.Scalar(), YAML::Clone(kv.second));
  for (const auto& [k, v] : entries) map.remove(k);
  for (const auto& [k, v] : entries) map[k == from ? to : k] = v;
  if (from.empty()) map[to] = YAML::Clone(value);
  return copy;
}

// "path: unknown key (expected one of: a, b, c)" -> {a, b, c}
std::optional<std::vector<std::string>> acceptedKeys(const std::string& message, const std::string& path) {
  const std::string marker = ": " + path + ": unknown key (expected one of: ";
  const auto a = message.find(marker);
  if (a == std::string::npos) return std::nullopt;
  const auto b = message.find(')', a + marker.size());
  std::vector<std::string> keys;
  std::stringstream ss(message.substr(a + marker.size(), b - a - marker.size()));
  for (std::string k; std::getline(ss, k, ',');) keys.push_back(k.substr(k.find_first_not_of(' ')));
  return keys;
}

std::vector<std::string> nearMisses(const std::string& key, const std::vector<std::string>& accepted) {
  std::vector<std::string> v;
  if (key.size() > 1) v.push_back(key.substr(0, key.size() - 1));
  if (key.size() > 1 && key[0] != key[1]) v.push_back(std::string{key[1], key[0]} + key.substr(2));
  if (std::islower(static_cast<unsigned char>(key[0])))
    v.push_back(std::string(1, static_cast<char>(std::toupper(key[0]))) + key.substr(1));
  v.push_back(key + "s");
  std::vector<std::string> out;
  for (const std::string& s : v)
    if (!s.empty() && s != key && std::find(accepted.begin(), accepted.end(), s) == accepted.end() &&
        std::find(out.begin(), out.end(), s) == out.end())
      out.push_back(s);
  return out;
}

// One file kind: its valid documents (name -> YAML) and its loader.
struct Kind {
  std::string name;
  std::vector<std::pair<std::string, std::string>> documents;
  std::function<void(const std::string& path)> load;
};

class Walker {
 public:
  Walker(const Kind& kind, std::string dir) : kind_(kind), dir_(std::move(dir)) {}

  // Walks every document; returns the normalised paths of the levels walked.
  void run() {
    for (const auto& [name, text] : kind_.documents) {
      SCOPED_TRACE(kind_.name + " " + name);
      const YAML::Node doc = YAML::Load(text);
      ASSERT_EQ(error(doc, name), "") << "the base document must load";
      walk(doc, {}, name);
    }
    for (const std::string& level : required_)
      EXPECT_TRUE(walked_.count(level)) << kind_.name << ": the loader takes a mapping at " << level
                                        << ", but no document of the kind has one there: add it, so that its keys are checked";
    EXPECT_GE(walked_.size(), 2u);
  }
  const std::set<std::string>& walked() const { return walked_; }
  int checks() const { return checks_; }

 private:
  // The loader's message for `doc`, "" if it loads.
  std::string error(const YAML::Node& doc, const std::string& name) {
    const std::string file = dir_ + name;
    {
      YAML::Emitter out;
      out << doc;
      std::ofstream(file) << out.c_str() << "\n";
    }
    ++checks_;
    try {
      kind_.load(file);
    } catch (const InvalidParameter& e) {
      return e.what();
    }
    return "";
  }

  void walk(const YAML::Node& doc, const Loc& loc, const std::string& name) {
    const YAML::Node map = at(doc, loc);
    const std::string where = pathOf(loc).empty() ? "(top level)" : pathOf(loc);
    walked_.insert(pathOf(loc, true));
    const std::vector<std::string> present = keysOf(map);
    ASSERT_FALSE(present.empty()) << where;
    const YAML::Node sibling = map[present.front()];

    // An unknown key, with a sibling's value so that only its name is wrong.
    const std::string unknown = childPath(loc, "zz_unknown");
    const std::string e0 = error(edited(doc, loc, "", "zz_unknown", sibling), name);
    EXPECT_NE(e0.find(": " + unknown + ": unknown"), std::string::npos)
        << where << ": an unknown key was " << (e0.empty() ? "accepted" : "misreported: " + e0);
    const std::vector<std::string> accepted = acceptedKeys(e0, unknown).value_or(std::vector<std::string>{});
    // (Levels of named entries, such as tuning parameters, reject an unknown name in their own words.)
    if (acceptedKeys(e0, unknown)) {
      for (const std::string& k : present)
        EXPECT_NE(std::find(accepted.begin(), accepted.end(), k), accepted.end()) << where << ": '" << k << "' loads but is not listed";
    }

    // Near misses of the keys present (renamed) and of the accepted keys absent (added).
    for (const std::string& k : present)
      for (const std::string& miss : nearMisses(k, accepted)) {
        const std::string e = error(edited(doc, loc, k, miss, YAML::Node()), name);
        const bool unknown_named = e.find(": " + childPath(loc, miss) + ": unknown") != std::string::npos;
        const bool missing_named = e.find(childPath(loc, k) + ": missing") != std::string::npos;
        EXPECT_TRUE(unknown_named || missing_named)
            << where << ": '" << k << "' misspelled '" << miss << "' gave: " << (e.empty() ? "no error" : e);
      }
    for (const std::string& k : accepted) {
      if (map[k]) continue;
      for (const std::string& miss : nearMisses(k, accepted)) {
        const std::string e = error(edited(doc, loc, "", miss, YAML::Node(1)), name);
        EXPECT_NE(e.find(": " + childPath(loc, miss) + ": unknown"), std::string::npos)
            << where << ": '" << miss << "' (for '" << k << "') gave: " << (e.empty() ? "no error" : e);
      }
    }

    // Deeper levels: walk those present, probe the others.
    for (const std::string& k : present) {
      const YAML::Node v = map[k];
      Loc child = loc;
      child.push_back({k, std::nullopt});
      if (v.IsMap()) walk(doc, child, name);
      if (v.IsSequence())
        for (std::size_t i = 0; i < v.size(); ++i)
          if (v[i].IsMap()) {
            Loc element = child;
            element.push_back({"", i});
            walk(doc, element, name);
          }
    }
    for (const std::string& k : accepted) {
      if (map[k] && map[k].IsMap()) continue;
      YAML::Node probe(YAML::NodeType::Map);
      probe["zz_probe"] = 1;
      YAML::Node list(YAML::NodeType::Sequence);
      list.push_back(probe);
      const std::string p = childPath(loc, k);
      const Loc base = loc;
      auto probed = [&](const YAML::Node& value) {
        YAML::Node copy = YAML::Clone(doc);
        at(copy, base)[k] = value;
        return error(copy, name);
      };
      if (probed(probe).find(": " + p + ".zz_probe: unknown") != std::string::npos)
        required_.insert(pathOf(loc, true) + (loc.empty() ? "" : ".") + k);
      if (probed(list).find(": " + p + "[0].zz_probe: unknown") != std::string::npos)
        required_.insert(pathOf(loc, true) + (loc.empty() ? "" : ".") + k + "[]");
    }
  }

  const Kind& kind_;
  std::string dir_;
  std::set<std::string> walked_, required_;
  int checks_ = 0;
};

// The documents. Between them they hold every form of every level: the robot as a preset,
// a file and inline; every input type; gains as one mapping and as a list; both
// references; path and waypoint trajectories with angle and tip points; every algorithm block.
const char* kModuleDefaults =
    "{mass: 0.02621, inertia_x: 1.757e-7, inertia_y: 1.7313e-7, cable_distance: 0.046, damping: 0.0,"
    " sheets: {count: 15, mass: 0.001, inertia_x: 1.757e-7, inertia_y: 1.7313e-7}}";
const char* kModules =
    "[{length: 0.09, plane_angle: 0.0, bending_stiffness: 0.163594,"
    " sheets: {count: 3, mass: 0.001, inertia_x: 1.0e-8, inertia_y: 1.0e-8, inertia_z: 2.0e-8, positions: [0.03, 0.06, 0.09]}},"
    " {length: 0.09, plane_angle_deg: 90, youngs_modulus: 2.0e11, area_moment: 8.1797e-13, inertia_z: 3.4883e-7}]";

std::string robotDoc() {
  return fmt::format(
      "name: two\ngravity: [0, 0, -9.81]\nmodel: {{type: pcc, segments: 2, mass_distribution: sheets}}\n"
      "module_defaults: {}\nmodules: {}\n",
      kModuleDefaults, kModules);
}

const char* kClosedLoopHelper = "robot: dcm-cdcr\ncontroller: {preset: PID}\nreference: {theta: [0.01, 0.0]}\nduration: 0.05\n";

std::vector<Kind> kinds() {
  std::vector<Kind> k;
  k.push_back({"robot file",
               {{"robot.yaml", robotDoc()},
                {"strip.yaml",
                 "module_defaults: {length: 0.09, mass: 0.02, inertia_x: 1.0e-7, inertia_y: 1.0e-7, cable_distance: 0.046,"
                 " backbone: {width: 0.026, thickness: 0.0006, youngs_modulus: 2.0e11, poisson_ratio: 0.3}}\n"
                 "modules:\n  - {plane_angle: 0.0}\n"
                 "  - {plane_angle: 1.5, backbone: {width: 0.026, thickness: 0.0006, youngs_modulus: 2.0e11, shear_modulus: 7.7e10}}\n"}},
               [](const std::string& p) { loadRobotFile(p); }});
  k.push_back(
      {"scenario file",
       {{"open.yaml", fmt::format("name: open\ndescription: every input type\n"
                                  "robot: {{name: inline, gravity: [0, 0, -9.81], model: {{type: cc}}, module_defaults: {}, modules: {}}}\n"
                                  "model: {{type: pcc, segments: 2, mass_distribution: uniform}}\n"
                                  "initial: {{q: [0.01, 0.0], qd: [0.0, 0.0]}}\n"
                                  "inputs:\n"
                                  "  - {{type: constant, cable: 1_1, value: 0.5}}\n"
                                  "  - {{type: step, cable: 1_2, value: 0.3, before: 0.1, t0: 0.01}}\n"
                                  "  - {{type: ramp, cable: 2_1, from: 0.0, to: 0.4, t0: 0.0, t1: 0.02}}\n"
                                  "  - {{type: sine, cable: 2_2, offset: 0.5, amplitude: 0.2, frequency: 5.0, phase: 0.1}}\n"
                                  "  - {{type: csv, file: tensions.csv}}\n"
                                  "duration: 0.05\noutput: {{dt: 0.01}}\n"
                                  "integrator: {{method: dopri5, rtol: 1.0e-8, atol: 1.0e-10, step: 1.0e-4, max_steps: 1000000}}\n",
                                  kModuleDefaults, kModules)},
        {"closed_a.yaml",
         "robot: {preset: dcm-cdcr}\n"
         "controller: {preset: PID, gains: [{kp: 6, ki: 3, kd: 1, lambda: 1.0, mu: 1.0}, {kp: 6, ki: 3, kd: 1, lambda: 0.9, mu: 1.1}],"
         " derivative_on: error, u_min: -10, u_max: 10, feedforward: true, pretension: 0.1, max_tension: 50,"
         " sample_time: 0.001, gl_memory: 100, derivative_filter: 0.001, sampled_fractional: oustaloup}\n"
         "reference: {equilibrium_of: {1_1: 2.0, 2_2: 1.0}}\nduration: 0.05\n"},
        {"closed_b.yaml",
         "robot: {file: robot.yaml}\nmodel: {type: cc}\ncontroller: {gains: {kp: 5, ki: 1, kd: 1}}\n"
         "reference: {theta: [0.01, 0.02]}\nduration: 0.05\n"}},
       [](const std::string& p) { loadScenario(p); }});
  k.push_back({"tracking file",
               {{"path.yaml",
                 "name: circle\ndescription: a path\nrobot: dcm-cdcr\n"
                 "trajectory: {type: path, shape: circle, center: [0.0, 0.0], height: 0.17, radius: 0.01, radius_start: 0.0, turns: 1,"
                 " phase: 0.0, duration: 0.1, timing: min_jerk, knot_spacing: 0.01}\n"
                 "ik: {weights: [1, 1, 0], limits: [1.5, 1.5], tolerance: 1.0e-9, gradient_tolerance: 1.0e-10, max_iterations: 200,"
                 " multi_start: false, max_starts: 4}\n"
                 "mode: feedforward_feedback\ncontroller: {preset: PID, gains: {kp: 5}}\n"
                 "initial: {q: [0.0, 0.0], qd: [0.0, 0.0]}\nduration: 0.1\noutput: {dt: 0.01}\nintegrator: {method: dopri5}\n"
                 "workspace: {samples: 5}\nmodel: {type: pcc, segments: 2, mass_distribution: uniform}\n"},
                {"joint.yaml",
                 "robot: {file: robot.yaml}\n"
                 "trajectory: {type: waypoints, points: [{t: 0.0, theta: [0.0, 0.0]}, {t: 0.1, theta: [0.02, 0.01]}]}\n"
                 "mode: feedback\ncontroller: {gains: [{kp: 5, ki: 1, kd: 1}, {kp: 5, ki: 1, kd: 1}]}\n"},
                {"tip.yaml",
                 "robot: {preset: dcm-cdcr}\n"
                 "trajectory: {type: waypoints, points: [{t: 0.0, tip: [0.0, 0.0, 0.18]}, {t: 0.1, tip: [0.039819, 0.008970, 0.174064]}]}\n"
                 "mode: feedforward\n"},
                {"file.yaml", "robot: dcm-cdcr\ntrajectory: {type: waypoints, file: waypoints.csv}\ncontroller: {preset: PID}\n"}},
               [](const std::string& p) { loadTrackFile(p); }});
  k.push_back({"tuning file",
               {{"tune.yaml",
                 "name: t\ndescription: every block\nscenarios: [s1.yaml, {file: s2.yaml, weight: 2}]\nset: [controller.preset=PID]\n"
                 "parameters:\n  kp: [0, 60]\n  kd: {min: 0.1, max: 10, scale: log}\n"
                 "cost: {metric: itae, penalties: {overshoot: 0.1, settling_time: 0.1, peak_tension: 0.01, control_effort: 0.01},"
                 " diverged: 1000}\n"
                 "algorithm: {name: pso, population: 8, pso: {omega: 0.7, eta1: 2.0, eta2: 2.0, max_vel: 0.5, variant: 5,"
                 " neighbourhood: lbest, neighbourhood_size: 4}, cmaes: {sigma0: 0.3}, de: {F: 0.8, CR: 0.9, variant: 2},"
                 " nsga2: {cr: 0.95, eta_c: 10, m: 0.01, eta_m: 50}}\n"
                 "budget: {generations: 2, evaluations: 100, wall_time: 10}\nseed: 3\nthreads: 1\nislands: 2\n"
                 "island_algorithms: [{name: pso}, {name: de, population: 6, pso: {omega: 0.7}, cmaes: {sigma0: 0.3}, de: {F: 0.8},"
                 " nsga2: {cr: 0.95}}]\n"},
                {"pareto.yaml",
                 "scenarios: [s1.yaml]\nparameters: {ki: [0, 10]}\nobjectives: [cost, control_effort]\n"
                 "algorithm: {name: nsga2, population: 8}\n"}},
               [](const std::string& p) { loadTuningFile(p); }});
  k.push_back({"comparison file",
               {{"compare.yaml",
                 "name: c\ndescription: two controllers\nscenarios: [s1.yaml, s2.yaml]\n"
                 "controllers:\n  - {label: PID, set: [controller.preset=PID]}\n  - {label: OPID, set: [controller.preset=OPID]}\n"}},
               [](const std::string& p) { loadComparisonFile(p); }});
  return k;
}

class UnknownKeys : public ::testing::TestWithParam<std::size_t> {
 protected:
  static std::string dir() {
    static const std::string d = [] {
      // One folder per process: ctest runs the kinds in parallel processes.
      const std::string p = ::testing::TempDir() + fmt::format("cdcr_unknown_keys_{}/", ::getpid());
      fs::remove_all(p);
      fs::create_directories(p);
      std::ofstream(p + "robot.yaml") << robotDoc();
      std::ofstream(p + "tensions.csv") << "t,F1_1\n0,0.1\n1,0.2\n";
      std::ofstream(p + "waypoints.csv") << "t,theta1,theta2\n0,0,0\n0.1,0.02,0.01\n";
      std::ofstream(p + "s1.yaml") << kClosedLoopHelper;
      std::ofstream(p + "s2.yaml") << kClosedLoopHelper;
      return p;
    }();
    return d;
  }
};

TEST_P(UnknownKeys, AreRejectedAtEveryLevel) {
  const Kind kind = kinds()[GetParam()];
  // Each kind in a folder of its own (the helper files beside it).
  const std::string d = dir() + fmt::format("kind{}/", GetParam());
  fs::create_directories(d);
  for (const char* f : {"robot.yaml", "tensions.csv", "waypoints.csv", "s1.yaml", "s2.yaml"})
    fs::copy_file(dir() + f, d + f, fs::copy_options::overwrite_existing);
  Walker w(kind, d);
  w.run();
  RecordProperty("levels", static_cast<int>(w.walked().size()));
  RecordProperty("loads", w.checks());
}

INSTANTIATE_TEST_SUITE_P(FileKinds, UnknownKeys, ::testing::Range<std::size_t>(0, 5), [](const auto& info) {
  std::string n = kinds()[info.param].name;
  std::replace(n.begin(), n.end(), ' ', '_');
  return n;
});

// The walk itself: it sees the levels each loader is known to have (a walk that silently
// skipped levels would pass everything).
TEST(UnknownKeysWalk, VisitsTheKnownLevels) {
  const std::string d = ::testing::TempDir() + fmt::format("cdcr_unknown_keys_walk_{}/", ::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d + "s1.yaml") << kClosedLoopHelper;
  std::ofstream(d + "s2.yaml") << kClosedLoopHelper;
  const Kind tuning = kinds()[3];
  Walker w(tuning, d);
  w.run();
  for (const char* level :
       {"", "scenarios[]", "parameters", "parameters.kd", "cost", "cost.penalties", "algorithm", "algorithm.pso", "algorithm.cmaes",
        "algorithm.de", "algorithm.nsga2", "budget", "island_algorithms[]", "island_algorithms[].de"})
    EXPECT_TRUE(w.walked().count(level)) << "'" << level << "'";
  const Kind robot = kinds()[0];
  Walker robots(robot, d);
  robots.run();
  for (const char* level : {"", "model", "module_defaults", "module_defaults.sheets", "module_defaults.backbone", "modules[]",
                            "modules[].sheets", "modules[].backbone"})
    EXPECT_TRUE(robots.walked().count(level)) << "'" << level << "'";
}

}  // namespace
}  // namespace cdcr::io
