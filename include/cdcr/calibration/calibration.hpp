// Calibration of the static model against measured tip positions (the paper's Sec. 5.3
// bench: cable tensions applied by hand, tip measured by a 3D measuring arm).
//
// Each measurement i gives tensions F_i and a measured tip p_i. The model predicts
//   p_i(theta) = tip(q_i(theta)) + offset,   K(q_i; theta) = Q(F_i)   (equilibrium)
// and the fit minimises sum_i |p_i(theta) - p_i|^2 over the chosen parameters theta by
// Levenberg-Marquardt (Eigen's MINPACK port), with the exact Jacobian from implicit
// differentiation of the equilibrium: dq/dtheta = -(dK/dq)^-1 dK/dtheta.
// Uncertainty: covariance s^2 (J^T J)^-1 with s^2 = RSS / (3 m - p).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr {

/// One bench measurement.
struct TipMeasurement {
  Eigen::VectorXd tensions;  ///< 2N cable tensions [N]
  Eigen::Vector3d tip;       ///< measured robot tip in the measurement frame [m]
};

/// Parameters that can be fitted, by name:
///   bending_stiffness      E I_b of every module (one shared value) [N m^2]
///   bending_stiffness<k>   E I_b of module k (1-based) [N m^2]
///   mass                   movable mass of every module (one shared value) [kg]
///   mass<k>                movable mass of module k [kg]
///   offset                 the measurement frame's offset of the base: 3 values x, y, z [m]
std::vector<std::string> calibrationParameterNames();

struct CalibrationResult {
  std::vector<std::string> names;  ///< one per fitted scalar (offset expands to offset_x, _y, _z)
  Eigen::VectorXd values;          ///< fitted values [SI]
  Eigen::VectorXd initial;         ///< starting values [SI]
  Eigen::VectorXd std_errors;      ///< 1-sigma uncertainty [SI]
  Eigen::MatrixXd covariance;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< fitted or fixed (zero) [m]
  Robot robot;                                       ///< the robot with the fitted parameters
  Eigen::MatrixXd residuals;                         ///< m x 3: predicted - measured tip [m]
  double rms = 0.0;                                  ///< sqrt(mean of squared residual components) [m]
  int evaluations = 0;
  bool converged = false;
  std::string message;
};

/// Fits `parameters` (names as above) starting from `robot`'s values. Throws
/// std::invalid_argument for an unknown name, too few measurements, or wrong sizes.
CalibrationResult calibrate(const Robot& robot, const std::vector<TipMeasurement>& data, const std::vector<std::string>& parameters);

}  // namespace cdcr
