// Statics of a tendon-driven Cosserat rod (the Kirchhoff rod: inextensible and unshearable),
// one rod through every module, with the strip's two bending stiffnesses and its torsional
// stiffness, and the cables as tendons at constant offsets from the backbone
// (Rucker & Webster 2011, IEEE T-RO 27(6), Sec. II-III; docs/models.md, "The Cosserat rod").
//
// With n(s), m(s) the force and moment that the rod and the tendons distal of s exert on the
// part proximal of s (about p(s), base frame), the equilibrium of the distal part gives
//     p' = R e3,   R' = R [u]x,   n' = -mu(s) g,   m' = -p' x n,
// with point weights at the sheets (n jumps by -m_i g across s_i). The tendons are internal
// to (n, m), so n(0) is the resultant of the external loads, known in advance; their tension
// enters the constitutive law of the rod's own moment, m = R K u + sum_i (R r_i) x tau_i t_i(u),
// t_i = R (e3 + u x r_i + r_i') / |e3 + u x r_i + r_i'| the tendon's direction, solved for u at
// every point; r_i(s) is the cable's route through the sheets' holes (model/cable_route.hpp),
// linear between two sheets, so that r_i' jumps at a hole where the route bends: there the
// cable pulls on the sheet, and u jumps.
// The unknown m(0) (3 values) is found by shooting: Newton's method on m(L) = M_tip.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cdcr/model/cable_route.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

/// Section properties of a module's backbone beyond the robot's in-plane bending stiffness.
struct CosseratSection {
  double bending_stiffness_out = 0.0;  ///< E I about the module's bending direction (out of its bending plane) [N m^2]
  double torsional_stiffness = 0.0;    ///< G J about the tangent [N m^2]
};

/// The section of a thin rectangular strip, `width` across and `thickness` thick in the module's
/// bending direction, of the module's in-plane E I: E = 12 E I / (w t^3), E I_out = E I (w/t)^2,
/// G = E / (2 (1 + poisson)), J = w t^3 (1 - 0.630 t/w) / 3 (Saint-Venant, thin rectangle).
CosseratSection stripSection(const Module& module, double width, double thickness, double poisson);

/// The sections the robot's modules give (Module::bending_stiffness_out, torsional_stiffness),
/// one per module: the cosserat model's, as the robot file describes it.
std::vector<CosseratSection> moduleSections(const Robot& robot);

struct CosseratOptions {
  int steps_per_module = 60;  ///< Runge-Kutta 4 steps per module, at least one between two sheets [-]
  double tolerance = 1e-11;   ///< accept when |m(L) - M_tip| <= tolerance * max(1, |loads| L) [N m]
  int max_iterations = 60;    ///< Newton iterations of the shooting
};

struct CosseratStatics {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;           ///< |m(L) - M_tip| [N m]
  std::vector<double> s;           ///< arc length of every stored point, base to tip [m]
  std::vector<int> module;         ///< the module (0-based) of every stored point
  std::vector<Eigen::Vector3d> p;  ///< backbone points [m]
  std::vector<Eigen::Matrix3d> R;  ///< material frames (z: the tangent) [-]
  Eigen::VectorXd theta;           ///< module bending angles in their planes (N) [rad]
  Eigen::VectorXd twist;           ///< module twists: the integral of the torsional curvature u_3 over each module (N) [rad]
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_moment = Eigen::Vector3d::Zero();  ///< m(0), the shooting's unknown [N m]
  /// The tension of every cable (columns, 2N) at every half step of the integration, base to
  /// tip (rows: 2 x steps + 1; row 2j is the point s[j]); 0 beyond a cable's anchor. With
  /// friction it falls (or rises) along the cable; the next point of a sweep starts from it [N].
  Eigen::MatrixXd tension;
};

/// The rod of a robot: its modules' lengths, planes, masses (strip and sheets), in-plane E I and
/// cable routes, and one CosseratSection per module.
class CosseratRod {
 public:
  CosseratRod(const Robot& robot, std::vector<CosseratSection> sections, CosseratOptions options = {});

  /// The equilibrium under cable tensions F (2N) [N], a dead force and a moment at the tip
  /// [N, N m, base frame], from the base moment `guess` (e.g. the last point of a sweep); if
  /// Newton's method fails from there, by continuation of the loads from zero (8, then 64 parts).
  /// A solve that still fails says so (converged false) with the last iterate's shape.
  ///
  /// With friction (Module::friction_coefficient) the result depends on the history: `previous`
  /// is the cables' tension profile of the last equilibrium (CosseratStatics::tension of the
  /// sweep's last point); without it the cables are pulled from slack (the loading branch).
  /// Where a cable can keep its previous tension within the friction band it sticks, elsewhere
  /// it slips (docs/models.md, "Cable friction").
  CosseratStatics solve(const Eigen::VectorXd& F, const Eigen::Vector3d& tip_force = Eigen::Vector3d::Zero(),
                        const Eigen::Vector3d& tip_moment = Eigen::Vector3d::Zero(), const Eigen::Vector3d& guess = Eigen::Vector3d::Zero(),
                        const Eigen::MatrixXd* previous = nullptr) const;

  /// Rows of CosseratStatics::tension (2 x steps + 1).
  int tensionPoints() const { return 2 * total_steps_ + 1; }
  /// Whether any module has friction: only then does a solve depend on `previous`.
  bool hasFriction() const { return has_friction_; }

  const Robot& robot() const { return robot_; }

 private:
  struct Interval {
    int module;
    double s0, s1;
    int steps;
    double weight_at_end;  // sheet mass at s1 [kg]
  };
  // Every cable's route on interval iv: r(s) = r0 + (s - s0) dr (body frame) [m, -], for the
  // cables that pass it (the others are left as they are).
  void routeOn(int iv, std::vector<Eigen::Vector3d>& r0, std::vector<Eigen::Vector3d>& dr) const;
  // The curvature u in module k where the rod's own moment in the body frame is b, the
  // tensions tau and the cables at offsets r with slopes dr: Newton's method on
  // K u + sum tau r x t(u) = b (t = (e3 + u x r + r') / |...|), from `start`, or without one
  // from the tendons' moment on the straight rod.
  Eigen::Vector3d curvatureAt(int k, const Eigen::Vector3d& b, const Eigen::VectorXd& tau, const std::vector<Eigen::Vector3d>& r,
                              const std::vector<Eigen::Vector3d>& dr, const Eigen::Vector3d* start) const;
  CosseratStatics solveFrom(const Eigen::VectorXd& F, const Eigen::Vector3d& tip_force, const Eigen::Vector3d& tip_moment,
                            const Eigen::Vector3d& guess, const Eigen::MatrixXd* previous) const;
  // Integrates from the base with m(0) = m0; fills `out` (if not null) and returns m(L).
  Eigen::Vector3d shoot(const Eigen::Vector3d& m0, const Eigen::VectorXd& F, const Eigen::Vector3d& n0, const Eigen::MatrixXd* previous,
                        CosseratStatics* out) const;

  Robot robot_;
  std::vector<CosseratSection> sections_;
  CosseratOptions options_;
  std::vector<Eigen::Matrix3d> K_, Kinv_;  // body-frame stiffness of every module
  std::vector<double> mu_;                 // strip mass per length of every module [kg/m]
  int ncables_ = 0;
  std::vector<CablePath> paths_;    // every cable's route
  std::vector<double> max_offset_;  // the largest |r| of every cable's route [m]
  std::vector<Interval> intervals_;
  double total_length_ = 0.0;
  std::vector<double> friction_;  // friction coefficient of every module [-]
  bool has_friction_ = false;
  int total_steps_ = 0;
};

}  // namespace cdcr
