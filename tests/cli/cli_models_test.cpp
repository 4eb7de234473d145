// The model choice on the command line: cdcr info --json (modes of any model), cdcr verify,
// cdcr static --tip-force, model keys in scenarios, and bad model settings (exit 2, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace cdcr {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::slurp;

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";
const std::string kRobot = std::string(CDCR_SOURCE_DIR) + "/examples/robots/dcm_cdcr.yaml";

std::string tempDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("cdcr_models_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = tempDir(name) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(CliModels, InfoJsonGivesTheModesOfEachModel) {
  const auto cc = runCli("info --robot " + kRobot + " --json");
  ASSERT_EQ(cc.code, 0) << cc.err;
  const nlohmann::json jc = nlohmann::json::parse(cc.out);
  ASSERT_EQ(jc["modes"].size(), 2u);
  EXPECT_NEAR(jc["modes"][0]["frequency_hz"].get<double>(), 14.434, 1e-3);
  EXPECT_TRUE(jc["modes"][0]["stable"].get<bool>());
  const std::string pcc = writeFile("pcc_robot", slurp(kRobot) + "model: {type: pcc, segments: 6}\n");
  const auto p = runCli("info --robot " + pcc + " --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const nlohmann::json jp = nlohmann::json::parse(p.out);
  EXPECT_EQ(jp["model"], "pcc");
  ASSERT_EQ(jp["modes"].size(), 12u);
  for (std::size_t i = 1; i < jp["modes"].size(); ++i)
    EXPECT_LE(jp["modes"][i - 1]["eigenvalue"].get<double>(), jp["modes"][i]["eigenvalue"].get<double>());
  // The sheet-resolved model is softer than the lumped one in its first mode.
  EXPECT_LT(jp["modes"][0]["frequency_hz"].get<double>(), jc["modes"][0]["frequency_hz"].get<double>());
}

// The strain rod's modes name what they deform: the paper's robot twists (its sheets' polar
// inertia on the soft strip) below the second bending mode of the paper's lumped model.
TEST(CliModels, InfoNamesTheDeformationOfTheCosseratModelsModes) {
  const std::string rod = writeFile("rod_robot", slurp(kRobot) + "model: {type: cosserat, segments: 3}\n");
  const auto r = runCli("info --robot " + rod + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "cosserat");
  EXPECT_EQ(j["segments"], 3);
  ASSERT_EQ(j["modes"].size(), 18u);
  int count[3] = {0, 0, 0};
  double first_torsion = 0;
  for (const auto& m : j["modes"]) {
    const std::string d = m["deformation"];
    const int i = d == "in-plane" ? 0 : d == "out-of-plane" ? 1 : d == "torsion" ? 2 : -1;
    ASSERT_GE(i, 0) << d;
    ++count[i];
    if (i == 2 && first_torsion == 0) first_torsion = m["frequency_hz"].get<double>();
  }
  // Three segments per module, two modules: each kind stores most of the strain energy of six
  // modes (the strip's out-of-plane modes are kHz, each holding its energy in the stiff axis).
  EXPECT_EQ(j["modes"][0]["deformation"], "in-plane");
  EXPECT_EQ(count[0], 6);
  EXPECT_EQ(count[1], 6);
  EXPECT_EQ(count[2], 6);
  EXPECT_GT(first_torsion, 20.0);
  EXPECT_LT(first_torsion, 88.0);  // below the lumped model's second mode
  const auto text = runCli("info --robot " + rod);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("cosserat (strain rod): 3 segments per module"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(", torsion"), std::string::npos) << text.out;
}

TEST(CliModels, VerifyPassesAndReportsEveryCheck) {
  const auto r = runCli("verify --quick --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["passed"].get<bool>());
  bool cc = false, elastica = false, greenhill = false;
  for (const auto& c : j["checks"]) {
    cc = cc || c["model"] == "cc";
    elastica = elastica || c["check"].get<std::string>().rfind("elastica", 0) == 0;
    greenhill = greenhill || c["check"] == "greenhill.load";
  }
  EXPECT_TRUE(cc && elastica && greenhill);
}

TEST(CliModels, StaticTipForceAloneBendsTheRobot) {
  const std::string out = tempDir("tipforce");
  const auto r = runCli("static --robot " + kRobot + " --tip-force 0.5,0,0 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/static.csv");
  EXPECT_NE(csv.find("tip_x,tip_y,tip_z"), std::string::npos);
  EXPECT_NE(csv.find(",ok"), std::string::npos);
  // --cables without --tension is a usage error; nothing written.
  const std::string bad = tempDir("tipforce_bad");
  EXPECT_EQ(runCli("static --robot " + kRobot + " --cables 1_1 --out " + bad).code, 2);
  EXPECT_FALSE(fs::exists(bad));
}

TEST(CliModels, ScenarioModelKeyAndOverrideRunThePccModel) {
  const std::string out = tempDir("pcc_sim");
  const auto r =
      runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --duration 0.005 --set model.type=pcc --set model.segments=3 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(out + "/timeseries.csv").find("theta1"), std::string::npos);
}

TEST(CliModels, BadModelSettingsExitTwoNamingTheKeyAndWriteNothing) {
  for (const char* set : {"model.segments=0", "model.type=rod", "model.mass_distribution=lumpy", "model.segments=1.5"}) {
    const std::string out = tempDir("bad_model");
    const auto r = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --set model.type=pcc --set " + set + " --out " + out);
    EXPECT_EQ(r.code, 2) << set << ": " << r.err;
    const std::string key(set);
    EXPECT_NE(r.err.find(key.substr(0, key.find('='))), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
  // Sheets that do not fit in the module's mass.
  const std::string heavy = writeFile("heavy", std::string(R"(
name: heavy
modules:
  - {length: 0.09, plane_angle: 0, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7, bending_stiffness: 0.16, cable_distance: 0.04,
     sheets: {count: 15, mass: 0.01, inertia_x: 1e-8, inertia_y: 1e-8}}
)"));
  const auto r = runCli("info --robot " + heavy);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sheets"), std::string::npos) << r.err;
}

TEST(CliModels, ClosedLoopRunsOnThePccModel) {
  // The controllers measure the module angles of whatever model the robot uses.
  const std::string out = tempDir("pcc_closed");
  const auto c =
      runCli("simulate " + kPaper + "fig15a_module1.yaml --duration 0.02 --set model.type=pcc --set model.segments=3 --out " + out);
  ASSERT_EQ(c.code, 0) << c.err;
  const std::string series = slurp(out + "/timeseries.csv");
  EXPECT_NE(series.find("theta1_d"), std::string::npos);
  EXPECT_NE(series.find("u1"), std::string::npos);
  EXPECT_EQ(series.find("nan"), std::string::npos);
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

TEST(CliModels, EvalGivesAnyModelsQuantitiesFromModuleAnglesOrCoordinates) {
  const std::string pcc = writeFile("eval_pcc", slurp(kRobot) + "model: {type: pcc, segments: 3}\n");
  const auto a = runCli("eval --robot " + pcc + " --q 0.3,-0.2 --qd 1,2 --tensions 2,0,0,1 --json");
  ASSERT_EQ(a.code, 0) << a.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["model"], "pcc");
  ASSERT_EQ(ja["q"].size(), 6u);
  EXPECT_NEAR(ja["theta"][0].get<double>(), 0.3, 1e-15);
  // The same state given as the six segment angles of the uniform arcs.
  const auto c = runCli("eval --robot " + pcc +
                        " --q 0.1,0.1,0.1,-0.0666666666666666657,-0.0666666666666666657,-0.0666666666666666657 "
                        "--qd 0.3333333333333333,0.3333333333333333,0.3333333333333333,0.6666666666666666,0.6666666666666666,"
                        "0.6666666666666666 --tensions 2,0,0,1 --json");
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json jc = nlohmann::json::parse(c.out);
  for (const char* k : {"tip", "qdd", "K"})
    for (std::size_t i = 0; i < ja[k].size(); ++i) EXPECT_NEAR(ja[k][i].get<double>(), jc[k][i].get<double>(), 1e-9) << k << i;
  // The printed quantities satisfy the equations of motion: M qdd = Q - c - K (no damping).
  for (std::size_t i = 0; i < 6; ++i) {
    double lhs = 0;
    for (std::size_t j = 0; j < 6; ++j) lhs += ja["M"][i][j].get<double>() * ja["qdd"][j].get<double>();
    const double rhs = ja["Q"][i].get<double>() - ja["c"][i].get<double>() - ja["K"][i].get<double>();
    EXPECT_NEAR(lhs, rhs, 1e-9 * (1 + std::abs(rhs))) << i;
  }
  // A wrong count names both accepted sizes.
  const auto d = runCli("eval --robot " + pcc + " --q 0.1,0.2,0.3");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("6 coordinates"), std::string::npos) << d.err;
}

TEST(CliModels, CalibrationFitsThePccModelAndRefusesTheCosseratOne) {
  const std::string bench = std::string(CDCR_SOURCE_DIR) + "/examples/calibration/bench_synthetic.csv";
  const std::string out = tempDir("calib_pcc");
  const auto r =
      runCli("calibrate --data " + bench + " --robot " + writeFile("calib_pcc_robot", slurp(kRobot) + "model: {type: pcc, segments: 3}\n") +
             " --fit bending_stiffness,offset --out " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(out + "/robot.yaml").find("pcc"), std::string::npos);
  const std::string out2 = tempDir("calib_cosserat");
  const auto c =
      runCli("calibrate --data " + bench + " --robot " + writeFile("calib_cosserat_robot", slurp(kRobot) + "model: {type: cosserat}\n") +
             " --fit bending_stiffness --out " + out2);
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_NE(c.err.find("model.type"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(out2));
}

}  // namespace
}  // namespace cdcr

namespace cdcr {
namespace {

TEST(CliModels, StaticOnTheCosseratModelWritesTheTwists) {
  const std::string rod = writeFile("cosserat_robot", slurp(kRobot) + "model: {type: cosserat, nodes: 40}\n");
  const std::string out = tempDir("cosserat_static");
  const auto r = runCli("static --robot " + rod + " --cables 1_1,2_1 --tension 0:20:10 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out + "/static.csv");
  EXPECT_NE(csv.find(",twist1,twist2"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // The same sweep on the pcc model: the module angles agree to the out-of-plane flexibility.
  const std::string pcc = writeFile("cosserat_vs_pcc", slurp(kRobot) + "model: {type: pcc, segments: 16}\n");
  const std::string out2 = tempDir("cosserat_static_pcc");
  ASSERT_EQ(runCli("static --robot " + pcc + " --cables 1_1,2_1 --tension 0:20:10 --out " + out2).code, 0);
  const auto lastRow = [](const std::string& text) {
    std::vector<double> v;
    std::string line = text.substr(text.rfind('\n', text.size() - 2) + 1);
    std::stringstream ss(line);
    std::string cell;
    for (int i = 0; i < 3 && std::getline(ss, cell, ','); ++i) v.push_back(std::stod(cell));
    return v;  // tension, theta1, theta2
  };
  const auto a = lastRow(csv), b = lastRow(slurp(out2 + "/static.csv"));
  EXPECT_EQ(a[0], 20.0);
  EXPECT_NEAR(a[1], b[1], 1e-4);
  EXPECT_NEAR(a[2], b[2], 1e-4);
}

TEST(CliModels, TheCosseratModelNeedsItsStiffnesses) {
  // Without the out-of-plane and torsional stiffnesses: exit 2 naming the key, nothing written.
  std::string text = slurp(kRobot);
  const auto cut = [&](const std::string& key) {
    const auto i = text.find("  " + key + ":");
    text.erase(i, text.find('\n', i) - i + 1);
  };
  cut("bending_stiffness_out");
  const std::string bad = writeFile("cosserat_bad", text + "model: {type: cosserat}\n");
  const std::string out = tempDir("cosserat_bad_out");
  const auto r = runCli("static --robot " + bad + " --cables 1_1 --tension 5 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bending_stiffness_out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // And for its dynamics (the strain rod).
  const std::string out2 = tempDir("cosserat_sim_bad");
  const std::string scenario =
      writeFile("cosserat_bad_scenario", "robot: {file: " + bad + "}\ninputs: [{cable: 2_1, type: step, value: 2.0}]\nduration: 0.01\n");
  const auto s = runCli("simulate " + scenario + " --out " + out2);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("bending_stiffness_out"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(out2));
}

TEST(CliModels, TheCosseratModelSimulatesWithThreeCoordinatesPerSegment) {
  // Module 2's cables pass module 1 across its plane: pulled, they bend module 1 out of its
  // plane too (the q1_1 column, alpha of module 1's first segment), which cc and pcc cannot show.
  const std::string out = tempDir("cosserat_sim");
  const auto r = runCli("simulate " + kPaper +
                        "fig7b_step_cable21.yaml --set model.type=cosserat --set model.segments=2 --duration 0.01 --set "
                        "integrator.method=generalized_alpha --set integrator.step=1e-4 --out " +
                        out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string ts = slurp(out + "/timeseries.csv");
  const std::string header = ts.substr(0, ts.find('\n'));
  for (const char* col : {"theta1", "theta2", "q1_1", "q1_6", "q2_6", "tip_x"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  EXPECT_EQ(header.find("q1_7"), std::string::npos) << header;
  EXPECT_NE(slurp(out + "/inputs/robot.yaml").find("type: cosserat"), std::string::npos);
  // Module 1 bends out of its plane, alone: its in-plane angle stays 0.
  const std::string last = ts.substr(ts.rfind('\n', ts.size() - 2) + 1);
  EXPECT_EQ(last.substr(0, last.find(',', last.find(',') + 1)), "0.01,0") << last;
  const auto cell = [](const std::string& line, std::size_t index) {
    std::size_t at = 0;
    for (std::size_t i = 0; i < index; ++i) at = line.find(',', at) + 1;
    return line.substr(at, line.find(',', at) - at);
  };
  const auto column = [&](const std::string& name) {
    const std::size_t at = header.find("," + name + ",");
    return static_cast<std::size_t>(std::count(header.begin(), header.begin() + static_cast<long>(at) + 1, ','));
  };
  EXPECT_GT(std::abs(std::stod(cell(last, column("q1_1")))), 1e-6) << header << "\n" << last;  // alpha of module 1, segment 1
  EXPECT_EQ(std::stod(cell(last, column("q1_2"))), 0.0) << last;                               // its theta
}

TEST(CliModels, AStaticSweepUpAndDownWithCableFrictionTracesAHysteresisLoop) {
  // The paper's robot with friction 0.1 in every hole, pulled to 10 N and released.
  std::string text = slurp(kRobot);
  for (std::size_t at = text.find("torsional_stiffness:"); at != std::string::npos; at = text.find("torsional_stiffness:", at + 1)) {
    const std::size_t line = text.rfind('\n', at) + 1;
    const std::string key = std::string(at - line, ' ') + "friction_coefficient: 0.1\n";
    text.insert(line, key);
    at = text.find('\n', at + key.size());
  }
  const std::string rod = writeFile("friction_robot", text + "model: {type: cosserat, nodes: 40}\n");
  const std::string out = tempDir("friction_static");
  const auto r = runCli("static --robot " + rod + " --cables 1_1 --tension 0:10:2,8:0:2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto read = [](const std::string& file) {
    std::vector<std::pair<double, double>> rows;  // tension, theta1
    std::stringstream csv(slurp(file));
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
      std::stringstream ss(line);
      std::string t, th;
      std::getline(ss, t, ',');
      std::getline(ss, th, ',');
      rows.emplace_back(std::stod(t), std::stod(th));
    }
    return rows;
  };
  const auto rows = read(out + "/static.csv");
  ASSERT_EQ(rows.size(), 11u);
  for (std::size_t i = 1; i < 5; ++i) {
    ASSERT_EQ(rows[i].first, rows[10 - i].first);
    EXPECT_GT(std::abs(rows[10 - i].second), std::abs(rows[i].second)) << rows[i].first << " N: down above up";
  }
  EXPECT_NEAR(rows.back().second, 0.0, 1e-10);  // released: straight again
  // The same sweep without friction retraces itself.
  const std::string smooth = writeFile("smooth_robot", slurp(kRobot) + "model: {type: cosserat, nodes: 40}\n");
  const std::string out2 = tempDir("smooth_static");
  ASSERT_EQ(runCli("static --robot " + smooth + " --cables 1_1 --tension 0:10:2,8:0:2 --out " + out2).code, 0);
  const auto smooth_rows = read(out2 + "/static.csv");
  ASSERT_EQ(smooth_rows.size(), 11u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(smooth_rows[10 - i].second, smooth_rows[i].second, 1e-10) << smooth_rows[i].first;
  // A range with a step of the wrong sign: exit 2, nothing written.
  const std::string out3 = tempDir("friction_bad_range");
  const auto bad = runCli("static --robot " + rod + " --cables 1_1 --tension 10:0:-2 --out " + out3);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("step > 0"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out3));
}

}  // namespace
}  // namespace cdcr
