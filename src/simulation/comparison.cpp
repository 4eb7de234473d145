#include "cdcr/simulation/comparison.hpp"

namespace cdcr {

std::vector<ComparisonRow> runComparison(const ComparisonStudy& study, const std::atomic<bool>* stop) {
  std::vector<ComparisonRow> rows;
  for (const ComparisonCase& c : study.cases) {
    if (stop && stop->load()) return rows;
    ComparisonRow r;
    r.controller = c.controller;
    r.setup = c.scenario;
    r.setup.plant.integrator.stop = stop;
    r.scenario = r.setup.plant.name;
    r.run = simulateClosedLoop(r.setup);
    r.setup.plant.integrator.stop = nullptr;
    const IntegrationStatus st = r.run.plant.integration.status;
    r.status = st == IntegrationStatus::Ok            ? RunStatus::Ok
               : st == IntegrationStatus::Interrupted ? RunStatus::Interrupted
                                                      : RunStatus::Diverged;
    r.metrics = controlMetrics(r.setup, r.run);
    r.wall_time = r.run.plant.integration.stats.wall_time;
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace cdcr
