#include "cdcr/simulation/metrics.hpp"

#include <cmath>
#include <limits>

namespace cdcr {

ControlMetrics controlMetrics(const ClosedLoopScenario& sc, const ClosedLoopTrajectory& tr) {
  ControlMetrics m;
  const auto& t = tr.plant.t;
  const Eigen::Index rows = static_cast<Eigen::Index>(t.size()), n = tr.plant.q.cols();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (rows == 0) return m;
  auto trapezoid = [&](auto f) {
    double s = 0;
    for (Eigen::Index i = 1; i < rows; ++i) s += 0.5 * (f(i) + f(i - 1)) * (t[i] - t[i - 1]);
    return s;
  };
  bool any_active = false;
  for (Eigen::Index k = 0; k < n; ++k) {
    auto e = [&](Eigen::Index i) { return sc.setpoint[k] - tr.plant.q(i, k); };
    m.iae += trapezoid([&](Eigen::Index i) { return std::abs(e(i)); });
    m.ise += trapezoid([&](Eigen::Index i) { return e(i) * e(i); });
    m.itae += trapezoid([&](Eigen::Index i) { return t[i] * std::abs(e(i)); });
    m.itse += trapezoid([&](Eigen::Index i) { return t[i] * e(i) * e(i); });
    m.control_effort += trapezoid([&](Eigen::Index i) { return tr.u(i, k) * tr.u(i, k); });
    m.steady_state_error = std::max(m.steady_state_error, std::abs(e(rows - 1)));
    const double start = tr.plant.q(0, k), step = sc.setpoint[k] - start;
    if (std::abs(step) < 1e-12) continue;
    any_active = true;
    // Progress along the step: 0 at the start, 1 at the set-point.
    auto p = [&](Eigen::Index i) { return (tr.plant.q(i, k) - start) / step; };
    double peak = 0, t10 = nan, t90 = nan, settle = 0;
    for (Eigen::Index i = 0; i < rows; ++i) {
      peak = std::max(peak, p(i));
      if (std::isnan(t10) && p(i) >= 0.1) t10 = t[i];
      if (std::isnan(t90) && p(i) >= 0.9) t90 = t[i];
      if (std::abs(1.0 - p(i)) > 0.02) settle = i + 1 < rows ? t[i + 1] : nan;
    }
    m.overshoot = std::max(m.overshoot, 100.0 * std::max(0.0, peak - 1.0));
    const double rise = t90 - t10;
    m.rise_time = (std::isnan(rise) || std::isnan(m.rise_time)) ? nan : std::max(m.rise_time, rise);
    m.settling_time = (std::isnan(settle) || std::isnan(m.settling_time)) ? nan : std::max(m.settling_time, settle);
  }
  if (!any_active) m.rise_time = m.settling_time = 0;
  m.peak_tension = tr.plant.F.maxCoeff();
  return m;
}

}  // namespace cdcr
