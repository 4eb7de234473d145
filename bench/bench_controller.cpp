// One sampled controller step (one module): PID; FOPID with Oustaloup order 5 (discretised,
// ZOH); FOPID with Grunwald-Letnikov memory 1000; and a whole 10 s run at 0.1 ms (100 001
// samples) of the FOPID with the default whole-run memory and with 10 000 samples (target:
// the whole run within 2x the 10 000-sample run of the direct sum, cdcr_bench_fractional's
// BM_DirectSumRun). Run: build/bin/cdcr_bench_controller
#include <benchmark/benchmark.h>

#include <cmath>

#include "cdcr/control/sampled_controller.hpp"

namespace {

void run(benchmark::State& state, const cdcr::SampledLaw& law) {
  cdcr::SampledLawState st(law);
  double t = 0, acc = 0;
  for (auto _ : state) {
    t += 1e-4;
    acc += cdcr::step(law, st, 0.01 * std::sin(t), -0.01 * t, false);
    benchmark::DoNotOptimize(acc);
  }
}

const cdcr::PidGains kFopid{2.1635, 11.2252, 5.2320, 0.778, 0.712};  // Table 2

void BM_PidStep(benchmark::State& s) { run(s, cdcr::SampledLaw({6.186, 3.725, 1.175, 1, 1}, 1e-4, 1000, 0.0)); }
void BM_FopidOustaloup5Step(benchmark::State& s) {
  run(s, cdcr::SampledLaw(kFopid, 1e-4, 1000, 0.0, cdcr::SampledFractionalMethod::Oustaloup));
}
void BM_FopidGl1000Step(benchmark::State& s) { run(s, cdcr::SampledLaw(kFopid, 1e-4, 1000, 0.0)); }
BENCHMARK(BM_PidStep);
BENCHMARK(BM_FopidOustaloup5Step);
BENCHMARK(BM_FopidGl1000Step);

// A 10 s run at 0.1 ms from a fresh state, GL memory range(0) samples (100 001: the whole run).
void BM_FopidGlRun(benchmark::State& state) {
  const long steps = 100001;
  const cdcr::SampledLaw law(kFopid, 1e-4, static_cast<int>(state.range(0)), 0.0);
  for (auto _ : state) {
    cdcr::SampledLawState st(law);
    double acc = 0;
    for (long k = 0; k < steps; ++k) {
      const double t = 1e-4 * static_cast<double>(k);
      acc += cdcr::step(law, st, 0.01 * std::sin(t), -0.01 * t, false);
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["ns_per_step"] =
      benchmark::Counter(1e-9 * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FopidGlRun)->Arg(10000)->Arg(100001)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
