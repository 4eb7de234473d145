// Controllers (include/cdcr/control): the (FO)PID description, the paper's gains, tension
// allocation. Closed-loop runs are in bind_simulation.cpp.
#include "bindings.hpp"
#include "cdcr/control/allocation.hpp"
#include "cdcr/control/controller.hpp"
#include "cdcr/control/fractional.hpp"

namespace cdcr::python {

void bindControl(py::module_& m) {
  py::class_<PidGains>(m, "PidGains", CDCR_DOC_PidGains)
      .def(py::init<>())
      .def(py::init([](double kp, double ki, double kd, double lambda, double mu) {
             return PidGains{kp, ki, kd, lambda, mu};
           }),
           py::arg("kp") = 0.0, py::arg("ki") = 0.0, py::arg("kd") = 0.0, py::arg("lambda_") = 1.0, py::arg("mu") = 1.0)
      .def_readwrite("kp", &PidGains::kp, CDCR_DOC_PidGains_kp)
      .def_readwrite("ki", &PidGains::ki, CDCR_DOC_PidGains_ki)
      .def_readwrite("kd", &PidGains::kd, CDCR_DOC_PidGains_kd)
      .def_readwrite("lambda_", &PidGains::lambda, CDCR_DOC_PidGains_lambda)
      .def_readwrite("mu", &PidGains::mu, CDCR_DOC_PidGains_mu)
      .def("__repr__", [](const PidGains& g) {
        return "PidGains(kp=" + std::to_string(g.kp) + ", ki=" + std::to_string(g.ki) + ", kd=" + std::to_string(g.kd) +
               ", lambda_=" + std::to_string(g.lambda) + ", mu=" + std::to_string(g.mu) + ")";
      });

  py::class_<AllocationOptions>(m, "AllocationOptions")
      .def(py::init<>())
      .def_readwrite("pretension", &AllocationOptions::pretension, CDCR_DOC_AllocationOptions_pretension)
      .def_readwrite("max_tension", &AllocationOptions::max_tension, CDCR_DOC_AllocationOptions_max_tension)
      .def("validate", &AllocationOptions::validate, CDCR_DOC_AllocationOptions_validate);

  py::class_<OustaloupOptions>(m, "OustaloupOptions", CDCR_DOC_OustaloupOptions)
      .def(py::init<>())
      .def_readwrite("omega_b", &OustaloupOptions::omega_b, CDCR_DOC_OustaloupOptions_omega_b)
      .def_readwrite("omega_h", &OustaloupOptions::omega_h, CDCR_DOC_OustaloupOptions_omega_h)
      .def_readwrite("order", &OustaloupOptions::order, CDCR_DOC_OustaloupOptions_order)
      .def("validate", &OustaloupOptions::validate, CDCR_DOC_OustaloupOptions_validate);

  py::class_<ControllerSpec>(m, "ControllerSpec", "A (FO)PID controller description, one PidGains per module (paper Eq. 17).")
      .def(py::init<>())
      .def_readwrite("name", &ControllerSpec::name)
      .def_readwrite("modules", &ControllerSpec::modules, CDCR_DOC_ControllerSpec_modules)
      .def_readwrite("derivative_on_measurement", &ControllerSpec::derivative_on_measurement,
                     CDCR_DOC_ControllerSpec_derivative_on_measurement)
      .def_readwrite("derivative_filter", &ControllerSpec::derivative_filter, CDCR_DOC_ControllerSpec_derivative_filter)
      .def_readwrite("u_min", &ControllerSpec::u_min, CDCR_DOC_ControllerSpec_u_min)
      .def_readwrite("u_max", &ControllerSpec::u_max, CDCR_DOC_ControllerSpec_u_min)
      .def_readwrite("feedforward", &ControllerSpec::feedforward, CDCR_DOC_ControllerSpec_feedforward)
      .def_readwrite("allocation", &ControllerSpec::allocation)
      .def_readwrite("fractional", &ControllerSpec::fractional, CDCR_DOC_ControllerSpec_fractional)
      .def_readwrite("sample_time", &ControllerSpec::sample_time, CDCR_DOC_ControllerSpec_sample_time)
      .def_readwrite("gl_memory", &ControllerSpec::gl_memory, CDCR_DOC_ControllerSpec_gl_memory)
      .def_readwrite("sampled_oustaloup", &ControllerSpec::sampled_oustaloup, CDCR_DOC_ControllerSpec_sampled_oustaloup)
      .def("validate", &ControllerSpec::validate, py::arg("nq"), CDCR_DOC_ControllerSpec_validate);

  m.def("paper_controller", &paperController, py::arg("name"), py::arg("nq") = 2, CDCR_DOC_paperController);

  m.def(
      "allocate_tensions",
      [](const Robot& robot, const Eigen::VectorXd& u, const AllocationOptions& options) {
        checkSize("u", u.size(), robot.nq());
        checkFinite("u", u);
        TensionAllocator allocator(robot, options);
        Eigen::VectorXd F(robot.ncables());
        const bool saturated = allocator.allocate(u, F);
        return py::make_tuple(F, saturated);
      },
      py::arg("robot"), py::arg("u"), py::arg("options") = AllocationOptions{},
      CDCR_DOC_TensionAllocator_allocate "\n\nReturns (tensions (2N,) [N], saturated).");
}

}  // namespace cdcr::python
