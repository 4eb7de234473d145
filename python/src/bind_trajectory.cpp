// Trajectory tracking (include/cdcr/trajectory, kinematics/inverse_kinematics.hpp,
// io/track_file.hpp): inverse kinematics, the workspace, inverse dynamics, and tracking
// files run like `cdcr track`, returning the CLI's columns.
#include "bindings.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/kinematics/inverse_kinematics.hpp"
#include "cdcr/trajectory/tracking.hpp"

namespace cdcr::python {

void bindTrajectory(py::module_& m) {
  py::class_<IkOptions>(m, "IkOptions", "Options of solve_ik (inverse kinematics of the tip position).")
      .def(py::init<>())
      .def_readwrite("weights", &IkOptions::weights, CDCR_DOC_IkOptions_weights)
      .def_readwrite("max_iterations", &IkOptions::max_iterations, CDCR_DOC_IkOptions_max_iterations)
      .def_readwrite("multi_start", &IkOptions::multi_start, CDCR_DOC_IkOptions_multi_start)
      .def_readwrite("max_starts", &IkOptions::max_starts, CDCR_DOC_IkOptions_max_starts)
      .def_readwrite("gradient_tolerance", &IkOptions::gradient_tolerance, CDCR_DOC_IkOptions_gradient_tolerance);

  py::class_<IkResult>(m, "IkResult", "The answer of solve_ik.")
      .def_readonly("theta", &IkResult::theta, CDCR_DOC_IkResult_theta)
      .def_readonly("tip", &IkResult::tip, CDCR_DOC_IkResult_tip)
      .def_readonly("distance", &IkResult::distance, CDCR_DOC_IkResult_distance)
      .def_readonly("iterations", &IkResult::iterations, CDCR_DOC_IkResult_iterations)
      .def_readonly("starts", &IkResult::starts, CDCR_DOC_IkResult_starts)
      .def_property_readonly(
          "status", [](const IkResult& r) { return toString(r.status); }, "\"converged\", \"nearest_point\" or \"not_converged\"");

  m.def(
      "solve_ik",
      [](const Robot& robot, const Eigen::Vector3d& target, std::optional<Eigen::VectorXd> guess, const IkOptions& options) {
        robot.validate();
        const Eigen::VectorXd g = guess ? *guess : Eigen::VectorXd::Zero(robot.nq());
        checkSize("guess", g.size(), robot.nq());
        Data data(robot);
        return solveIk(robot, data, target, g, options);
      },
      py::arg("robot"), py::arg("target"), py::arg("guess") = std::nullopt, py::arg("options") = IkOptions{}, CDCR_DOC_solveIk);

  m.def("default_joint_limits", &defaultJointLimits, py::arg("robot"), CDCR_DOC_defaultJointLimits);

  m.def(
      "sample_workspace",
      [](const Robot& robot, std::optional<Eigen::VectorXd> limits, int per_module) {
        robot.validate();
        const Eigen::VectorXd b = limits ? *limits : defaultJointLimits(robot);
        checkSize("limits", b.size(), robot.nq());
        const WorkspaceSample w = sampleWorkspace(robot, b, per_module);
        return py::make_tuple(w.theta, Eigen::MatrixXd(w.tip));
      },
      py::arg("robot"), py::arg("limits") = std::nullopt, py::arg("per_module") = 41,
      "A grid over the box |theta_k| <= limits_k (default: the model's range) with per_module points per module. "
      "Returns (theta (samples, N) [rad], tip (samples, 3) [m]); module 1 varies slowest.");

  m.def(
      "inverse_dynamics",
      [](const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
        robot.validate();
        checkSize("q", q.size(), robot.nq());
        checkSize("qd", qd.size(), robot.nq());
        checkSize("qdd", qdd.size(), robot.nq());
        Data data(robot);
        return Eigen::VectorXd(inverseDynamics(robot, data, q, qd, qdd));
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), py::arg("qdd"), CDCR_DOC_inverseDynamics);

  m.def(
      "_track",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        const io::TrackFile f = io::loadTrackFile(path, overrides);
        TrackingRun run;
        Table series;
        TrackingSummary summary;
        {
          py::gil_scoped_release release;
          run = simulateTracking(f.scenario);
          series = trackingSeries(f.scenario, run);
          summary = summarizeTracking(f.scenario, series);
        }
        return py::make_tuple(tableToDict(series), io::trackingSummaryJson(f, run, summary));
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
      "Runs a tracking file like `cdcr track`: (columns of timeseries.csv, summary.json text). Releases the GIL.");
}

}  // namespace cdcr::python
