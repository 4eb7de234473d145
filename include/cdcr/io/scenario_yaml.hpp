// Scenario files (YAML): one open-loop run. Schema, units and defaults: docs/scenario-file.md.
#pragma once

#include <string>
#include <vector>

#include <optional>

#include "cdcr/simulation/closed_loop.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace YAML {
class Node;
}

namespace cdcr::io {

/// A scenario file: always the plant part; the closed loop when it has `controller` and
/// `reference` blocks.
struct ScenarioFile {
  Scenario plant;
  std::optional<ClosedLoopScenario> closed_loop;
};

/// Loads an open- or closed-loop scenario file (overrides and errors as loadScenarioFile).
ScenarioFile loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
ScenarioFile parseScenarioFileYaml(const std::string& text, const std::string& source, const std::string& base_dir,
                                   const std::vector<std::string>& overrides = {});

/// Loads an open-loop scenario file (a closed-loop one is an error), first applying `overrides` ("key.path=value", value in YAML
/// syntax, e.g. "integrator.rtol=1e-8", "inputs[0].value=3", "initial.q=[0.1, 0]").
/// Relative file names inside (robot files, CSV inputs) are relative to the scenario's
/// folder. Every error is an InvalidParameter naming the source, line and key path.
Scenario loadScenarioFile(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from YAML text; `base_dir` resolves relative file names.
Scenario parseScenarioYaml(const std::string& text, const std::string& source, const std::string& base_dir,
                           const std::vector<std::string>& overrides = {});

/// Applies one "key.path=value" assignment to a YAML tree (creating missing mapping keys).
void applyOverride(YAML::Node& root, const std::string& assignment);

/// The robot given by a scenario's `robot` node: a preset name, {preset: NAME},
/// {file: PATH} or an inline robot mapping.
Robot robotFromScenarioNode(const YAML::Node& node, const std::string& source, const std::string& base_dir, const std::string& key_path);

}  // namespace cdcr::io
