#include "cdcr/simulation/inputs.hpp"

#include "cdcr/model/robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cdcr {

double TensionProfile::operator()(double t) const {
  switch (kind) {
    case Kind::Constant: return value;
    case Kind::Step: return t < t0 ? before : value;
    case Kind::Ramp:
      if (t <= t0) return from;
      if (t >= t1) return to;
      return from + (to - from) * (t - t0) / (t1 - t0);
    case Kind::Sine: return offset + amplitude * std::sin(2.0 * std::numbers::pi * frequency * t + phase);
    case Kind::Table: {
      if (t <= times.front()) return values.front();
      if (t >= times.back()) return values.back();
      const auto it = std::upper_bound(times.begin(), times.end(), t);
      const std::size_t i = static_cast<std::size_t>(it - times.begin());
      const double a = (t - times[i - 1]) / (times[i] - times[i - 1]);
      return values[i - 1] + a * (values[i] - values[i - 1]);
    }
  }
  return 0.0;
}

std::vector<double> TensionProfile::breakpoints() const {
  switch (kind) {
    case Kind::Step: return {t0};
    case Kind::Ramp: return {t0, t1};
    default: return {};
  }
}

void TensionProfile::validate(const std::string& where, int ncables) const {
  auto bad = [&](const std::string& field, double v, const char* rule) {
    throw InvalidParameter(fmt::format("{}.{}", where, field), fmt::format("{}, got {}", rule, v));
  };
  auto finite = [&](const std::string& field, double v) {
    if (!std::isfinite(v)) bad(field, v, "must be finite");
  };
  auto tension = [&](const std::string& field, double v) {
    if (!std::isfinite(v) || v < 0) bad(field, v, "must be a finite tension >= 0 [N] (cables can only pull)");
  };
  if (cable < 0 || cable >= ncables)
    throw InvalidParameter(fmt::format("{}.cable", where),
                           fmt::format("the robot has cables 1_1 .. {}_2, got index {}", ncables / 2, cable));
  switch (kind) {
    case Kind::Constant: tension("value", value); break;
    case Kind::Step:
      tension("value", value);
      tension("before", before);
      finite("t0", t0);
      break;
    case Kind::Ramp:
      tension("from", from);
      tension("to", to);
      finite("t0", t0);
      finite("t1", t1);
      if (!(t1 > t0)) bad("t1", t1, fmt::format("must be later than t0 = {}", t0).c_str());
      break;
    case Kind::Sine:
      finite("amplitude", amplitude);
      finite("frequency", frequency);
      finite("phase", phase);
      tension("offset", offset);
      if (offset - std::abs(amplitude) < 0)
        bad("amplitude", amplitude, fmt::format("must not exceed offset = {} (the tension would go negative)", offset).c_str());
      break;
    case Kind::Table:
      if (times.size() < 1 || times.size() != values.size())
        throw InvalidParameter(where, "a table needs at least one (time, tension) row");
      for (std::size_t i = 0; i < times.size(); ++i) {
        finite(fmt::format("t[{}]", i), times[i]);
        tension(fmt::format("F{}[{}]", cableName(cable), i), values[i]);
        if (i > 0 && !(times[i] > times[i - 1])) bad(fmt::format("t[{}]", i), times[i], "times must increase strictly");
      }
      break;
  }
}

void InputSchedule::tensions(double t, Eigen::Ref<Eigen::VectorXd> F) const {
  F.setZero();
  for (const TensionProfile& p : profiles) F[p.cable] += p(t);
}

std::vector<double> InputSchedule::breakpoints() const {
  std::vector<double> b;
  for (const TensionProfile& p : profiles)
    for (double t : p.breakpoints()) b.push_back(t);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

}  // namespace cdcr
