// Internal: the shape of one module in its own base frame, a function of its bending angle.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "cdcr/kinematics/arc_functions.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr::detail {

/// Throws std::invalid_argument "<what>: expected <expected> values (one per module), got <got>".
void checkSize(const char* what, Eigen::Index got, int expected);

/// (sin phi, cos phi) of a bending-plane angle, exact at multiples of 90 deg (to within
/// 1e-12 rad): the crossed planes of the paper's robot are then exactly orthogonal in
/// floating point, so symmetric motions stay exactly symmetric (cos(pi/2) would be 6e-17).
struct PlaneSinCos {
  double s, c;
};
inline PlaneSinCos planeSinCos(double phi) {
  constexpr double quarter = 1.5707963267948966;  // pi/2
  phi = std::remainder(phi, 4.0 * quarter);       // into [-pi, pi]: exact, and the cast below is safe
  const double r = phi / quarter, n = std::nearbyint(r);
  if (std::abs(r - n) * quarter < 1e-12) {
    switch (static_cast<long long>(n) & 3) {  // two's complement: -1 & 3 == 3
      case 0: return {0.0, 1.0};
      case 1: return {1.0, 0.0};
      case 2: return {0.0, -1.0};
      default: return {-1.0, 0.0};
    }
  }
  return {std::sin(phi), std::cos(phi)};
}

/// Rotation by the angle with sine s and cosine c about the unit axis a (Rodrigues).
inline Eigen::Matrix3d axisRotation(const Eigen::Vector3d& a, double s, double c) {
  // c I + s [a]x + (1 - c) a a^T, entry by entry.
  const double t = 1.0 - c, x = a.x(), y = a.y(), z = a.z();
  Eigen::Matrix3d R;
  R << c + t * x * x, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, c + t * y * y, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, c + t * z * z;
  return R;
}

/// Module k in its base frame, with derivatives with respect to theta_k.
struct ModuleGeometry {
  Eigen::Vector3d axis;                 ///< bending axis Rz(phi) y [-]
  Eigen::Matrix3d tip_rotation;         ///< R_k,lcl(l), Eq. (2)
  Eigen::Matrix3d mid_rotation;         ///< R_k,lcl(l/2)
  Eigen::Vector3d tip, tip_d1, tip_d2;  ///< r_k,lcl(l), Eqs. (3)-(4), and d/dtheta, d2/dtheta2 [m, m/rad, m/rad^2]
  Eigen::Vector3d com, com_d1, com_d2;  ///< (1/l) int_0^l r_k,lcl ds, Eq. (8), and derivatives
};

ModuleGeometry moduleGeometry(const Module& mod, double theta);
/// The same with the plane's (sin, cos) given.
ModuleGeometry moduleGeometry(const Module& mod, double theta, PlaneSinCos plane);

/// A point at arc length s of module k in its base frame.
struct ArcPoint {
  Eigen::Vector3d axis;         ///< bending axis [-]
  Eigen::Vector3d position;     ///< r_k,lcl(s) [m]
  Eigen::Vector3d position_d1;  ///< d r_k,lcl(s) / d theta_k [m/rad]
  Eigen::Matrix3d rotation;     ///< R_k,lcl(s)
};

inline ArcPoint arcPoint(const Module& mod, double theta, double s) {
  ArcPoint p;
  const auto [sphi, cphi] = planeSinCos(mod.plane_angle);
  p.axis = Eigen::Vector3d(-sphi, cphi, 0.0);
  const double alpha = theta * s / mod.length;  // theta_k,s = s theta_k / l
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const arc::ArcFunctions a = arc::arcFunctions(alpha, sa, ca);
  // r_lcl(s) = s [f1(alpha), f0(alpha)] in the bending plane; d/dtheta = (s^2/l) [f1', f0'].
  p.position = Eigen::Vector3d(s * a.f1.v * cphi, s * a.f1.v * sphi, s * a.f0.v);
  const double k = s * s / mod.length;
  p.position_d1 = Eigen::Vector3d(k * a.f1.d1 * cphi, k * a.f1.d1 * sphi, k * a.f0.d1);
  p.rotation = axisRotation(p.axis, sa, ca);
  return p;
}

}  // namespace cdcr::detail
