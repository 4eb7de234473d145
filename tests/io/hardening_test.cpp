// Hostile inputs, one test per class of defect and several inputs each: input files that
// are not regular files or too large, text that is not UTF-8, numbers in every spelling,
// --set paths, CSV headers, names that become paths, output folders, integration intervals
// below the time resolution, resource limits, extreme calibration data, the model's range,
// and the library's own guards.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "cdcr/calibration/calibration.hpp"
#include "cdcr/control/allocation.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/io/comparison.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/input_file.hpp"
#include "cdcr/io/number.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/model/data.hpp"
#include "cdcr/model/limits.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/simulation/closed_loop.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace hardening_test {

namespace fs = std::filesystem;
const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string tmp(const std::string& name) {
  const std::string p = ::testing::TempDir() + "cdcr_harden_" + std::to_string(::getpid()) + "_" + name;
  std::error_code ec;
  fs::remove_all(p, ec);
  return p;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The message of the std::invalid_argument that f throws ("(accepted)" if none).
std::string rejection(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// --- 4. inputs that never end or never come ---------------------------------------------

TEST(InputFiles, OnlyRegularFilesAreReadAndNeverBlock) {
  const std::string fifo = tmp("fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string dir = tmp("folder.yaml");
  fs::create_directories(dir);
  // A FIFO without a writer would block a plain open(); every loader refuses it at once.
  for (const std::string& p : {fifo, dir, std::string("/dev/null"), std::string("/dev/zero")}) {
    EXPECT_TRUE(contains(rejection([&] { io::loadRobotFile(p); }), "not a regular file")) << p;
    EXPECT_TRUE(contains(rejection([&] { io::loadScenario(p); }), "not a regular file")) << p;
    EXPECT_TRUE(contains(rejection([&] { io::loadTrackFile(p); }), "not a regular file")) << p;
    EXPECT_TRUE(contains(rejection([&] { io::loadComparisonFile(p); }), "not a regular file")) << p;
    EXPECT_TRUE(contains(rejection([&] { io::loadTuningFile(p); }), "not a regular file")) << p;
    EXPECT_TRUE(contains(rejection([&] { io::readCsv(p); }), "not a regular file")) << p;
  }
  // ... also when named inside another file.
  const std::string sc = tmp("csv_fifo.yaml");
  write(sc, "robot: dcm-cdcr\nduration: 1\ninputs:\n  - {type: csv, file: " + fifo + "}\n");
  EXPECT_TRUE(contains(rejection([&] { io::loadScenario(sc); }), "inputs[0].file: " + fifo + ": cannot open CSV file: a FIFO"));
  fs::remove(fifo);
}

TEST(InputFiles, SizeIsLimitedAndTheContentReadOnceExactly) {
  const std::string big = tmp("big.yaml");
  write(big, "robot: dcm-cdcr\n");
  fs::resize_file(big, limits::kInputFileBytes + 1);  // sparse: no disk used
  const std::string msg = rejection([&] { io::loadScenario(big); });
  EXPECT_TRUE(contains(msg, "above the limit of 67108864 bytes")) << msg;
  EXPECT_TRUE(contains(rejection([&] { io::readCsv(big); }), "above the limit")) << msg;
  fs::remove(big);
  const std::string ok = tmp("ok.csv");
  const std::string text = "t,F1_1\n0,1\n# comment\n0.5,2\n";
  write(ok, text);
  EXPECT_EQ(io::readInputFile(ok, "CSV file"), text);
  EXPECT_EQ(io::readCsv(ok).columns[1], (std::vector<double>{1, 2}));
}

// --- 6. messages: text, numbers, --set paths, CSV headers ---------------------------------

TEST(Text, InvalidUtf8IsFoundWhereverItIs) {
  for (const std::string& good : {std::string("plain"), std::string("Größe µ ∂θ/∂t 数 😀"), std::string(), std::string("\x7f")})
    EXPECT_EQ(io::invalidUtf8(good), std::string::npos) << good;
  const std::pair<std::string, std::size_t> bad[] = {{"ab\xff", 2},
                                                     {"\xc0\x80", 0},          // overlong NUL
                                                     {"x\xed\xa0\x80", 1},     // a surrogate
                                                     {"\xf4\x90\x80\x80", 0},  // above U+10FFFF
                                                     {"\xe2\x82", 0},          // truncated
                                                     {"ok\x80", 2}};           // a lone continuation byte
  for (const auto& [s, at] : bad) EXPECT_EQ(io::invalidUtf8(s), at);
  // In a file: rejected when read, with the line; in --set, a name, or a YAML escape: too.
  const std::string f = tmp("latin1.yaml");
  write(f, "# comment\nname: caf\xe9\nrobot: dcm-cdcr\nduration: 1\n");
  EXPECT_EQ(rejection([&] { io::loadScenario(f); }), f + ":2: scenario file: byte 0xE9 is not valid UTF-8 (a scenario file is UTF-8 text)");
  EXPECT_TRUE(contains(rejection([&] { io::loadScenario(kPaper + "fig7a_step_cable11.yaml", {"name=caf\xe9"}); }), "not valid UTF-8"));
  EXPECT_TRUE(contains(rejection([&] { io::parseScenarioFileYaml("name: \"a\\0b\"\nrobot: dcm-cdcr\nduration: 1\n", "s.yaml", ""); }),
                       "s.yaml:1: name: byte 0x00"));
  EXPECT_EQ(rejection([&] { io::parseRobotYaml("name: \"\\uD800\"\nmodules: []\n", "r.yaml"); }),
            "r.yaml:1: YAML syntax error: invalid unicode: 55296");  // yaml-cpp refuses a lone surrogate itself
}

// Every message is text, whatever bytes the input held: the loaders refuse text that is not
// UTF-8 at entry (also when it does not come from a file), and a key made of any bytes by a
// YAML escape is quoted with its odd bytes written as \xNN.
TEST(Text, EveryMessageIsPrintableWhateverTheInputBytes) {
  EXPECT_EQ(io::printable("plain Größe ∂θ/∂t\ttab\nline"), "plain Größe ∂θ/∂t\ttab\nline");
  EXPECT_EQ(io::printable(std::string("a\xff"
                                      "b\x01\0c\x7f\xe2\x82",
                                      9)),
            "a\\xFFb\\x01\\x00c\\x7F\\xE2\\x82");
  const auto isText = [](const std::string& m) { return io::invalidUtf8(m) == std::string::npos && m.find('\0') == std::string::npos; };
  const std::string raw_key = "name: r\nmodules:\n  - {length: 0.1, inertia_y\xbc\xdf: 1}\n";
  const std::string m1 = rejection([&] { io::parseRobotYaml(raw_key, "r.yaml"); });
  EXPECT_EQ(m1, "r.yaml: byte 0xBC at offset 44 is not valid UTF-8");
  const std::string m2 = rejection([&] { io::parseRobotYaml("name: r\n\"mo\\0dules\\x01\": []\n", "r.yaml"); });
  EXPECT_TRUE(isText(m2)) << io::printable(m2);
  EXPECT_TRUE(contains(m2, "r.yaml:2: \"mo\\x00dules\\x01\": unknown key")) << m2;
  const std::string m3 = rejection([&] { io::parseScenarioFileYaml("name: s\nrobot: dcm-cdcr\nduration: \"\\a\\x02\"\n", "s.yaml", ""); });
  EXPECT_TRUE(isText(m3)) << io::printable(m3);
  const std::string m4 = rejection([&] { io::parseCsv("t,F\n0,1\xfe\n", "in.csv"); });
  EXPECT_EQ(m4, "in.csv: byte 0xFE at offset 7 is not valid UTF-8");
  const std::string m5 = rejection([&] { io::loadScenario(kPaper + "fig7a_step_cable11.yaml", {"dura\xd6\x9btion=1"}); });
  EXPECT_EQ(m5, "--set dura\xd6\x9btion: a non-ASCII character cannot be part of a key path (names, '.' and [index] only)");
  const std::string m6 = rejection([&] { io::loadScenario(kPaper + "fig7a_step_cable11.yaml", {"dura\x01tion=1"}); });
  EXPECT_EQ(m6, "--set dura\\x01tion: byte 0x01 cannot be part of a key path (names, '.' and [index] only)");
  for (const std::string& m : {m1, m2, m3, m4, m5, m6}) EXPECT_TRUE(isText(m));
  // A name that is not a plain name is quoted, so that it cannot read as part of the message.
  EXPECT_EQ(io::quotedName("bending_stiffness"), "bending_stiffness");
  EXPECT_EQ(io::quotedName("r.yaml:3: x"), "\"r.yaml:3: x\"");
  EXPECT_EQ(io::quotedName("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(rejection([&] { io::parseCsv("t,in.csv:2: x\n0,y\n", "in.csv"); }),
            "in.csv:2: column \"in.csv:2: x\": 'y' is not a finite number");
  // A file name from the input is printed as it is, unless it could read as part of the
  // message: a scenario named "t.yaml:5: x" in a tuning file that is itself t.yaml, line 5.
  EXPECT_EQ(io::messagePath("/a/b c/robot.yaml"), "/a/b c/robot.yaml");
  for (const std::string& name : std::vector<std::string>{"t.yaml:5: x", "a\"b", "a\\b", "a\nb", std::string(201, 'a')})
    EXPECT_EQ(io::messagePath(name), io::quotedName(name)) << io::printable(name);
  const std::string dir = ::testing::TempDir() + "cdcr_message_path";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string tuning = dir + "/t.yaml";
  std::ofstream(tuning) << "scenarios:\n  - 'fig.yaml:5: parameters'\nparameters: {kp: [0, 1]}\n";
  const std::string m7 = rejection([&] { io::loadTuningFile(tuning); });
  EXPECT_NE(m7.find(": \"" + dir + "/fig.yaml:5: parameters\": cannot open scenario file"), std::string::npos) << m7;
  fs::remove_all(dir);
}

TEST(Numbers, OneParserForEverySpelling) {
  const std::pair<const char*, double> good[] = {{"2", 2},  {"-0.5", -0.5}, {"+1e-3", 1e-3}, {".5", 0.5},
                                                 {"5.", 5}, {"1E2", 100},   {"1e-400", 0.0}, {"-0", -0.0}};
  for (const auto& [text, v] : good) {
    double out = 99;
    EXPECT_EQ(io::parseNumber(text, out), io::NumberStatus::Ok) << text;
    EXPECT_EQ(out, v) << text;
  }
  for (const char* text : {"", " 1", "1 ", "0x10", "1e", "e5", "--1", "+-1", "1,5", "one", "1_000", "1e5x", "."}) {
    double out = 99;
    EXPECT_EQ(io::parseNumber(text, out), io::NumberStatus::NotANumber) << text;
    EXPECT_EQ(out, 99) << text;
  }
  for (const char* text : {"1e400", "-1e309", "inf", ".inf", "-.Inf", "nan", ".NaN", "Infinity"}) {
    double out = 0;
    EXPECT_EQ(io::parseNumber(text, out), io::NumberStatus::NotFinite) << text;
  }
  long w = 0;
  EXPECT_EQ(io::parseWholeNumber("-12", w), io::NumberStatus::Ok);
  EXPECT_EQ(w, -12);
  for (const char* text : {"2.5", "1e3", "99999999999999999999"})
    EXPECT_EQ(io::parseWholeNumber(text, w), io::NumberStatus::NotWhole) << text;
  EXPECT_EQ(io::parseWholeNumber("x", w), io::NumberStatus::NotANumber);
  // In YAML: text is not a number, however it is spelled.
  auto durationError = [](const std::string& d) {
    return rejection([&] { io::parseScenarioFileYaml("robot: dcm-cdcr\nduration: " + d + "\n", "s.yaml", ""); });
  };
  EXPECT_EQ(durationError("!!str 3"), "s.yaml:2: duration: expected a number, got '3'");
  EXPECT_EQ(durationError("'3'"), "s.yaml:2: duration: expected a number, got '3'");
  EXPECT_EQ(durationError("0x3"), "s.yaml:2: duration: expected a number, got '0x3'");
  EXPECT_EQ(durationError("1e999"), "s.yaml:2: duration: expected a finite number, got 1e999");
  EXPECT_EQ(durationError("!!float 3"), "(accepted)");
  EXPECT_TRUE(contains(rejection([&] { io::loadScenario(kPaper + "fig15a_module1.yaml", {"integrator.max_steps=!!str 3"}); }),
                       "--set integrator.max_steps: expected a whole number, got '3'"));
}

// A key whose value is read inside a try block that relocates the library's refusals (a
// preset, an integration method, an algorithm name): an empty value is refused once, with
// one location (found by fuzzing: "s.yaml:3: controller.preset: s.yaml:3: controller.preset: ...").
TEST(Messages, AnEmptyValueReadInsideARelocatingTryIsLocatedOnce) {
  const std::string base = "robot: dcm-cdcr\nduration: 0.1\n";
  EXPECT_EQ(rejection([&] { io::parseScenarioFileYaml(base + "controller:\n  preset:   # none\n", "s.yaml", ""); }),
            "s.yaml:5: controller.preset: expected text, got nothing");  // yaml-cpp marks an empty value at the next line
  EXPECT_EQ(rejection([&] { io::parseScenarioFileYaml(base + "integrator: {method: }\n", "s.yaml", ""); }),
            "s.yaml:3: integrator.method: expected text, got nothing");
  EXPECT_EQ(rejection([&] { io::parseScenarioFileYaml(base + "integrator: {method: [a]}\n", "s.yaml", ""); }),
            "s.yaml:3: integrator.method: expected text, got a list");
  // The library's own refusal is still located at the key.
  EXPECT_EQ(rejection([&] { io::parseScenarioFileYaml(base + "integrator: {method: euler}\n", "s.yaml", ""); }),
            "s.yaml:3: integrator.method: unknown integration method 'euler' (expected dopri5, rk4, bulirsch_stoer, "
            "rosenbrock4 or generalized_alpha)");
  const std::string d = tmp("located_once");
  fs::create_directories(d);
  std::ofstream(d + "/t.yaml") << "scenarios: ['" << kPaper << "fig15a_module1.yaml']\nparameters: {kp: [1, 2]}\nalgorithm: {name: }\n";
  const std::string tuning = rejection([&] { io::loadTuningFile(d + "/t.yaml"); });
  EXPECT_EQ(tuning, d + "/t.yaml:3: algorithm.name: expected text, got nothing");
  const std::string set = rejection([&] { io::loadScenario(kPaper + "fig15a_module1.yaml", {"controller.preset=[a]"}); });
  EXPECT_EQ(set.find("--set controller.preset"), set.rfind("--set controller.preset")) << set;
}

// yaml-cpp's own message quotes one byte of a bad escape: the first byte of a two-byte
// character is not text on its own. Every message that carries yaml-cpp's text is made
// printable (found by fuzzing: --set t={"\<0xCE 0x8D>).
TEST(Messages, YamlParserMessagesAreTextWhateverTheBytes) {
  for (const std::string& value :
       {std::string("{\"\\\xCE\x8D"), std::string("\"\\\xE2\x82\xAC"), std::string("[\"\\\xF0\x9F\x98\x80\"]")}) {
    const std::string msg = rejection([&] { io::loadScenario(kPaper + "fig15a_module1.yaml", {"t=" + value}); });
    EXPECT_EQ(io::invalidUtf8(msg), std::string::npos) << msg;
    EXPECT_NE(msg.find("--set t: value"), std::string::npos) << msg;
  }
}

TEST(SetPaths, EveryKeyOfThePathIsAName) {
  const std::string f = kPaper + "fig7a_step_cable11.yaml";
  for (const char* set : {"duration.=1", ".duration=1", "a..b=1", "output.dt.=1", "inputs[0].=3", "dura tion=1", "duration\x01=1", "=1",
                          "duration", "inputs[x].value=1", "inputs[0]x=1"}) {
    const std::string msg = rejection([&] { io::loadScenario(f, {set}); });
    EXPECT_TRUE(contains(msg, "--set")) << set << ": " << msg;
  }
  EXPECT_EQ(io::loadScenario(f, {"duration=0.01", "inputs[0].value=3"}).plant.duration, 0.01);
}

TEST(Csv, HeadersAreUniqueNamedAndCellsNumbers) {
  EXPECT_EQ(rejection([] { io::parseCsv("t,F1_1,F1_1\n0,1,2\n", "a.csv"); }), "a.csv: column 'F1_1' appears twice");
  EXPECT_EQ(rejection([] { io::parseCsv("t,,F1_1\n0,1,2\n", "a.csv"); }), "a.csv:1: column 2 of the header has no name");
  EXPECT_EQ(rejection([] { io::parseCsv("t, F1_1 ,F1_1\n0,1,2\n", "a.csv"); }), "a.csv: column 'F1_1' appears twice");
  for (const char* cell : {"0x1", "1e999", "nan", "--1", "1 2"})
    EXPECT_TRUE(contains(rejection([&] { io::parseCsv(std::string("t,F1_1\n0,") + cell + "\n", "a.csv"); }), "a.csv:2: column F1_1"))
        << cell;
  const io::CsvData d = io::parseCsv("tip_x,tip_y\r\n+1,-2e-3\r\n", "a.csv");
  EXPECT_EQ(d.columns[0][0], 1.0);
  EXPECT_EQ(d.columns[1][0], -2e-3);
}

// --- 3. names that become paths; output folders -------------------------------------------

TEST(PathNames, OneCheckForEveryNameThatBecomesAPath) {
  for (const std::string& ok : {std::string("PID@1ms"), std::string("FOPID+ff 0.1 ms"), std::string("θ-ref"), std::string(100, 'a')})
    EXPECT_EQ(rejection([&] { io::checkPathName("label", ok); }), "(accepted)") << ok;
  for (const std::string& bad : {std::string(""), std::string("."), std::string(".."), std::string("../../x"), std::string("a/b"),
                                 std::string("a\\b"), std::string(".hidden"), std::string("tab\there"), std::string("nl\n"),
                                 std::string(101, 'a'), std::string("\xff"), std::string("a\0b", 3)})
    EXPECT_TRUE(contains(rejection([&] { io::checkPathName("label", bad); }), "cannot name a file or folder")) << bad;
  // Comparison labels and scenario names, tuned scenario names: checked when the file loads.
  const std::string dir = tmp("labels");
  fs::create_directories(dir);
  for (const char* label : {"../../x", "\"\"", "\".\"", "a/b"}) {
    write(dir + "/c.yaml", fmt::format("scenarios: [{}fig15a_module1.yaml]\ncontrollers:\n  - {{label: {}, set: []}}\n", kPaper, label));
    EXPECT_TRUE(contains(rejection([&] { io::loadComparisonFile(dir + "/c.yaml"); }), "controllers[0].label")) << label;
  }
  write(dir + "/c.yaml",
        fmt::format("scenarios: [{}fig15a_module1.yaml]\ncontrollers:\n  - {{label: PID, set: [name=../../x]}}\n", kPaper));
  EXPECT_TRUE(contains(rejection([&] { io::loadComparisonFile(dir + "/c.yaml"); }), "cannot name a file or folder"));
  write(dir + "/c.yaml",
        fmt::format("scenarios: [{0}fig15a_module1.yaml, {0}fig15a_module1.yaml]\ncontrollers:\n  - {{label: PID}}\n", kPaper));
  EXPECT_TRUE(contains(rejection([&] { io::loadComparisonFile(dir + "/c.yaml"); }), "is also that of scenarios[0]"));
  write(dir + "/t.yaml", fmt::format("scenarios: [{}fig15a_module1.yaml]\nset: [name=../x]\nparameters: {{kp: [0, 1]}}\n", kPaper));
  EXPECT_TRUE(contains(rejection([&] { io::loadTuningFile(dir + "/t.yaml"); }), "cannot name a file or folder"));
}

TEST(OutputFolders, UnusableOnesAreRefusedBeforeAnything) {
  const std::string file = tmp("a_file");
  write(file, "x");
  const std::string link = tmp("a_link");
  fs::create_directory_symlink(::testing::TempDir(), link);
  const std::string foreign = tmp("foreign");
  fs::create_directories(foreign);
  write(foreign + "/notes.txt", "mine");
  const std::pair<std::string, std::string> cases[] = {{"", "empty"},
                                                       {file, "a file, not a folder"},
                                                       {"/dev/null", "a device, not a folder"},
                                                       {"/proc/x", "cannot create a folder in /proc"},
                                                       {"/", "the root folder"},
                                                       {".", "the current folder"},
                                                       {link, "a symbolic link"},
                                                       {foreign, "holds files cdcr did not write"},
                                                       {file + "/sub", "is a file, not a folder"}};
  for (const auto& [path, why] : cases) {
    const std::string& where = path;  // a structured binding is not captured by clang 14
    const std::string msg = rejection([&] { io::OutputDir out("--out", where); });
    EXPECT_TRUE(contains(msg, why)) << "'" << path << "': " << msg;
  }
  EXPECT_EQ(io::readInputFile(foreign + "/notes.txt", "file"), "mine");  // untouched
  // A refused or abandoned folder leaves nothing behind, not even the parents it made.
  const std::string fresh = tmp("fresh");
  { io::OutputDir out("--out", fresh + "/a/b/run"); }
  EXPECT_FALSE(fs::exists(fresh));
  fs::remove(link);
}

TEST(OutputFolders, ARunAppearsCompleteAndNeverMixesWithThePrevious) {
  const std::string dir = tmp("run");
  {
    io::OutputDir out("--out", dir);
    EXPECT_FALSE(fs::exists(dir));  // nothing in place before the commit
    out.commit({{"timeseries.csv", "t\n0\n"}, {"summary.json", "{}\n"}, {"workspace.csv", "x\n"}, {"runs/PID/fig15a/summary.json", "{}"}});
  }
  EXPECT_EQ(io::readInputFile(dir + "/summary.json", "file"), "{}\n");
  EXPECT_TRUE(fs::exists(dir + "/" + io::kRunMarker));
  EXPECT_TRUE(contains(io::readInputFile(dir + "/" + io::kRunMarker, "file"), "runs/PID/fig15a/summary.json"));
  write(dir + "/figures.png", "an image another program put there");
  {
    io::OutputDir out("--out", dir);  // the second run writes no workspace.csv
    out.commit({{"timeseries.csv", "t\n1\n"}, {"summary.json", "{\"second\": true}\n"}});
  }
  EXPECT_EQ(io::readInputFile(dir + "/timeseries.csv", "file"), "t\n1\n");
  EXPECT_FALSE(fs::exists(dir + "/workspace.csv"));
  EXPECT_FALSE(fs::exists(dir + "/runs"));
  EXPECT_FALSE(fs::exists(dir + "/figures.png"));
  // A run that fails before its commit leaves the previous results as they were.
  { io::OutputDir out("--out", dir); }
  EXPECT_EQ(io::readInputFile(dir + "/summary.json", "file"), "{\"second\": true}\n");
  // Nothing but the run folder itself beside it.
  for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".cdcr_harden_" + std::to_string(::getpid()) + "_run."), std::string::npos) << e.path();
  // Files whose names would leave the folder, or collide, never get written.
  for (const char* bad : {"../x", "/etc/x", "a/../../x", ".cdcr-run", ""})
    EXPECT_THROW(io::OutputDir("--out", dir).commit({{bad, "x"}}), std::exception) << bad;
  EXPECT_THROW(io::OutputDir("--out", dir).commit({{"a", "1"}, {"a", "2"}}), std::exception);
  EXPECT_EQ(io::readInputFile(dir + "/summary.json", "file"), "{\"second\": true}\n");
}

TEST(OutputFolders, StaleStagingOfKilledRunsIsRemovedAndOldResultsReplaceable) {
  const std::string dir = tmp("stale");
  const fs::path parent = fs::path(dir).parent_path(), name = fs::path(dir).filename();
  // A killed run's staging folder (pid 2^22 + 1 is above Linux's pid_max: never alive).
  const fs::path stale = parent / ("." + name.string() + ".cdcr-partial.4194305");
  fs::create_directories(stale);
  write((stale / "timeseries.csv").string(), std::string(1000, 'x'));
  const fs::path stale_old = parent / ("." + name.string() + ".cdcr-old.4194305");
  fs::create_directories(stale_old);
  // A live run's staging folder (of the parent process) and one of another folder are left alone.
  const fs::path live = parent / ("." + name.string() + ".cdcr-partial." + std::to_string(::getppid()));
  const fs::path other = parent / ("." + name.string() + "x.cdcr-partial.4194305");
  fs::create_directories(live);
  fs::create_directories(other);
  // A folder written by an earlier cdcr (no marker, only its file names, a left temp file).
  fs::create_directories(dir + "/tuned");
  for (const char* f : {"best.json", "history.csv", "tuned/fig15a_module1.yaml", ".best.json.tmp.123"}) write(dir + "/" + f, "old");
  {
    io::OutputDir out("--out", dir);
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_FALSE(fs::exists(stale_old));
    EXPECT_TRUE(fs::exists(live));
    EXPECT_TRUE(fs::exists(other));
    out.commit({{"best.json", "new"}});
  }
  EXPECT_EQ(io::readInputFile(dir + "/best.json", "file"), "new");
  EXPECT_FALSE(fs::exists(dir + "/history.csv"));
  EXPECT_FALSE(fs::exists(dir + "/.best.json.tmp.123"));
  fs::remove_all(live);
  fs::remove_all(other);
}

// --- 1. integration intervals below the time resolution -----------------------------------

TEST(TinyIntervals, EveryMethodHandlesSegmentsOfAFewUlp) {
  for (const IntegrationMethod m :
       {IntegrationMethod::Dopri5, IntegrationMethod::BulirschStoer, IntegrationMethod::Rosenbrock4, IntegrationMethod::Rk4}) {
    // A duration of 1e-15 s and of 1e-300 s; an input step at 1e-300 s; two steps one ulp apart.
    std::vector<std::vector<std::string>> sets = {
        {"duration=1e-15"},
        {"duration=1e-300"},
        {"inputs[0].t0=1e-300", "duration=0.01"},
        {"inputs=[{cable: 1_1, type: step, t0: 0.05, value: 2}, {cable: 1_1, type: step, t0: 0.05000000000000001, value: 1}]",
         "duration=0.1"},
        {"inputs=[{cable: 1_1, type: ramp, t0: 1e-300, t1: 2e-300, to: 2}]", "duration=0.01"},
        {"duration=3e-14", "output.dt=1e-14"}};
    for (const auto& s : sets) {
      std::vector<std::string> o = s;
      o.push_back("integrator.method=" + toString(m));
      const Scenario sc = io::loadScenario(kPaper + "fig7a_step_cable11.yaml", o).plant;
      const Trajectory tr = simulate(sc);
      EXPECT_EQ(tr.integration.status, IntegrationStatus::Ok) << toString(m) << " " << s[0] << ": " << tr.integration.message;
      EXPECT_EQ(tr.t.size(), sc.outputTimes().size());
      EXPECT_TRUE(tr.q.allFinite() && tr.qd.allFinite());
    }
  }
  // The closed loops too (sampled: each sample a segment of its own).
  for (const char* ts : {"0", "1e-9"}) {
    io::ScenarioFile f = io::loadScenario(kPaper + "fig15a_module1.yaml", {"duration=1e-12", std::string("controller.sample_time=") + ts});
    const ClosedLoopTrajectory cl = simulateClosedLoop(*f.closed_loop);
    EXPECT_EQ(cl.plant.integration.status, IntegrationStatus::Ok) << ts;
    EXPECT_TRUE(cl.plant.q.allFinite());
  }
  ASSERT_NO_THROW({
    io::TrackFile t = io::loadTrackFile(kPaper + "track_p2p.yaml", {"duration=1e-300"});
    const TrackingRun run = simulateTracking(t.scenario);
    EXPECT_EQ(run.run.plant.integration.status, IntegrationStatus::Ok);
  });
}

// --- 5. unbounded work and memory: limits checked up front --------------------------------

TEST(Limits, EveryUnboundedLoopOrBufferHasAKeyedLimit) {
  const std::string f = kPaper + "fig15a_module1.yaml";
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"output.dt=1e-9"}, "output.dt: 1e-09 s over 2 s: the time series (samples x columns) is"},
      {{"duration=1e7"}, "above the limit of 5e+07"},
      {{"controller.sample_time=1e-12"},
       "controller.sample_time: 1e-12 s over 2 s: the number of controller samples is 2e+12, above the limit of 1e+08"},
      {{"integrator.max_steps=9000000000000"}, "integrator.max_steps: the step budget is 9e+12, above the limit of 1e+09"}};
  for (const auto& [set, message] : cases) {
    const std::vector<std::string>& overrides = set;  // a structured binding is not captured by clang 14
    EXPECT_TRUE(contains(rejection([&] { io::loadScenario(f, overrides); }), message)) << set[0];
  }
  const std::string t = kPaper + "track_spatial.yaml";
  EXPECT_TRUE(contains(rejection([&] { io::loadTrackFile(t, {"trajectory.knot_spacing=1e-9"}); }),
                       "trajectory.knot_spacing: 1e-09 s over 4 s: the number of IK knots is 4e+09"));
  EXPECT_TRUE(contains(rejection([&] { io::loadTrackFile(t, {"workspace.samples=100000"}); }), "workspace.samples: 100000 per module"));
  EXPECT_TRUE(contains(rejection([&] { io::loadTrackFile(t, {"ik.max_starts=2000000000"}); }), "ik.max_starts"));
  EXPECT_TRUE(contains(rejection([&] { io::loadTrackFile(t, {"ik.max_iterations=99999999999"}); }), "ik.max_iterations"));
  // N = 1000 modules: refused by name before any N^3 buffer exists.
  Robot big = presets::uniform(100, std::vector<double>(100, 0.0));
  EXPECT_EQ(rejection([&] { big.validate(); }), "(accepted)");
  big.modules.resize(1000, big.modules[0]);
  EXPECT_EQ(rejection([&] { Data d(big); }),
            "modules: the number of modules is 1000, above the limit of 100 (docs/scenario-file.md, Limits)");
  EXPECT_TRUE(contains(rejection([] { presets::uniform(1000, std::vector<double>(1000, 0.0)); }), "above the limit of 100"));
  std::string yaml = "modules:\n";
  for (int k = 0; k < 101; ++k)
    yaml +=
        "  - {length: 0.1, plane_angle: 0, mass: 0.1, inertia_x: 1e-5, inertia_y: 1e-5, bending_stiffness: 0.1, cable_distance: 0.05}\n";
  EXPECT_TRUE(contains(rejection([&] { io::parseRobotYaml(yaml, "r.yaml"); }), "r.yaml: modules: the number of modules is 101"));
}

// --- 2. calibration on extreme numbers ------------------------------------------------------

TEST(ExtremeNumbers, CalibrationFailsHonestlyOrRefuses) {
  const Robot robot = presets::dcmCdcr();
  auto rows = [&](double tension, double tip) {
    std::vector<TipMeasurement> d;
    for (int i = 0; i < 4; ++i) d.push_back({Eigen::Vector4d(0.5 * i, 0, 0.2 * i, 0), Eigen::Vector3d(0.01 * i, 0, 0.2)});
    d[1].tensions[0] = tension;
    d[2].tip.x() = tip;
    return d;
  };
  for (const double tension : {1e200, 1e308}) {
    const CalibrationResult r = calibrate(robot, rows(tension, 0.0), {"bending_stiffness", "offset"});
    EXPECT_FALSE(r.converged) << tension;
    EXPECT_FALSE(r.message.empty());
  }
  for (const double tip : {1e200, 1e308, -1e308}) {
    const CalibrationResult r = calibrate(robot, rows(0.0, tip), {"bending_stiffness", "offset"});
    EXPECT_FALSE(r.converged && !std::isfinite(r.rms)) << tip;
    if (r.converged) {
      EXPECT_TRUE(r.std_errors.allFinite() && r.values.allFinite());
    }
  }
}

// --- 10. beyond the model's range -------------------------------------------------------------

TEST(ModelRange, OpenLoopAndStaticRunsFlagNegativeCableLengths) {
  const Robot robot = presets::dcmCdcr();
  for (int k = 0; k < robot.nq(); ++k) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq());
    q[k] = 0.999 * modelRange(robot, k);
    EXPECT_EQ(outsideModelRange(robot, q), "");
    EXPECT_GT(cableLengths(robot, q).minCoeff(), 0.0);
    q[k] = -modelRange(robot, k);
    EXPECT_TRUE(contains(outsideModelRange(robot, q), fmt::format("theta{} = ", k + 1)));
    if (k == 0) {
      EXPECT_LE(cableLengths(robot, q).minCoeff(), 1e-15);  // module 1's inner cable: length 0
    }
  }
  // Open loop: a huge step folds module 1 beyond 2 l/d; the run ends there, not as ok.
  for (const char* value : {"200", "1000"}) {
    const Scenario sc = io::loadScenario(kPaper + "fig7a_step_cable11.yaml", {std::string("inputs[0].value=") + value, "duration=1"}).plant;
    const Trajectory tr = simulate(sc);
    EXPECT_EQ(tr.integration.status, IntegrationStatus::Diverged) << value;
    EXPECT_TRUE(contains(tr.integration.message, "outside the model's range")) << tr.integration.message;
    for (Eigen::Index i = 0; i < tr.q.rows(); ++i) EXPECT_LT(std::abs(tr.q(i, 0)), modelRange(sc.robot, 0));
  }
  EXPECT_TRUE(contains(rejection([] { io::loadScenario(kPaper + "fig7a_step_cable11.yaml", {"initial.q=[9, 0]"}); }),
                       "initial.q[0]: 9 rad is outside the model's range"));
  // Statics: the sweep flags every equilibrium beyond the range.
  const std::vector<SweepPoint> sweep = staticSweep(robot, {0}, {2.0, 500.0, 1000.0});
  EXPECT_EQ(sweep[0].status, SweepStatus::Ok);
  for (std::size_t i = 1; i < sweep.size(); ++i) {
    if (!sweep[i].equilibrium.converged) continue;
    EXPECT_EQ(sweep[i].status, SweepStatus::OutOfRange) << sweep[i].tension << " N: theta1 = " << sweep[i].equilibrium.q[0];
  }
}

// --- 9. the library's own guards ----------------------------------------------------------------

TEST(LibraryGuards, ARobotEditedAfterConstructionIsRefusedEverywhere) {
  const Eigen::VectorXd q = Eigen::Vector2d(0.1, -0.2), qd = Eigen::Vector2d::Zero();
  const std::pair<std::function<void(Robot&)>, std::string> edits[] = {
      {[](Robot& r) { r.modules[0].mass = -1; }, "modules[0].mass"},
      {[](Robot& r) { r.modules[1].length = 0; }, "modules[1].length"},
      {[](Robot& r) { r.modules[0].bending_stiffness = std::nan(""); }, "modules[0].bending_stiffness"},
      {[](Robot& r) { r.gravity.z() = HUGE_VAL; }, "gravity[2]"}};
  for (const auto& [edit, field] : edits) {
    Robot r = presets::dcmCdcr();
    edit(r);
    EXPECT_TRUE(contains(rejection([&] { Data d(r); }), field)) << field;
    EXPECT_TRUE(contains(rejection([&] { TensionAllocator a(r, AllocationOptions{}); }), field)) << field;
    EXPECT_TRUE(contains(rejection([&] { staticSweep(r, {0}, {1.0}); }), field)) << field;
  }
  const Robot r = presets::dcmCdcr();
  for (const double F : {-1.0, std::nan(""), HUGE_VAL})
    EXPECT_TRUE(contains(rejection([&] { generalizedForce(r, Eigen::Vector4d(1, F, 0, 0)); }), "tensions: cable 1_2 has")) << F;
  EXPECT_EQ(rejection([&] { generalizedForce(r, Eigen::Vector4d(1, 0, 0, 2)); }), "(accepted)");
  (void)q;
  (void)qd;
}

}  // namespace hardening_test
}  // namespace cdcr
