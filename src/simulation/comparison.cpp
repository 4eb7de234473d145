#include "cdcr/simulation/comparison.hpp"

namespace cdcr {

std::vector<ComparisonRow> runComparison(const ComparisonStudy& study) {
  std::vector<ComparisonRow> rows;
  for (const ComparisonCase& c : study.cases) {
    ComparisonRow r;
    r.controller = c.controller;
    r.setup = c.scenario;
    r.scenario = r.setup.plant.name;
    r.run = simulateClosedLoop(r.setup);
    r.status = r.run.plant.integration.status == IntegrationStatus::Ok ? RunStatus::Ok : RunStatus::Diverged;
    r.metrics = controlMetrics(r.setup, r.run);
    r.wall_time = r.run.plant.integration.stats.wall_time;
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace cdcr
