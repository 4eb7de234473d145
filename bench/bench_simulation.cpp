// The paper's Fig. 7c run (0.3 s, 2 N on cables 1_1 and 2_1, 3001 output samples) with the
// tolerances that keep the error below 1e-8 rad (measured against an rtol-1e-13 reference:
// dopri5 rtol 1e-8 -> 8.6e-9 rad; Bulirsch-Stoer rtol 1e-9 -> 8.0e-10 rad), and at the
// defaults. Integration only (no file output). Run: build/bin/cdcr_bench_simulation
#include <benchmark/benchmark.h>

#include "cdcr/io/scenario_yaml.hpp"

namespace {

void run(benchmark::State& state, const std::vector<std::string>& overrides) {
  const cdcr::Scenario sc = cdcr::io::loadScenarioFile(std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig7c_step_both.yaml", overrides);
  long evals = 0;
  for (auto _ : state) {
    const cdcr::Trajectory tr = cdcr::simulate(sc);
    evals = tr.integration.stats.rhs_evaluations;
    benchmark::DoNotOptimize(tr.q.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(evals);
}

void BM_Fig7c_Dopri5_rtol1e8(benchmark::State& s) { run(s, {"integrator.rtol=1e-8", "integrator.atol=1e-10"}); }
void BM_Fig7c_BulirschStoer_rtol1e9(benchmark::State& s) {
  run(s, {"integrator.method=bulirsch_stoer", "integrator.rtol=1e-9", "integrator.atol=1e-11"});
}
void BM_Fig7c_Dopri5_defaults(benchmark::State& s) { run(s, {}); }
void BM_Fig7c_Dopri5_rtol1e8_coarse_output(benchmark::State& s) {
  run(s, {"integrator.rtol=1e-8", "integrator.atol=1e-10", "output.dt=1e-3"});
}
BENCHMARK(BM_Fig7c_Dopri5_rtol1e8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig7c_BulirschStoer_rtol1e9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig7c_Dopri5_defaults)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig7c_Dopri5_rtol1e8_coarse_output)->Unit(benchmark::kMillisecond);

// A 2 s closed-loop run of the Fig. 15a task (module 1 to its 2 N equilibrium).
void closedLoop(benchmark::State& state, const std::vector<std::string>& overrides) {
  const cdcr::io::ScenarioFile f = cdcr::io::loadScenario(std::string(CDCR_SOURCE_DIR) + "/examples/paper/fig15a_module1.yaml", overrides);
  long evals = 0, steps = 0;
  for (auto _ : state) {
    const cdcr::ClosedLoopTrajectory tr = cdcr::simulateClosedLoop(*f.closed_loop);
    evals = tr.plant.integration.stats.rhs_evaluations;
    steps = tr.plant.integration.stats.steps;
    benchmark::DoNotOptimize(tr.plant.q.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(evals);
  state.counters["steps"] = static_cast<double>(steps);
  // Seconds simulated per CPU second (> 1: faster than real time on one core).
  state.counters["real_time_factor"] =
      benchmark::Counter(f.closed_loop->plant.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_Fig15a_PID_continuous(benchmark::State& s) { closedLoop(s, {}); }
void BM_Fig15a_PID_sampled_0_1ms(benchmark::State& s) { closedLoop(s, {"controller.sample_time=1e-4"}); }
void BM_Fig15a_FOPID_continuous_rosenbrock(benchmark::State& s) {
  closedLoop(s, {"controller.preset=FOPID", "integrator.method=rosenbrock4", "integrator.rtol=1e-8", "integrator.atol=1e-10"});
}
void BM_Fig15a_FOPID_sampled_0_1ms_GL(benchmark::State& s) {
  closedLoop(s, {"controller.preset=FOPID", "controller.sample_time=1e-4", "controller.gl_memory=1000"});
}
BENCHMARK(BM_Fig15a_PID_continuous)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig15a_PID_sampled_0_1ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig15a_FOPID_continuous_rosenbrock)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Fig15a_FOPID_sampled_0_1ms_GL)->Unit(benchmark::kMillisecond);

// The same closed loop (Table 2's PID, continuous) on the cosserat model's strain rod of the
// paper's robot, with range(0) segments per module (2: the first natural frequency within 0.9 %
// of its converged value, 3: within 0.4 %; docs/models.md), by generalized_alpha with a step of
// range(1) microseconds.
void BM_Fig15a_PID_cosserat(benchmark::State& state) {
  closedLoop(state, {"model.type=cosserat", "model.segments=" + std::to_string(state.range(0)), "integrator.method=generalized_alpha",
                     "integrator.step=" + std::to_string(static_cast<double>(state.range(1)) * 1e-6)});
}
BENCHMARK(BM_Fig15a_PID_cosserat)->Args({2, 1000})->Args({3, 1000})->Args({2, 100})->Args({3, 100})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
