// provenance.json, inputs/ and `cdcr rerun` end to end, for every command that writes a
// folder: the rerun reproduces each bit for bit; overrides appear resolved in inputs/; a
// changed robot in inputs/ is reported by file and column; refused input writes nothing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/model/presets.hpp"
#include "support/cli.hpp"

namespace cdcr_provenance_test {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;

const std::string kExamples = std::string(CDCR_SOURCE_DIR) + "/examples/";

std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_prov_" + name;
  fs::remove_all(d);
  fs::remove_all(d + ".rerun");
  return d;
}

// Every key the provenance must carry.
void expectProvenance(const std::string& dir, const std::string& command) {
  const std::string text = slurp(dir + "/provenance.json");
  ASSERT_FALSE(text.empty()) << dir;
  const nlohmann::json j = nlohmann::json::parse(text);  // throws (fails the test) when not JSON
  for (const char* k : {"cdcr", "command", "argv", "working_directory", "start_time", "end_time", "wall_time", "threads", "seeds", "host",
                        "build", "libraries", "inputs", "rerun"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["command"], command);
  EXPECT_TRUE(j["argv"].is_array());
  EXPECT_EQ(j["argv"][1], command);
  for (const char* k : {"version", "revision", "dirty"}) EXPECT_TRUE(j["cdcr"].contains(k)) << k;
  const std::regex iso(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");
  EXPECT_TRUE(std::regex_match(j["start_time"].get<std::string>(), iso)) << j["start_time"];
  EXPECT_TRUE(std::regex_match(j["end_time"].get<std::string>(), iso)) << j["end_time"];
  EXPECT_LE(j["start_time"].get<std::string>(), j["end_time"].get<std::string>());
  EXPECT_GE(j["wall_time"].get<double>(), 0.0);
  EXPECT_GE(j["threads"].get<int>(), 1);
  EXPECT_FALSE(j["host"]["cpu_model"].get<std::string>().empty());
  EXPECT_GE(j["host"]["cores"].get<int>(), 1);
  EXPECT_FALSE(j["build"]["compiler"].get<std::string>().empty());
  EXPECT_FALSE(j["build"]["build_type"].get<std::string>().empty());
  for (const char* k : {"eigen", "boost", "yaml-cpp", "fmt", "nlohmann-json"})
    EXPECT_FALSE(j["libraries"][k].get<std::string>().empty()) << k;
  EXPECT_EQ(j["libraries"].contains("pagmo"), command == "tune");
  for (const auto& f : j["inputs"]) EXPECT_TRUE(fs::is_regular_file(dir + "/" + f.get<std::string>())) << f;
  EXPECT_EQ(j["rerun"][0], command);
}

// `cdcr rerun DIR` reproduces the folder bit for bit (exit 0) into DIR.rerun.
void expectRerunEqual(const std::string& dir) {
  const CliRun r = runCli("rerun " + dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("rerun: equal"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir + ".rerun/provenance.json"));
}

TEST(CliProvenance, SimulateRecordsResolvedInputsAndRerunReproduces) {
  const std::string out = fresh("simulate");
  const CliRun r = runCli("simulate " + kExamples + "paper/fig7a_step_cable11.yaml --out " + out +
                          " --duration 0.05 --set integrator.rtol=1e-9 --set initial.q=[0.01,0]");
  ASSERT_EQ(r.code, 0) << r.err;
  expectProvenance(out, "simulate");
  // The overrides, resolved: the loader of inputs/ reads them as given.
  const std::string sc = slurp(out + "/inputs/scenario.yaml");
  EXPECT_NE(sc.find("rtol: 1e-9"), std::string::npos) << sc;
  EXPECT_NE(sc.find("duration: 0.050000000000000003"), std::string::npos) << sc;  // --duration, 17 digits
  EXPECT_NE(sc.find("name: fig7a_step_cable11"), std::string::npos) << sc;        // the default name, explicit
  EXPECT_NE(sc.find("file: robot.yaml"), std::string::npos) << sc;
  EXPECT_EQ(slurp(out + "/inputs/robot.yaml"), cdcr::io::robotToYaml(cdcr::presets::dcmCdcr()));
  expectRerunEqual(out);
  // The rerun's own inputs are the same files: resolving is idempotent.
  EXPECT_EQ(slurp(out + ".rerun/inputs/scenario.yaml").substr(sc.find('\n')), sc.substr(sc.find('\n')));
  EXPECT_EQ(slurp(out + ".rerun/inputs/robot.yaml"), slurp(out + "/inputs/robot.yaml"));
}

TEST(CliProvenance, ChangedRobotInInputsIsReported) {
  const std::string out = fresh("changed");
  ASSERT_EQ(runCli("simulate " + kExamples + "paper/fig7a_step_cable11.yaml --out " + out + " --duration 0.02").code, 0);
  cdcr::Robot robot = cdcr::presets::dcmCdcr();
  robot.modules[0].mass *= 1.01;
  std::ofstream(out + "/inputs/robot.yaml") << cdcr::io::robotToYaml(robot);
  const CliRun r = runCli("rerun " + out);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("DIFFERENT: timeseries.csv, column theta1, sample 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("also differs: summary.json"), std::string::npos) << r.out;
  // The robot was renamed nowhere: the summary of the rerun says it is not the preset.
  const auto j = nlohmann::json::parse(slurp(out + ".rerun/summary.json"));
  EXPECT_EQ(j["robot"], "dcm-cdcr (modified)");
}

TEST(CliProvenance, StaticAndCalibrateRerun) {
  const std::string st = fresh("static");
  ASSERT_EQ(runCli("static --cables 1_1,2_1 --tension 0:4:1 --tip-force 0,0.01,0 --out " + st).code, 0);
  expectProvenance(st, "static");
  expectRerunEqual(st);
  const std::string cal = fresh("calibrate");
  const CliRun r = runCli("calibrate --data " + kExamples + "calibration/bench_synthetic.csv --fit bending_stiffness,offset --out " + cal);
  ASSERT_EQ(r.code, 0) << r.err;
  expectProvenance(cal, "calibrate");
  EXPECT_EQ(slurp(cal + "/inputs/data.csv"), slurp(kExamples + "calibration/bench_synthetic.csv"));
  expectRerunEqual(cal);
}

TEST(CliProvenance, TrackRerun) {
  const std::string out = fresh("track");
  const CliRun r =
      runCli("track " + kExamples + "paper/track_p2p.yaml --out " + out + " --set duration=0.3 --workspace --set workspace.samples=4");
  ASSERT_EQ(r.code, 0) << r.err;
  expectProvenance(out, "track");
  const auto j = nlohmann::json::parse(slurp(out + "/provenance.json"));
  EXPECT_EQ(j["rerun"], nlohmann::json({"track", "inputs/track.yaml", "--workspace"}));
  EXPECT_NE(slurp(out + "/inputs/track.yaml").find("samples: 4"), std::string::npos);
  expectRerunEqual(out);
}

TEST(CliProvenance, CompareRerun) {
  const std::string dir = fresh("compare_in");
  fs::create_directories(dir);
  std::ofstream(dir + "/cmp.yaml") << "scenarios: [" << kExamples << "paper/fig15a_module1.yaml, " << kExamples
                                   << "paper/fig15c_both.yaml]\ncontrollers:\n"
                                      "  - {label: PID, set: [controller.preset=PID, duration=0.05]}\n"
                                      "  - {label: OPID, set: [controller.preset=OPID, duration=0.05]}\n";
  const std::string out = fresh("compare");
  const CliRun r = runCli("compare " + dir + "/cmp.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  expectProvenance(out, "compare");
  EXPECT_TRUE(fs::exists(out + "/inputs/scenarios/1-fig15a_module1.yaml"));
  EXPECT_TRUE(fs::exists(out + "/inputs/scenarios/2-fig15c_both.robot.yaml"));
  EXPECT_NE(slurp(out + "/inputs/comparison.yaml").find("name: cmp"), std::string::npos);
  expectRerunEqual(out);
}

TEST(CliProvenance, TuneRerunWithSeedAndThreads) {
  const std::string dir = fresh("tune_in");
  fs::create_directories(dir);
  std::ofstream(dir + "/t.yaml") << "scenarios: [" << kExamples
                                 << "paper/fig15a_module1.yaml]\nset: [controller.preset=PID, duration=0.05]\n"
                                    "parameters: {kp: [1, 10], ki: [0, 5], kd: [0.5, 2]}\n"
                                    "algorithm: {name: pso, population: 4}\nbudget: {generations: 2}\nseed: 5\n";
  const std::string out = fresh("tune");
  const CliRun r = runCli("tune " + dir + "/t.yaml --out " + out + " --seed 7 --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  expectProvenance(out, "tune");
  const auto j = nlohmann::json::parse(slurp(out + "/provenance.json"));
  EXPECT_EQ(j["seeds"]["seed"], 7);
  EXPECT_EQ(j["threads"], 2);
  const std::string t = slurp(out + "/inputs/tuning.yaml");
  EXPECT_NE(t.find("seed: 7"), std::string::npos) << t;
  EXPECT_NE(t.find("threads: 2"), std::string::npos) << t;
  const CliRun rr = runCli("rerun " + out);
  EXPECT_EQ(rr.code, 0) << rr.out << rr.err;
  EXPECT_NE(rr.out.find("skipped: tuned_compare.yaml"), std::string::npos) << rr.out;
}

TEST(CliProvenance, RefusedInputWritesNothingAndRerunNeedsProvenance) {
  const std::string out = fresh("refused");
  const CliRun r = runCli("simulate " + kExamples + "paper/fig7a_step_cable11.yaml --out " + out + " --set duration=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
  const std::string bare = fresh("bare");
  fs::create_directories(bare);
  const CliRun rr = runCli("rerun " + bare);
  EXPECT_EQ(rr.code, 2);
  EXPECT_NE(rr.err.find("no provenance.json"), std::string::npos) << rr.err;
  EXPECT_FALSE(fs::exists(bare + ".rerun"));
  // Never into the folder itself.
  const std::string ok = fresh("self");
  ASSERT_EQ(runCli("static --cables 1_1 --tension 0:1:1 --out " + ok).code, 0);
  EXPECT_EQ(runCli("rerun " + ok + " --out " + ok).code, 2);
  EXPECT_EQ(runCli("rerun " + ok + " --out " + ok + "/inner").code, 2);
  // "DIR/." and "DIR/" are DIR: the new run goes beside it.
  const CliRun dot = runCli("rerun " + ok + "/.");
  EXPECT_EQ(dot.code, 0) << dot.out << dot.err;
  EXPECT_TRUE(fs::exists(ok + ".rerun/static.csv"));
}

TEST(CliProvenance, ModifiedPresetIsNotReportedUnderItsName) {
  const std::string dir = fresh("modified_in");
  fs::create_directories(dir);
  cdcr::Robot robot = cdcr::presets::dcmCdcr();
  robot.modules[1].mass = 0.03;
  std::ofstream(dir + "/robot.yaml") << cdcr::io::robotToYaml(robot);
  std::ofstream(dir + "/s.yaml") << "robot: {file: robot.yaml}\nduration: 0.01\n";
  const std::string out = fresh("modified");
  ASSERT_EQ(runCli("simulate " + dir + "/s.yaml --out " + out).code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(out + "/summary.json"))["robot"], "dcm-cdcr (modified)");
  EXPECT_EQ(slurp(out + "/inputs/robot.yaml"), cdcr::io::robotToYaml(robot));  // the robot actually run
  // The preset itself, under a model choice, keeps its name.
  const std::string pcc = fresh("pcc");
  ASSERT_EQ(runCli("simulate " + kExamples + "paper/fig7a_step_cable11.yaml --out " + pcc + " --duration 0.01 --set model.type=pcc").code,
            0);
  EXPECT_EQ(nlohmann::json::parse(slurp(pcc + "/summary.json"))["robot"], "dcm-cdcr");
}

}  // namespace cdcr_provenance_test
