// Statics (paper Sec. 5.3): equilibria K(q) = Q of the robot under constant cable tensions.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdcr/model/data.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr {

struct EquilibriumOptions {
  /// accept when max_k |K_k(q) - Q_k| <= tolerance * max(1, max_k |Q_k|) [N m]: absolute for
  /// the paper's loads (|Q| < 1 N m), relative for heavier ones where round-off alone exceeds it
  double tolerance = 1e-12;
  int max_iterations = 100;  ///< Newton iterations
};

struct Equilibrium {
  Eigen::VectorXd q;      ///< equilibrium angles [rad]
  double residual = 0.0;  ///< max_k |K_k(q) - Q_k| [N m]
  int iterations = 0;
  bool converged = false;
  bool stable = false;  ///< the tangent stiffness dK/dq is positive definite there
};

/// Newton's method with a backtracking line search on |K(q) - Q|^2, using the analytic
/// tangent stiffness dK/dq (computeStiffnessMatrix); where dK/dq is not positive definite
/// the step is regularised (Levenberg) so that it still descends. Starts from `guess`.
Equilibrium solveEquilibrium(const Robot& robot, Data& data, const Eigen::VectorXd& Q, const Eigen::VectorXd& guess,
                             const EquilibriumOptions& options = {});

/// How a sweep point's equilibrium was judged. The files say "ok", "not_converged",
/// "unstable", "multiple" (io/status.hpp).
enum class SweepStatus {
  Ok,
  NotConverged,  ///< Newton did not meet the tolerance
  OutOfRange,    ///< some |theta_k| >= 2 l_k / d_k: a cable length would be negative (model_range.hpp)
  Unstable,      ///< dK/dq is not positive definite there
  Multiple,      ///< a solve from the upright pose found a different equilibrium: not unique
};

class Plant;
/// The same Newton method on any model through the plant interface, with a dead tip load
/// f [N, base frame]: K(q) - J_tip^T f = Q; tolerance relative to max(1, |Q|, |f| l).
Equilibrium solveEquilibrium(Plant& plant, const Eigen::VectorXd& Q, const Eigen::Vector3d& tip_force, const Eigen::VectorXd& guess,
                             const EquilibriumOptions& options = {});

/// The module torques that hold a robot at rest with given module bending angles.
struct HoldingTorques {
  Eigen::VectorXd tau;    ///< module torques (N) [N m]: the generalized force A^T tau on the plant
  Eigen::VectorXd q;      ///< the equilibrium in the model's coordinates [rad]
  double residual = 0.0;  ///< max |K(q) - A^T tau|, |A q - theta| of the last iterate
  int iterations = 0;
  bool converged = false;
};

/// The torques tau with K(q) = A^T tau at a pose q with module angles A q = theta (A: the
/// plant's angleMatrix): the Lagrange multipliers of  min U(q)  subject to  A q = theta.
/// Newton's method on that KKT system with the analytic stiffness, from the uniform-arc pose
/// coordinatesOf(theta). For cc (A = I) it is K(theta) itself, with no iteration. This is the
/// static feedforward of the closed loops.
HoldingTorques holdingTorques(Plant& plant, const Eigen::VectorXd& theta, const EquilibriumOptions& options = {});

/// One point of a tension sweep.
struct SweepPoint {
  double tension = 0.0;     ///< tension on every swept cable [N]
  Equilibrium equilibrium;  ///< continued from the previous point (the physical branch); q in the model's coordinates
  Eigen::VectorXd theta;    ///< the module bending angles at the equilibrium (N) [rad]
  Eigen::VectorXd twist;    ///< cosserat: each module's twist, the integral of its torsional curvature (N) [rad]; else empty
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< robot tip [m]
  SweepStatus status = SweepStatus::Ok;
};

/// Sweeps the tension of the cables `cables` (0-based indices, all at the same value)
/// over `tensions`, from the upright pose, continuing each solution from the last, on the
/// robot's model, with an optional constant dead load `tip_force` [N, base frame] at the tip.
/// For the cosserat model the solve is the rod's shooting (models/cosserat.hpp), continued along
/// the sweep; equilibrium.q is then empty and `twist` holds the modules' twists.
std::vector<SweepPoint> staticSweep(const Robot& robot, const std::vector<int>& cables, const std::vector<double>& tensions,
                                    const EquilibriumOptions& options = {}, const Eigen::Vector3d& tip_force = Eigen::Vector3d::Zero());

}  // namespace cdcr
