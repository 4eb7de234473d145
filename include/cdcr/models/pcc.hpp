// The piecewise-constant-curvature (pcc) model: every module is n sub-segments, each a
// constant-curvature arc with its own bending angle in the module's plane, carrying a
// distribution of rigid bodies (point masses with rotary inertia) along its arc.
//
// Derivation and conventions: docs/models.md ("The pcc model"). In short, with S = sum_k n_k
// segments and the coordinates q = (theta_1 ... theta_S) (segment bending angles, base to tip):
//
//   kinematics  segment j of module k has length h_j = l_k / n_k, bends about the axis
//               w_j = R_j Rz(phi_k) y; its point at arc fraction sigma is
//               x(sigma) = p_j + sigma h_j (f1(sigma theta_j) e_j + f0(sigma theta_j) z_j),
//               with e_j = R_j Rz(phi_k) x, z_j = R_j z (the arc functions of arc_functions.hpp:
//               exact and smooth at theta_j = 0), and the frame R(sigma) = Rot(w_j, sigma theta_j) R_j
//               (the constant-curvature map of the cc model applied per segment);
//   kinetic     T = 1/2 sum_b [ m_b |v_b|^2 + omega_b^T I_b omega_b ]   over the bodies b;
//   potential   U = - sum_b m_b g^T x_b + sum_j (E I_k / 2 h_j) theta_j^2;
//   damping     -d_j dtheta_j with d_j = c_k l_k / h_j (the module's c_k spread per unit length:
//               the same dissipation as the cc model for a uniform bend);
//   cables      arc-offset routing: cable (k, i) through modules 1..k at offset +-(d_k/2) along
//               module k's bending direction, L = sum_j [h_j -+ (d_k/2) cos(phi_k - phi_mod(j)) theta_j]
//               (the length of the curve parallel to the backbone), so dL/dq is constant and
//               Q = -(dL/dq)^T F.
//
// M, c, K and dK/dq are analytic (no finite differences): M and dK/dq in O(S^2) from the
// composite quantities of the bodies distal of each segment, c and K in O(S) by Kane's form
// (the recursion of velocity-product accelerations). See docs/models.md for the formulas.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr {

/// One constant-curvature sub-segment of a pcc model.
struct PccSegment {
  int module = 0;            ///< 0-based module the segment belongs to
  double length = 0.0;       ///< h_j [m]
  double plane_angle = 0.0;  ///< phi of its module [rad]
  double stiffness = 0.0;    ///< E I / h_j [N m/rad]
  double damping = 0.0;      ///< d_j = c_k l_k / h_j [N m s/rad]
};

/// A rigid body riding on a segment's arc.
struct PccBody {
  int segment = 0;                   ///< segment it is attached to
  double sigma = 0.0;                ///< arc fraction of its position in the segment, in [0, 1] [-]
  double mass = 0.0;                 ///< [kg]
  Eigen::Vector3d inertia{0, 0, 0};  ///< principal inertia (I_x, I_y, I_z) in the arc frame R(sigma)
                                     ///< at its position [kg m^2]
  bool sheet = false;                ///< a sheet (true) or a quadrature point of the strip (false)
};

/// The pcc model built from a robot description: segments, bodies and cable map (immutable).
class PccModel {
 public:
  /// Builds the model of `robot` with `robot.model.segments` sub-segments per module and the
  /// mass distribution `robot.model.mass_distribution`. Throws InvalidParameter naming the key.
  explicit PccModel(const Robot& robot);

  int nq() const { return static_cast<int>(segments_.size()); }  ///< S, the number of coordinates
  int nmodules() const { return nmodules_; }                     ///< N
  int ncables() const { return 2 * nmodules_; }
  const std::vector<PccSegment>& segments() const { return segments_; }
  const std::vector<PccBody>& bodies() const { return bodies_; }  ///< sorted by segment
  /// Bodies of segment j are bodies()[bodyBegin(j) .. bodyBegin(j + 1)).
  int bodyBegin(int j) const { return body_begin_[static_cast<std::size_t>(j)]; }
  /// First segment of module k (0-based); firstSegment(N) = S.
  int firstSegment(int k) const { return first_segment_[static_cast<std::size_t>(k)]; }
  const Eigen::Vector3d& gravity() const { return gravity_; }
  /// dL/dq: 2N x S, constant (arc-offset routing) [m/rad].
  const Eigen::MatrixXd& cableJacobian() const { return cable_jacobian_; }
  /// Cable lengths at the straight pose, 2N [m].
  const Eigen::VectorXd& cableRestLengths() const { return cable_rest_; }
  /// The module bending angles theta_k = sum of the module's segment angles: N x S, 0/1 entries.
  const Eigen::MatrixXd& moduleMap() const { return module_map_; }

 private:
  std::vector<PccSegment> segments_;
  std::vector<PccBody> bodies_;
  std::vector<int> body_begin_;
  std::vector<int> first_segment_;
  int nmodules_ = 0;
  Eigen::Vector3d gravity_{0, 0, -9.81};
  Eigen::MatrixXd cable_jacobian_;
  Eigen::VectorXd cable_rest_;
  Eigen::MatrixXd module_map_;
};

/// Workspace of the pcc algorithms (no allocation after construction). Index j is a segment,
/// index b a body; vectors in the base frame, SI.
struct PccData {
  explicit PccData(const PccModel& model);

  // --- pccKinematics ------------------------------------------------------------------
  std::vector<Eigen::Vector3d> p;        ///< p_j: base point of segment j; p[S] is the robot tip [m]
  std::vector<Eigen::Matrix3d> R;        ///< R_j: base frame of segment j; R[S] the tip frame [-]
  std::vector<Eigen::Vector3d> e, z, w;  ///< bending direction, tangent and bending axis at segment j's base [-]
  std::vector<Eigen::Vector3d> u;        ///< u_j = d p_{j+1} / d theta_j (base fixed) [m/rad]
  std::vector<Eigen::Vector3d> ud;       ///< d u_j / d theta_j [m/rad^2]
  std::vector<Eigen::Vector3d> x;        ///< body position [m]
  std::vector<Eigen::Matrix3d> Rb;       ///< body frame R(sigma) [-]
  std::vector<Eigen::Matrix3d> Ib;       ///< body inertia in the base frame [kg m^2]
  std::vector<Eigen::Vector3d> a;        ///< d x_b / d theta_j of its own segment (base fixed) [m/rad]
  std::vector<Eigen::Vector3d> ad;       ///< d^2 x_b / d theta_j^2 [m/rad^2]

  // --- results --------------------------------------------------------------------------
  Eigen::MatrixXd M;    ///< mass matrix, S x S [kg m^2/rad^2]
  Eigen::VectorXd c;    ///< Coriolis and centripetal terms C(q, qd) qd [N m]
  Eigen::VectorXd K;    ///< dU/dq, gravity + elasticity (+ a tip load's -J^T f) [N m]
  Eigen::MatrixXd dK;   ///< d^2U/dq^2, the tangent stiffness, S x S [N m/rad]
  Eigen::VectorXd tau;  ///< scratch [N m]
  Eigen::VectorXd qdd;  ///< pccForwardDynamics result [rad/s^2]
  Eigen::LLT<Eigen::MatrixXd> llt;

  // --- scratch ----------------------------------------------------------------------------
  std::vector<Eigen::Vector3d> F_lin, F_ang;                     ///< per segment: momentum of the bodies moved by theta_j
  std::vector<Eigen::Vector3d> v_seg, om_seg, acc_seg, alp_seg;  ///< segment base velocity / acceleration at qdd = 0
  std::vector<Eigen::Vector3d> xd, om;                           ///< body velocity and angular velocity
};

/// Positions, frames and arc derivatives of every segment and body at q (S values).
void pccKinematics(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q);

/// M(q) into data.M (after pccKinematics at the same q is not needed: it is called).
const Eigen::MatrixXd& pccMassMatrix(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q);

/// The backbone frame at arc length s [m] from the base of module k (0-based), after
/// pccKinematics at the same q: position p [m] and rotation R (its z axis the tangent).
void pccBackbonePoint(const PccModel& model, const PccData& data, Eigen::Ref<const Eigen::VectorXd> q, int k, double s, Eigen::Vector3d& p,
                      Eigen::Matrix3d& R);

/// c(q, qd) into data.c; also fills data.xd, data.om (body velocities).
const Eigen::VectorXd& pccCoriolis(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                   Eigen::Ref<const Eigen::VectorXd> qd);

/// K(q) = dU/dq into data.K. `tip_force` [N, base frame] is a dead load at the robot's tip,
/// whose potential -f . p_tip is included (K gains -J_tip^T f).
const Eigen::VectorXd& pccPotentialForces(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                          const Eigen::Vector3d& tip_force = Eigen::Vector3d::Zero());

/// dK/dq (symmetric) into data.dK, with the same optional dead tip load.
const Eigen::MatrixXd& pccStiffnessMatrix(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                          const Eigen::Vector3d& tip_force = Eigen::Vector3d::Zero());

/// qdd = M^-1 (Q - c - K - D qd) into data.qdd; Q the generalized forces [N m].
const Eigen::VectorXd& pccForwardDynamics(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                          Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> Q);

/// Kinetic energy [J], computed from the body velocities (not from M).
double pccKineticEnergy(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q, Eigen::Ref<const Eigen::VectorXd> qd);
/// Potential energy (gravity, zero at the base, + elasticity) [J].
double pccPotentialEnergy(const PccModel& model, PccData& data, Eigen::Ref<const Eigen::VectorXd> q);

/// Generalized force of cable tensions F (2N) [N] -> Q (S) [N m].
Eigen::VectorXd pccGeneralizedForce(const PccModel& model, Eigen::Ref<const Eigen::VectorXd> F);
/// Cable lengths (2N) [m].
Eigen::VectorXd pccCableLengths(const PccModel& model, Eigen::Ref<const Eigen::VectorXd> q);
/// Tip Jacobian d p_tip / dq, 3 x S [m/rad] (needs pccKinematics at q).
Eigen::Matrix3Xd pccTipJacobian(const PccModel& model, const PccData& data);

}  // namespace cdcr
