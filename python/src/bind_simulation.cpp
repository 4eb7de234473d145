// Simulation (include/cdcr/simulation, io/scenario_yaml): scenarios, open- and closed-loop
// runs. A run returns its time series as the columns of the CLI's timeseries.csv and its
// summary as the text of summary.json (the same functions make both).
#include <fmt/format.h>

#include "bindings.hpp"
#include "cdcr/integration/integrator.hpp"
#include "cdcr/io/comparison.hpp"
#include "cdcr/io/results.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/simulation/closed_loop.hpp"

namespace cdcr::python {
namespace {

py::tuple runOpenLoop(const Scenario& sc) {
  sc.validate();
  Trajectory tr;
  Table series;
  RunSummary summary;
  std::string json;
  {
    py::gil_scoped_release release;
    tr = simulate(sc);
    series = timeSeries(sc.robot, tr);
    summary = summarize(sc, series);
    json = io::simulationSummaryJson(sc, tr, summary);
  }
  return py::make_tuple(tableToDict(series), json);
}

py::tuple runClosedLoop(const ClosedLoopScenario& sc) {
  sc.validate();
  Table series;
  std::string json;
  {
    py::gil_scoped_release release;
    const ClosedLoopTrajectory cl = simulateClosedLoop(sc);
    series = closedLoopSeries(sc, cl);
    const RunSummary summary = summarize(sc, series);
    json = io::simulationSummaryJson(sc, cl, summary);
  }
  return py::make_tuple(tableToDict(series), json);
}

/// One `cdcr compare` run: the study's rows, each with its metrics and its series, plus
/// the texts of comparison.csv and comparison.md (the functions the CLI uses).
py::dict runComparisonFile(const std::string& path) {
  const ComparisonStudy study = io::loadComparisonFile(path);
  std::vector<ComparisonRow> rows;
  std::vector<Table> series;
  std::vector<std::string> summaries;
  std::string csv, md;
  {
    py::gil_scoped_release release;
    rows = runComparison(study);
    for (const ComparisonRow& r : rows) {
      series.push_back(closedLoopSeries(r.setup, r.run));
      const RunSummary s = summarize(r.setup, series.back());
      summaries.push_back(io::simulationSummaryJson(r.setup, r.run, s));
    }
    csv = io::comparisonCsv(rows);
    md = io::comparisonMarkdown(study, rows);
  }
  py::list out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ComparisonRow& r = rows[i];
    py::dict row;
    row["controller"] = r.controller;
    row["scenario"] = r.scenario;
    row["status"] = io::toString(r.status);
    row["metrics"] = r.metrics;
    row["wall_time"] = r.wall_time;
    row["columns"] = tableToDict(series[i]);
    row["summary_json"] = summaries[i];
    out.append(row);
  }
  py::dict d;
  d["name"] = study.name;
  d["rows"] = out;
  d["csv"] = csv;
  d["markdown"] = md;
  return d;
}

}  // namespace

void bindSimulation(py::module_& m) {
  py::enum_<IntegrationMethod>(m, "IntegrationMethod")
      .value("dopri5", IntegrationMethod::Dopri5)
      .value("rk4", IntegrationMethod::Rk4)
      .value("rosenbrock4", IntegrationMethod::Rosenbrock4)
      .value("generalized_alpha", IntegrationMethod::GeneralizedAlpha)
      .value("bulirsch_stoer", IntegrationMethod::BulirschStoer);

  py::class_<IntegratorOptions>(m, "IntegratorOptions")
      .def(py::init<>())
      .def_readwrite("method", &IntegratorOptions::method)
      .def_readwrite("rtol", &IntegratorOptions::rtol, CDCR_DOC_IntegratorOptions_rtol)
      .def_readwrite("atol", &IntegratorOptions::atol, CDCR_DOC_IntegratorOptions_atol)
      .def_readwrite("step", &IntegratorOptions::step, CDCR_DOC_IntegratorOptions_step)
      .def_readwrite("max_steps", &IntegratorOptions::max_steps, CDCR_DOC_IntegratorOptions_max_steps)
      .def_readwrite("rho_inf", &IntegratorOptions::rho_inf, CDCR_DOC_IntegratorOptions_rho_inf)
      .def("validate", &IntegratorOptions::validate, CDCR_DOC_IntegratorOptions_validate);

  py::class_<TensionProfile> tp(m, "TensionProfile", CDCR_DOC_TensionProfile);
  py::enum_<TensionProfile::Kind>(tp, "Kind")
      .value("constant", TensionProfile::Kind::Constant)
      .value("step", TensionProfile::Kind::Step)
      .value("ramp", TensionProfile::Kind::Ramp)
      .value("sine", TensionProfile::Kind::Sine)
      .value("table", TensionProfile::Kind::Table);
  tp.def(py::init<>())
      .def_readwrite("kind", &TensionProfile::kind)
      .def_readwrite("cable", &TensionProfile::cable, CDCR_DOC_TensionProfile_cable)
      .def_readwrite("value", &TensionProfile::value, CDCR_DOC_TensionProfile_value)
      .def_readwrite("before", &TensionProfile::before, CDCR_DOC_TensionProfile_before)
      .def_readwrite("t0", &TensionProfile::t0, CDCR_DOC_TensionProfile_t0)
      .def_readwrite("t1", &TensionProfile::t1, CDCR_DOC_TensionProfile_t1)
      .def_readwrite("from_", &TensionProfile::from, CDCR_DOC_TensionProfile_from)
      .def_readwrite("to", &TensionProfile::to, CDCR_DOC_TensionProfile_to)
      .def_readwrite("offset", &TensionProfile::offset, CDCR_DOC_TensionProfile_offset)
      .def_readwrite("amplitude", &TensionProfile::amplitude, CDCR_DOC_TensionProfile_amplitude)
      .def_readwrite("frequency", &TensionProfile::frequency, CDCR_DOC_TensionProfile_frequency)
      .def_readwrite("phase", &TensionProfile::phase, CDCR_DOC_TensionProfile_phase)
      .def_readwrite("times", &TensionProfile::times, CDCR_DOC_TensionProfile_times)
      .def_readwrite("values", &TensionProfile::values, CDCR_DOC_TensionProfile_values)
      .def("__call__", &TensionProfile::operator(), py::arg("t"), "The tension at time t [s], in N.");

  py::class_<InputSchedule>(m, "InputSchedule", CDCR_DOC_InputSchedule)
      .def(py::init<>())
      .def_readwrite("ncables", &InputSchedule::ncables)
      .def_readwrite("profiles", &InputSchedule::profiles)
      .def(
          "tensions",
          [](const InputSchedule& s, double t) {
            Eigen::VectorXd F(s.ncables);
            s.tensions(t, F);
            return F;
          },
          py::arg("t"), CDCR_DOC_InputSchedule_tensions);

  py::class_<Scenario>(m, "Scenario", CDCR_DOC_Scenario)
      .def(py::init<>())
      .def_readwrite("name", &Scenario::name)
      .def_readwrite("robot", &Scenario::robot)
      .def_readwrite("q0", &Scenario::q0, CDCR_DOC_Scenario_q0)
      .def_readwrite("qd0", &Scenario::qd0, CDCR_DOC_Scenario_qd0)
      .def_readwrite("inputs", &Scenario::inputs, CDCR_DOC_Scenario_inputs)
      .def_readwrite("duration", &Scenario::duration, CDCR_DOC_Scenario_duration)
      .def_readwrite("dt_out", &Scenario::dt_out, CDCR_DOC_Scenario_dt_out)
      .def_readwrite("integrator", &Scenario::integrator)
      .def("validate", &Scenario::validate, CDCR_DOC_Scenario_validate)
      .def("output_times", &Scenario::outputTimes, CDCR_DOC_Scenario_outputTimes);

  py::class_<ClosedLoopScenario>(m, "ClosedLoopScenario")
      .def(py::init<>())
      .def_readwrite("plant", &ClosedLoopScenario::plant, CDCR_DOC_ClosedLoopScenario_plant)
      .def_readwrite("controller", &ClosedLoopScenario::controller)
      .def_readwrite("setpoint", &ClosedLoopScenario::setpoint, CDCR_DOC_ClosedLoopScenario_setpoint)
      .def("validate", &ClosedLoopScenario::validate);

  py::class_<io::ScenarioFile>(m, "ScenarioFile", CDCR_DOC_ScenarioFile)
      .def_readwrite("plant", &io::ScenarioFile::plant)
      .def_readwrite("closed_loop", &io::ScenarioFile::closed_loop)
      .def_property_readonly("is_closed_loop", [](const io::ScenarioFile& f) { return f.closed_loop.has_value(); });

  m.def("load_scenario", &io::loadScenario, py::arg("path"), py::arg("overrides") = std::vector<std::string>{}, CDCR_DOC_loadScenario);

  py::class_<ControlMetrics>(m, "ControlMetrics", "Metrics of a closed-loop set-point run (sums over modules).")
      .def_readonly("iae", &ControlMetrics::iae, "IAE = sum_k int |e_k| dt [rad s]")
      .def_readonly("ise", &ControlMetrics::ise, "ISE = sum_k int e_k^2 dt [rad^2 s]")
      .def_readonly("itae", &ControlMetrics::itae, "ITAE = sum_k int t |e_k| dt [rad s^2]")
      .def_readonly("overshoot", &ControlMetrics::overshoot, CDCR_DOC_ControlMetrics_overshoot)
      .def_readonly("rise_time", &ControlMetrics::rise_time, CDCR_DOC_ControlMetrics_rise_time)
      .def_readonly("settling_time", &ControlMetrics::settling_time, CDCR_DOC_ControlMetrics_settling_time)
      .def_readonly("steady_state_error", &ControlMetrics::steady_state_error, CDCR_DOC_ControlMetrics_steady_state_error)
      .def_readonly("peak_tension", &ControlMetrics::peak_tension, CDCR_DOC_ControlMetrics_peak_tension)
      .def_readonly("itse", &ControlMetrics::itse, "ITSE = sum_k int t e_k^2 dt [rad^2 s^2]")
      .def_readonly("control_effort", &ControlMetrics::control_effort, CDCR_DOC_ControlMetrics_control_effort)
      .def("__repr__", [](const ControlMetrics& c) {
        return fmt::format(
            "ControlMetrics(itae={}, iae={}, ise={}, itse={}, overshoot={}, rise_time={}, settling_time={}, "
            "steady_state_error={}, peak_tension={}, control_effort={})",
            c.itae, c.iae, c.ise, c.itse, c.overshoot, c.rise_time, c.settling_time, c.steady_state_error, c.peak_tension,
            c.control_effort);
      });

  m.def("_compare", &runComparisonFile, py::arg("path"),
        CDCR_DOC_runComparison
        " From a comparison file (docs/scenario-file.md); returns a dict with name, rows "
        "(controller, scenario, status, metrics, wall_time, columns, summary_json), csv and "
        "markdown (the texts of comparison.csv and comparison.md).");

  m.def("_simulate", &runOpenLoop, py::arg("scenario"), CDCR_DOC_simulate " Returns (columns: dict name -> array, summary.json text).");
  m.def("_simulate_closed_loop", &runClosedLoop, py::arg("scenario"),
        CDCR_DOC_simulateClosedLoop " Returns (columns: dict name -> array, summary.json text).");
}

}  // namespace cdcr::python
