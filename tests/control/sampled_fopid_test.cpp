// The sampled FOPID against the continuous one, on whole trajectories: the sampled law's GL
// sums (over the whole run, the default) and the continuous law's Oustaloup filters
// integrated with the plant are two independent realisations of Eq. (17), so as T_s -> 0 the
// sampled trajectory must approach the continuous one at every output sample (up to the
// Oustaloup filters' own small error), at first order in T_s (the GL sums and the
// zero-order hold are both first order). Checked on the paper's three Fig. 15 tasks with
// Table 2's FOPID, and on a grid of orders lambda, mu over (0, 2), with and without
// feedforward. Also: the share of weight a short memory leaves out, and the run-summary
// warning about it, which appears exactly when a sampled GL integral forgets part of the run.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cdcr/control/fractional.hpp"
#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/simulation/closed_loop.hpp"
#include "support/cli.hpp"

namespace cdcr {
namespace {

std::string example(const std::string& name) { return std::string(CDCR_SOURCE_DIR) + "/examples/paper/" + name; }

/// A Fig. 15 task file with the paper's FOPID and `sets` applied.
ClosedLoopScenario task(const std::string& file, std::vector<std::string> sets) {
  sets.insert(sets.begin(), "controller.preset=FOPID");
  const io::ScenarioFile f = io::loadScenario(example(file), sets);
  return *f.closed_loop;
}

/// The continuous realisation, integrated tightly (as fig15_compare.yaml does); `oustaloup_order`
/// the order N of its fractional filters (5, the default: 11 pole/zero pairs each).
ClosedLoopScenario continuous(ClosedLoopScenario s, int oustaloup_order = 5) {
  s.controller.sample_time = 0.0;
  s.controller.fractional.order = oustaloup_order;
  s.plant.integrator.method = IntegrationMethod::Rosenbrock4;
  s.plant.integrator.rtol = 1e-8;
  s.plant.integrator.atol = 1e-10;
  return s;
}

ClosedLoopScenario sampled(ClosedLoopScenario s, double Ts) {
  s.controller.sample_time = Ts;
  s.plant.integrator = IntegratorOptions{};  // dopri5 between samples
  return s;
}

Eigen::MatrixXd angles(const ClosedLoopScenario& s) {
  const ClosedLoopTrajectory tr = simulateClosedLoop(s);
  EXPECT_EQ(tr.plant.integration.status, IntegrationStatus::Ok) << tr.plant.integration.message;
  EXPECT_EQ(tr.plant.t.size(), static_cast<std::size_t>(std::lround(s.plant.duration / s.plant.dt_out)) + 1);
  return tr.plant.q;
}

/// Sampled runs at T_s = 0.2, 0.1, 0.05 ms against the continuous one, on the 1 ms output grid
/// (every output time is a sample instant of each T_s). Distances are max over the output
/// samples and modules, relative to the step (the largest set-point angle).
struct Convergence {
  static constexpr double kTs[3] = {2e-4, 1e-4, 5e-5};
  double distance[3] = {};        ///< |theta_Ts - theta_continuous| / step
  double final_distance[3] = {};  ///< at t = T relative to |theta_continuous(T)|, worst moving module
  double change[2] = {};          ///< |theta_Ts - theta_{Ts/2}| / step
  double order = 0.0;             ///< log2(change[0]/change[1]): the observed order in T_s
  /// |(2 theta_0.05 - theta_0.1) - theta_continuous| / step: the first-order extrapolation to
  /// T_s = 0, i.e. how far the limit of the sampled loop lies from the continuous one.
  double limit_distance = 0.0;
  bool ok = false;
};

Convergence converge(const ClosedLoopScenario& s, int oustaloup_order = 5) {
  Convergence c;
  const Eigen::MatrixXd ref = angles(continuous(s, oustaloup_order));
  const double step = s.setpoint.cwiseAbs().maxCoeff();
  const Eigen::Index last = ref.rows() - 1;
  Eigen::MatrixXd q[3];
  for (int i = 0; i < 3; ++i) {
    q[i] = angles(sampled(s, Convergence::kTs[i]));
    if (q[i].rows() != ref.rows()) return c;
    c.distance[i] = (q[i] - ref).cwiseAbs().maxCoeff() / step;
    for (Eigen::Index k = 0; k < ref.cols(); ++k)
      if (std::abs(ref(last, k)) > 1e-3 * step)
        c.final_distance[i] = std::max(c.final_distance[i], std::abs(q[i](last, k) / ref(last, k) - 1.0));
    if (i > 0) c.change[i - 1] = (q[i] - q[i - 1]).cwiseAbs().maxCoeff() / step;
  }
  c.order = std::log2(c.change[0] / c.change[1]);
  c.limit_distance = (2.0 * q[2] - q[1] - ref).cwiseAbs().maxCoeff() / step;
  c.ok = true;
  return c;
}

std::string describe(const Convergence& c) {
  std::string s = "distance to the continuous loop, of the step:";
  for (int i = 0; i < 3; ++i)
    s += fmt::format(" {} ms {:.2e} (theta(T) {:.2e});", Convergence::kTs[i] * 1e3, c.distance[i], c.final_distance[i]);
  return s + fmt::format(" extrapolated to 0: {:.2e}; observed order {:.3f}", c.limit_distance, c.order);
}

void report(const std::string& what, const Convergence& c) {
  std::printf("[ order    ] %s: %s\n", what.c_str(), describe(c).c_str());
  ::testing::Test::RecordProperty("observed_order", fmt::format("{:.3f}", c.order));
  ::testing::Test::RecordProperty("distance_at_0_1_ms", fmt::format("{:.3e}", c.distance[1]));
}

/// What every case must show: convergence of the sampled trajectories at (at least) first
/// order (a Cauchy sequence), to a limit that is the continuous loop (within 0.5 % of the step
/// at every output sample; what remains is the Oustaloup filters' error, which T_s does not
/// touch). The schemes are first order (measured 1.01-1.11); a lightly damped loop near its
/// sampling-stability limit converges faster than that before it reaches the asymptotic range
/// (mu = 0.25 below: 1.65, and it diverges at 0.4 ms), hence the upper bound of 2.
void expectConvergence(const Convergence& c) {
  ASSERT_TRUE(c.ok);
  EXPECT_GT(c.order, 0.8) << describe(c);
  EXPECT_LT(c.order, 2.0) << describe(c);
  EXPECT_LT(c.limit_distance, 5e-3) << describe(c);
  EXPECT_LT(c.distance[2], c.distance[0]) << describe(c);
}

// ---------------------------------------------------------------------------------------
// The paper's tasks with Table 2's FOPID
// ---------------------------------------------------------------------------------------

struct PaperCase {
  const char* file;
  bool feedforward;
};

class PaperTask : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperTask, SampledFopidConvergesToTheContinuousOneAtEverySample) {
  const PaperCase p = GetParam();
  const ClosedLoopScenario s = task(p.file, {fmt::format("controller.feedforward={}", p.feedforward)});
  const Convergence c = converge(s);
  report(fmt::format("{}{}", p.file, p.feedforward ? " + feedforward" : ""), c);
  expectConvergence(c);
  // theta(2 s) at 0.1 ms within 0.5 % of the continuous loop's (the measure of docs/fractional.md: 36 % off
  // with a memory of 1 s), and the whole trajectory within 0.5 % of the step at 0.1 ms...
  EXPECT_LT(c.final_distance[1], 5e-3) << describe(c);
  const bool fast_transient = p.feedforward && std::string(p.file) != "fig15a_module1.yaml";
  if (!fast_transient) {
    EXPECT_LT(c.distance[1], 5e-3) << describe(c);
  } else {
    // ...except in the first milliseconds after the feedforward's step on module 2, whose loop
    // is fast for 0.1 ms (a closed-loop pole near -4.5e3 s^-1 for the PID: T_s p = 0.45):
    // there the zero-order hold lags by about 0.9 % of the step at 0.1 ms (the integer PID
    // by 0.66 %, see below), 0.44 % at 0.05 ms.
    EXPECT_LT(c.distance[1], 1e-2) << describe(c);
    EXPECT_LT(c.distance[2], 5e-3) << describe(c);
  }
}

INSTANTIATE_TEST_SUITE_P(Fig15, PaperTask,
                         ::testing::Values(PaperCase{"fig15a_module1.yaml", false}, PaperCase{"fig15b_module2.yaml", false},
                                           PaperCase{"fig15c_both.yaml", false}, PaperCase{"fig15a_module1.yaml", true},
                                           PaperCase{"fig15b_module2.yaml", true}, PaperCase{"fig15c_both.yaml", true}),
                         [](const auto& info) {
                           const std::string f = info.param.file;
                           return f.substr(5, 1) + (info.param.feedforward ? "_feedforward" : "_feedback");
                         });

TEST(SampledFopid, TheFeedforwardTransientLagsAsMuchForTheIntegerPid) {
  // The 0.1 ms lag of module 2's feedforward transient is the zero-order hold's, not the
  // fractional terms': the integer PID (exact running sum and backward difference) shows it too.
  ClosedLoopScenario s = task("fig15b_module2.yaml", {"controller.preset=PID", "controller.feedforward=true", "duration=0.1"});
  s.plant.integrator.rtol = 1e-10;
  const Eigen::MatrixXd ref = angles(s), q = angles(sampled(s, 1e-4));
  const double d = (q - ref).cwiseAbs().maxCoeff() / s.setpoint.cwiseAbs().maxCoeff();
  std::printf("[ lag      ] PID + feedforward on task (b) at 0.1 ms: %.2e of the step\n", d);
  EXPECT_GT(d, 5e-3);
  EXPECT_LT(d, 1e-2);
}

TEST(SampledFopid, AShortMemoryMissesThePaperTaskByFarMore) {
  // The old default, 10 000 samples (1 s of the 2 s task at 0.1 ms): the integral of order
  // 0.778 forgets its first second, and theta_1(2 s) falls far short of the continuous loop's.
  ClosedLoopScenario s = sampled(task("fig15a_module1.yaml", {}), 1e-4);
  const Eigen::MatrixXd ref = angles(continuous(s)), full = angles(s);
  s.controller.gl_memory = 10000;
  const Eigen::MatrixXd cut = angles(s);
  const Eigen::Index last = ref.rows() - 1;
  EXPECT_LT(std::abs(full(last, 0) / ref(last, 0) - 1.0), 5e-3);
  EXPECT_GT(std::abs(cut(last, 0) / ref(last, 0) - 1.0), 0.2);
  // Identical up to 1 s, while the memory still holds the whole past.
  const Eigen::Index one = std::lround(1.0 / s.plant.dt_out);
  EXPECT_LT((cut.topRows(one) - full.topRows(one)).cwiseAbs().maxCoeff(), 1e-12);
}

// ---------------------------------------------------------------------------------------
// Orders over (0, 2)
// ---------------------------------------------------------------------------------------

struct OrderCase {
  double lambda, mu;
  bool feedforward;
};

class Orders : public ::testing::TestWithParam<OrderCase> {};

TEST_P(Orders, SampledFopidConvergesToTheContinuousOneAtEverySample) {
  // Task (c), both modules, 0.5 s; Table 2's K_P and K_I, and K_D scaled with mu so that the
  // D term has the gain of the paper's K_D s^0.712 at omega_x = 2e3 rad/s, near the loop's
  // crossover: K_D(mu) = 5.232 omega_x^(0.712 - mu) [N s^mu/rad]. (With a fixed K_D an order
  // near 2 would push the crossover far beyond any sampling rate.)
  // The continuous reference uses Oustaloup filters of order 10: the default order 5 ripples
  // by up to 1.4 % of the step in these fast transients (mu = 1.75 with feedforward), more
  // than the tolerance; order 10 brings the extrapolated distance below 0.2 %.
  const OrderCase p = GetParam();
  const double kd = 5.232 * std::pow(2e3, 0.712 - p.mu);
  const ClosedLoopScenario s =
      task("fig15c_both.yaml", {fmt::format("controller.feedforward={}", p.feedforward), "duration=0.5",
                                fmt::format("controller.gains={{lambda: {}, mu: {}, kd: {}}}", p.lambda, p.mu, kd)});
  ASSERT_EQ(s.controller.modules[1].lambda, p.lambda);
  ASSERT_EQ(s.controller.modules[1].mu, p.mu);
  const Convergence c = converge(s, 10);
  report(fmt::format("lambda {} mu {}{}", p.lambda, p.mu, p.feedforward ? " + feedforward" : ""), c);
  expectConvergence(c);
  // Without feedforward the loop is slow enough for 0.1 ms to be within 0.5 % at every sample
  // (with it, the step's transient lags by up to 4.6 % at 0.1 ms for mu = 1.75, first order).
  if (!p.feedforward) {
    EXPECT_LT(c.distance[1], 5e-3) << describe(c);
  }
}

std::vector<OrderCase> orderGrid() {
  std::vector<OrderCase> v;
  for (bool ff : {false, true})
    for (double lambda : {0.25, 0.75, 1.25, 1.75})
      for (double mu : {0.25, 0.75, 1.25, 1.75}) v.push_back({lambda, mu, ff});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Grid, Orders, ::testing::ValuesIn(orderGrid()), [](const auto& info) {
  auto name = [](double v) { return std::to_string(static_cast<int>(std::lround(100 * v))); };
  return "lambda" + name(info.param.lambda) + "_mu" + name(info.param.mu) + (info.param.feedforward ? "_feedforward" : "_feedback");
});

// ---------------------------------------------------------------------------------------
// The memory and its warning
// ---------------------------------------------------------------------------------------

TEST(SampledFopidMemory, TruncatedWeightIsTheTailOfTheWeights) {
  // 1 - sum_{j<L} w_j / sum_{j<N} w_j for the weights of I^lambda, summed directly.
  for (double lambda : {0.3, 0.778, 1.0, 1.5})
    for (const auto& [L, N] : std::vector<std::pair<int, int>>{{10000, 20000}, {1000, 1001}, {100, 5000}, {1, 300}}) {
      const GrunwaldLetnikov op(-lambda, 1e-4, N);
      long double kept = 0.0L, total = 0.0L;
      for (int j = 0; j < N; ++j) {
        total += op.weights()[j];
        if (j < L) kept += op.weights()[j];
      }
      const double direct = static_cast<double>(1.0L - kept / total);
      EXPECT_NEAR(truncatedIntegralWeight(lambda, L, N), direct, 1e-10 + 1e-9 * direct) << lambda << " " << L << " " << N;
      EXPECT_EQ(truncatedIntegralWeight(lambda, N, N), 0.0);
      EXPECT_EQ(truncatedIntegralWeight(lambda, N + 5, N), 0.0);
    }
  // lambda = 1 (every weight 1): exactly the share of the samples forgotten.
  EXPECT_NEAR(truncatedIntegralWeight(1.0, 10000, 20000), 0.5, 1e-9);  // lgamma of 2e4: ~1e-11 absolute
}

TEST(SampledFopidMemory, WarningAppearsExactlyWhenASampledIntegralForgetsPartOfTheRun) {
  const double T = 2.0;  // 20 000 samples at 0.1 ms
  ControllerSpec c = paperController("FOPID");
  c.sample_time = 1e-4;
  EXPECT_EQ(sampledSteps(T, c.sample_time), 20000);
  // Default: the whole run.
  EXPECT_EQ(c.gl_memory, 0);
  EXPECT_EQ(glMemory(c, T), 20000);
  EXPECT_TRUE(memoryWarnings(c, T).empty());
  // Explicit memories: at least the run (capped to it), or shorter.
  for (int L : {20000, 20001, 50000}) {
    c.gl_memory = L;
    EXPECT_EQ(glMemory(c, T), 20000);
    EXPECT_TRUE(memoryWarnings(c, T).empty()) << L;
  }
  for (int L : {19999, 10000, 1}) {
    c.gl_memory = L;
    EXPECT_EQ(glMemory(c, T), L);
    const std::vector<std::string> w = memoryWarnings(c, T);
    ASSERT_EQ(w.size(), 1u) << L;
    const std::string share = fmt::format("{:.3g} %", 100.0 * truncatedIntegralWeight(0.778, L, 20000));
    for (const std::string& part : {fmt::format("controller.gl_memory = {} samples", L), std::string("20000 samples"),
                                    "module 1 (lambda = 0.778): " + share, "module 2 (lambda = 0.778): " + share})
      EXPECT_NE(w[0].find(part), std::string::npos) << w[0] << " lacks " << part;
  }
  c.gl_memory = 10000;
  EXPECT_NE(memoryWarnings(c, T)[0].find("41.7 %"), std::string::npos);  // 1 - 0.5^0.778 = 0.417
  // No GL integral that could forget anything: no warning, whatever the memory.
  auto none = [&](ControllerSpec v, const char* why) { EXPECT_TRUE(memoryWarnings(v, T).empty()) << why; };
  ControllerSpec v = c;
  v.sample_time = 0.0;
  none(v, "continuous mode");
  v = c;
  v.sampled_oustaloup = true;
  none(v, "Oustaloup filters");
  v = c;
  for (PidGains& g : v.modules) g.lambda = 1.0;
  none(v, "lambda = 1: the exact running sum (mu = 0.712 is a derivative)");
  v = c;
  for (PidGains& g : v.modules) g.ki = 0.0;
  none(v, "K_I = 0");
  EXPECT_TRUE(memoryWarnings(c, 1.0).empty()) << "a run no longer than the memory";
  // Only the modules whose integral is cut short are named.
  v = c;
  v.modules[0].lambda = 1.0;
  const std::vector<std::string> w = memoryWarnings(v, T);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].find("module 1"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("module 2 (lambda = 0.778)"), std::string::npos) << w[0];
}

TEST(SampledFopidMemory, RunSummaryWarnsExactlyWhenTheMemoryIsShort) {
  // The CLI's printed line and summary.json, both ways.
  const std::string base =
      "simulate " + example("fig15a_module1.yaml") + " --duration 0.2 --set controller.preset=FOPID --set controller.sample_time=1e-4";
  for (int L : {0, 2000, 1000}) {
    const std::string out = fmt::format("{}sampled_fopid_memory_{}", ::testing::TempDir(), L);
    const test::CliRun r = test::runCli(fmt::format("{} --set controller.gl_memory={} --out {}", base, L, out));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(test::slurp(out + "/summary.json"));
    ASSERT_TRUE(j["warnings"].is_array());
    if (L == 1000) {  // 2000 samples in 0.2 s: only 1000 cuts the integral short
      ASSERT_EQ(j["warnings"].size(), 1u) << j.dump();
      const std::string w = j["warnings"][0];
      EXPECT_NE(w.find("controller.gl_memory = 1000 samples"), std::string::npos) << w;
      EXPECT_NE(r.out.find("ok with 1 warning,"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("warning: " + w), std::string::npos) << r.out;
    } else {
      EXPECT_TRUE(j["warnings"].empty()) << j.dump();
      EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find(": ok, "), std::string::npos) << r.out;
    }
  }
}

TEST(SampledFopidMemory, AWholeRunBeyondTheLargestMemoryIsABadInput) {
  // 1001 s at 0.1 ms: 10 010 000 samples, more than kMaxMemory; an explicit memory is accepted.
  ClosedLoopScenario s = sampled(task("fig15a_module1.yaml", {}), 1e-4);
  s.plant.duration = 1001.0;
  try {
    s.validate();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.gl_memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("10010000"), std::string::npos) << e.what();
  }
  s.controller.gl_memory = 10000;
  EXPECT_NO_THROW(s.validate());
  s.controller.gl_memory = 0;
  s.controller.sampled_oustaloup = true;
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace cdcr
