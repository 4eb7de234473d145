// One module's sampled (zero-order-hold) Eq. (17), split as the project does everywhere:
// an immutable description (gains, sample time, the discretised operators) that any number
// of runs share, and a state that one run owns.
//
//   integral    lambda = 1: T_s sum e (the right-endpoint rule: GL of order -1, full memory)
//               lambda != 1: GL sum of order -lambda over the memory given (a run uses
//               glMemory(): the whole run unless controller.gl_memory says otherwise), or the
//               ZOH-discretised Oustaloup s^-lambda (fractional_method = Oustaloup; its band
//               is capped at 1/Ts, a third of Nyquist)
//   derivative  mu = 1: backward difference (GL of order 1), else GL of order mu or the
//               discretised Oustaloup s^mu
//   filter      optional y_n = a y_{n-1} + (1 - a) D_n, a = exp(-T_s / T_f)
// so the unit orders reproduce the integer PID exactly. step() allocates nothing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cdcr/control/controller.hpp"
#include "cdcr/control/fractional.hpp"

namespace cdcr {

enum class SampledFractionalMethod { GrunwaldLetnikov, Oustaloup };

class SampledLaw {
 public:
  /// Ts > 0 [s]; gl_memory >= 1 the memory of the GL sums [samples] (glMemory() gives a run's);
  /// derivative_filter T_f >= 0 [s]; `fractional` the Oustaloup options when method == Oustaloup.
  SampledLaw(const PidGains& gains, double Ts, int gl_memory, double derivative_filter,
             SampledFractionalMethod method = SampledFractionalMethod::GrunwaldLetnikov, const OustaloupOptions& fractional = {});
  const PidGains& gains() const { return g_; }
  double sampleTime() const { return ts_; }

 private:
  friend struct SampledLawState;
  friend double step(const SampledLaw&, struct SampledLawState&, double, double, bool);
  PidGains g_;
  double ts_, a_ = 0.0;
  std::optional<GrunwaldLetnikov> gl_i_, gl_d_;
  std::optional<DiscreteStateSpace> ou_i_, ou_d_;
};

struct SampledLawState {
  explicit SampledLawState(const SampledLaw& law);
  std::optional<GrunwaldLetnikovState> gl_i, gl_d;
  std::optional<DiscreteState> ou_i, ou_d;
  double sum = 0.0, previous = 0.0, filtered = 0.0;
  bool first = true;
};

/// One sample: e the error [rad], d the signal the derivative acts on (e, or -theta on
/// measurement) [rad]; hold_integral feeds the integral 0 instead of e (conditional
/// integration). Returns u before output limits [N].
double step(const SampledLaw& law, SampledLawState& state, double e, double d, bool hold_integral);

// ---- memory of the sampled fractional terms over a run ----

/// Controller samples of a sampled run of `duration` [s] at period Ts [s]: the updates at
/// t = 0, Ts, 2 Ts, ... before `duration` (the last one's output is held up to the end).
long sampledSteps(double duration, double Ts);

/// The GL memory a sampled run of `duration` [s] uses [samples]: controller.gl_memory when
/// set (> 0), else (0, the default) the whole run, so that the sums are the exact GL sums;
/// never more than the run's samples (older lags would multiply zeros). >= 1.
int glMemory(const ControllerSpec& controller, double duration);

/// The share of a GL integral's weight (order lambda in (0, 2)) that a memory of `memory`
/// samples leaves out at the `samples`-th sample: 1 - S_L/S_N with S_n = sum_{j<n} w_j =
/// Gamma(n + lambda)/(Gamma(lambda + 1) Gamma(n)) (the weights are positive), L = memory,
/// N = samples; 0 when L >= N. It is the relative shortfall of the integral of a constant
/// signal, about 1 - (L/N)^lambda. [-]
double truncatedIntegralWeight(double lambda, long memory, long samples);

/// The warnings of a run of `duration` [s] about the memory of its sampled fractional
/// integrals: one text (naming controller.gl_memory and, per module, the share of the weight
/// left out) when some module's GL integral (K_I > 0, lambda != 1) remembers fewer samples
/// than the run takes; empty otherwise (continuous mode, Oustaloup terms, full memory).
std::vector<std::string> memoryWarnings(const ControllerSpec& controller, double duration);

/// Throws std::invalid_argument naming controller.gl_memory when the default (whole-run)
/// memory of a sampled GL run of `duration` [s] exceeds GrunwaldLetnikov::kMaxMemory.
void validateGlMemory(const ControllerSpec& controller, double duration);

}  // namespace cdcr
