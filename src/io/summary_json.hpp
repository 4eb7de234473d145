// Internal: the pieces that every run summary (summary.json of cdcr simulate and cdcr track,
// best.json of cdcr tune, comparison.json of cdcr compare) writes the same way.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>

#include "cdcr/control/controller.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/simulation/metrics.hpp"
#include "cdcr/simulation/simulate.hpp"

namespace cdcr::io::detail {

using ojson = nlohmann::ordered_json;

/// scenario, robot, status ("ok" / "diverged" / "interrupted"), diverged_at [s] (null unless
/// diverged), message.
inline void putRunStatus(ojson& j, const Scenario& sc, const IntegrationResult& ig) {
  const bool diverged = ig.status == IntegrationStatus::Diverged;
  j["scenario"] = sc.name;
  j["robot"] = robotLabel(sc.robot);  // "<preset> (modified)" for a changed preset
  j["status"] = ig.status == IntegrationStatus::Ok ? "ok" : diverged ? "diverged" : "interrupted";
  j["diverged_at"] = diverged ? ojson(ig.end_time) : ojson(nullptr);
  j["message"] = ig.message;
}

/// duration, end_time, samples, dt_out [s], the integrator's settings and statistics, wall_time [s].
inline void putRunStats(ojson& j, const Scenario& sc, const Trajectory& tr) {
  const IntegrationResult& ig = tr.integration;
  j["duration"] = sc.duration;
  j["end_time"] = tr.t.empty() ? 0.0 : tr.t.back();
  j["samples"] = tr.t.size();
  j["dt_out"] = sc.dt_out;
  j["integrator"] = {{"method", toString(sc.integrator.method)},
                     {"rtol", sc.integrator.rtol},
                     {"atol", sc.integrator.atol},
                     {"step", sc.integrator.step},
                     {"steps", ig.stats.steps},
                     {"rhs_evaluations", ig.stats.rhs_evaluations},
                     {"jacobian_evaluations", ig.stats.jacobian_evaluations}};
  j["wall_time"] = ig.stats.wall_time;
}

/// The metrics of a closed-loop run by their names in the files: IAE, ISE, ITAE, ITSE,
/// overshoot, rise_time, settling_time (null when undefined), steady_state_error,
/// peak_tension, control_effort; added to `j` in that order.
inline void putMetrics(ojson& j, const ControlMetrics& m) {
  auto finite = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
  j["IAE"] = m.iae;
  j["ISE"] = m.ise;
  j["ITAE"] = m.itae;
  j["ITSE"] = m.itse;
  j["overshoot"] = m.overshoot;
  j["rise_time"] = finite(m.rise_time);
  j["settling_time"] = finite(m.settling_time);
  j["steady_state_error"] = m.steady_state_error;
  j["peak_tension"] = m.peak_tension;
  j["control_effort"] = m.control_effort;
}

/// [{kp, ki, kd, lambda, mu}] per module.
inline ojson gainsJson(const ControllerSpec& c) {
  ojson gains = ojson::array();
  for (const PidGains& g : c.modules) gains.push_back({{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"lambda", g.lambda}, {"mu", g.mu}});
  return gains;
}

}  // namespace cdcr::io::detail
