#include "cdcr/model/limits.hpp"

#include <fmt/format.h>

#include "cdcr/model/robot.hpp"

namespace cdcr::limits {

void require(const std::string& key, double amount, double limit, const std::string& what) {
  if (amount <= limit) return;
  throw InvalidParameter(
      fmt::format("{}: {} is {:.6g}, above the limit of {:.6g} (docs/scenario-file.md, Limits)", key, what, amount, limit));
}

}  // namespace cdcr::limits
