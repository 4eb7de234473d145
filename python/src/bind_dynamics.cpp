// Dynamics (include/cdcr/dynamics): M, c, K, forward dynamics, energies; one state or many.
#include <fmt/format.h>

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

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using BatchArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shapeText(const py::array& a) {
  std::string t = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) t += (d ? ", " : "") + std::to_string(a.shape(d));
  return t + (a.ndim() == 1 ? ",)" : ")");
}

/// A batch argument: S states, one per row, of `width` values each, i.e. shape (S, width), the
/// batch-first layout of numpy, PyTorch and JAX. `count` < 0: this argument sets S. The
/// error names the argument, the expected and the given shape, and says when the given array
/// looks like the transposed layout (one state per column): a wrong layout is never
/// transposed silently.
Eigen::Map<const RowMatrix> batchRows(const char* what, const BatchArray& a, Eigen::Index width, const char* width_text,
                                      Eigen::Index count) {
  const std::string expected = count < 0 ? fmt::format("(S, {}) (S states, one per row; {})", width, width_text)
                                         : fmt::format("({}, {}) (S = {} states, one per row; {})", count, width, count, width_text);
  if (a.ndim() != 2)
    throw std::invalid_argument(fmt::format("{}: expected a 2-D array of shape {}, got shape {}", what, expected, shapeText(a)));
  const Eigen::Index rows = a.shape(0), cols = a.shape(1);
  if (cols != width || (count >= 0 && rows != count)) {
    const bool transposed = rows == width && (count < 0 || cols == count);
    throw std::invalid_argument(fmt::format("{}: expected shape {}, got {}{}", what, expected, shapeText(a),
                                            transposed ? fmt::format(": one state per column; pass {}.T", what) : ""));
  }
  return Eigen::Map<const RowMatrix>(a.data(), rows, cols);
}

py::array_t<double> newBatch(Eigen::Index count, Eigen::Index width) {
  return py::array_t<double>({static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(width)});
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
      [](const Robot& robot, const BatchArray& q_in, const BatchArray& qd_in, std::optional<BatchArray> Q_in,
         std::optional<BatchArray> tensions_in) {
        robot.validate();
        const Eigen::Index n = robot.nq();
        if (Q_in && tensions_in) throw std::invalid_argument("forward_dynamics_batch: give Q or tensions, not both");
        const auto q = batchRows("q", q_in, n, "N = nq angles [rad]", -1);
        const Eigen::Index count = q.rows();
        const auto qd = batchRows("qd", qd_in, n, "N = nq rates [rad/s]", count);
        std::optional<Eigen::Map<const RowMatrix>> Q, tensions;
        if (Q_in) Q.emplace(batchRows("Q", *Q_in, n, "N = nq generalized forces [N m]", count));
        if (tensions_in) tensions.emplace(batchRows("tensions", *tensions_in, 2 * n, "2N = ncables tensions [N]", count));
        py::array_t<double> out = newBatch(count, n);
        Eigen::Map<RowMatrix> qdd(out.mutable_data(), count, n);
        {
          py::gil_scoped_release release;
          Data data(robot);
          Eigen::VectorXd gf = Eigen::VectorXd::Zero(n);
          for (Eigen::Index i = 0; i < count; ++i) {
            if (tensions)
              gf = generalizedForce(robot, tensions->row(i).transpose());
            else if (Q)
              gf = Q->row(i).transpose();
            qdd.row(i) = forwardDynamics(robot, data, q.row(i).transpose(), qd.row(i).transpose(), gf).transpose();
          }
        }
        return out;
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"), py::arg("Q") = py::none(), py::arg("tensions") = py::none(),
      CDCR_DOC_forwardDynamics
      "\n\nVectorised over S states, batch-first (one state per row, as numpy, PyTorch and JAX): q, qd and Q of "
      "shape (S, N), or tensions (S, 2N); returns qdd (S, N) [rad/s^2]. Another shape (the transposed layout "
      "included) is a ValueError naming the expected one. One workspace for all states; releases the GIL.");
  m.def(
      "compute_all_batch",
      [](const Robot& robot, const BatchArray& q_in, const BatchArray& qd_in) {
        robot.validate();
        const Eigen::Index n = robot.nq();
        const auto q = batchRows("q", q_in, n, "N = nq angles [rad]", -1);
        const Eigen::Index count = q.rows();
        const auto qd = batchRows("qd", qd_in, n, "N = nq rates [rad/s]", count);
        py::array_t<double> M({static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
        py::array_t<double> c = newBatch(count, n), K = newBatch(count, n);
        auto Mw = M.mutable_unchecked<3>();
        Eigen::Map<RowMatrix> cw(c.mutable_data(), count, n), Kw(K.mutable_data(), count, n);
        {
          py::gil_scoped_release release;
          Data data(robot);
          for (Eigen::Index i = 0; i < count; ++i) {
            computeAll(robot, data, q.row(i).transpose(), qd.row(i).transpose());
            for (Eigen::Index a = 0; a < n; ++a)
              for (Eigen::Index b = 0; b < n; ++b) Mw(i, a, b) = data.M(a, b);
            cw.row(i) = data.c.transpose();
            Kw.row(i) = data.K.transpose();
          }
        }
        return py::make_tuple(M, c, K);
      },
      py::arg("robot"), py::arg("q"), py::arg("qd"),
      CDCR_DOC_computeAll
      "\n\nVectorised over S states, batch-first: q, qd of shape (S, N); returns (M (S, N, N), "
      "c (S, N), K (S, N)), state i in M[i], c[i], K[i]. Releases the GIL.");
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
      .def_property_readonly(
          "deformation", [](const NaturalMode& mode) { return std::string(deformationName(mode.deformation)); },
          CDCR_DOC_NaturalMode_deformation)
      .def("__repr__", [](const NaturalMode& mode) {
        return "NaturalMode(frequency=" + std::to_string(mode.frequency) + " Hz, module " + std::to_string(mode.dominant_module + 1) + ")";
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
