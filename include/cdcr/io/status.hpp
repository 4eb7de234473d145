// The words the result files use for the library's statuses.
#pragma once

#include <string>

#include "cdcr/simulation/metrics.hpp"
#include "cdcr/statics/equilibrium.hpp"
#include "cdcr/tuning/optimizer.hpp"

namespace cdcr::io {

/// "ok", "diverged", "failed", "interrupted".
std::string toString(RunStatus status);
/// "ok", "not_converged", "unstable", "multiple".
std::string toString(SweepStatus status);
/// "generations", "evaluations", "wall_time", "interrupted".
std::string toString(tuning::StopReason reason);

}  // namespace cdcr::io
