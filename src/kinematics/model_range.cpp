#include "cdcr/kinematics/model_range.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cdcr {

double modelRange(const Robot& robot, int k) { return 2.0 * robot.modules[k].length / robot.modules[k].cable_distance; }

std::string outsideModelRange(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, std::string_view verb) {
  for (int k = 0; k < robot.nq() && k < q.size(); ++k) {
    const double range = modelRange(robot, k);
    if (!(std::abs(q[k]) < range))
      return fmt::format("theta{} = {:.4g} rad {} the model's range (|theta| < 2 l/d = {:.4g} rad)", k + 1, q[k], verb, range);
  }
  return {};
}

}  // namespace cdcr
