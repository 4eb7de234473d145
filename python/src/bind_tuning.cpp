// Controller tuning (include/cdcr/tuning, include/cdcr/io/tuning_yaml.hpp): run a tuning
// file and get what `cdcr tune` writes, as Python objects (no files).
#include <fmt/format.h>

#include <stdexcept>

#include "bindings.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "cdcr/tuning/tuning.hpp"

namespace cdcr::python {
namespace {

// One island's outcome as plain Python values (ints, floats: doubles exactly), so that it
// travels between processes (pickle) unchanged.
py::dict islandDict(const tuning::IslandRun& r) {
  py::dict d;
  d["island"] = r.island;
  d["seed"] = r.outcome.seed;
  d["algorithm"] = tuning::algorithmName(r.outcome.algorithm);
  d["best_cost"] = r.outcome.best_cost;
  d["evaluations"] = r.run.evaluations;
  d["best_x"] = r.run.best_x;
  d["best_f"] = r.run.best_f;
  py::list history;
  for (const tuning::GenerationRecord& g : r.run.history)
    history.append(py::make_tuple(g.generation, g.evaluations, g.best, g.mean, g.wall_time));
  d["history"] = history;
  d["front_x"] = r.run.front_x;
  d["front_f"] = r.run.front_f;
  d["generations"] = r.run.generations;
  d["stopped_by"] = static_cast<int>(r.run.stopped_by);
  d["wall_time"] = r.run.wall_time;
  return d;
}

tuning::IslandRun islandFromDict(const py::dict& d) {
  tuning::IslandRun r;
  r.island = d["island"].cast<int>();
  r.outcome.seed = d["seed"].cast<unsigned>();
  r.outcome.algorithm = tuning::algorithmFromName(d["algorithm"].cast<std::string>());
  r.outcome.best_cost = d["best_cost"].cast<double>();
  r.outcome.evaluations = d["evaluations"].cast<long>();
  r.run.evaluations = r.outcome.evaluations;
  r.run.best_x = d["best_x"].cast<std::vector<double>>();
  r.run.best_f = d["best_f"].cast<std::vector<double>>();
  for (const py::handle h : d["history"].cast<py::list>()) {
    const auto t = h.cast<py::tuple>();
    r.run.history.push_back({t[0].cast<int>(), t[1].cast<long>(), t[2].cast<double>(), t[3].cast<double>(), t[4].cast<double>()});
  }
  r.run.front_x = d["front_x"].cast<std::vector<std::vector<double>>>();
  r.run.front_f = d["front_f"].cast<std::vector<std::vector<double>>>();
  r.run.generations = d["generations"].cast<int>();
  const int stopped = d["stopped_by"].cast<int>();
  if (stopped < 0 || stopped > static_cast<int>(tuning::StopReason::Interrupted))
    throw std::invalid_argument(fmt::format("island outcome: stopped_by {} is not a stop reason", stopped));
  r.run.stopped_by = static_cast<tuning::StopReason>(stopped);
  r.run.wall_time = d["wall_time"].cast<double>();
  return r;
}

}  // namespace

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
      "_tuning_prepare",
      [](const std::string& path, const std::vector<std::string>& overrides, const std::string& out) {
        const io::TuningFile file = io::loadTuningFile(path, overrides);
        io::ResolvedInputs in = io::resolvedTuningInputs(path, overrides);
        io::writeTuningDefaults(in, file);
        io::OutputDir::check("--out", out);
        py::list files;
        for (const auto& [name, content] : in.files) files.append(py::make_tuple(name, py::bytes(content)));
        py::dict d;
        d["islands"] = file.spec.islands;
        d["seed"] = file.spec.seed;
        d["name"] = file.spec.name;
        d["inputs"] = files;
        return d;
      },
      py::arg("path"), py::arg("overrides"), py::arg("out"),
      "Loads and checks a tuning file as `cdcr tune` does (with `overrides` as --set) and the folder `out` (nothing is "
      "created); returns a dict: islands, seed, name, inputs (the (name, bytes) of its inputs/, tuning.yaml with every "
      "default written out, from which a worker loads the same spec). Raises cdcr.InvalidParameter.");

  m.def(
      "_tune_island",
      [](const std::string& path, int island, const std::vector<std::string>& overrides) {
        const io::TuningFile file = io::loadTuningFile(path, overrides);
        tuning::IslandRun r;
        {
          py::gil_scoped_release release;
          r = tuning::tuneIsland(file.spec, island);
        }
        return islandDict(r);
      },
      py::arg("path"), py::arg("island"), py::arg("overrides") = std::vector<std::string>{},
      "Runs one island of a tuning file (tuning::tuneIsland); returns its outcome as a dict of plain values (island, seed, "
      "algorithm, best_cost, evaluations, best_x, best_f, history, front_x, front_f, generations, stopped_by, wall_time) for "
      "_tune_merge. Releases the GIL.");

  m.def(
      "_tune_merge",
      [](const std::string& path, const std::vector<std::string>& overrides, const py::list& islands, const std::string& out,
         const std::vector<std::string>& argv, int threads) {
        const io::TuningFile file = io::loadTuningFile(path, overrides);
        std::vector<tuning::IslandRun> runs;
        for (const py::handle h : islands) runs.push_back(islandFromDict(h.cast<py::dict>()));
        tuning::TuningResult r;
        {
          py::gil_scoped_release release;
          r = tuning::mergeIslands(file.spec, std::move(runs));
        }
        if (r.run.best_x.empty()) throw std::runtime_error("tuning: no island completed a generation; nothing written");
        std::vector<const char*> args;
        for (const std::string& a : argv) args.push_back(a.c_str());
        io::beginRun(static_cast<int>(args.size()), args.data(), "tune");
        io::RunRecord& rec = io::currentRun();
        rec.inputs = io::resolvedTuningInputs(path, overrides);
        io::writeTuningDefaults(rec.inputs, file);
        rec.threads = threads;
        rec.seeds = {{"seed", file.spec.seed}};
        io::OutputDir dir("--out", out);
        dir.commit(io::tuningFiles(file, r, threads));
        py::dict d;
        d["cost"] = r.best.cost;
        d["start_cost"] = r.start.cost;
        d["best_island"] = r.best_island;
        d["evaluations"] = r.run.evaluations;
        d["params"] = py::dict();
        for (std::size_t i = 0; i < r.parameter_names.size(); ++i) d["params"][py::str(r.parameter_names[i])] = r.run.best_x[i];
        return d;
      },
      py::arg("path"), py::arg("overrides"), py::arg("islands"), py::arg("out"), py::arg("argv"), py::arg("threads"),
      "Merges the outcomes of _tune_island for islands 0, 1, ... (tuning::mergeIslands) and writes the folder `out` as "
      "`cdcr tune` does (provenance.json with `argv` and `threads`); returns a dict: cost, start_cost, best_island, "
      "evaluations, params.");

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
