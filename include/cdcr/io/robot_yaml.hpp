// Robot description files (YAML). Schema, units and an example: docs/robot-file.md.
//
// Unknown keys are errors, not ignored; every error is an InvalidParameter whose message
// starts with "<source>:<line>: <key path>:" and names the offending value. The result
// has passed Robot::validate().
#pragma once

#include <string>

#include "cdcr/model/robot.hpp"

namespace YAML {
class Node;
}

namespace cdcr::io {

/// Loads and validates a robot file.
Robot loadRobotFile(const std::string& path);

/// Parses and validates a robot from YAML text; `source` names it in error messages.
Robot parseRobotYaml(const std::string& text, const std::string& source = "<string>");

/// Parses and validates a robot from a YAML mapping found at `key_path` of `source`
/// (for robots given inline inside other files).
Robot robotFromYaml(const YAML::Node& node, const std::string& source, const std::string& key_path);

/// A `model:` mapping ({type: cc|pcc, segments: n, mass_distribution: uniform|sheets|auto}) applied
/// over `spec`; errors name `path`.
ModelSpec modelFromYaml(const YAML::Node& node, const std::string& source, const std::string& path, ModelSpec spec);

/// The robot as a YAML robot file (every field explicit, SI, round-trips exactly).
std::string robotToYaml(const Robot& robot);

}  // namespace cdcr::io
