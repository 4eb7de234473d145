// The plant interface: the mechanics of a robot as the simulators, the statics and the
// controllers see them, whatever the model (cc, pcc, ...).
//
// A plant has its own coordinates q (nq of them: N for cc, the N n segment angles for pcc)
// and the same measured outputs for every model: the module bending angles theta_k (the
// angle between the tangents at module k's base and tip, in its bending plane), the module
// end points, the cable lengths, and T and U. Inputs are cable tensions F (2N values [N]),
// which act through Q = B F with the constant input matrix B = -(dL/dq)^T.
//
// A Plant owns its workspace: use one per thread (clone() gives another).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr {

/// What a coordinate deforms: bending in its module's plane (cc, pcc and the strain rod's
/// theta), bending out of it, or twist about the backbone (the strain rod's alpha and psi).
enum class Deformation { in_plane, out_of_plane, twist };
/// "in-plane", "out-of-plane", "torsion".
const char* deformationName(Deformation d);

class Plant {
 public:
  using Vec = Eigen::Ref<const Eigen::VectorXd>;
  using VecOut = Eigen::Ref<Eigen::VectorXd>;

  virtual ~Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// A plant of the same robot with a workspace of its own.
  virtual std::unique_ptr<Plant> clone() const = 0;

  const Robot& robot() const { return robot_; }
  /// Number of coordinates q.
  virtual int nq() const = 0;
  int nmodules() const { return robot_.nq(); }
  int ncables() const { return robot_.ncables(); }
  /// "cc", "pcc".
  virtual const char* modelName() const = 0;
  /// The module (0-based) that coordinate i belongs to.
  virtual int moduleOf(int i) const = 0;
  /// What coordinate i deforms.
  virtual Deformation deformationOf(int /*i*/) const { return Deformation::in_plane; }
  /// Column names of the coordinates in result tables: theta<k> when they are the module
  /// angles (cc), else q<k>_<j> (module k, its j-th coordinate, both 1-based) [rad].
  std::vector<std::string> stateColumns() const;

  // --- outputs ---------------------------------------------------------------------------
  /// theta_k of every module (N) [rad].
  virtual void moduleAngles(Vec q, VecOut theta) const = 0;
  /// The module angles are linear in the coordinates for every model: theta = A q, with the
  /// constant N x nq matrix A (identity for cc; for pcc, row k sums module k's segment angles).
  /// The cables act through the module angles alone, B = A^T B_cc, so a module torque tau
  /// [N m] (the controllers' and the allocator's currency) is the generalized force A^T tau.
  const Eigen::MatrixXd& angleMatrix() const { return angle_matrix_; }
  /// d theta_k / dt (N) [rad/s].
  virtual void moduleRates(Vec q, Vec qd, VecOut dtheta) const = 0;
  /// The coordinates of the pose in which every module is one constant-curvature arc of
  /// angle theta_k (initial states are given this way) [rad].
  virtual Eigen::VectorXd coordinatesOf(const Eigen::VectorXd& theta) const = 0;
  /// The same map for rates: coordinates' rates of a uniform bending rate dtheta_k [rad/s].
  virtual Eigen::VectorXd ratesOf(const Eigen::VectorXd& dtheta) const = 0;
  /// End point of every module (N) and, for k = N - 1, the robot's tip [m].
  virtual void moduleEnds(Vec q, std::vector<Eigen::Vector3d>& points) = 0;
  /// The robot's tip [m].
  virtual Eigen::Vector3d tipPosition(Vec q) = 0;
  /// The backbone frames at arc lengths s [m] from the base of module k (0-based): positions
  /// [m] and rotations (z axis the tangent; for every model the frame of the arc it lies on).
  virtual void backbonePoints(Vec q, int k, const std::vector<double>& s, std::vector<Eigen::Vector3d>& p,
                              std::vector<Eigen::Matrix3d>& R) = 0;

  // --- mechanics -------------------------------------------------------------------------
  /// qdd = M^-1 (Q - c - K - D qd) [rad/s^2].
  virtual const Eigen::VectorXd& forwardDynamics(Vec q, Vec qd, Vec Q) = 0;
  /// M(q), nq x nq.
  virtual const Eigen::MatrixXd& massMatrix(Vec q) = 0;
  /// c(q, qd) = C(q, qd) qd: Coriolis and centripetal forces [N m].
  virtual const Eigen::VectorXd& coriolisForces(Vec q, Vec qd) = 0;
  /// K(q) = dU/dq, with a dead load f [N, base frame] at the robot's tip (K gains -J_tip^T f).
  virtual const Eigen::VectorXd& potentialForces(Vec q, const Eigen::Vector3d& tip_force) = 0;
  /// dK/dq with the same tip load (symmetric).
  virtual const Eigen::MatrixXd& stiffnessMatrix(Vec q, const Eigen::Vector3d& tip_force) = 0;
  /// B = -(dL/dq)^T (nq x 2N): Q = B F [m/rad].
  const Eigen::MatrixXd& inputMatrix() const { return input_matrix_; }
  /// Cable lengths (2N) [m].
  virtual void cableLengths(Vec q, VecOut L) const = 0;
  /// Kinetic and potential energy [J].
  virtual double kineticEnergy(Vec q, Vec qd) = 0;
  virtual double potentialEnergy(Vec q) = 0;
  /// Whether the model dissipates (a damping coefficient > 0).
  bool damped() const;
  /// Empty if q lies in the model's range, where every cable keeps a positive length in every
  /// piece of the backbone the model bends as one arc (cc: |theta_k| < 2 l_k / d_k, module k's
  /// cables in module k; pcc: every segment, every cable through it, docs/models.md); else a
  /// message naming the first coordinate outside, "<name> = <value> rad <verb> the model's range (...)".
  virtual std::string outsideRange(Vec q, std::string_view verb = "is outside") const = 0;

 protected:
  explicit Plant(Robot robot) : robot_(std::move(robot)) {}
  Robot robot_;
  Eigen::MatrixXd input_matrix_;
  Eigen::MatrixXd angle_matrix_;
};

/// The plant of `robot.model` (validates the robot; throws InvalidParameter naming the key).
std::unique_ptr<Plant> makePlant(const Robot& robot);

}  // namespace cdcr
