// Shared helpers of the command line: argument parsing and robot selection. No physics.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr::cli {

/// Exit codes of every command.
enum ExitCode : int { kOk = 0, kFailure = 1, kUsage = 2, kInternal = 3 };

/// Bad command-line input: reported as one line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "0.3,-0.2" -> {0.3, -0.2}; every item must be a finite number. `flag` names the option
/// in the error message.
Eigen::VectorXd parseList(const std::string& flag, const std::string& text);

/// One number (io::parseNumber: the parser of every input); `flag` names the option.
double parseNumberOption(const std::string& flag, const std::string& text);

/// 17 significant digits: the text of a number that parses back to the same double.
std::string formatNumber(double v);

/// A CLI11 check: a whole number >= lo, with a short message ("--threads: must be >= 0, got -1").
CLI::Validator wholeNumberAtLeast(long lo);

/// "1_1,2_1" -> {0, 2}: cable names <module>_<1|2> of a robot with `ncables` cables.
std::vector<int> parseCables(const std::string& flag, const std::string& text, int ncables);

/// "" for no warnings, else " with N warning(s)": the note that a run's "ok" line carries
/// when warning lines follow it.
std::string warningCount(const std::vector<std::string>& warnings);

/// For the commands that run the Python package (plot, view): from a build tree, puts the
/// build's package (bin/../python) first on PYTHONPATH; an installed cdcr, which has no such
/// folder next to it, leaves the interpreter to find the installed package.
void useBuildTreePythonPackage();
/// Every option and argument given on the command line of `sub` has a value: an empty one
/// (`--tip-force ''`, `--out ''`) is a UsageError naming it, never taken as "not given".
void rejectEmptyValues(const CLI::App& sub);

/// --robot FILE / --preset NAME on a subcommand.
struct RobotOptions {
  std::string file;
  std::string preset = "dcm-cdcr";
  void add(CLI::App& app);
  /// The selected robot, validated; a bad file or name is a UsageError.
  Robot load() const;
};

}  // namespace cdcr::cli
