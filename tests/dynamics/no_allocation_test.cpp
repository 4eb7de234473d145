// The hot calls allocate nothing once their workspace exists: the dynamics once a Data
// exists, the closed loop's right-hand side once its system is built, a sampled controller
// step once its state exists, the tension allocator once it is built. malloc is interposed
// in this executable and counts every allocation, from our code, Eigen or libstdc++.
// Built only without sanitizers (which own malloc themselves).
#include <gtest/gtest.h>

#include <cstddef>
#include <cmath>
#include <cstdlib>

#include "cdcr/control/allocation.hpp"
#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/simulation/closed_loop.hpp"

#include "support/malloc_counter.hpp"

namespace cdcr {
namespace {

using test_support::allocationsOf;

TEST(NoAllocation, CounterSeesAllocations) {  // the probe itself works
  EXPECT_GT(allocationsOf([] {
              Eigen::VectorXd v = Eigen::VectorXd::Zero(100);
              (void)v;
            }),
            0);
}

TEST(NoAllocation, ForwardDynamicsAndItsPartsAllocateNothing) {
  for (int n : {2, 5}) {
    const Robot r = n == 2 ? presets::dcmCdcr() : presets::uniform(5, {0, 1, 2, 3, 4});
    Data d(r);
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -0.5, 0.7), qd = Eigen::VectorXd::Constant(n, 2.0),
                          Q = Eigen::VectorXd::Constant(n, 0.01);
    forwardDynamics(r, d, q, qd, Q);  // warm-up
    EXPECT_EQ(allocationsOf([&] { forwardDynamics(r, d, q, qd, Q); }), 0);
    EXPECT_EQ(allocationsOf([&] { computeAll(r, d, q, qd); }), 0);
    EXPECT_EQ(allocationsOf([&] { computeJacobians(r, d, q); }), 0);
    EXPECT_EQ(allocationsOf([&] { computeMassMatrixDerivatives(r, d, q); }), 0);
    EXPECT_EQ(allocationsOf([&] { computeCoriolisMatrix(r, d, q, qd); }), 0);
    EXPECT_EQ(allocationsOf([&] { computeStiffnessMatrix(r, d, q); }), 0);
  }
}

TEST(NoAllocation, ClosedLoopRightHandSideAllocatesNothing) {
  // The paper's PID (exact integrator) and FOPID (Oustaloup filters: 44 controller states),
  // with and without the static feedforward, as integrate() calls the system.
  for (const char* name : {"PID", "FOPID"})
    for (bool feedforward : {false, true}) {
      ClosedLoopScenario sc;
      sc.plant.robot = presets::dcmCdcr();
      sc.plant.q0 = sc.plant.qd0 = Eigen::Vector2d::Zero();
      sc.plant.inputs.ncables = 4;
      sc.plant.duration = 1.0;
      sc.controller = paperController(name);
      sc.controller.feedforward = feedforward;
      sc.setpoint = Eigen::Vector2d(0.0256, -0.02);
      Eigen::VectorXd x;
      const OdeSystem sys = closedLoopOde(sc, x);
      x.head(4) << 0.01, -0.02, 0.3, -0.1;
      Eigen::VectorXd dx(sys.dim);
      sys.rhs(0.1, x, dx);  // warm-up
      EXPECT_EQ(allocationsOf([&] { sys.rhs(0.2, x, dx); }), 0) << name << (feedforward ? " + ff" : "");
    }
}

TEST(NoAllocation, SampledControllerStepAllocatesNothing) {
  const double Ts = 1e-4;
  for (const char* name : {"PID", "FOPID"})
    for (SampledFractionalMethod method : {SampledFractionalMethod::GrunwaldLetnikov, SampledFractionalMethod::Oustaloup}) {
      const SampledLaw law(paperController(name).modules[0], Ts, 1000, 1e-3, method);
      SampledLawState state(law);
      double u = step(law, state, 0.01, -0.001, false);  // warm-up
      EXPECT_EQ(allocationsOf([&] {
                  for (int i = 0; i < 100; ++i) u += step(law, state, 0.01 - 1e-5 * i, -0.001 * i, i % 7 == 0);
                }),
                0)
          << name;
      EXPECT_TRUE(std::isfinite(u));
    }
}

TEST(NoAllocation, TensionAllocatorAllocatesNothing) {
  // Routings where each module's cables load only that module (the closed form): the
  // paper's crossed planes and a single module. A coupled routing goes through the NNLS,
  // whose passive set changes size between iterations: it allocates (allocation.hpp).
  for (const Robot& r : {presets::dcmCdcr(), presets::uniform(1, {0.3})}) {
    TensionAllocator alloc(r, {0.5, 40.0});
    const int n = r.nq();
    const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(n, -3.0, 2.0), tau = Eigen::VectorXd::LinSpaced(n, 0.02, -0.05);
    Eigen::VectorXd F(r.ncables());
    alloc.allocate(u, F);  // warm-up
    alloc.allocateForce(tau, F);
    EXPECT_EQ(allocationsOf([&] { alloc.allocate(u, F); }), 0) << n << " modules";
    EXPECT_EQ(allocationsOf([&] { alloc.allocateForce(tau, F); }), 0) << n << " modules";
  }
}

}  // namespace
}  // namespace cdcr
