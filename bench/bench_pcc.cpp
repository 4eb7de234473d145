// Cost of the pcc model's forward dynamics at 2, 8, 32 and 128 coordinates (the paper's
// robot with 1, 4, 16 and 64 segments per module, sheets distribution), and of the verification
// suite's static solve. Run: build/bin/cdcr_bench_pcc
#include <benchmark/benchmark.h>

#include <random>

#include "cdcr/models/cosserat.hpp"
#include "cdcr/model/presets.hpp"
#include "cdcr/models/pcc.hpp"
#include "cdcr/plant/plant.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace {

cdcr::Robot paper(int segments) {
  cdcr::Robot r = cdcr::presets::dcmCdcr();
  r.model.type = cdcr::ModelType::pcc;
  r.model.segments = segments;
  return r;
}

void BM_PccForwardDynamics(benchmark::State& state) {
  const int nq = static_cast<int>(state.range(0));
  const cdcr::PccModel model(paper(nq / 2));
  cdcr::PccData data(model);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(nq), qd(nq), Q(nq);
  for (int i = 0; i < nq; ++i) {
    q[i] = 0.5 * u(rng) * 2.0 / nq;
    qd[i] = 3 * u(rng);
    Q[i] = 0.05 * u(rng);
  }
  for (auto _ : state) {
    q[0] += 1e-12;
    benchmark::DoNotOptimize(cdcr::pccForwardDynamics(model, data, q, qd, Q).data());
  }
  state.counters["bodies"] = static_cast<double>(model.bodies().size());
}
BENCHMARK(BM_PccForwardDynamics)->Arg(2)->Arg(8)->Arg(32)->Arg(128);

// The Fig. 7c run (2 N steps on cables 1_1 and 2_1, 0.3 s, output every 0.1 ms) with 15
// segments per module: the whole simulation, without file output. Second argument: 0 dopri5
// at rtol 1e-6 (resolving every sub-segment mode), 1 and 2 generalized_alpha with steps of
// 1e-4 s and 5e-5 s (damping the modes the step cannot resolve; docs/models.md).
void BM_Fig7cPcc15(benchmark::State& state) {
  cdcr::Scenario sc;
  sc.robot = paper(static_cast<int>(state.range(0)));
  sc.q0 = Eigen::VectorXd::Zero(2);
  sc.qd0 = Eigen::VectorXd::Zero(2);
  sc.inputs.ncables = 4;
  for (int c : {0, 2}) {
    cdcr::TensionProfile p;
    p.kind = cdcr::TensionProfile::Kind::Step;
    p.cable = c;
    p.value = 2.0;
    sc.inputs.profiles.push_back(p);
  }
  sc.duration = 0.3;
  sc.dt_out = 1e-4;
  if (state.range(1) == 0) {
    sc.integrator.rtol = 1e-6;
    sc.integrator.atol = 1e-9;
  } else {
    sc.integrator.method = cdcr::IntegrationMethod::GeneralizedAlpha;
    sc.integrator.step = state.range(1) == 1 ? 1e-4 : 5e-5;
    sc.integrator.rtol = 1e-8;
    sc.integrator.atol = 1e-10;
  }
  long steps = 0;
  for (auto _ : state) {
    const cdcr::Trajectory tr = cdcr::simulate(sc);
    steps = tr.integration.stats.steps;
    benchmark::DoNotOptimize(tr.q.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_Fig7cPcc15)->Args({15, 0})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig7cPcc15)->Args({15, 1})->Args({15, 2})->Unit(benchmark::kMillisecond);

// One static solve of the Cosserat rod of the paper's robot (both modules' cables at 20 N,
// gravity, 60 Runge-Kutta steps per module), from a straight guess.
void BM_CosseratStaticSolve(benchmark::State& state) {
  const cdcr::Robot r = cdcr::presets::dcmCdcr();
  std::vector<cdcr::CosseratSection> s;
  for (const cdcr::Module& m : r.modules) s.push_back(cdcr::stripSection(m, 0.026, 0.0006, 0.3));
  const cdcr::CosseratRod rod(r, s);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(4);
  F[0] = F[2] = 20.0;
  for (auto _ : state) benchmark::DoNotOptimize(rod.solve(F).tip.data());
}
BENCHMARK(BM_CosseratStaticSolve)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
