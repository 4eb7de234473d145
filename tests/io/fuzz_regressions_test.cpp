// Every input of tests/fuzz_regressions/<target>/ (crashes and hangs found by the fuzz
// targets of fuzz/, and hostile inputs written by hand: deep nesting, alias fan-out, times
// of a few ulp, labels that would leave the output folder, text that is not UTF-8) through
// the loader of that target: accepted, or refused with an std::invalid_argument whose message
// is UTF-8 text. Runs in every build, the sanitizer one included, without libFuzzer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "cdcr/io/comparison.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/input_file.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/io/tuning_yaml.hpp"

namespace cdcr {
namespace {

namespace fs = std::filesystem;
const fs::path kRegressions = fs::path(CDCR_SOURCE_DIR) / "tests" / "fuzz_regressions";
const fs::path kPaper = fs::path(CDCR_SOURCE_DIR) / "examples" / "paper";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The loaders as the fuzz targets call them; inputs that name other files find the examples.
const std::map<std::string, std::function<void(const std::string&, const fs::path&)>>& loaders() {
  static const std::map<std::string, std::function<void(const std::string&, const fs::path&)>> m = {
      {"robot", [](const std::string& t, const fs::path&) { io::parseRobotYaml(t, "robot.yaml"); }},
      {"scenario", [](const std::string& t, const fs::path&) { io::parseScenarioFileYaml(t, (kPaper / "s.yaml").string(), kPaper.string()); }},
      {"track", [](const std::string& t, const fs::path&) { io::parseTrackYaml(t, (kPaper / "t.yaml").string(), kPaper.string()); }},
      {"csv", [](const std::string& t, const fs::path&) { io::parseCsv(t, "input.csv"); }},
      {"comparison", [](const std::string& t, const fs::path& scratch) {
         const fs::path p = scratch / "comparison_input.yaml";
         std::ofstream(p, std::ios::binary) << t;
         io::loadComparisonFile(p.string());
       }},
      {"tuning", [](const std::string& t, const fs::path& scratch) {
         const fs::path p = scratch / "tuning_input.yaml";
         std::ofstream(p, std::ios::binary) << t;
         io::loadTuningFile(p.string());
       }},
      {"set", [](const std::string& t, const fs::path&) {
         std::vector<std::string> sets;
         std::istringstream in(t);
         for (std::string line; std::getline(in, line) && sets.size() < 8;) sets.push_back(line);
         try {
           io::loadScenario((kPaper / "fig15a_module1.yaml").string(), sets);
         } catch (const std::invalid_argument& e) {
           if (io::invalidUtf8(e.what()) != std::string::npos) throw std::runtime_error("message is not UTF-8");
         }
         io::loadTuningFile((kPaper / "tune_opid.yaml").string(), sets);
       }}};
  return m;
}

TEST(FuzzRegressions, EveryStoredInputIsLoadedOrRefusedCleanly) {
  // A scratch copy of the paper's examples, for inputs that must be files beside them.
  const fs::path scratch = fs::path(::testing::TempDir()) / ("cdcr_fuzz_regressions_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  fs::copy(kPaper, scratch, fs::copy_options::recursive);
  fs::copy(fs::path(CDCR_SOURCE_DIR) / "examples" / "robots", scratch.parent_path() / "robots",
           fs::copy_options::recursive | fs::copy_options::skip_existing);
  int inputs = 0;
  for (const auto& [target, load] : loaders()) {
    ASSERT_TRUE(fs::is_directory(kRegressions / target)) << target;
    for (const auto& e : fs::directory_iterator(kRegressions / target)) {
      ++inputs;
      const std::string text = slurp(e.path());
      try {
        load(text, scratch);
      } catch (const std::invalid_argument& err) {
        const std::string m = err.what();
        EXPECT_FALSE(m.empty()) << e.path();
        EXPECT_EQ(io::invalidUtf8(m), std::string::npos) << e.path() << ": " << m;
      } catch (const std::exception& err) {
        ADD_FAILURE() << e.path() << ": " << typeid(err).name() << ": " << err.what();
      }
    }
  }
  EXPECT_GE(inputs, 15);
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace cdcr
