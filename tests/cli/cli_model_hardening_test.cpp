// The model keys (model: {type, segments, mass_distribution}, module sheets) and the
// commands verify, info --json and static --tip-force on hostile input, end to end: every bad
// value ends within seconds with exit 2, a message naming the key and the value (or the
// limit), and nothing written; a resolution that the model's memory or time would not allow
// is refused up front; an extreme but finite load ends with an honest status and finite
// numbers. Tested as classes: several inputs each.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;
using Clock = std::chrono::steady_clock;

std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_cli_model_harden_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(d);
  return d;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Runs the CLI, expecting `code` and a stderr containing `message`, within `seconds` (a hang
// guard, not a speed test), with a message of one short line.
void expectExit(const std::string& args, int code, const std::string& message, double seconds = 60) {
  const auto t0 = Clock::now();
  const CliRun r = runCli(args);
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(r.code, code) << args << "\n" << r.err;
  EXPECT_TRUE(contains(r.err, message)) << args << "\nstderr: " << r.err;
  EXPECT_LT(took, seconds) << args;
  EXPECT_LT(r.err.size(), 600u) << args << ": " << r.err;
}

// A two-module robot file with the paper's parameters, `model` and `sheets` (YAML flow
// mappings, or "" for none) and `modules` (the modules list's text).
std::string robotFile(const std::string& dir, const std::string& name, const std::string& model, const std::string& sheets,
                      const std::string& modules = "[{plane_angle_deg: 0}, {plane_angle_deg: 90}]") {
  fs::create_directories(dir);
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream f(path);
  f << "name: " << name << "\n";
  if (!model.empty()) f << "model: " << model << "\n";
  f << "module_defaults:\n  length: 0.09\n  mass: 0.02621\n  inertia_x: 1.757e-7\n  inertia_y: 1.7313e-7\n"
       "  bending_stiffness: 0.163594\n  cable_distance: 0.046\n";
  if (!sheets.empty()) f << "  sheets: " << sheets << "\n";
  f << "modules: " << modules << "\n";
  return path;
}

const char* kSheets = "{count: 15, mass: 0.001, inertia_x: 1.757e-7, inertia_y: 1.7313e-7}";

TEST(CliModelHardening, BadModelKeysNameKeyAndValue) {
  const std::string dir = fresh("model_keys");
  const std::pair<std::string, std::string> cases[] = {
      {"{type: pcc, segments: 0}", "model.segments: must be in 1..4096, got 0"},
      {"{type: pcc, segments: -3}", "model.segments: must be in 1..4096, got -3"},
      {"{type: pcc, segments: 4097}", "model.segments: must be in 1..4096, got 4097"},
      {"{type: pcc, segments: 1e9}", "model.segments"},
      {"{type: pcc, segments: 2.5}", "model.segments"},
      {"{type: pcc, segments: '8'}", "model.segments"},
      {"{type: pcc, segments: .nan}", "model.segments"},
      {"{type: pcc, segments: 99999999999999999999999}", "model.segments"},
      {"{type: PCC}", "model.type"},
      {"{type: ''}", "model.type"},
      {"{type: pcc, mass_distribution: lumped}", "model.mass_distribution: expected uniform, sheets or auto, got 'lumped'"},
      {"{type: pcc, mass_distribution: sheets}", "model.mass_distribution: sheets needs every module's sheets"},
      {"{type: pcc, segment: 4}", "model.segment"},
      {"[pcc, 4]", "model"},
      {"pcc", "model"}};
  int i = 0;
  for (const auto& [model, message] : cases) {
    const std::string robot = robotFile(dir, fmt::format("r{}", i++), model, "");
    const std::string out = dir + "/out";
    expectExit("info --robot " + robot, 2, message, 20);
    expectExit("info --json --robot " + robot, 2, message, 20);
    expectExit("static --robot " + robot + " --cables 1_1 --tension 0:1:1 --out " + out, 2, message, 20);
    EXPECT_FALSE(fs::exists(out)) << model;
  }
}

TEST(CliModelHardening, ResolutionsBeyondTheModelsMemoryAreRefusedUpFront) {
  // 4096 segments is the largest resolution of one module; the pcc model's coordinates
  // (modules x segments) are bounded too: its workspace holds dense S x S matrices.
  const std::string dir = fresh("resolution");
  const std::string out = dir + "/out";
  const std::string two = robotFile(dir, "two", "{type: pcc, segments: 4096}", "");
  const std::string many = robotFile(
      dir, "many", "{type: pcc, segments: 100}", "", "[" + [] {
        std::string m;
        for (int k = 0; k < 50; ++k) m += fmt::format("{}{{plane_angle_deg: {}}}", k ? ", " : "", 90 * k);
        return m;
      }() + "]");
  for (const std::string& robot : {two, many}) {
    const std::string message = "model.segments: ";
    expectExit("info --robot " + robot, 2, message, 20);
    expectExit("info --json --robot " + robot, 2, "the pcc model's coordinates", 20);
    expectExit("static --robot " + robot + " --cables 1_1 --tension 0:1:1 --out " + out, 2, "above the limit of 4096", 20);
    expectExit("eval --robot " + robot + " --q 0,0", 2, "model.segments", 20);
    EXPECT_FALSE(fs::exists(out));
  }
  // The same bound through --set on a scenario (the limit names the key the file set).
  const std::string scenario = std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig7a_step_cable11.yaml";
  expectExit("simulate " + scenario + " --out " + out + " --set model.type=pcc --set model.segments=4000000", 2, "model.segments", 20);
  expectExit("simulate " + scenario + " --out " + out + " --set model.type=pcc --set model.segments=4096", 2,
             "model.segments: 4096 segments x 2 modules: the pcc model's coordinates is 8192, above the limit of 4096", 20);
  EXPECT_FALSE(fs::exists(out));
  // A cc robot ignores segments: the bound is the pcc model's.
  const std::string cc = robotFile(dir, "cc", "{type: cc, segments: 4096}", "");
  const CliRun r = runCli("info --json --robot " + cc);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(CliModelHardening, BadSheetsNameTheModuleKeyAndValue) {
  const std::string dir = fresh("sheets");
  const std::string out = dir + "/out";
  const std::pair<std::string, std::string> cases[] = {
      {"{count: 3, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.03, 0.02, 0.09]}",
       "sheets.positions[1]: must be ascending arc positions in (0, 0.09] (the module's length) [m], got 0.02"},
      {"{count: 3, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.03, 0.06, 0.1]}", "sheets.positions[2]"},
      {"{count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [-0.01, 0.05]}", "sheets.positions[0]"},
      {"{count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0, 0.05]}", "sheets.positions[0]"},
      {"{count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.05, 0.05]}", "sheets.positions[1]"},
      {"{count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.05, .nan]}", "sheets.positions[1]"},
      {"{count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.05]}",
       "sheets.positions: expected 2 positions (sheets.count), got 1"},
      {"{count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: 0.05}", "sheets.positions"},
      {"{count: 0, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.05]}", "sheets.positions: given without sheets.count"},
      {"{count: -1, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7}", "sheets.count: must be in 0..100000, got -1"},
      {"{count: 100001, mass: 1e-9, inertia_x: 1e-7, inertia_y: 1e-7}", "sheets.count: must be in 0..100000, got 100001"},
      {"{count: 1e12, mass: 1e-9, inertia_x: 1e-7, inertia_y: 1e-7}", "sheets.count"},
      {"{count: 60000, mass: 1e-9, inertia_x: 1e-9, inertia_y: 1e-9}",  // two modules: 120000 sheets
       "modules[1].sheets.count: the number of sheets of modules[0..1] is 120000, above the limit of 100000"},
      {"{count: 30, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7}", "sheets: 30 sheets of 0.001 kg do not fit in the module's mass"},
      {"{count: 3, mass: -0.001, inertia_x: 1e-7, inertia_y: 1e-7}", "sheets.mass"},
      {"{count: 3, mass: 0.001, inertia_x: -1e-7, inertia_y: 1e-7}", "sheets.inertia_x"},
      {"{count: 3, mass: 0.001, inertia_y: 1e-7}", "sheets.inertia_x: missing"},
      {"{count: 3, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, colour: red}", "sheets.colour"}};
  int i = 0;
  for (const auto& [sheets, message] : cases) {
    const std::string robot = robotFile(dir, fmt::format("s{}", i++), "{type: pcc, segments: 3}", sheets);
    expectExit("info --json --robot " + robot, 2, message, 20);
    expectExit("static --robot " + robot + " --cables 1_1 --tension 0:1:1 --out " + out, 2, message, 20);
    EXPECT_FALSE(fs::exists(out)) << sheets;
  }
}

TEST(CliModelHardening, TipForceArgumentsAreCheckedBeforeTheSweep) {
  const std::string dir = fresh("tip_force");
  const std::string out = dir + "/out";
  const std::pair<std::string, std::string> cases[] = {{"''", "--tip-force: an empty value"},
                                                       {"1,2", "--tip-force: expected FX,FY,FZ [N], got '1,2'"},
                                                       {"1,2,3,4", "--tip-force: expected FX,FY,FZ [N], got '1,2,3,4'"},
                                                       {"nan,0,0", "--tip-force: 'nan' is not a finite number"},
                                                       {"1e999,0,0", "--tip-force: '1e999' is not a finite number"},
                                                       {"x,0,0", "--tip-force: 'x' is not a finite number"},
                                                       {"0x10,0,0", "--tip-force: '0x10' is not a finite number"},
                                                       {"1,,0", "--tip-force: '' is not a finite number"}};
  for (const auto& [force, message] : cases) {
    expectExit("static --cables 1_1 --tension 0:1:1 --tip-force " + force + " --out " + out, 2, message, 20);
    expectExit("static --tip-force " + force + " --out " + out, 2, message, 20);
    EXPECT_FALSE(fs::exists(out)) << force;
  }
  expectExit("static --cables 1_1 --out " + out, 2, "--cables and --tension: give both", 20);
  expectExit("static --out " + out, 2, "give --cables with --tension, or --tip-force, or both", 20);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliModelHardening, ExtremeTipForcesEndWithAnHonestStatusAndFiniteFiles) {
  // Finite but absurd loads: the sweep runs, and every row is flagged (no equilibrium the
  // model describes) or an equilibrium inside the model's range; never NaN, never "ok" at a
  // state of no robot.
  const std::string dir = fresh("tip_force_extreme");
  for (const std::string force : {"1e6,0,0", "0,0,-1e12", "1e200,1e200,1e200", "1.7e308,0,0", "-1.7e308,1.7e308,-1.7e308"}) {
    for (const std::string model : {"cc", "pcc"}) {
      const std::string out = dir + "/" + model + std::to_string(std::hash<std::string>{}(force));
      const std::string robot = robotFile(dir, model, model == "cc" ? "{type: cc}" : "{type: pcc, segments: 4}", "");
      const CliRun r = runCli("static --robot " + robot + " --tip-force " + force + " --out " + out);
      ASSERT_EQ(r.code, 0) << force << "\n" << r.err;
      const std::string csv = slurp(out + "/static.csv");
      ASSERT_FALSE(csv.empty()) << force;
      EXPECT_FALSE(contains(csv, "nan")) << force << "\n" << csv;
      EXPECT_FALSE(contains(csv, "inf")) << force << "\n" << csv;
      std::istringstream lines(csv);
      std::string header, row;
      std::getline(lines, header);
      while (std::getline(lines, row))
        if (contains(row, ",ok")) {
          // an "ok" row's angles are inside the model's range |theta| < 2 l / d = 3.913 rad
          std::istringstream cells(row);
          std::string tension, theta1, theta2;
          std::getline(cells, tension, ',');
          std::getline(cells, theta1, ',');
          std::getline(cells, theta2, ',');
          EXPECT_LT(std::abs(std::stod(theta1)), 2 * 0.09 / 0.046) << force << ": " << row;
          EXPECT_LT(std::abs(std::stod(theta2)), 2 * 0.09 / 0.046) << force << ": " << row;
        }
    }
  }
}

TEST(CliModelHardening, EmptyOptionValuesAreErrorsOnEveryCommand) {
  // "" is never "not given": one check for every option of every command.
  const std::string dir = fresh("empty");
  const std::string out = dir + "/out";
  const std::string scenario = std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig7a_step_cable11.yaml";
  const std::pair<std::string, std::string> cases[] = {
      {"eval --q 0.1,0.2 --qd ''", "--qd: an empty value"},
      {"eval --q 0.1,0.2 --tensions ''", "--tensions: an empty value"},
      {"eval --q ''", "--q: an empty value"},
      {"info --robot ''", "--robot: an empty value"},
      {"info --json --preset ''", "--preset: an empty value"},
      {"static --cables 1_1 --tension 0:1:1 --tip-force '' --out " + out, "--tip-force: an empty value"},
      {"static --cables '' --tension 0:1:1 --out " + out, "--cables: an empty value"},
      {"simulate " + scenario + " --dt-out '' --out " + out, "--dt-out: an empty value"},
      {"simulate " + scenario + " --set '' --out " + out, "--set: an empty value"},
      {"simulate '' --out " + out, "scenario: an empty value"},
      {"view ''", "run_dir: an empty value"},
      {"view " + dir + " --out ''", "--out: an empty value"},
      {"view " + dir + " --max-frames ''", "--max-frames: an empty value"}};
  for (const auto& [args, message] : cases) {
    expectExit(args, 2, message, 20);
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(CliModelHardening, VerifyAndInfoArgumentCases) {
  expectExit("verify --quick extra", 2, "extra", 20);
  expectExit("verify --json=3", 2, "json was given a disallowed flag override", 20);
  expectExit("verify --quick --quick-ish", 2, "--quick-ish", 20);
  expectExit("info --json --yaml", 2, "excludes", 20);
  expectExit("info --json --robot /dev/null", 2, "not a regular file", 20);
  expectExit("info --json --robot /nonexistent/robot.yaml", 2, "robot.yaml", 20);
  expectExit("info --json --preset nope", 2, "nope", 20);
  // info --json of a pcc robot: finite numbers only (no null for a mode).
  const std::string dir = fresh("info_json");
  const std::string robot = robotFile(dir, "pcc", "{type: pcc, segments: 6, mass_distribution: sheets}", kSheets);
  const CliRun r = runCli("info --json --robot " + robot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.out, "null")) << r.out;  // how a non-finite number would print
  EXPECT_TRUE(contains(r.out, "\"segments\": 6")) << r.out;
}

}  // namespace
