// Dynamics (include/cdcr/dynamics): M, c, K, forward dynamics, energies; one state or many.
#include "bindings.hpp"
#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/dynamics/modes.hpp"

namespace cdcr::python {
namespace {

void checkState(const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  robot.validate();  // a robot edited after construction
  checkSize("q", q.size(), robot.nq());
  checkSize("qd", qd.size(), robot.nq());
  checkFinite("q", q);
  checkFinite("qd", qd);
}

/// Q from exactly one of Q [N m] (N values) or tensions [N] (2N values); zero if neither.
Eigen::VectorXd generalizedForces(const Robot& robot, const std::optional<Eigen::VectorXd>& Q,
                                  const std::optional<Eigen::VectorXd>& tensions) {
  if (Q && tensions) throw std::invalid_argument("forward_dynamics: give Q or tensions, not both");
  if (tensions) {
    checkSize("tensions", tensions->size(), robot.ncables());
    return generalizedForce(robot, *tensions);
  }
  if (Q) {
    checkSize("Q", Q->size(), robot.nq());
    checkFinite("Q", *Q);
    return *Q;
  }
  return Eigen::VectorXd::Zero(robot.nq());
}

void checkBatch(const char* what, const Eigen::MatrixXd& a, Eigen::Index rows, Eigen::Index cols) {
  if (a.rows() != rows || a.cols() != cols)
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(rows) + ", " +
                                std::to_string(cols) + "), got (" + std::to_string(a.rows()) + ", " +
                                std::to_string(a.cols()) + ")");
}

}  // namespace

void bindDynamics(py::module_& m) {
  m.def(
      "mass_matrix",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkSize("q", q.size(), robot.nq());
        checkFinite("q", q);
        Data data(robot);
        return Eigen::MatrixXd(computeMassMatrix(robot, data, q));
      },
      py::arg("robot"), py::arg("q"), CDCR_DOC_computeMassMatrix);
  m.def(
      "coriolis",
      [](const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        checkState(robot, q, qd);
        Data data(robot);
        return Eigen::VectorXd(computeCoriolis(robot, data, q, qd));
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), CDCR_DOC_computeCoriolis);
  m.def(
      "potential_forces",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkSize("q", q.size(), robot.nq());
        checkFinite("q", q);
        Data data(robot);
        return Eigen::VectorXd(computePotentialForces(robot, data, q));
      },
      py::arg("robot"), py::arg("q"), CDCR_DOC_computePotentialForces);
  m.def(
      "compute_all",
      [](const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        checkState(robot, q, qd);
        Data data(robot);
        computeAll(robot, data, q, qd);
        return py::make_tuple(Eigen::MatrixXd(data.M), Eigen::VectorXd(data.c), Eigen::VectorXd(data.K));
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), CDCR_DOC_computeAll "\n\nReturns (M (N, N), c (N,), K (N,)).");
  m.def(
      "forward_dynamics",
      [](const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, std::optional<Eigen::VectorXd> Q,
         std::optional<Eigen::VectorXd> tensions) {
        checkState(robot, q, qd);
        const Eigen::VectorXd gf = generalizedForces(robot, Q, tensions);
        Data data(robot);
        return Eigen::VectorXd(forwardDynamics(robot, data, q, qd, gf));
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), py::arg("Q") = py::none(), py::arg("tensions") = py::none(),
      CDCR_DOC_forwardDynamics
      "\n\nQ: generalized forces (N,) [N m], or tensions: cable tensions (2N,) [N] (Q = generalized_force(robot, "
      "tensions)); neither: Q = 0. Returns qdd (N,) [rad/s^2].");
  m.def(
      "forward_dynamics_batch",
      [](const Robot& robot, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd, std::optional<Eigen::MatrixXd> Q,
         std::optional<Eigen::MatrixXd> tensions) {
        const Eigen::Index n = robot.nq(), count = q.cols();
        checkBatch("q", q, n, count);
        checkBatch("qd", qd, n, count);
        if (Q && tensions) throw std::invalid_argument("forward_dynamics_batch: give Q or tensions, not both");
        if (Q) checkBatch("Q", *Q, n, count);
        if (tensions) checkBatch("tensions", *tensions, 2 * n, count);
        Eigen::MatrixXd qdd(n, count);
        {
          py::gil_scoped_release release;
          Data data(robot);
          Eigen::VectorXd gf = Eigen::VectorXd::Zero(n);
          for (Eigen::Index i = 0; i < count; ++i) {
            if (tensions)
              gf = generalizedForce(robot, tensions->col(i));
            else if (Q)
              gf = Q->col(i);
            qdd.col(i) = forwardDynamics(robot, data, q.col(i), qd.col(i), gf);
          }
        }
        return qdd;
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), py::arg("Q") = py::none(), py::arg("tensions") = py::none(),
      CDCR_DOC_forwardDynamics
      "\n\nVectorised over S states, one per column: q, qd and Q of shape (N, S), or tensions (2N, S); returns qdd "
      "(N, S) [rad/s^2]. One workspace for all states; releases the GIL.");
  m.def(
      "compute_all_batch",
      [](const Robot& robot, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd) {
        const Eigen::Index n = robot.nq(), count = q.cols();
        checkBatch("q", q, n, count);
        checkBatch("qd", qd, n, count);
        py::array_t<double> M({static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
        Eigen::MatrixXd c(n, count), K(n, count);
        auto Mw = M.mutable_unchecked<3>();
        {
          py::gil_scoped_release release;
          Data data(robot);
          for (Eigen::Index i = 0; i < count; ++i) {
            computeAll(robot, data, q.col(i), qd.col(i));
            for (Eigen::Index a = 0; a < n; ++a)
              for (Eigen::Index b = 0; b < n; ++b) Mw(i, a, b) = data.M(a, b);
            c.col(i) = data.c;
            K.col(i) = data.K;
          }
        }
        return py::make_tuple(M, c, K);
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"),
      CDCR_DOC_computeAll "\n\nVectorised over S states (columns of q, qd: (N, S)); returns (M (S, N, N), c (N, S), "
                          "K (N, S)). Releases the GIL.");
  m.def(
      "kinetic_energy",
      [](const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        checkState(robot, q, qd);
        Data data(robot);
        return kineticEnergy(robot, data, q, qd);
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), CDCR_DOC_kineticEnergy);
  m.def(
      "potential_energy",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkSize("q", q.size(), robot.nq());
        checkFinite("q", q);
        Data data(robot);
        return potentialEnergy(robot, data, q);
      },
      py::arg("robot"), py::arg("q"), CDCR_DOC_potentialEnergy);
  m.def(
      "generalized_force",
      [](const Robot& robot, const Eigen::VectorXd& F) {
        checkSize("tensions", F.size(), robot.ncables());
        return Eigen::VectorXd(generalizedForce(robot, F));
      },
      py::arg("robot"), py::arg("tensions"), CDCR_DOC_generalizedForce);
  m.def(
      "stiffness_matrix",
      [](const Robot& robot, const Eigen::VectorXd& q) {
        checkSize("q", q.size(), robot.nq());
        checkFinite("q", q);
        Data data(robot);
        return Eigen::MatrixXd(computeStiffnessMatrix(robot, data, q));
      },
      py::arg("robot"), py::arg("q"), CDCR_DOC_computeStiffnessMatrix);
  m.def(
      "coriolis_matrix",
      [](const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        checkState(robot, q, qd);
        Data data(robot);
        return Eigen::MatrixXd(computeCoriolisMatrix(robot, data, q, qd));
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), CDCR_DOC_computeCoriolisMatrix);
  m.def(
      "state_space",
      [](const Robot& robot, const Eigen::VectorXd& S) {
        checkSize("S", S.size(), 2 * robot.nq());
        Data data(robot);
        const StateSpaceForm f = stateSpace(robot, data, S);
        return py::make_tuple(f.f, f.h);
      },
      py::arg("robot"), py::arg("S"), CDCR_DOC_StateSpaceForm "\n\nReturns (f (2N,), h (2N, 2N)).");
  py::class_<NaturalMode>(m, "NaturalMode", CDCR_DOC_NaturalMode)
      .def_readonly("omega_squared", &NaturalMode::omega_squared, CDCR_DOC_NaturalMode_omega_squared)
      .def_readonly("omega", &NaturalMode::omega, CDCR_DOC_NaturalMode_omega)
      .def_readonly("frequency", &NaturalMode::frequency, CDCR_DOC_NaturalMode_frequency)
      .def_readonly("shape", &NaturalMode::shape, CDCR_DOC_NaturalMode_shape)
      .def_readonly("dominant_module", &NaturalMode::dominant_module, CDCR_DOC_NaturalMode_dominant_module)
      .def("__repr__", [](const NaturalMode& mode) {
        return "NaturalMode(frequency=" + std::to_string(mode.frequency) + " Hz, module " +
               std::to_string(mode.dominant_module + 1) + ")";
      });
  m.def(
      "natural_modes",
      [](const Robot& robot, std::optional<Eigen::VectorXd> q) {
        if (!q) return naturalModes(robot);
        checkSize("q", q->size(), robot.nq());
        return naturalModes(robot, *q);
      },
      py::arg("robot"), py::arg("q") = py::none(),
      CDCR_DOC_naturalModes "\n\nq: the pose (N,) [rad], default upright. Returns a list of NaturalMode, ascending.");
}

}  // namespace cdcr::python
