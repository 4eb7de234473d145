// The words the result files use for the library's statuses.
#pragma once

#include <string>

#include "cdcr/simulation/metrics.hpp"

namespace cdcr::io {

/// "ok", "diverged", "failed", "interrupted".
std::string toString(RunStatus status);

}  // namespace cdcr::io
