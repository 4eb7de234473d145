// Tuning cost: one candidate's evaluation (the three Fig. 15 tasks, as in the paper-sized
// examples/paper/tune_*.yaml) for Table 2's OPID and FOPID gains, and a small PSO run on
// both cores (evaluations per second). The paper-sized run itself: `make bench-tune`
// (cdcr tune examples/paper/tune_fopid.yaml; run.json has wall time and evaluations/s).
// Run: build/bin/cdcr_bench_tuning
#include <benchmark/benchmark.h>

#include "cdcr/io/tuning_yaml.hpp"

namespace {

const std::string kPaper = std::string(CDCR_SOURCE_DIR) + "/examples/paper/";

void evaluate(benchmark::State& state, const std::string& file, const std::vector<double>& x) {
  const cdcr::io::TuningFile f = cdcr::io::loadTuningFile(kPaper + file);
  double cost = 0;
  for (auto _ : state) {
    cost = cdcr::tuning::evaluateCandidate(f.spec, x).cost;
    benchmark::DoNotOptimize(cost);
  }
  state.counters["cost"] = cost;
  state.counters["simulations/s"] = benchmark::Counter(3.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EvaluateOpidTable2(benchmark::State& s) { evaluate(s, "tune_opid.yaml", {1.0964, 0.7885, 5.7056}); }
void BM_EvaluateFopidTable2(benchmark::State& s) { evaluate(s, "tune_fopid.yaml", {2.1635, 11.2252, 5.2320, 0.778, 0.712}); }

// 10 particles x 3 generations of the FOPID tuning, every core.
void BM_FopidPsoSmall(benchmark::State& state) {
  cdcr::io::TuningFile f = cdcr::io::loadTuningFile(kPaper + "tune_fopid.yaml", {"algorithm.population=10", "budget.generations=3"});
  long evals = 0;
  for (auto _ : state) evals += cdcr::tuning::tune(f.spec).run.evaluations;
  state.counters["evaluations/s"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_EvaluateOpidTable2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateFopidTable2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FopidPsoSmall)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
