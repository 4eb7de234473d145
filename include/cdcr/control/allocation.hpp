// Tension allocation: from controller outputs to non-negative cable tensions
// (docs/conventions.md, "Controller output and tensions").
//
// A controller's output for module k is a differential tension u_k [N] (the paper's Eq. 17
// with gains in N/rad), i.e. the generalized force tau_k = (d_k/2) u_k it asks for. The
// cables give Q = B F with B = -(dL/dq)^T (N x 2N), and they can only pull. Allocation solves
//     min_F |B F - tau|^2   subject to   F >= p          (p: pretension [N])
// as a non-negative least-squares problem in G = F - p (Lawson & Hanson 1974, the active-set
// NNLS; its solution is basic: for the paper's crossed planes exactly one cable of each pair
// rises above the pretension and F_k,1 - F_k,2 = u_k holds exactly). Tensions above the
// maximum F_max are then clipped to it and the step is reported as saturated.
#pragma once

#include <Eigen/Core>

#include "cdcr/model/robot.hpp"

namespace cdcr {

struct AllocationOptions {
  double pretension = 0.0;   ///< p: every cable carries at least this [N], >= 0
  double max_tension = 1e9;  ///< F_max: upper limit of every cable [N], > pretension
  void validate() const;     ///< throws std::invalid_argument naming the field
};

/// Precomputed matrices and scratch for one robot. When each module's cables load only that
/// module (the paper's crossed planes, one module) a call is closed form and allocates
/// nothing; a coupled routing solves an NNLS, which allocates its working matrices.
class TensionAllocator {
 public:
  TensionAllocator(const Robot& robot, const AllocationOptions& options);

  /// Tensions for the differential-tension command u (N values) [N] into F (2N values).
  /// Returns true if any tension was clipped at max_tension or the least-squares residual
  /// is not zero (the command is not realisable exactly): "saturated".
  bool allocate(const Eigen::VectorXd& u, Eigen::Ref<Eigen::VectorXd> F);

  /// The same from a desired generalized force tau (N values) [N m].
  bool allocateForce(const Eigen::VectorXd& tau, Eigen::Ref<Eigen::VectorXd> F);

  const Eigen::MatrixXd& B() const { return B_; }  ///< Q = B F
  const AllocationOptions& options() const { return opt_; }

 private:
  AllocationOptions opt_;
  Eigen::MatrixXd B_;                 // N x 2N
  Eigen::VectorXd half_d_;            // d_k / 2
  bool decoupled_ = false;            // each module's cables load only that module: closed form
  Eigen::VectorXd pretension_force_;  // B p: the generalized force of the pretension alone [N m]
  // NNLS workspace
  Eigen::VectorXd r_, tau_, g_, w_, z_;
  Eigen::MatrixXd Bp_;
  Eigen::VectorXi passive_;
};

/// Lawson-Hanson non-negative least squares: min |A x - b| subject to x >= 0, into x.
/// Returns the number of iterations. `A` is m x n, small and dense.
int nonNegativeLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& x);

}  // namespace cdcr
