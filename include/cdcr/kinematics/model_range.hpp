// The range of the constant-curvature cable model: module k's inner cable has the length
// l_k - |theta_k| d_k / 2 (cable_lengths), which must stay positive, so the model holds for
// |theta_k| < 2 l_k / d_k. Beyond it the equations still give numbers, but of no robot.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "cdcr/model/robot.hpp"

namespace cdcr {

/// 2 l_k / d_k [rad]: the largest |theta_k| of module k (0-based) the model describes.
double modelRange(const Robot& robot, int k);

/// Empty if every |theta_k| < 2 l_k / d_k (and finite); else a message naming the first
/// module outside: "theta1 = 12.65 rad is outside the model's range (|theta| < 2 l/d = 8.4 rad)".
/// `verb` replaces "is outside" (the closed loops say "left").
std::string outsideModelRange(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, std::string_view verb = "is outside");

}  // namespace cdcr
