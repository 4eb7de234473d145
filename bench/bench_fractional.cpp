// Cost of one step of the fractional operators. Run: build/bin/cdcr_bench_fractional
// Targets: GL with a memory of 1000 samples under 2 us, the order-5 Oustaloup
// discrete filter under 100 ns, and no allocation in either step. malloc is interposed in
// this executable (as in tests/dynamics/no_allocation_test.cpp) and every benchmark counts
// the allocations of 1000 steps before timing; a step that allocates fails the benchmark.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <functional>

#include "cdcr/control/fractional.hpp"

#include "support/malloc_counter.hpp"

namespace {

using cdcr::test_support::allocationsOf;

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
BENCHMARK(BM_GrunwaldLetnikovStep)->Arg(100)->Arg(1000)->Arg(10000);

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
