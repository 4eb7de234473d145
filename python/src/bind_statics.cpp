// Statics (include/cdcr/statics): equilibria and tension sweeps. static_sweep returns the
// columns of the CLI's static.csv (cdcr static).
#include <fmt/format.h>

#include "bindings.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/statics/equilibrium.hpp"

namespace cdcr::python {

void bindStatics(py::module_& m) {
  py::class_<EquilibriumOptions>(m, "EquilibriumOptions")
      .def(py::init<>())
      .def_readwrite("tolerance", &EquilibriumOptions::tolerance, CDCR_DOC_EquilibriumOptions_tolerance)
      .def_readwrite("max_iterations", &EquilibriumOptions::max_iterations, CDCR_DOC_EquilibriumOptions_max_iterations);

  py::class_<Equilibrium>(m, "Equilibrium")
      .def_readonly("q", &Equilibrium::q, CDCR_DOC_Equilibrium_q)
      .def_readonly("residual", &Equilibrium::residual, CDCR_DOC_Equilibrium_residual)
      .def_readonly("iterations", &Equilibrium::iterations)
      .def_readonly("converged", &Equilibrium::converged)
      .def_readonly("stable", &Equilibrium::stable, CDCR_DOC_Equilibrium_stable)
      .def("__repr__", [](const Equilibrium& e) {
        return fmt::format("Equilibrium(q={}, residual={}, iterations={}, converged={}, stable={})", reprList(e.q), e.residual,
                           e.iterations, e.converged ? "True" : "False", e.stable ? "True" : "False");
      });

  m.def(
      "solve_equilibrium",
      [](const Robot& robot, const Eigen::VectorXd& Q, std::optional<Eigen::VectorXd> guess, const EquilibriumOptions& options) {
        checkSize("Q", Q.size(), robot.nq());
        const Eigen::VectorXd g = guess ? *guess : Eigen::VectorXd::Zero(robot.nq());
        checkSize("guess", g.size(), robot.nq());
        Data data(robot);
        py::gil_scoped_release release;
        return solveEquilibrium(robot, data, Q, g, options);
      },
      py::arg("robot"), py::arg("Q"), py::arg("guess") = py::none(), py::arg("options") = EquilibriumOptions{},
      CDCR_DOC_solveEquilibrium "\n\nQ: generalized forces (N,) [N m]; guess: start (default upright).");

  m.def(
      "static_sweep",
      [](const Robot& robot, const std::vector<int>& cables, const std::vector<double>& tensions, const EquilibriumOptions& options) {
        for (int c : cables)
          if (c < 0 || c >= robot.ncables())
            throw std::invalid_argument("cables: index " + std::to_string(c) + " outside 0.." + std::to_string(robot.ncables() - 1));
        std::vector<SweepPoint> sweep;
        {
          py::gil_scoped_release release;
          sweep = staticSweep(robot, cables, tensions, options);
        }
        const auto n = static_cast<py::ssize_t>(sweep.size());
        const int nq = robot.nq();
        py::dict d;
        auto column = [&](const std::string& name, auto get) {
          py::array_t<double> a(n);
          auto w = a.mutable_unchecked<1>();
          for (py::ssize_t i = 0; i < n; ++i) w(i) = get(sweep[static_cast<std::size_t>(i)]);
          d[py::str(name)] = a;
        };
        column("tension", [](const SweepPoint& p) { return p.tension; });
        // The module angles (pcc: the sum of each module's segment angles; cosserat: from the
        // rod's frames, which has no q), and the cosserat model's twists, as static.csv has them.
        for (int k = 0; k < nq; ++k) column("theta" + std::to_string(k + 1), [k](const SweepPoint& p) { return p.theta[k]; });
        if (robot.model.type == ModelType::cosserat)
          for (int k = 0; k < nq; ++k) column("twist" + std::to_string(k + 1), [k](const SweepPoint& p) { return p.twist[k]; });
        column("tip_x", [](const SweepPoint& p) { return p.tip.x(); });
        column("tip_y", [](const SweepPoint& p) { return p.tip.y(); });
        column("tip_z", [](const SweepPoint& p) { return p.tip.z(); });
        column("residual", [](const SweepPoint& p) { return p.equilibrium.residual; });
        column("iterations", [](const SweepPoint& p) { return double(p.equilibrium.iterations); });
        column("stable", [](const SweepPoint& p) { return p.equilibrium.stable ? 1.0 : 0.0; });
        py::list status;
        for (const SweepPoint& p : sweep) status.append(io::toString(p.status));
        d["status"] = py::module_::import("numpy").attr("array")(status);
        return d;
      },
      py::arg("robot"), py::arg("cables"), py::arg("tensions"), py::arg("options") = EquilibriumOptions{},
      CDCR_DOC_staticSweep
      "\n\ncables: 0-based cable indices (cable (k, j) is 2(k-1) + (j-1)); tensions [N]. Returns the columns of "
      "`cdcr static`'s static.csv: tension [N], theta<k> [rad] (module k's bending angle), twist<k> [rad] (cosserat), "
      "tip_x/y/z [m], residual [N m], iterations, stable (1/0), status (strings).");
}

}  // namespace cdcr::python
