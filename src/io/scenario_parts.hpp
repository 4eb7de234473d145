// Internal: the parts of a scenario file that other files (tracking files) share, parsed
// with the same strict checks and located messages (docs/scenario-file.md).
#pragma once

#include <Eigen/Core>

#include "cdcr/control/controller.hpp"
#include "cdcr/integration/integrator.hpp"
#include "cdcr/model/robot.hpp"
#include "yaml_util.hpp"

namespace cdcr::io::detail {

/// `parent[key]` as n numbers (one per module) at `path`.key, zeros if absent.
Eigen::VectorXd vectorOr(const Ctx& ctx, const YAML::Node& parent, const char* key, const std::string& path, int n);

/// The top-level `model:` of a scenario or tracking file, if present: the model `robot` runs
/// (over its robot file's own choice), validated, errors located at the key.
void applyModelKey(const Ctx& ctx, const YAML::Node& root, Robot& robot);

/// The `integrator` block on top of `base`.
IntegratorOptions parseIntegrator(const Ctx& ctx, const YAML::Node& ig, IntegratorOptions base);

/// The `controller` block (preset, gains, derivative_on, limits, feedforward, allocation,
/// sampled mode) for n modules; not yet validated.
ControllerSpec parseController(const Ctx& ctx, const YAML::Node& c, int n);

}  // namespace cdcr::io::detail
