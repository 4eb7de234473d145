// Uses the installed cdcr::core: the package's version agrees with the header's, and a free
// swing of the paper's robot (module 1 released from 0.1 rad, no damping) keeps module 2
// exactly straight and conserves T + U. The matrices the library allocates are read, copied,
// multiplied and freed here. Prints "... ok" and exits 0 when all holds, after every cdcr and
// Eigen object is gone (a consumer whose Eigen settings differ from the library's crashes in
// free() before that line).
#include <cdcr/dynamics/dynamics.hpp>
#include <cdcr/model/presets.hpp>
#include <cdcr/simulation/simulate.hpp>
#include <cdcr/version.hpp>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

bool freeSwing(std::string& report) {
  cdcr::Scenario sc;
  sc.name = "free_swing";
  sc.robot = cdcr::presets::dcmCdcr();
  sc.q0 = Eigen::Vector2d(0.1, 0.0);
  sc.qd0 = Eigen::Vector2d::Zero();
  sc.inputs.ncables = sc.robot.ncables();
  sc.duration = 0.2;
  sc.dt_out = 0.01;
  cdcr::Trajectory tr = cdcr::simulate(sc);
  if (tr.integration.status != cdcr::IntegrationStatus::Ok || tr.t.size() != 21) {
    report = "the run failed: " + tr.integration.message;
    return false;
  }
  cdcr::Data data(sc.robot);
  auto energy = [&](Eigen::Index i) {
    const Eigen::VectorXd q = tr.q.row(i).transpose(), qd = tr.qd.row(i).transpose();
    return cdcr::kineticEnergy(sc.robot, data, q, qd) + cdcr::potentialEnergy(sc.robot, data, q);
  };
  const double e0 = energy(0), e1 = energy(tr.q.rows() - 1);
  double theta2 = 0;
  for (Eigen::Index i = 0; i < tr.q.rows(); ++i) theta2 = std::max(theta2, std::abs(tr.q(i, 1)));
  // The library's storage, resized and multiplied in this file's Eigen code.
  const Eigen::MatrixXd gram = tr.q.transpose() * tr.q;
  tr.q.conservativeResize(tr.q.rows() + 1, Eigen::NoChange);
  tr.q.row(tr.q.rows() - 1).setZero();
  char line[256];
  std::snprintf(line, sizeof line, "theta1(0.2 s) = %.6f rad, max |theta2| = %g rad, energy %.9g -> %.9g J", tr.q(tr.q.rows() - 2, 0),
                theta2, e0, e1);
  report = line;
  return theta2 == 0.0 && gram(1, 1) == 0.0 && gram(0, 0) > 0 && std::abs(e1 - e0) < 1e-7 * std::abs(e0);
}

}  // namespace

int main() {
  if (std::string(cdcr::kVersion) != CDCR_PACKAGE_VERSION) {
    std::printf("consumer: header version %s, package version %s\n", cdcr::kVersion, CDCR_PACKAGE_VERSION);
    return 1;
  }
  std::string report;
  const bool ok = freeSwing(report);
#ifdef __AVX__
  const char* simd = "AVX";
#else
  const char* simd = "baseline";
#endif
  std::printf("consumer: cdcr %s, compiled for %s, %s: %s\n", cdcr::kVersion, simd, report.c_str(), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
