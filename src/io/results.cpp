#include "cdcr/io/results.hpp"

#include <nlohmann/json.hpp>

#include "cdcr/control/sampled_controller.hpp"
#include "summary_json.hpp"

namespace cdcr::io {
namespace {
using json = nlohmann::ordered_json;

json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

json summaryJson(const Scenario& sc, const Trajectory& tr, const RunSummary& s, const ClosedLoopScenario* cl) {
  json j;
  detail::putRunStatus(j, sc, tr.integration);
  j["warnings"] = cl ? memoryWarnings(cl->controller, sc.duration) : std::vector<std::string>{};
  detail::putRunStats(j, sc, tr);
  if (!tr.t.empty()) {
    const auto last = tr.q.rows() - 1;
    j["final"] = {{"t", tr.t.back()}, {"q", vec(tr.q.row(last).transpose())}, {"qd", vec(tr.qd.row(last).transpose())}};
  }
  json tips = json::array();
  for (std::size_t k = 0; k < s.tip_max_displacement.size(); ++k)
    tips.push_back({{"module", k + 1},
                    {"max_displacement", s.tip_max_displacement[k]},
                    {"final", {s.tip_final[k].x(), s.tip_final[k].y(), s.tip_final[k].z()}}});
  j["module_tips"] = tips;
  json modules = json::array();
  for (std::size_t k = 0; k < s.peak_angle.size(); ++k)
    modules.push_back({{"module", k + 1},
                       {"peak_angle", s.peak_angle[k]},
                       {"peak_time", s.peak_time[k]},
                       {"dominant_frequency", s.dominant_frequency[k]}});
  j["module_response"] = modules;
  j["energy"] = {
      {"initial", s.energy_initial}, {"final", s.energy_final}, {"max_drift", s.energy_max_drift}, {"conservative", s.conservative}};
  return j;
}

}  // namespace

std::string simulationSummaryJson(const Scenario& sc, const Trajectory& tr, const RunSummary& s) {
  return summaryJson(sc, tr, s, nullptr).dump(2) + "\n";
}

std::string simulationSummaryJson(const ClosedLoopScenario& cl, const ClosedLoopTrajectory& run, const RunSummary& s) {
  json j = summaryJson(cl.plant, run.plant, s, &cl);
  const json gains = detail::gainsJson(cl.controller);
  j["controller"] = {{"name", cl.controller.name},
                     {"mode", cl.controller.sample_time > 0 ? "sampled" : "continuous"},
                     {"sample_time", cl.controller.sample_time},
                     {"gains", gains},
                     {"setpoint", vec(cl.setpoint)},
                     {"feedforward", cl.controller.feedforward},
                     {"saturated", run.saturated}};
  detail::putMetrics(j["metrics"], controlMetrics(cl, run));
  return j.dump(2) + "\n";
}

}  // namespace cdcr::io
