// The resolved inputs of a run (inputs/) load to the same objects as the original file with
// its overrides; the comparison of run folders finds the first differing column and sample.
#include "cdcr/io/provenance.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/model/presets.hpp"

namespace cdcr_provenance_io_test {

namespace fs = std::filesystem;
using namespace cdcr;

std::string tempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_prov_io_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeFiles(const std::string& dir, const io::ResolvedInputs& in) {
  for (const auto& [rel, content] : in.files) {
    fs::create_directories((fs::path(dir) / rel).parent_path());
    std::ofstream(fs::path(dir) / rel, std::ios::binary) << content;
  }
}

void expectSameScenario(const io::ScenarioFile& a, const io::ScenarioFile& b) {
  EXPECT_EQ(a.plant.name, b.plant.name);
  EXPECT_EQ(io::robotToYaml(a.plant.robot), io::robotToYaml(b.plant.robot));
  EXPECT_EQ(a.plant.duration, b.plant.duration);
  EXPECT_EQ(a.plant.dt_out, b.plant.dt_out);
  EXPECT_EQ(a.plant.q0, b.plant.q0);
  EXPECT_EQ(a.plant.qd0, b.plant.qd0);
  EXPECT_EQ(a.plant.integrator.method, b.plant.integrator.method);
  EXPECT_EQ(a.plant.integrator.rtol, b.plant.integrator.rtol);
  EXPECT_EQ(a.plant.integrator.atol, b.plant.integrator.atol);
  ASSERT_EQ(a.plant.inputs.profiles.size(), b.plant.inputs.profiles.size());
  EXPECT_EQ(a.closed_loop.has_value(), b.closed_loop.has_value());
  // The same run, bit for bit.
  const Trajectory ta = simulate(a.plant), tb = simulate(b.plant);
  EXPECT_EQ(ta.t, tb.t);
  EXPECT_TRUE(ta.q == tb.q);
  EXPECT_TRUE(ta.F == tb.F);
}

TEST(ProvenanceInputs, ScenarioRoundTripWithOverridesRobotFileAndCsv) {
  const std::string src = tempDir("src");
  Robot robot = presets::dcmCdcr();
  robot.name = "bench";
  robot.modules[0].damping = 1e-4;
  std::ofstream(src + "/r.yaml") << io::robotToYaml(robot);
  std::ofstream(src + "/f.csv") << "t,F1_1\n0,0\n0.01,1\n0.02,2.5\n";
  std::ofstream(src + "/run.yaml") << "robot: {file: r.yaml}\nduration: 0.03\ninputs:\n  - {type: csv, file: f.csv}\n"
                                      "  - {cable: 2_1, type: step, value: 1}\n";
  const std::vector<std::string> overrides = {"integrator.rtol=1e-9", "initial.q=[0.01, -0.02]", "output.dt=0.005"};
  const io::ScenarioFile original = io::loadScenario(src + "/run.yaml", overrides);
  const io::ResolvedInputs in = io::resolvedScenarioInputs("simulate", src + "/run.yaml", overrides, original.plant);
  EXPECT_EQ(in.rerun, (std::vector<std::string>{"simulate", "inputs/scenario.yaml"}));
  const std::string dst = tempDir("dst");
  writeFiles(dst, in);
  ASSERT_TRUE(fs::exists(dst + "/robot.yaml"));
  // The defaults the file leaves out, written out as the loader used them.
  const std::string& text = in.files.front().second;
  for (const char* key : {"name: run", "method: dopri5", "atol: 1e-12", "max_steps: 20000000", "rho_inf: 0.5", "qd: [0, 0]", "dt: 0.005"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " in\n" << text;
  ASSERT_TRUE(fs::exists(dst + "/scenario.input0.csv"));
  const io::ScenarioFile again = io::loadScenario(dst + "/scenario.yaml");  // no overrides: they are in the file
  EXPECT_EQ(again.plant.name, "run");                                       // the original's default name
  expectSameScenario(original, again);
  // Resolving the resolved inputs gives the same files (but the first comment line).
  const io::ResolvedInputs twice = io::resolvedScenarioInputs("simulate", dst + "/scenario.yaml", {}, again.plant);
  ASSERT_EQ(twice.files.size(), in.files.size());
  for (std::size_t k = 0; k < in.files.size(); ++k) {
    EXPECT_EQ(twice.files[k].first, in.files[k].first);
    const std::string& a = in.files[k].second;
    const std::string& b = twice.files[k].second;
    EXPECT_EQ(a.substr(a[0] == '#' ? a.find('\n') : 0), b.substr(b[0] == '#' ? b.find('\n') : 0)) << in.files[k].first;
  }
}

TEST(ProvenanceInputs, ClosedLoopScenarioRoundTrip) {
  const std::string paper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig15c_both.yaml";
  const std::vector<std::string> overrides = {"controller.preset=OPID", "duration=0.02", "model.type=pcc", "model.segments=2"};
  const io::ScenarioFile original = io::loadScenario(paper, overrides);
  const io::ResolvedInputs in =
      io::resolvedScenarioInputs("simulate", paper, overrides, original.plant, {}, &original.closed_loop->controller);
  // The preset's gains and the controller's defaults, written out.
  const std::string& text = in.files.front().second;
  for (const char* key :
       {"preset: OPID", "derivative_on: measurement", "sampled_fractional: grunwald_letnikov", "max_tension: ", "lambda: 1"})
    EXPECT_NE(text.find(key), std::string::npos) << key << " in\n" << text;
  EXPECT_NE(text.find("u_min: -.inf"), std::string::npos) << text;  // infinite: YAML's spelling, which the loader reads
  EXPECT_NE(text.find("u_max: .inf"), std::string::npos) << text;
  const std::string dst = tempDir("closed");
  writeFiles(dst, in);
  const io::ScenarioFile again = io::loadScenario(dst + "/scenario.yaml");
  ASSERT_TRUE(again.closed_loop.has_value());
  EXPECT_EQ(again.closed_loop->controller.name, original.closed_loop->controller.name);
  ASSERT_EQ(again.closed_loop->controller.modules.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(again.closed_loop->controller.modules[k].kp, original.closed_loop->controller.modules[k].kp);
    EXPECT_EQ(again.closed_loop->controller.modules[k].lambda, original.closed_loop->controller.modules[k].lambda);
  }
  EXPECT_EQ(again.plant.robot.model.segments, 2);
  const ClosedLoopTrajectory a = simulateClosedLoop(*original.closed_loop), b = simulateClosedLoop(*again.closed_loop);
  EXPECT_EQ(a.plant.t, b.plant.t);
  EXPECT_TRUE(a.plant.q == b.plant.q);
  EXPECT_TRUE(a.u == b.u);
}

TEST(ProvenanceInputs, RobotLabelMarksAModifiedPreset) {
  Robot r = presets::dcmCdcr();
  EXPECT_EQ(io::robotLabel(r), "dcm-cdcr");
  r.model.type = ModelType::pcc;  // another model of the same robot
  r.model.segments = 4;
  EXPECT_EQ(io::robotLabel(r), "dcm-cdcr");
  r.modules[1].bending_stiffness *= 2;
  EXPECT_EQ(io::robotLabel(r), "dcm-cdcr (modified)");
  r.name = "stiffer";
  EXPECT_EQ(io::robotLabel(r), "stiffer");
}

void writeRun(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files) {
  fs::create_directories(dir);
  std::string listing = "# A complete run of cdcr: these files were written together.\n";
  for (const auto& [rel, content] : files) {
    std::ofstream(fs::path(dir) / rel, std::ios::binary) << content;
    listing += rel + "\n";
  }
  std::ofstream(fs::path(dir) / io::kRunMarker) << listing;
}

TEST(ProvenanceCompare, FirstDifferingColumnAndSampleTimingSkipped) {
  const std::string a = tempDir("cmp_a"), b = tempDir("cmp_b");
  writeRun(a, {{"t.csv", "t,x,wall_time\n0,1,0.5\n1,2,0.25\n2,3,0.1\n"}, {"s.json", R"({"status":"ok","wall_time":0.1,"n":[1,2]})"}});
  writeRun(b, {{"t.csv", "t,x,wall_time\n0,1,0.7\n1,2,0.35\n2,3,0.2\n"}, {"s.json", R"({"status":"ok","wall_time":0.3,"n":[1,2]})"}});
  io::FolderDiff d = io::compareRunFolders(a, b);
  EXPECT_TRUE(d.equal) << d.file << " " << d.column;
  EXPECT_EQ(d.compared.size(), 2u);
  // One bit in the last digit is a difference.
  writeRun(b, {{"t.csv", "t,x,wall_time\n0,1,0.7\n1,2.0000000000000004,0.35\n2,3,0.2\n"},
               {"s.json", R"({"status":"ok","wall_time":0.3,"n":[1,3]})"}});
  d = io::compareRunFolders(a, b);
  EXPECT_FALSE(d.equal);
  EXPECT_EQ(d.file, "t.csv");
  EXPECT_EQ(d.column, "x");
  EXPECT_EQ(d.sample, 2);
  EXPECT_EQ(d.old_value, "2");
  EXPECT_EQ(d.new_value, "2.0000000000000004");
  EXPECT_EQ(d.differing, (std::vector<std::string>{"t.csv", "s.json"}));
  // A file missing from the new run.
  writeRun(b, {{"t.csv", "t,x,wall_time\n0,1,0.5\n1,2,0.25\n2,3,0.1\n"}});
  d = io::compareRunFolders(a, b);
  EXPECT_FALSE(d.equal);
  EXPECT_EQ(d.file, "s.json");
  EXPECT_EQ(d.new_value, "missing");
  // A file the new run wrote that the old one did not: the folders differ too.
  writeRun(b, {{"t.csv", "t,x,wall_time\n0,1,0.5\n1,2,0.25\n2,3,0.1\n"},
               {"s.json", R"({"status":"ok","wall_time":0.3,"n":[1,2]})"},
               {"extra.csv", "t,y\n0,1\n"}});
  d = io::compareRunFolders(a, b);
  EXPECT_FALSE(d.equal);
  EXPECT_EQ(d.file, "extra.csv");
  EXPECT_EQ(d.old_value, "missing");
  EXPECT_EQ(d.new_value, "present");
  EXPECT_EQ(d.differing, (std::vector<std::string>{"extra.csv"}));
  // The same doubles spelt differently (17 digits, as cdcr wrote CSV cells before, against
  // the shortest form) are equal; -0 and 0, or a number and a word, are not.
  writeRun(a, {{"t.csv", "t,x\n0,0.089999999999999997\n0.001,1.0000000000000001e-05\n"}});
  writeRun(b, {{"t.csv", "t,x\n0,0.09\n0.001,1e-05\n"}});
  d = io::compareRunFolders(a, b);
  EXPECT_TRUE(d.equal) << d.column << " " << d.old_value << " " << d.new_value;
  writeRun(b, {{"t.csv", "t,x\n0,0.09\n0.001,1.00000000000000003e-05\n"}});
  EXPECT_TRUE(io::compareRunFolders(a, b).equal);  // more digits, the same double
  writeRun(b, {{"t.csv", "t,x\n-0,0.09\n0.001,1e-05\n"}});
  d = io::compareRunFolders(a, b);
  EXPECT_FALSE(d.equal);
  EXPECT_EQ(d.column, "t");
  writeRun(b, {{"t.csv", "t,x\n0,0.09\n0.001,1.0000000000000003e-05\n"}});
  d = io::compareRunFolders(a, b);
  EXPECT_FALSE(d.equal);
  EXPECT_EQ(d.new_value, "1.0000000000000003e-05");
}

TEST(ProvenanceCompare, RerunPlanNeedsProvenance) {
  const std::string a = tempDir("plan");
  EXPECT_THROW(io::loadRerunPlan(a), InvalidParameter);
  std::ofstream(a + "/provenance.json") << R"({"rerun": ["static", "--robot", "inputs/robot.yaml"]})";
  const io::RerunPlan p = io::loadRerunPlan(a);
  EXPECT_EQ(p.command, "static");
  EXPECT_EQ(p.args.size(), 3u);
  std::ofstream(a + "/provenance.json") << "{not json";
  EXPECT_THROW(io::loadRerunPlan(a), InvalidParameter);
}

TEST(ProvenanceRecord, JsonHasEveryKey) {
  const char* argv[] = {"cdcr", "simulate", "x.yaml", "--out", "d"};
  io::beginRun(5, argv, "simulate");
  io::currentRun().inputs.rerun = {"simulate", "inputs/scenario.yaml"};
  const nlohmann::json j = nlohmann::json::parse(io::provenanceJson(io::currentRun()));
  EXPECT_EQ(j["argv"], nlohmann::json({"cdcr", "simulate", "x.yaml", "--out", "d"}));
  EXPECT_EQ(j["cdcr"]["version"], io::buildInfo().version);
  EXPECT_FALSE(j["libraries"].contains("pagmo"));
  EXPECT_EQ(j["working_directory"], fs::current_path().string());
  io::currentRun() = io::RunRecord{};  // inactive again: the other tests' OutputDirs write no provenance
}

}  // namespace cdcr_provenance_io_test
