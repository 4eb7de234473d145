// Running the built `cdcr` CLI from a test (CDCR_CLI_PATH, set by tests/CMakeLists.txt).
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace cdcr::test {

struct CliRun {
  int code;         ///< exit status (-1 if it did not exit normally)
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// The whole text of a file ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `cdcr <args>` (shell syntax) and captures both streams through files of their own
/// per process and call: ctest runs the tests of one executable in parallel processes.
inline CliRun runCli(const std::string& args) {
  static int calls = 0;
  const std::string base = fmt::format("{}cdcr_cli_{}_{}", ::testing::TempDir(), ::getpid(), ++calls);
  const int status = std::system(fmt::format("{} {} >{}.out 2>{}.err", CDCR_CLI_PATH, args, base, base).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(base + ".out"), slurp(base + ".err")};
}

}  // namespace cdcr::test
