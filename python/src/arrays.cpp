// numpy <-> Eigen without copies where a view will do, with shape checks.
#include <cmath>
#include <cstdint>
#include <memory>

#include "bindings.hpp"

namespace posegeo::python {

void value_error(const std::string& message) { throw py::value_error(message); }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

namespace {
void check_finite(const double* p, py::ssize_t n, const char* what) {
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) value_error(std::string(what) + " contains NaN or infinity");
}
}  // namespace

ConstVecMap as_vector(const CArray& a, const char* what, Eigen::Index n, bool finite) {
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n)) {
    std::string want = n >= 0 ? "(" + std::to_string(n) + ",)" : "(n,)";
    value_error(std::string(what) + ": expected an array of shape " + want + ", got shape " + shape_text(a));
  }
  if (finite) check_finite(a.data(), a.size(), what);
  return ConstVecMap(a.data(), a.shape(0));
}

ConstRowMap as_matrix(const CArray& a, const char* what, Eigen::Index cols, bool finite) {
  if (a.ndim() != 2 || (cols >= 0 && a.shape(1) != cols)) {
    std::string want = cols >= 0 ? "(n, " + std::to_string(cols) + ")" : "(n, m)";
    value_error(std::string(what) + ": expected an array of shape " + want + ", got shape " + shape_text(a));
  }
  if (finite) check_finite(a.data(), a.size(), what);
  return ConstRowMap(a.data(), a.shape(0), a.shape(1));
}

ConstRowMap as_square(const CArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != a.shape(1))
    value_error(std::string(what) + ": expected a square array of shape (n, n), got shape " + shape_text(a));
  return ConstRowMap(a.data(), a.shape(0), a.shape(1));
}

ConstVecMap as_pose(const CArray& a, const Skeleton& s, const char* what) {
  return as_vector(a, what, s.dofs);
}

ConstRowMap as_poses(const CArray& a, const Skeleton& s, const char* what) {
  return as_matrix(a, what, s.dofs);
}

py::array owned_array(Eigen::MatrixXd&& m) {
  const py::ssize_t r = m.rows(), c = m.cols(), d = sizeof(double);
  auto* owned = new Eigen::MatrixXd(std::move(m));
  py::capsule owner(owned, [](void* p) { delete static_cast<Eigen::MatrixXd*>(p); });
  return py::array_t<double>({r, c}, {d, d * r}, owned->data(), owner);
}

py::array symmetric_to_numpy(Eigen::MatrixXd&& m) {
  const Eigen::Index n = m.rows();
  bool symmetric = m.cols() == n;
  for (Eigen::Index j = 0; symmetric && j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (!(m(i, j) == m(j, i))) {
        symmetric = false;
        break;
      }
  if (!symmetric) return owned_array(std::move(m));
  const py::ssize_t d = sizeof(double);
  auto* owned = new Eigen::MatrixXd(std::move(m));
  py::capsule owner(owned, [](void* p) { delete static_cast<Eigen::MatrixXd*>(p); });
  return py::array_t<double>({py::ssize_t(n), py::ssize_t(n)}, {d * n, d}, owned->data(), owner);
}

py::array copy_array(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> out({py::ssize_t(m.rows()), py::ssize_t(m.cols())});
  Eigen::Map<RowMatrixXd>(out.mutable_data(), m.rows(), m.cols()) = m;
  return out;
}

py::array copy_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(py::ssize_t(v.size()));
  Eigen::Map<Eigen::VectorXd>(out.mutable_data(), v.size()) = v;
  return out;
}

py::array copy_rows(const RowMatrixXd& m) {
  py::array_t<double> out({py::ssize_t(m.rows()), py::ssize_t(m.cols())});
  Eigen::Map<RowMatrixXd>(out.mutable_data(), m.rows(), m.cols()) = m;
  return out;
}

py::array view(RowMatrixXd& m, py::handle owner) {
  const py::ssize_t d = sizeof(double);
  return py::array_t<double>({py::ssize_t(m.rows()), py::ssize_t(m.cols())}, {d * m.cols(), d}, m.data(),
                             owner);
}

py::array int_array(const std::vector<int>& v) {
  py::array_t<std::int64_t> out(py::ssize_t(v.size()));
  auto* p = out.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) p[i] = v[i];
  return out;
}

}  // namespace posegeo::python
