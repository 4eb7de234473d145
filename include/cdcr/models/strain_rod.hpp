// The strain rod: the Kirchhoff rod of the cosserat model discretised in space for dynamics,
// with a constant strain in every sub-segment (the piecewise-constant-strain rod of Renda,
// Boyer, Dias & Seneviratne 2018, "Discrete Cosserat approach for multisection soft
// manipulator dynamics", IEEE T-RO 34(6), restricted to the inextensible, unshearable rod).
//
// It is the pcc model in three dimensions: the same sub-segments and rigid bodies (the strip's
// quadrature points and the sheets, PccModel), but every segment j has three coordinates, the
// rotation vector of its constant curvature, phi_j = h_j u_j = (alpha_j, theta_j, psi_j) in the
// strip's frame (x: the module's bending direction, y: the in-plane bending axis, z: the tangent):
//   alpha_j  bending out of the module's plane (about x), against E I_out,
//   theta_j  bending in the module's plane (about y), against E I: pcc's coordinate,
//   psi_j    twist about the tangent, against G J.
// With R_j the frame at segment j's base (pcc's convention: the module's strip frame is
// R_j Rz(phi_k)), the point at arc fraction sigma and its frame are
//   x(sigma) = p_j + sigma h_j R_j Rz(phi_k) V(sigma phi_j) e3,
//   R(sigma) = R_j Rz(phi_k) exp(sigma [phi_j]) Rz(-phi_k),
// exp the rotation of a rotation vector and V its left Jacobian, both exact and smooth at 0.
// Without alpha and psi this is pcc's kinematics exactly (tests/models/strain_rod_test.cpp).
//
// Cables: the tendon of module k at offset r (in segment j's strip frame) has the length
// h_j |e3 + u_j x r| along segment j (Rucker & Webster 2011); the model keeps its first
// order, h_j + (r x e3) . phi_j, which is exact for every bending (in and out of the plane)
// and misses only the second-order lengthening of a tendon wound into a helix by the twist
// psi (relative (psi r / h)^2 / 2). The cable map is then constant, as for cc and pcc. A
// routed cable (offsets r(s) changing from sheet to sheet, model/cable_route.hpp) keeps the
// same first order of h_j |e3 + u_j x r + r'|: its map has a torsion entry where the route
// winds about the backbone.
//
// Derivatives are exact: the kinematics is evaluated on second-order jets (value, first and
// second derivative along one direction of q), which give the Jacobians (one direction per
// coordinate), the velocity-product accelerations (the direction qd) and the Hessian of the
// potential (the directions e_i + e_j); no finite differences.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "cdcr/model/robot.hpp"
#include "cdcr/models/pcc.hpp"

namespace cdcr {

/// The strain rod built from a robot description (immutable): `robot.model.segments`
/// sub-segments per module, the pcc model's bodies, every module's bending_stiffness,
/// bending_stiffness_out and torsional_stiffness (the last two > 0, else InvalidParameter).
class StrainRodModel {
 public:
  explicit StrainRodModel(const Robot& robot);

  int nsegments() const { return pcc_.nq(); }
  int nq() const { return 3 * pcc_.nq(); }  ///< 3 S: (alpha, theta, psi) per segment
  int nmodules() const { return pcc_.nmodules(); }
  int ncables() const { return pcc_.ncables(); }
  /// The segments and bodies (positions on the arc, masses, inertias).
  const PccModel& pcc() const { return pcc_; }
  /// Elastic stiffness of every coordinate, (E I_out, E I, G J) / h_j [N m/rad].
  const Eigen::VectorXd& stiffness() const { return stiffness_; }
  /// Damping of every coordinate: the module's c_k l_k / h_j in the plane (as pcc), scaled by
  /// the stiffness ratio out of the plane and in torsion (Kelvin-Voigt) [N m s/rad].
  const Eigen::VectorXd& damping() const { return damping_; }
  /// dL/dq: 2N x 3S, constant [m/rad].
  const Eigen::MatrixXd& cableJacobian() const { return cable_jacobian_; }
  /// Cable lengths at the straight pose, 2N [m].
  const Eigen::VectorXd& cableRestLengths() const { return rest_lengths_; }
  /// theta_k = sum of module k's in-plane angles theta_j: N x 3S, 0/1 entries.
  const Eigen::MatrixXd& moduleMap() const { return module_map_; }
  const Eigen::Vector3d& gravity() const { return pcc_.gravity(); }

 private:
  PccModel pcc_;
  Eigen::VectorXd stiffness_, damping_;
  Eigen::MatrixXd cable_jacobian_, module_map_;
  Eigen::VectorXd rest_lengths_;
};

struct StrainRodScratch;  // the jets' chains and buffers (src/models/strain_rod.cpp)

/// Workspace of the strain rod's algorithms (allocated once). Vectors in the base frame, SI.
struct StrainRodData {
  explicit StrainRodData(const StrainRodModel& model);
  ~StrainRodData();
  StrainRodData(const StrainRodData&) = delete;
  StrainRodData& operator=(const StrainRodData&) = delete;

  std::vector<Eigen::Vector3d> p;   ///< base point of segment j; p[S] the tip [m]
  std::vector<Eigen::Matrix3d> R;   ///< base frame of segment j (pcc's convention); R[S] the tip's [-]
  std::vector<Eigen::Vector3d> x;   ///< body positions [m]
  std::vector<Eigen::Matrix3d> Rb;  ///< body frames [-]
  Eigen::MatrixXd Jv, Jw;           ///< per body 3 rows: d x_b / dq and the angular-velocity Jacobian (3B x 3S)
  Eigen::Matrix3Xd Jtip;            ///< d p_tip / dq (3 x 3S) [m/rad]
  Eigen::MatrixXd G;                ///< scratch: the weighted Jacobians (6B x 3S), M = G^T G

  Eigen::MatrixXd M;    ///< mass matrix [kg m^2/rad^2]
  Eigen::VectorXd c;    ///< C(q, qd) qd [N m]
  Eigen::VectorXd K;    ///< dU/dq (+ a tip load's -J^T f) [N m]
  Eigen::MatrixXd dK;   ///< d^2U/dq^2 [N m/rad]
  Eigen::VectorXd qdd;  ///< forward dynamics [rad/s^2]
  Eigen::LLT<Eigen::MatrixXd> llt;
  std::unique_ptr<StrainRodScratch> scratch;
};

/// Segment and body frames at q (3S values) into data.p, R, x, Rb.
void strainRodKinematics(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q);
/// Jacobians of every body and of the tip at q into data.Jv, Jw, Jtip (and the frames).
void strainRodJacobians(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q);
/// M(q) = sum_b m_b Jv_b^T Jv_b + Jw_b^T I_b Jw_b into data.M.
const Eigen::MatrixXd& strainRodMassMatrix(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q);
/// c(q, qd) = sum_b Jv_b^T m_b a_b + Jw_b^T (I_b alpha_b + omega_b x I_b omega_b), a_b and
/// alpha_b the accelerations at qdd = 0 (Kane), into data.c (after strainRodJacobians at q).
const Eigen::VectorXd& strainRodCoriolis(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                         Eigen::Ref<const Eigen::VectorXd> qd);
/// K(q) = dU/dq: gravity, elasticity, and a dead tip load f [N] (K gains -J_tip^T f).
const Eigen::VectorXd& strainRodPotentialForces(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                                const Eigen::Vector3d& tip_force = Eigen::Vector3d::Zero());
/// dK/dq (symmetric), with the same tip load.
const Eigen::MatrixXd& strainRodStiffnessMatrix(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                                const Eigen::Vector3d& tip_force = Eigen::Vector3d::Zero());
/// qdd = M^-1 (Q - c - K - D qd) into data.qdd.
const Eigen::VectorXd& strainRodForwardDynamics(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q,
                                                Eigen::Ref<const Eigen::VectorXd> qd, Eigen::Ref<const Eigen::VectorXd> Q);
/// Kinetic energy from the body velocities [J].
double strainRodKineticEnergy(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> qd);
/// Potential energy (gravity, zero at the base, + elasticity) [J].
double strainRodPotentialEnergy(const StrainRodModel& model, StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q);
/// Cable lengths (2N) [m].
Eigen::VectorXd strainRodCableLengths(const StrainRodModel& model, Eigen::Ref<const Eigen::VectorXd> q);
/// The backbone frame at arc length s [m] from the base of module k (after strainRodKinematics at q).
void strainRodBackbonePoint(const StrainRodModel& model, const StrainRodData& data, Eigen::Ref<const Eigen::VectorXd> q, int k, double s,
                            Eigen::Vector3d& p, Eigen::Matrix3d& R);

}  // namespace cdcr
