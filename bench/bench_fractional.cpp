// Cost of one step of the fractional operators. Run: build/bin/cdcr_bench_fractional
// Targets: GL with a memory of 1000 samples under 2 us, the order-5 Oustaloup discrete filter
// under 100 ns, and no allocation in either step; a whole-run (full-memory) GL sum over a 10 s
// run at 0.1 ms (100 001 samples) within 2x the cost of a direct sum over 10 000 samples
// (BM_DirectSumStep/10000, the evaluation the GL operator used before its FFT bands). malloc is interposed in
// this executable (as in tests/dynamics/no_allocation_test.cpp) and every benchmark counts
// the allocations of 1000 steps before timing; a step that allocates fails the benchmark.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "cdcr/control/fractional.hpp"

#include "support/malloc_counter.hpp"

namespace {

using cdcr::test_support::allocationsOf;

/// Reports the wall time per step of a benchmark whose iteration runs `steps` steps [ns].
void perStep(benchmark::State& state, long steps) {
  state.counters["ns_per_step"] =
      benchmark::Counter(1e-9 * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_GrunwaldLetnikovStep(benchmark::State& state) {
  const cdcr::GrunwaldLetnikov op(0.712, 1e-4, static_cast<int>(state.range(0)));
  cdcr::GrunwaldLetnikovState s(op);
  double t = 0.0;
  const long allocations = allocationsOf([&] {
    for (int k = 0; k < 1000; ++k) benchmark::DoNotOptimize(cdcr::step(op, s, std::sin(t += 1e-4)));
  });
  if (allocations != 0) state.SkipWithError("the GL step allocates");
  for (auto _ : state) {
    t += 1e-4;
    benchmark::DoNotOptimize(cdcr::step(op, s, t));
  }
  state.counters["allocations_per_1000_steps"] = static_cast<double>(allocations);
}
BENCHMARK(BM_GrunwaldLetnikovStep)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100001);

// A whole run from a fresh state: 10 s at 0.1 ms, memory range(0) samples (100 001: the
// whole run, every step the exact GL sum over all earlier samples). Time per step, the
// state's construction (buffers, FFT plans) included.
void BM_GrunwaldLetnikovRun(benchmark::State& state) {
  const long steps = 100001;
  const cdcr::GrunwaldLetnikov op(-0.778, 1e-4, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    cdcr::GrunwaldLetnikovState s(op);
    double acc = 0.0;
    for (long k = 0; k < steps; ++k) acc += cdcr::step(op, s, std::sin(1e-4 * static_cast<double>(k)));
    benchmark::DoNotOptimize(acc);
  }
  perStep(state, steps);
}
BENCHMARK(BM_GrunwaldLetnikovRun)->Arg(10000)->Arg(100001)->Unit(benchmark::kMillisecond);

// The baseline: the direct evaluation, one dot product of length L per step over a ring
// buffer holding every sample twice (as the GL operator did before its FFT bands).
struct DirectSum {
  std::vector<double> w, history;
  int head = 0, L;
  explicit DirectSum(const cdcr::GrunwaldLetnikov& op) : w(op.weights()), history(2 * op.weights().size(), 0.0), L(op.memory()) {}
  double step(double x) {
    head = (head == 0 ? L : head) - 1;
    history[head] = history[head + L] = x;
    return Eigen::Map<const Eigen::VectorXd>(w.data(), L).dot(Eigen::Map<const Eigen::VectorXd>(history.data() + head, L));
  }
};

void BM_DirectSumStep(benchmark::State& state) {
  const cdcr::GrunwaldLetnikov op(0.712, 1e-4, static_cast<int>(state.range(0)));
  DirectSum d(op);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-4;
    benchmark::DoNotOptimize(d.step(t));
  }
}
BENCHMARK(BM_DirectSumStep)->Arg(1000)->Arg(10000)->Arg(100001);

void BM_DirectSumRun(benchmark::State& state) {
  const long steps = 100001;
  const cdcr::GrunwaldLetnikov op(-0.778, 1e-4, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    DirectSum d(op);
    double acc = 0.0;
    for (long k = 0; k < steps; ++k) acc += d.step(std::sin(1e-4 * static_cast<double>(k)));
    benchmark::DoNotOptimize(acc);
  }
  perStep(state, steps);
}
BENCHMARK(BM_DirectSumRun)->Arg(10000)->Arg(100001)->Unit(benchmark::kMillisecond);

void BM_OustaloupDiscreteStep(benchmark::State& state) {
  cdcr::OustaloupOptions o;  // default band [1e-3, 1e6] rad/s
  o.order = static_cast<int>(state.range(0));
  o.variant = state.range(1) ? cdcr::OustaloupVariant::Refined : cdcr::OustaloupVariant::Classic;
  const cdcr::DiscreteStateSpace filter = cdcr::discretize(cdcr::realize(cdcr::Oustaloup(0.712, o)), 1e-4);
  cdcr::DiscreteState s(filter);
  double u = 0.0;
  const long allocations = allocationsOf([&] {
    for (int k = 0; k < 1000; ++k) benchmark::DoNotOptimize(cdcr::step(filter, s, std::sin(u += 1e-3)));
  });
  if (allocations != 0) state.SkipWithError("the Oustaloup step allocates");
  for (auto _ : state) {
    u += 1e-9;
    benchmark::DoNotOptimize(cdcr::step(filter, s, u));
  }
  state.counters["states"] = filter.states();
  state.counters["allocations_per_1000_steps"] = static_cast<double>(allocations);
}
BENCHMARK(BM_OustaloupDiscreteStep)->Args({5, 0})->Args({5, 1})->Args({10, 0});

}  // namespace

BENCHMARK_MAIN();
