// Natural modes: the small oscillations of the unforced, undamped robot about a pose,
//     K_q v = w^2 M v,   K_q = dK/dq (the tangent stiffness), M the mass matrix (Eq. 14),
// a generalized symmetric eigenproblem. About the upright pose of the paper's robot the
// modules decouple; docs/model.md, "Numbers for the paper's robot", gives the closed forms.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cdcr/model/robot.hpp"
#include "cdcr/plant/plant.hpp"

namespace cdcr {

/// One natural mode.
struct NaturalMode {
  double omega_squared = 0.0;  ///< w^2 [rad^2/s^2]; <= 0: unstable (gravity exceeds the stiffness)
  double omega = 0.0;          ///< w = sqrt(w^2) [rad/s]; NaN when unstable
  double frequency = 0.0;      ///< w / (2 pi) [Hz]; NaN when unstable
  Eigen::VectorXd shape;       ///< mode shape over the model's coordinates (the bending angles for cc,
                               ///< the segment angles for pcc), unit Euclidean norm [-]
  int dominant_module = 0;     ///< the module (0-based) with the largest |shape| entry
  /// The deformation that stores the largest part of the mode's strain energy (v_d^T K_dd v_d
  /// over its coordinates d): bending in the modules' planes for cc and pcc; for the strain rod
  /// also bending out of them, or twist.
  Deformation deformation = Deformation::in_plane;
};

/// The natural modes of the robot's model (plant/plant.hpp) about the pose q in the model's
/// coordinates (default: upright, q = 0), ascending in w^2. The linearisation holds at an
/// equilibrium under constant generalized forces (q = 0 unforced).
std::vector<NaturalMode> naturalModes(const Robot& robot);
std::vector<NaturalMode> naturalModes(const Robot& robot, const Eigen::VectorXd& q);

}  // namespace cdcr
