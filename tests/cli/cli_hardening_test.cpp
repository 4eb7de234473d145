// The command line on hostile input, end to end: every reproducer ends within seconds with
// exit 2 (bad input, nothing written) or with a run's honest status and its files; --out is
// checked before any work; a run's folder appears complete or not at all; SIGTERM stops
// tune, compare and track cleanly, even in the first milliseconds.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/cli.hpp"

namespace cli_hardening_test {

namespace fs = std::filesystem;
using cdcr::test::CliRun;
using cdcr::test::runCli;
using cdcr::test::slurp;
using Clock = std::chrono::steady_clock;

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "cdcr_cli_harden_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(d);
  return d;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Runs the CLI, expecting `code` and a stderr line containing `message`, within `seconds`.
void expectExit(const std::string& args, int code, const std::string& message, double seconds = 60) {
  const auto t0 = Clock::now();
  const CliRun r = runCli(args);
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(r.code, code) << args << "\n" << r.err;
  EXPECT_TRUE(contains(r.err, message)) << args << "\nstderr: " << r.err;
  EXPECT_LT(took, seconds) << args;
  EXPECT_LT(r.err.size(), 600u) << args << ": " << r.err;  // one line, not a 309-digit range
}

// A child `cdcr <args>` with stdout and stderr to files; signalled after `delay`.
struct Child {
  pid_t pid;
  std::string out, err;
};

Child spawn(const std::vector<std::string>& args, const std::string& base) {
  Child c{-1, base + ".out", base + ".err"};
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 1);
    ::dup2(::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    std::vector<char*> argv;
    std::string exe = CDCR_CLI_PATH;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return c;
}

// True once the child catches SIGTERM (its first act in main), false if it ended or 30 s
// passed: a signal before that meets the default action, whatever the program does.
bool catchesSigterm(const Child& c) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < 30) {
    const std::string status = slurp("/proc/" + std::to_string(c.pid) + "/status");
    const auto at = status.find("SigCgt:");
    if (at == std::string::npos) return false;
    if (std::stoull(status.substr(at + 7, status.find('\n', at) - at - 7), nullptr, 16) & (1ull << (SIGTERM - 1))) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

int waitFor(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// --- the reproducers of every class --------------------------------------------------------

TEST(CliHardening, TinyIntegrationIntervalsRunCleanly) {
  // Valid input: a run over 1e-15 s is a run (exit 0), with its files.
  const std::string a = fresh("tiny");
  const CliRun r = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + a + " --duration 1e-15");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(a + "/summary.json"))["status"], "ok");
  for (const char* m : {"bulirsch_stoer", "rosenbrock4"}) {
    const std::string d = fresh(std::string("tiny_") + m);
    const CliRun q = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + d + " --duration 1e-15 --set integrator.method=" + m);
    EXPECT_EQ(q.code, 0) << m << q.err;
  }
  const std::string b = fresh("tiny_track");
  const CliRun t = runCli("track " + kPaper + "track_p2p.yaml --out " + b + " --set duration=1e-300");
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(fs::exists(b + "/timeseries.csv"));
}

TEST(CliHardening, UnusableOutFoldersAreRefusedBeforeAnyWork) {
  const std::string dir = fresh("outs");
  fs::create_directories(dir);
  std::ofstream(dir + "/a_file") << "x";
  const std::pair<std::string, std::string> outs[] = {
      {"''", "--out: an empty value"}, {dir + "/a_file", "a file, not a folder"}, {"/dev/null", "a device"}, {"/proc/x", "cannot create"}};
  const std::string cmds[] = {"simulate " + kPaper + "fig7a_step_cable11.yaml",
                              "static --cables 1_1 --tension 0:1:1",
                              "calibrate --data " + std::string(CDCR_SOURCE_DIR) + "/examples/calibration/bench_synthetic.csv",
                              "compare " + kPaper + "fig15_compare.yaml",
                              "tune " + kPaper + "tune_opid.yaml",  // today's cost would be minutes of optimisation first
                              "track " + kPaper + "track_p2p.yaml"};
  for (const std::string& cmd : cmds)
    for (const auto& [out, message] : outs) expectExit(cmd + " --out " + out, 2, message, 20);
  for (int i = 0; i < 3; ++i) expectExit("plot " + dir + " --out " + outs[i].first, 2, outs[i].second, 20);
  // Nothing was written anywhere: not into the root, not beside the file.
  EXPECT_FALSE(fs::exists("/timeseries.csv"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(CliHardening, NamesThatWouldLeaveTheOutputFolderAreBadInput) {
  const std::string dir = fresh("escape");
  fs::create_directories(dir);
  for (const char* label : {"../../x", "\"\"", "\".\"", "/tmp/x", "a/../b"}) {
    std::ofstream(dir + "/c.yaml") << "scenarios: [" << kPaper << "fig15a_module1.yaml]\ncontrollers:\n  - {label: " << label << "}\n";
    expectExit("compare " + dir + "/c.yaml --out " + dir + "/out", 2, "cannot name a file or folder");
  }
  std::ofstream(dir + "/c.yaml") << "scenarios: [" << kPaper << "fig15a_module1.yaml]\ncontrollers:\n  - {label: x, set: [name=../../x]}\n";
  expectExit("compare " + dir + "/c.yaml --out " + dir + "/out", 2, "'../../x' cannot name a file or folder");
  EXPECT_FALSE(fs::exists(dir + "/out"));
  EXPECT_FALSE(fs::exists(fs::path(dir).parent_path() / "x"));
}

TEST(CliHardening, SpecialFilesAsInputsAreRefusedAtOnce) {
  const std::string dir = fresh("fifo");
  fs::create_directories(dir);
  const std::string fifo = dir + "/input.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string out = " --out " + dir + "/out";
  const std::string cmds[] = {"simulate " + fifo + out,      "compare " + fifo + out, "tune " + fifo + out,
                              "track " + fifo + out,         "info --robot " + fifo,  "calibrate --data " + fifo + out,
                              "eval --q 0,0 --robot " + fifo};
  for (const std::string& c : cmds) expectExit(c, 2, "a FIFO (named pipe), not a regular file", 10);
  EXPECT_FALSE(fs::exists(dir + "/out"));
  expectExit("info --robot /dev/zero", 2, "a device, not a regular file", 10);
  expectExit("info --robot " + dir, 2, "a folder, not a regular file", 10);
}

TEST(CliHardening, UnboundedWorkIsRefusedUpFrontNamingKeyAndLimit) {
  const std::string out = fresh("limits");
  expectExit("simulate " + kPaper + "fig15a_module1.yaml --out " + out + " --set controller.sample_time=1e-12", 2,
             "controller.sample_time: 1e-12 s over 2 s: the number of controller samples is 2e+12, above the limit of 1e+08", 10);
  expectExit("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + out + " --set output.dt=3e-8", 2,
             "output.dt: 3e-08 s over 0.3 s: the time series (samples x columns) is", 10);
  expectExit("track " + kPaper + "track_spatial.yaml --out " + out + " --workspace --set workspace.samples=5000", 2,
             "workspace.samples: 5000 per module, for 2 modules: the number of grid points is 2.5e+07, above the limit of 1e+07", 10);
  const std::string robot = fresh("robot1000.yaml");
  std::ofstream r(robot);
  r << "module_defaults: {length: 0.1, plane_angle: 0, mass: 0.1, inertia_x: 1e-5, inertia_y: 1e-5, bending_stiffness: 0.1, "
       "cable_distance: 0.05}\nmodules:\n";
  for (int k = 0; k < 1000; ++k) r << "  - {}\n";
  r.close();
  expectExit("info --robot " + robot, 2, "modules: the number of modules is 1000, above the limit of 100", 10);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliHardening, MessagesAreOneClearLine) {
  const std::string out = fresh("messages");
  const std::string f = kPaper + "fig7a_step_cable11.yaml --out " + out;
  expectExit("tune " + kPaper + "tune_opid.yaml --out " + out + " --threads -1", 2, "--threads: must be >= 0, got -1");
  expectExit("tune " + kPaper + "tune_opid.yaml --out " + out + " --threads x", 2, "--threads: expected a whole number, got 'x'");
  expectExit("simulate " + f + " --duration ''", 2, "--duration: an empty value");
  expectExit("simulate " + f + " --duration 1e999", 2, "--duration: expected a finite number, got 1e999");
  expectExit("simulate " + f + " --dt-out abc", 2, "--dt-out: expected a number, got 'abc'");
  expectExit("simulate " + f + " --set duration.=1", 2, "--set duration.: empty key in the path");
  expectExit("simulate " + f + " --set 'duration=!!str 3'", 2, "--set duration: expected a number, got '3'");
  expectExit("simulate " + f + " --set \"$(printf 'name=caf\\351')\"", 2, "not valid UTF-8");
  const std::string dir = fresh("msg_files");
  fs::create_directories(dir);
  std::ofstream(dir + "/latin1.yaml") << "name: caf\xe9\nrobot: dcm-cdcr\nduration: 0.1\n";
  expectExit("simulate " + dir + "/latin1.yaml --out " + out, 2, "latin1.yaml:1: scenario file: byte 0xE9 is not valid UTF-8");
  std::ofstream(dir + "/dup.csv") << "F1_1,tip_x,tip_y,tip_z,tip_x\n1,0,0,0.2,0\n2,0,0,0.2,0\n";
  expectExit("calibrate --data " + dir + "/dup.csv --out " + out, 2, "dup.csv: column 'tip_x' appears twice");
  // A robot file with an error, named in a scenario: each file's location once, not repeated.
  std::ofstream(dir + "/bad_robot.yaml") << "modules:\n  - {length: 0.1, plane_angle: 0, mass: -1, inertia_x: 1e-5, inertia_y: 1e-5, "
                                            "bending_stiffness: 0.1, cable_distance: 0.05}\n";
  std::ofstream(dir + "/s.yaml") << "robot: {file: bad_robot.yaml}\nduration: 0.1\n";
  const CliRun r = runCli("simulate " + dir + "/s.yaml --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find(dir + "/s.yaml"), r.err.rfind(dir + "/s.yaml")) << r.err;
  EXPECT_EQ(r.err.find("bad_robot.yaml:"), r.err.rfind("bad_robot.yaml:")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliHardening, ExtremeNumbersGiveAnHonestStatusOrAClearError) {
  const std::string dir = fresh("extreme");
  fs::create_directories(dir);
  const std::string bench = std::string(CDCR_SOURCE_DIR) + "/examples/calibration/bench_synthetic.csv";
  std::string csv = slurp(bench);
  csv.erase(0, csv.find("F1_1"));  // after the comment: the header, then the rows
  const std::string header = csv.substr(0, csv.find('\n') + 1);
  const std::string first = csv.substr(header.size(), csv.find('\n', header.size()) - header.size() + 1);
  const std::string rest = csv.substr(header.size() + first.size());
  // The first row's tension F1_1 (column 0) or its tip_x (column 4), made extreme.
  for (const auto& [column, v] : {std::pair{0, "1e200"}, std::pair{0, "1e308"}, std::pair{4, "1e308"}, std::pair{4, "-1e200"}}) {
    std::string row = first;
    std::size_t at = 0;
    for (int c = 0; c < column; ++c) at = row.find(',', at) + 1;
    row.replace(at, row.find(',', at) - at, v);
    std::ofstream(dir + "/t.csv") << header << row << rest;
    const std::string out = fresh(fmt::format("cal_{}_{}", column, v));
    const CliRun r = runCli("calibrate --data " + dir + "/t.csv --fit bending_stiffness,offset --out " + out);
    EXPECT_EQ(r.code, 1) << v << r.err;
    EXPECT_TRUE(contains(r.err, "data row 1:")) << r.err;
    EXPECT_FALSE(nlohmann::json::parse(slurp(out + "/calibration.json"))["converged"].get<bool>());
    EXPECT_FALSE(fs::exists(out + "/robot.yaml"));
  }
  // Static at 1000 N: the equilibrium lies beyond 2 l/d, flagged; open loop: the run ends there.
  const std::string st = fresh("static1000");
  ASSERT_EQ(runCli("static --cables 1_1 --tension 1000 --out " + st).code, 0);
  EXPECT_TRUE(contains(slurp(st + "/static.csv"), ",out_of_range\n")) << slurp(st + "/static.csv");
  const std::string sim = fresh("sim1000");
  const CliRun s = runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + sim + " --set inputs[0].value=1000");
  EXPECT_EQ(s.code, 1);
  const auto j = nlohmann::json::parse(slurp(sim + "/summary.json"));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_TRUE(contains(j["message"].get<std::string>(), "outside the model's range")) << j["message"];
  EXPECT_FALSE(contains(slurp(sim + "/timeseries.csv"), "nan"));
}

// --- 7. results as a unit ---------------------------------------------------------------------

TEST(CliHardening, ARerunReplacesThePreviousResultsWhole) {
  const std::string out = fresh("rerun");
  ASSERT_EQ(runCli("track " + kPaper + "track_p2p.yaml --out " + out + " --workspace --set duration=0.2 --set workspace.samples=5").code,
            0);
  ASSERT_TRUE(fs::exists(out + "/workspace.csv"));
  ASSERT_EQ(runCli("track " + kPaper + "track_p2p.yaml --out " + out + " --set duration=0.1").code, 0);
  EXPECT_FALSE(fs::exists(out + "/workspace.csv"));  // not a file of this run
  EXPECT_EQ(nlohmann::json::parse(slurp(out + "/summary.json"))["duration"].get<double>(), 0.1);
  // A run killed with SIGKILL leaves the previous results intact, and the next run cleans up.
  Child c = spawn({"simulate", kPaper + "fig7a_step_cable11.yaml", "--out", out, "--set", "duration=1000", "--set", "output.dt=0.1"},
                  fresh("kill9"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(c.pid, SIGKILL);
  EXPECT_EQ(waitFor(c), -SIGKILL);
  EXPECT_EQ(nlohmann::json::parse(slurp(out + "/summary.json"))["duration"].get<double>(), 0.1);
  ASSERT_EQ(runCli("simulate " + kPaper + "fig7a_step_cable11.yaml --out " + out + " --duration 0.01").code, 0);
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    EXPECT_FALSE(contains(e.path().filename().string(), fs::path(out).filename().string() + ".cdcr-")) << e.path();
  EXPECT_FALSE(fs::exists(out + "/workspace.csv"));
}

// --- 8. signals ----------------------------------------------------------------------------------

TEST(CliHardening, SigtermStopsTrackCompareAndTuneCleanly) {
  struct Case {
    std::vector<std::string> args;
    std::string file;  // written on a clean stop
  };
  const std::string base = fresh("sig");
  // A comparison of runs long enough (200 s each) that the signal always arrives mid-study,
  // however fast the machine.
  fs::create_directories(base);
  std::ofstream(base + "/long.yaml") << "scenarios: [" << kPaper << "fig15a_module1.yaml, " << kPaper
                                     << "fig15c_both.yaml]\ncontrollers:\n  - {label: PID, set: [controller.preset=PID, duration=200]}\n"
                                     << "  - {label: OPID, set: [controller.preset=OPID, duration=200]}\n";
  const Case cases[] = {
      {{"track", kPaper + "track_p2p.yaml", "--set", "duration=500"}, "summary.json"},
      {{"compare", base + "/long.yaml"}, "comparison.csv"},
      {{"tune", kPaper + "tune_opid.yaml", "--threads", "1", "--set", "algorithm.population=4", "--set", "budget.generations=100000"},
       "best.json"}};
  for (const Case& c : cases) {
    const std::string out = base + "_" + c.args[0];
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", out});
    Child ch = spawn(args, out + "_log");
    ASSERT_TRUE(catchesSigterm(ch)) << c.args[0];
    std::this_thread::sleep_for(std::chrono::seconds(c.args[0] == "tune" ? 8 : 3));
    ::kill(ch.pid, SIGTERM);
    const auto t0 = Clock::now();
    EXPECT_EQ(waitFor(ch), 1) << c.args[0] << ": " << slurp(ch.err);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 60) << c.args[0];
    EXPECT_TRUE(fs::exists(out + "/" + c.file)) << c.args[0] << ": " << slurp(ch.err);
    EXPECT_TRUE(contains(slurp(ch.err), "SIGTERM")) << c.args[0] << ": " << slurp(ch.err);
    if (c.args[0] == "track") {
      EXPECT_EQ(nlohmann::json::parse(slurp(out + "/summary.json"))["status"], "interrupted");
    }
  }
}

TEST(CliHardening, ASignalInTheFirstMillisecondsIsNotLost) {
  // Sent the moment the process catches it (the first act of main, before the arguments are
  // parsed or the input read): tune, compare and track stop before their first run and say
  // so (exit 1, nothing of a run written); any other command ends as killed by the signal.
  const std::vector<std::vector<std::string>> graceful = {
      {"tune", kPaper + "tune_opid.yaml"}, {"compare", kPaper + "fig15_compare.yaml"}, {"track", kPaper + "track_p2p.yaml"}};
  for (const auto& args : graceful)
    for (const int extra_ms : {0, 2, 20}) {
      const std::string out = fresh(fmt::format("early_{}_{}", args[0], extra_ms));
      std::vector<std::string> a = args;
      a.insert(a.end(), {"--out", out});
      Child t = spawn(a, out + "_log");
      ASSERT_TRUE(catchesSigterm(t));
      std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms));
      ::kill(t.pid, SIGTERM);
      EXPECT_EQ(waitFor(t), 1) << args[0] << " +" << extra_ms << " ms: " << slurp(t.err);
      EXPECT_TRUE(contains(slurp(t.err), "SIGTERM")) << args[0] << ": " << slurp(t.err);
      if (args[0] == "tune") {
        // Before the first evaluation nothing is written; once one is done, the best so far
        // is (20 ms may be either, depending on the machine): the message says which, and
        // the folder agrees.
        const std::string err = slurp(t.err);
        if (extra_ms == 0 || contains(err, "nothing written"))
          EXPECT_FALSE(fs::exists(out)) << extra_ms << " ms: " << err;
        else
          EXPECT_TRUE(contains(err, "the best so far is in") && fs::exists(out + "/best.json")) << extra_ms << " ms: " << err;
      }
    }
  for (const int extra_ms : {0, 20}) {
    const std::string out = fresh(fmt::format("early_sim_{}", extra_ms));
    Child s = spawn({"simulate", kPaper + "fig7a_step_cable11.yaml", "--out", out, "--set", "duration=1000", "--set", "output.dt=1"},
                    out + "_log");
    ASSERT_TRUE(catchesSigterm(s));
    std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms));
    ::kill(s.pid, SIGTERM);
    EXPECT_EQ(waitFor(s), -SIGTERM) << extra_ms;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace cli_hardening_test
