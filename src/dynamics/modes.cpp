#include "cdcr/dynamics/modes.hpp"

#include <memory>

#include "cdcr/plant/plant.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>

#include "cdcr/dynamics/dynamics.hpp"

namespace cdcr {

std::vector<NaturalMode> naturalModes(const Robot& robot) { return naturalModes(robot, Eigen::VectorXd::Zero(makePlant(robot)->nq())); }

std::vector<NaturalMode> naturalModes(const Robot& robot, const Eigen::VectorXd& q) {
  const std::unique_ptr<Plant> plant = makePlant(robot);
  const int nq = plant->nq();
  if (q.size() != nq)
    throw InvalidParameter(fmt::format("q: expected {} values (the {} model's coordinates), got {}", nq, plant->modelName(), q.size()));
  const Eigen::MatrixXd M = plant->massMatrix(q);
  const Eigen::MatrixXd Kq = plant->stiffnessMatrix(q, Eigen::Vector3d::Zero());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kq, M);
  std::vector<NaturalMode> modes;
  for (int i = 0; i < nq; ++i) {
    NaturalMode m;
    m.omega_squared = es.eigenvalues()[i];
    const bool stable = m.omega_squared > 0;
    m.omega = stable ? std::sqrt(m.omega_squared) : std::numeric_limits<double>::quiet_NaN();
    m.frequency = stable ? m.omega / (2 * std::numbers::pi) : std::numeric_limits<double>::quiet_NaN();
    m.shape = es.eigenvectors().col(i).normalized();
    Eigen::Index dominant = 0;
    m.shape.cwiseAbs().maxCoeff(&dominant);
    m.dominant_module = plant->moduleOf(static_cast<int>(dominant));
    // Where the mode stores its strain energy: v_d^T K_dd v_d over the coordinates of each
    // deformation d (the coordinates' own share; the coupling terms between kinds left out).
    double share[3] = {0, 0, 0};
    for (int j = 0; j < nq; ++j)
      for (int l = 0; l < nq; ++l)
        if (plant->deformationOf(j) == plant->deformationOf(l))
          share[static_cast<int>(plant->deformationOf(j))] += m.shape(j) * Kq(j, l) * m.shape(l);
    for (Deformation d : {Deformation::out_of_plane, Deformation::twist})
      if (share[static_cast<int>(d)] > share[static_cast<int>(m.deformation)]) m.deformation = d;
    modes.push_back(m);
  }
  return modes;
}

}  // namespace cdcr
