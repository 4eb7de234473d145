#include "cli_util.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <vector>

#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/model/presets.hpp"

namespace cdcr::cli {

std::string warningCount(const std::vector<std::string>& warnings) {
  if (warnings.empty()) return "";
  return fmt::format(" with {} warning{}", warnings.size(), warnings.size() == 1 ? "" : "s");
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
    const char* end = item.data() + item.size();
    const char* begin = item.data() + (item.size() > 1 && item[0] == '+' && item[1] != '-' ? 1 : 0);  // from_chars takes no '+'
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (item.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
      throw UsageError(fmt::format("{}: '{}' is not a finite number (in '{}')", flag, item, text));
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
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
    if (index < 0)
      throw UsageError(fmt::format("{}: '{}' is not a cable of this robot (1_1 .. {}_2)", flag, item, ncables / 2));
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

}  // namespace cdcr::cli
