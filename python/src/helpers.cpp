// Conversions shared by the extensions _cdcr and _tuning (declared in bindings.hpp).
#include "bindings.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cdcr::python {

py::dict tableToDict(const Table& table) {
  py::dict d;
  const Eigen::Index n = table.values.rows();
  for (std::size_t j = 0; j < table.names.size(); ++j) {
    py::array_t<double> a(n);
    auto w = a.mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < n; ++i) w(i) = table.values(i, static_cast<Eigen::Index>(j));
    d[py::str(table.names[j])] = a;
  }
  return d;
}

void checkFinite(const char* what, const Eigen::Ref<const Eigen::MatrixXd>& v) {
  for (Eigen::Index j = 0; j < v.cols(); ++j)
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      if (!std::isfinite(v(i, j)))
        throw std::invalid_argument(std::string(what) + ": must be finite, got " + std::to_string(v(i, j)) + " at index " +
                                    std::to_string(v.cols() == 1 ? i : i * v.cols() + j));
}

void checkSize(const char* what, Eigen::Index size, Eigen::Index n) {
  if (size != n)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(n) + " values, got " + std::to_string(size));
}

py::array_t<double> memberView(py::handle owner, Eigen::Vector3d& member) {
  return py::array_t<double>({py::ssize_t{3}}, {static_cast<py::ssize_t>(sizeof(double))}, member.data(), owner);
}

std::string reprList(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", v[i]);
  return s + "]";
}

}  // namespace cdcr::python
