// cdcr compare: several controllers on the same closed-loop scenarios, a table of metrics.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cdcr/control/sampled_controller.hpp"
#include "cdcr/io/comparison.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/geometry_json.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/results.hpp"
#include "cli_util.hpp"
#include "signals.hpp"
#include "commands.hpp"

namespace cdcr::cli {
namespace {

struct CompareOptions {
  std::string file, out;
  std::vector<std::string> sets;
};

int runCompare(const CompareOptions& o) {
  ComparisonStudy study;
  try {
    study = io::loadComparisonFile(o.file, o.sets);
    io::currentRun().inputs = io::resolvedComparisonInputs(o.file, o.sets);
  } catch (const InvalidParameter& e) {
    throw UsageError(e.what());
  }
  io::OutputDir out("--out", o.out);  // checked and prepared before the runs
  const std::vector<ComparisonRow> rows = runComparison(study, &stopRequested());
  out.commit(io::comparisonFiles(study, rows));
  std::cout << io::comparisonMarkdown(study, rows);
  const std::size_t planned = study.cases.size();
  if (stopRequested()) {
    std::size_t done = 0;
    for (const ComparisonRow& r : rows) done += r.status != RunStatus::Interrupted;
    std::cerr << fmt::format("cdcr: compare: stopped by {} after {} of {} runs (those done are in {})\n", stopSignalName(), done, planned,
                             o.out);
    return kFailure;
  }
  int diverged = 0;
  for (const ComparisonRow& r : rows) diverged += r.status != RunStatus::Ok;
  for (const ComparisonRow& r : rows)
    for (const std::string& w : memoryWarnings(r.setup.controller, r.setup.plant.duration))
      std::cerr << fmt::format("cdcr: warning: {} on {}: {}\n", r.controller, r.scenario, w);
  if (diverged) std::cerr << fmt::format("cdcr: {} of {} runs diverged (rows marked)\n", diverged, rows.size());
  return diverged ? kFailure : kOk;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand("compare", "Run several controllers on closed-loop scenarios; write a table of metrics");
  sub->add_option("file", o->file, "Comparison file (YAML, see docs/scenario-file.md)")->required();
  sub->add_option("--out", o->out, "Output folder: comparison.csv/.md/.json and runs/")->required();
  sub->add_option("--set", o->sets, "Override a key of the comparison file: key.path=value (YAML value); repeatable");
  return {sub, [o] { return runCompare(*o); }};
}

}  // namespace cdcr::cli
