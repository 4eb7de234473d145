// Open-loop simulation: energy conservation and its convergence, the exact symmetry of
// the crossed planes, the 2 N step oscillating about its static equilibrium, agreement of
// all integrators, and a stored high-accuracy reference.
#include "cdcr/simulation/simulate.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr {
namespace {

// theta(0.3 s) of Fig. 7c (2 N on cables 1_1 and 2_1 from rest): dopri5 and
// Bulirsch-Stoer at rtol 1e-13, atol 1e-15 gave 0.038018165737016635 / 0.038018165737013963
// and 0.045535661388099349 / 0.045535661388201074 (agreement 1e-13 rad); their mean:
constexpr double kFig7cTheta1 = 0.0380181657370153, kFig7cTheta2 = 0.0455356613881502;

Scenario paper(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return io::loadScenarioFile(std::string(CDCR_SOURCE_DIR) + "/examples/paper/" + name + ".yaml", overrides);
}

double energyScale(const Robot& r) {  // elastic energy of bending every module by 1 rad
  double s = 0;
  for (const Module& m : r.modules) s += 0.5 * m.bending_stiffness / m.length;
  return s;
}

TEST(Simulate, FreeResponseConservesEnergyAtDefaultTolerances) {
  for (const char* name : {"fig5_free_theta1", "fig6_free_theta2"}) {
    const Scenario sc = paper(name);
    const Table series = timeSeries(sc.robot, simulate(sc));
    const RunSummary s = summarize(sc, series);
    EXPECT_TRUE(s.conservative);
    EXPECT_LT(s.energy_max_drift, 1e-8 * energyScale(sc.robot)) << name;
  }
}

TEST(Simulate, TighterTolerancesReduceTheEnergyDrift) {
  double previous = INFINITY;
  for (const char* tol : {"1e-7", "1e-9", "1e-11"}) {
    const Scenario sc = paper("fig6_free_theta2", {std::string("integrator.rtol=") + tol, "integrator.atol=1e-14", "duration=0.2"});
    const double drift = summarize(sc, timeSeries(sc.robot, simulate(sc))).energy_max_drift;
    EXPECT_LT(drift, 0.5 * previous) << tol;
    previous = drift;
  }
}

TEST(Simulate, OnlyModuleOneExcitedKeepsModuleTwoExactlyStraight) {
  for (const char* name : {"fig5_free_theta1", "fig7a_step_cable11"}) {
    const Trajectory tr = simulate(paper(name));
    ASSERT_EQ(tr.integration.status, IntegrationStatus::Ok);
    EXPECT_EQ(tr.q.col(1).cwiseAbs().maxCoeff(), 0.0) << name;
    EXPECT_EQ(tr.qd.col(1).cwiseAbs().maxCoeff(), 0.0) << name;
    EXPECT_GT(tr.q.col(0).cwiseAbs().maxCoeff(), 0.02) << name;  // while module 1 moves
  }
}

TEST(Simulate, TwoNewtonStepOscillatesAboutTheStaticEquilibrium) {
  const Scenario sc = paper("fig7a_step_cable11");
  Data data(sc.robot);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(4);
  F[0] = 2.0;
  const Equilibrium eq = solveEquilibrium(sc.robot, data, generalizedForce(sc.robot, F), Eigen::Vector2d::Zero());
  ASSERT_TRUE(eq.converged);
  EXPECT_LT((computePotentialForces(sc.robot, data, eq.q) - generalizedForce(sc.robot, F)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(eq.q[0], 0.0256, 5e-4);  // docs/conventions.md, "Table 1 in SI": about 0.026 rad
  const Trajectory tr = simulate(sc);
  // Released at rest from 0, a nearly linear oscillator swings between 0 and 2 theta_eq
  // and its mean over whole periods is theta_eq.
  const double th = eq.q[0];
  EXPECT_NEAR(tr.q.col(0).maxCoeff(), 2 * th, 0.01 * th);
  EXPECT_NEAR(tr.q.col(0).minCoeff(), 0.0, 0.01 * th);
  const double period = 1.0 / 14.43;
  const auto samples = static_cast<Eigen::Index>(std::floor(4 * period / sc.dt_out));  // four whole periods
  EXPECT_NEAR(tr.q.col(0).head(samples).mean(), th, 0.01 * th);
}

TEST(Simulate, DampedStepSettlesAtTheEquilibrium) {
  Scenario sc = paper("fig7c_step_both", {"duration=3.0", "output.dt=0.01"});
  for (Module& m : sc.robot.modules) m.damping = 5e-3;
  const Trajectory tr = simulate(sc);
  Data data(sc.robot);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(4);
  F[0] = F[2] = 2.0;
  const Equilibrium eq = solveEquilibrium(sc.robot, data, generalizedForce(sc.robot, F), Eigen::Vector2d::Zero());
  EXPECT_LT((tr.q.bottomRows(1).transpose() - eq.q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Simulate, AllIntegratorsAgree) {
  const Trajectory ref = simulate(paper("fig7c_step_both", {"integrator.rtol=1e-12", "integrator.atol=1e-14"}));
  for (const char* m : {"dopri5", "bulirsch_stoer", "rosenbrock4", "rk4"}) {
    std::vector<std::string> o = {std::string("integrator.method=") + m};
    if (std::string(m) == "rk4") o.push_back("integrator.step=2e-6");
    if (std::string(m) == "rosenbrock4") o.insert(o.end(), {"integrator.rtol=1e-9", "integrator.atol=1e-11"});
    const Trajectory tr = simulate(paper("fig7c_step_both", o));
    ASSERT_EQ(tr.t.size(), ref.t.size()) << m;
    EXPECT_LT((tr.q - ref.q).cwiseAbs().maxCoeff(), 1e-7) << m;
  }
}

TEST(Simulate, MatchesStoredHighAccuracyReference) {
  // Default tolerances must land within 1e-8 rad of the stored reference (kFig7cTheta*).
  const Trajectory tr = simulate(paper("fig7c_step_both"));
  const Eigen::Index last = tr.q.rows() - 1;
  EXPECT_NEAR(tr.q(last, 0), kFig7cTheta1, 1e-8);
  EXPECT_NEAR(tr.q(last, 1), kFig7cTheta2, 1e-8);
}

TEST(Simulate, BenchmarkSettingsStayWithin1e8RadOverTheWholeRun) {
  // The settings quoted in README/bench_simulation.cpp, against an rtol-1e-13 run, every sample.
  const Trajectory ref = simulate(paper("fig7c_step_both", {"integrator.rtol=1e-13", "integrator.atol=1e-15"}));
  const std::vector<std::vector<std::string>> settings = {
      {"integrator.rtol=1e-8", "integrator.atol=1e-10"},
      {"integrator.method=bulirsch_stoer", "integrator.rtol=1e-9", "integrator.atol=1e-11"}};
  for (const auto& s : settings) {
    const Trajectory tr = simulate(paper("fig7c_step_both", s));
    EXPECT_LT((tr.q - ref.q).cwiseAbs().maxCoeff(), 1e-8) << s[0];
  }
}

TEST(Simulate, StepTimeAnywhereIsIntegratedCleanly) {
  // A step at an arbitrary time: the restart must land on it exactly, for every method
  // (a landing a few ulp short once looked like a step-size underflow).
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.001, 0.099);
  for (const char* m : {"dopri5", "bulirsch_stoer", "rosenbrock4"}) {
    for (int i = 0; i < 40; ++i) {
      const std::string t0 = fmt::format("{:.17g}", u(rng));
      const std::vector<std::string> o = {"inputs[0].t0=" + t0,   "duration=0.1",
                                          "output.dt=1e-3",       std::string("integrator.method=") + m,
                                          "integrator.rtol=1e-8", "integrator.atol=1e-10"};
      const Trajectory tr = simulate(paper("fig7a_step_cable11", o));
      ASSERT_EQ(tr.integration.status, IntegrationStatus::Ok) << m << " t0 = " << t0 << ": " << tr.integration.message;
      // Before the step nothing moves; after it, module 1 does.
      const double t_step = std::stod(t0);
      for (std::size_t k = 0; k < tr.t.size(); ++k)
        if (tr.t[k] < t_step) {
          ASSERT_EQ(tr.q(k, 0), 0.0) << m << " t0 = " << t0;
        }
      EXPECT_GT(tr.q.col(0).cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

TEST(Simulate, OutputGridAndColumns) {
  Scenario sc = paper("fig7c_step_both", {"duration=0.00105", "output.dt=1e-4"});
  const Trajectory tr = simulate(sc);
  ASSERT_EQ(tr.t.size(), 12u);  // 0, 1e-4, ..., 1e-3, and the end 1.05e-3
  EXPECT_EQ(tr.t[10], 10 * 1e-4);
  EXPECT_EQ(tr.t.back(), 0.00105);
  const Table t = timeSeries(sc.robot, tr);
  const std::vector<std::string> expected = {"t",      "theta1", "theta2", "dtheta1", "dtheta2", "F1_1",   "F1_2",  "F2_1",
                                             "F2_2",   "L1_1",   "L1_2",   "L2_1",    "L2_2",    "tip_x",  "tip_y", "tip_z",
                                             "tip1_x", "tip1_y", "tip1_z", "tip2_x",  "tip2_y",  "tip2_z", "T",     "U"};
  EXPECT_EQ(t.names, expected);
  EXPECT_EQ(t.values(5, t.column("F1_1")), 2.0);
  EXPECT_EQ(t.values(5, t.column("tip_x")), t.values(5, t.column("tip2_x")));
}

TEST(Simulate, AScheduleForAnotherNumberOfCablesIsRefusedNamingInputs) {
  for (int ncables : {2, 6}) {
    Scenario sc = paper("fig7c_step_both", {"duration=0.001"});
    sc.inputs.ncables = ncables;
    try {
      simulate(sc);
      ADD_FAILURE() << ncables << " cables accepted for a robot of 4";
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.key(), "inputs") << e.what();
      EXPECT_NE(std::string(e.what()).find(fmt::format("schedule has {} cables, the robot 4", ncables)), std::string::npos) << e.what();
    }
  }
}

TEST(Simulate, UnstableIntegrationEndsAsDivergedWithFiniteSamples) {
  // rk4 with a 10 ms step is unstable for the 88 Hz mode (h w = 5.5 > 2.8).
  const Trajectory tr =
      simulate(paper("fig7b_step_cable21", {"integrator.method=rk4", "integrator.step=0.01", "output.dt=0.01", "duration=5"}));
  EXPECT_EQ(tr.integration.status, IntegrationStatus::Diverged);
  EXPECT_LT(tr.integration.end_time, 5.0);
  EXPECT_TRUE(tr.q.allFinite() && tr.qd.allFinite());
  EXPECT_EQ(static_cast<std::size_t>(tr.q.rows()), tr.t.size());
}

}  // namespace
}  // namespace cdcr
