// Trajectory tracking: one IK solve per target point (warm-started as along a
// path, and cold with multi-start for an unreachable target), building the spatial
// example's reference (801 IK knots), and a 10 s tracking run of it (the figure-eight twice,
// PID + inverse-dynamics feedforward, continuous, dopri5 at the defaults).
// Run: build/bin/cdcr_bench_tracking
#include <benchmark/benchmark.h>

#include "cdcr/io/track_file.hpp"
#include "cdcr/kinematics/inverse_kinematics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/model/presets.hpp"

namespace {

const std::string kSpatial = std::string(CDCR_SOURCE_DIR) + "/examples/paper/track_spatial.yaml";

// Targets on a circle of the workspace, visited in order with the last answer as warm start.
void BM_Ik_WarmStart_PerPoint(benchmark::State& state) {
  const cdcr::Robot r = cdcr::presets::dcmCdcr();
  cdcr::Data d(r);
  std::vector<Eigen::Vector3d> targets;
  for (int i = 0; i < 1000; ++i) {
    const double a = 2 * 3.141592653589793 * i / 1000.0;
    targets.push_back(cdcr::tipPose(r, Eigen::Vector2d(0.4 * std::cos(a), 0.4 * std::sin(a))).position);
  }
  cdcr::IkOptions o;
  o.multi_start = false;
  Eigen::VectorXd q = Eigen::Vector2d(0.4, 0.0);
  std::size_t i = 0;
  long iterations = 0, solves = 0;
  for (auto _ : state) {
    const cdcr::IkResult res = cdcr::solveIk(r, d, targets[i], q, o);
    q = res.theta;
    iterations += res.iterations;
    ++solves;
    i = (i + 1) % targets.size();
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(solves);
}
BENCHMARK(BM_Ik_WarmStart_PerPoint)->Unit(benchmark::kMicrosecond);

void BM_Ik_ColdStart_Reachable(benchmark::State& state) {
  const cdcr::Robot r = cdcr::presets::dcmCdcr();
  cdcr::Data d(r);
  const Eigen::Vector3d t = cdcr::tipPose(r, Eigen::Vector2d(0.7, -0.5)).position;
  for (auto _ : state) benchmark::DoNotOptimize(cdcr::solveIk(r, d, t, Eigen::Vector2d::Zero()).theta.data());
}
BENCHMARK(BM_Ik_ColdStart_Reachable)->Unit(benchmark::kMicrosecond);

void BM_Ik_Unreachable_MultiStart(benchmark::State& state) {
  const cdcr::Robot r = cdcr::presets::dcmCdcr();
  cdcr::Data d(r);
  cdcr::IkOptions o;
  o.limits = Eigen::Vector2d(1.5, 1.5);
  int starts = 0;
  for (auto _ : state) {
    const cdcr::IkResult res = cdcr::solveIk(r, d, Eigen::Vector3d(0.05, 0.05, 0.10), Eigen::Vector2d::Zero(), o);
    starts = res.starts;
    benchmark::DoNotOptimize(res.theta.data());
  }
  state.counters["starts"] = starts;
}
BENCHMARK(BM_Ik_Unreachable_MultiStart)->Unit(benchmark::kMicrosecond);

void BM_BuildSpatialReference(benchmark::State& state) {
  for (auto _ : state) {
    const cdcr::io::TrackFile f = cdcr::io::loadTrackFile(kSpatial);
    benchmark::DoNotOptimize(f.scenario.reference.knotTheta().data());
  }
}
BENCHMARK(BM_BuildSpatialReference)->Unit(benchmark::kMillisecond);

void tracking(benchmark::State& state, const std::vector<std::string>& overrides) {
  const cdcr::io::TrackFile f = cdcr::io::loadTrackFile(kSpatial, overrides);
  long evals = 0;
  for (auto _ : state) {
    const cdcr::TrackingRun run = cdcr::simulateTracking(f.scenario);
    evals = run.run.plant.integration.stats.rhs_evaluations;
    benchmark::DoNotOptimize(run.run.plant.q.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(evals);
}
void BM_Track10s_PID_Feedforward(benchmark::State& s) { tracking(s, {"trajectory.turns=2", "trajectory.duration=9", "duration=10"}); }
void BM_Track10s_FeedforwardOnly(benchmark::State& s) {
  tracking(s, {"trajectory.turns=2", "trajectory.duration=9", "duration=10", "mode=feedforward"});
}
BENCHMARK(BM_Track10s_PID_Feedforward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Track10s_FeedforwardOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
