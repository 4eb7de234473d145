#include "cli_util.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <cmath>
#include <vector>

#include "cdcr/io/input_file.hpp"
#include "cdcr/io/number.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/model/presets.hpp"
#include "commands.hpp"
#include "signals.hpp"

namespace cdcr::cli {

std::string warningCount(const std::vector<std::string>& warnings) {
  if (warnings.empty()) return "";
  return fmt::format(" with {} warning{}", warnings.size(), warnings.size() == 1 ? "" : "s");
}

void rejectEmptyValues(const CLI::App& sub) {
  for (const CLI::Option* opt : sub.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag (--json): no value
    for (const std::string& r : opt->results())
      if (r.empty())
        throw UsageError(
            fmt::format("{}: an empty value; give one (cdcr {} --help) or leave the option out", opt->get_name(), sub.get_name()));
  }
}

Eigen::VectorXd parseList(const std::string& flag, const std::string& text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto first = item.find_first_not_of(" \t"), last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    double v = 0.0;
    if (io::parseNumber(item, v) != io::NumberStatus::Ok)
      throw UsageError(text.size() > 80 ? fmt::format("{}: '{}' is not a finite number", flag, io::shortText(item, 80))
                                        : fmt::format("{}: '{}' is not a finite number (in '{}')", flag, item, text));
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

double parseNumberOption(const std::string& flag, const std::string& text) {
  double v = 0.0;
  const io::NumberStatus s = io::parseNumber(text, v);
  if (s != io::NumberStatus::Ok) throw UsageError(fmt::format("{}: {}", flag, io::numberProblem(s, text)));
  return v;
}

std::string formatNumber(double v) { return fmt::format("{:.17g}", v); }

CLI::Validator wholeNumberAtLeast(long lo) {
  return CLI::Validator(
      [lo](std::string& in) -> std::string {
        long v = 0;
        const io::NumberStatus s = io::parseWholeNumber(in, v);
        if (s != io::NumberStatus::Ok) return io::numberProblem(io::NumberStatus::NotWhole, in);
        if (v < lo) return fmt::format("must be >= {}, got {}", lo, v);
        return {};
      },
      fmt::format("INT >= {}", lo));
}

std::vector<int> parseCables(const std::string& flag, const std::string& text, int ncables) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    int index = -1;
    for (int c = 0; c < ncables; ++c)
      if (item == cableName(c)) index = c;
    if (index < 0) throw UsageError(fmt::format("{}: '{}' is not a cable of this robot (1_1 .. {}_2)", flag, item, ncables / 2));
    out.push_back(index);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void RobotOptions::add(CLI::App& app) {
  CLI::Option* f = app.add_option("--robot", file, "Robot file (YAML, see docs/robot-file.md)");
  app.add_option("--preset", preset, "Built-in robot, used when --robot is not given")->capture_default_str()->excludes(f);
}

Robot RobotOptions::load() const {
  try {
    return file.empty() ? presets::byName(preset) : io::loadRobotFile(file);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
}

void useBuildTreePythonPackage() {
#if defined(CDCR_PYTHON_DIR_FROM_EXE)
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path package = fs::read_symlink("/proc/self/exe", ec).parent_path() / CDCR_PYTHON_DIR_FROM_EXE;
  if (!ec && fs::exists(package / "cdcr" / "__init__.py", ec)) {
    std::string path = package.lexically_normal().string();
    if (const char* old = std::getenv("PYTHONPATH"); old && *old) path += std::string(":") + old;
    ::setenv("PYTHONPATH", path.c_str(), 1);
  }
#endif
}

int runTuner(const std::string& command, std::vector<std::string> args) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path tuner = fs::read_symlink("/proc/self/exe", ec).parent_path() / "cdcr-tune";
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  holdStopSignalsForExec();  // a Ctrl-C from here on reaches cdcr-tune's handler
  if (!ec) ::execv(tuner.c_str(), argv.data());
  releaseStopSignals();
  std::cerr << fmt::format("cdcr: {}: cannot run {} (it is installed next to cdcr)\n", command, tuner.string());
  return static_cast<int>(kFailure);
}

}  // namespace cdcr::cli
