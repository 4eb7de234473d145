// Uses the installed cdcr::core: the package's version agrees with the header's, and a free
// swing of the paper's robot (module 1 released from 0.1 rad, no damping) keeps module 2
// exactly straight and conserves T + U. Exit 0 when all holds.
#include <cdcr/dynamics/dynamics.hpp>
#include <cdcr/model/presets.hpp>
#include <cdcr/simulation/simulate.hpp>
#include <cdcr/version.hpp>
#include <cmath>
#include <cstdio>
#include <string>

int main() {
  if (std::string(cdcr::kVersion) != CDCR_PACKAGE_VERSION) {
    std::printf("consumer: header version %s, package version %s\n", cdcr::kVersion, CDCR_PACKAGE_VERSION);
    return 1;
  }
  cdcr::Scenario sc;
  sc.name = "free_swing";
  sc.robot = cdcr::presets::dcmCdcr();
  sc.q0 = Eigen::Vector2d(0.1, 0.0);
  sc.qd0 = Eigen::Vector2d::Zero();
  sc.inputs.ncables = sc.robot.ncables();
  sc.duration = 0.2;
  sc.dt_out = 0.01;
  const cdcr::Trajectory tr = cdcr::simulate(sc);
  if (tr.integration.status != cdcr::IntegrationStatus::Ok || tr.t.size() != 21) {
    std::printf("consumer: the run failed: %s\n", tr.integration.message.c_str());
    return 1;
  }
  cdcr::Data data(sc.robot);
  auto energy = [&](Eigen::Index i) {
    const Eigen::VectorXd q = tr.q.row(i).transpose(), qd = tr.qd.row(i).transpose();
    return cdcr::kineticEnergy(sc.robot, data, q, qd) + cdcr::potentialEnergy(sc.robot, data, q);
  };
  const double e0 = energy(0), e1 = energy(tr.q.rows() - 1);
  double theta2 = 0;
  for (Eigen::Index i = 0; i < tr.q.rows(); ++i) theta2 = std::max(theta2, std::abs(tr.q(i, 1)));
  std::printf("consumer: cdcr %s, theta1(0.2 s) = %.6f rad, max |theta2| = %g rad, energy %.9g -> %.9g J\n", cdcr::kVersion,
              tr.q(tr.q.rows() - 1, 0), theta2, e0, e1);
  return theta2 == 0.0 && std::abs(e1 - e0) < 1e-7 * std::abs(e0) ? 0 : 1;
}
