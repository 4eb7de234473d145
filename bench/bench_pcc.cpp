// Cost of the pcc model's forward dynamics at 2, 8, 32 and 128 coordinates (the paper's
// robot with 1, 4, 16 and 64 segments per module, sheets distribution), and of the verification
// suite's static solve. Run: build/bin/cdcr_bench_pcc
#include <benchmark/benchmark.h>

#include <random>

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
// segments per module: the whole simulation, without file output.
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
  long steps = 0;
  for (auto _ : state) {
    const cdcr::Trajectory tr = cdcr::simulate(sc);
    steps = tr.integration.stats.steps;
    benchmark::DoNotOptimize(tr.q.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_Fig7cPcc15)->Arg(15)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
