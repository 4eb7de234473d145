#include "cdcr/control/sampled_controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cdcr/errors.hpp"

namespace cdcr {

SampledLaw::SampledLaw(const PidGains& gains, double Ts, int gl_memory, double derivative_filter, SampledFractionalMethod method,
                       const OustaloupOptions& fractional)
    : g_(gains), ts_(Ts) {
  if (derivative_filter > 0) a_ = std::exp(-Ts / derivative_filter);
  const bool gl = method == SampledFractionalMethod::GrunwaldLetnikov;
  // A sampled filter can only represent frequencies below Nyquist (pi/Ts): an approximation
  // band reaching past it leaves a huge feedthrough (omega_h^mu) that destabilises the loop.
  // The band is therefore capped at 1/Ts (a third of Nyquist).
  OustaloupOptions band = fractional;
  band.omega_h = std::min(band.omega_h, 1.0 / Ts);
  if (g_.lambda != 1.0) {
    if (gl)
      gl_i_.emplace(-g_.lambda, Ts, gl_memory);
    else
      ou_i_ = discretize(realize(Oustaloup(-g_.lambda, band)), Ts);
  }
  if (g_.mu != 1.0) {
    if (gl)
      gl_d_.emplace(g_.mu, Ts, gl_memory);
    else
      ou_d_ = discretize(realize(Oustaloup(g_.mu, band)), Ts);
  }
}

SampledLawState::SampledLawState(const SampledLaw& law) {
  if (law.gl_i_) gl_i.emplace(*law.gl_i_);
  if (law.gl_d_) gl_d.emplace(*law.gl_d_);
  if (law.ou_i_) ou_i.emplace(*law.ou_i_);
  if (law.ou_d_) ou_d.emplace(*law.ou_d_);
}

double step(const SampledLaw& law, SampledLawState& st, double e, double d, bool hold) {
  const double ie = hold ? 0.0 : e;
  double I;
  if (law.gl_i_) {
    I = step(*law.gl_i_, *st.gl_i, ie);
  } else if (law.ou_i_) {
    I = step(*law.ou_i_, *st.ou_i, ie);
  } else {
    st.sum += law.ts_ * ie;
    I = st.sum;
  }
  double D;
  if (law.gl_d_) {
    D = step(*law.gl_d_, *st.gl_d, d);
  } else if (law.ou_d_) {
    D = step(*law.ou_d_, *st.ou_d, d);
  } else {
    D = st.first ? 0.0 : (d - st.previous) / law.ts_;
    st.previous = d;
  }
  st.first = false;
  st.filtered = law.a_ * st.filtered + (1.0 - law.a_) * D;
  const PidGains& g = law.g_;
  return g.kp * e + g.ki * I + g.kd * st.filtered;
}

long sampledSteps(double duration, double Ts) { return static_cast<long>(std::ceil(duration / Ts * (1 - 1e-12))); }

int glMemory(const ControllerSpec& c, double duration) {
  const long run = std::max(1L, sampledSteps(duration, c.sample_time));
  const long wanted = c.gl_memory > 0 ? std::min<long>(c.gl_memory, run) : run;
  return static_cast<int>(std::min<long>(wanted, GrunwaldLetnikov::kMaxMemory));
}

double truncatedIntegralWeight(double lambda, long memory, long samples) {
  if (memory >= samples) return 0.0;
  const auto S = [lambda](long n) { return std::lgamma(n + lambda) - std::lgamma(static_cast<double>(n)); };  // + const
  return -std::expm1(S(memory) - S(samples));
}

namespace {
bool usesGlIntegral(const ControllerSpec& c, const PidGains& g) {
  return c.sample_time > 0 && !c.sampled_oustaloup && g.lambda != 1.0 && g.ki > 0;
}
}  // namespace

std::vector<std::string> memoryWarnings(const ControllerSpec& c, double duration) {
  if (!(c.sample_time > 0)) return {};
  const long run = sampledSteps(duration, c.sample_time), L = glMemory(c, duration);
  std::string modules;
  for (std::size_t k = 0; k < c.modules.size(); ++k) {
    const PidGains& g = c.modules[k];
    if (!usesGlIntegral(c, g) || L >= run) continue;
    modules += fmt::format("{}module {} (lambda = {}): {:.3g} %", modules.empty() ? "" : ", ", k + 1, g.lambda,
                           100.0 * truncatedIntegralWeight(g.lambda, L, run));
  }
  if (modules.empty()) return {};
  return {
      fmt::format("controller.gl_memory = {} samples ({:.6g} s) is shorter than the run ({} samples, {:.6g} s): "
                  "the sampled fractional integral forgets its older past; share of its weight left out by the "
                  "end of the run: {} (set gl_memory: 0, the default, to keep the whole run)",
                  L, L * c.sample_time, run, run * c.sample_time, modules)};
}

void validateGlMemory(const ControllerSpec& c, double duration) {
  if (!(c.sample_time > 0) || c.sampled_oustaloup || c.gl_memory > 0) return;
  bool gl = false;
  for (const PidGains& g : c.modules) gl = gl || g.lambda != 1.0 || g.mu != 1.0;
  const long run = sampledSteps(duration, c.sample_time);
  if (gl && run > GrunwaldLetnikov::kMaxMemory)
    throw InvalidParameter("controller.gl_memory",
                           fmt::format("the default keeps the whole run, {} samples here, more than the largest memory {}; "
                                       "set controller.gl_memory to at most {} samples, or controller.sampled_fractional: oustaloup, got 0",
                                       run, GrunwaldLetnikov::kMaxMemory, GrunwaldLetnikov::kMaxMemory));
}

}  // namespace cdcr
