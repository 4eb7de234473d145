// Controller tuning (include/cdcr/tuning, include/cdcr/io/tuning_yaml.hpp): run a tuning
// file and get what `cdcr tune` writes, as Python objects (no files).
#include "bindings.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "cdcr/tuning/tuning.hpp"

namespace cdcr::python {

void bindTuning(py::module_& m) {
  m.def(
      "_tune",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        io::TuningFile file = io::loadTuningFile(path, overrides);
        tuning::TuningResult r;
        {
          py::gil_scoped_release release;  // minutes of simulations
          r = tuning::tune(file.spec);
        }
        py::dict out;
        out["best_json"] = io::tuningBestJson(file, r);
        out["history_csv"] = io::tuningHistoryCsv(r);
        out["pareto_csv"] = file.spec.algorithm.kind == tuning::Algorithm::Nsga2 ? io::tuningParetoCsv(file, r) : std::string();
        out["wall_time"] = r.run.wall_time;
        return out;
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
      "Runs a tuning file (docs/tuning-file.md) like `cdcr tune`; returns the texts of best.json, history.csv and "
      "pareto.csv (cdcr.tune() parses them). Releases the GIL.");

  m.def(
      "_evaluate_candidate",
      [](const std::string& path, const std::vector<double>& values, const std::vector<std::string>& overrides) {
        const io::TuningFile file = io::loadTuningFile(path, overrides);
        checkSize("values", static_cast<Eigen::Index>(values.size()), static_cast<Eigen::Index>(file.spec.parameters.size()));
        tuning::CandidateOutcome c;
        {
          py::gil_scoped_release release;
          c = tuning::evaluateCandidate(file.spec, values);
        }
        py::dict out;
        out["cost"] = c.cost;
        py::list scenarios;
        for (const tuning::ScenarioOutcome& s : c.scenarios) {
          py::dict d;
          d["scenario"] = s.name;
          d["status"] = io::toString(s.status);
          d["cost"] = s.cost;
          d["message"] = s.message;
          d["ITAE"] = s.metrics.itae;
          d["IAE"] = s.metrics.iae;
          d["ISE"] = s.metrics.ise;
          d["ITSE"] = s.metrics.itse;
          d["control_effort"] = s.metrics.control_effort;
          d["peak_tension"] = s.metrics.peak_tension;
          scenarios.append(d);
        }
        out["scenarios"] = scenarios;
        py::list names;
        for (const tuning::FreeParameter& p : file.spec.parameters) names.append(p.name);
        out["parameters"] = names;
        return out;
      },
      py::arg("path"), py::arg("values"), py::arg("overrides") = std::vector<std::string>{}, CDCR_DOC_evaluateCandidate);
}

}  // namespace cdcr::python
