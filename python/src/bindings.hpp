#pragma once
// Shared helpers of the posegeo Python bindings: numpy arrays in and out without
// copies where a view will do, and shape checks whose messages name the expected
// shape (raised as ValueError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <utility>

#include "posegeo/core/motion.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::python {

namespace py = pybind11;

// float64, C order: an array that already is one passes through untouched;
// anything else (lists, float32, Fortran order, strided slices) is converted once.
// Complex input is refused (TypeError), not cast with a ComplexWarning that drops
// the imaginary part: see the caster below.
using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// TypeError for a complex number or an array (or numpy scalar) of complex dtype.
inline void refuse_complex(py::handle src) {
  bool complex = PyComplex_Check(src.ptr());
  if (!complex && py::hasattr(src, "dtype")) complex = py::str(src.attr("dtype").attr("kind")).cast<std::string>() == "c";
  if (complex)
    throw py::type_error("expected real (float) values, got complex ones: posegeo does not drop imaginary parts; "
                         "pass .real explicitly if that is what you mean");
}

}  // namespace posegeo::python

namespace pybind11::detail {
// pybind11's caster of array_t (numpy.h), with refuse_complex first: every CArray
// argument of the bindings refuses complex values in this one place.
template <>
struct pyobject_caster<posegeo::python::CArray> {
  using type = posegeo::python::CArray;
  bool load(handle src, bool convert) {
    if (!convert && !type::check_(src)) return false;
    posegeo::python::refuse_complex(src);
    value = type::ensure(src);
    return static_cast<bool>(value);
  }
  static handle cast(const handle& src, return_value_policy /*policy*/, handle /*parent*/) { return src.inc_ref(); }
  PYBIND11_TYPE_CASTER(type, handle_type_name<type>::name);
};
}  // namespace pybind11::detail

namespace posegeo::python {

using ConstRowMap = Eigen::Map<const RowMatrixXd>;
using ConstVecMap = Eigen::Map<const Eigen::VectorXd>;

// "(56,)", "(n, 56)", "(3, 4)": the shape the way numpy prints it.
std::string shape_text(const py::array& a);

// A 1-D array of length n (n < 0: any length). Throws ValueError naming `what`.
ConstVecMap as_vector(const CArray& a, const char* what, Eigen::Index n = -1, bool finite = true);
// A 2-D array with `cols` columns (cols < 0: any). Throws ValueError naming `what`.
ConstRowMap as_matrix(const CArray& a, const char* what, Eigen::Index cols = -1, bool finite = true);
// A square 2-D array (a distance matrix).
ConstRowMap as_square(const CArray& a, const char* what);

// A pose θ of the skeleton (dofs,) / poses (n, dofs).
ConstVecMap as_pose(const CArray& a, const Skeleton& s, const char* what);
ConstRowMap as_poses(const CArray& a, const Skeleton& s, const char* what);

// Moves an Eigen matrix into a numpy array that owns it (no copy; Fortran order).
py::array owned_array(Eigen::MatrixXd&& m);
// The same for a symmetric matrix, in C order when it is exactly symmetric (the
// column-major data then reads the same as rows), so it saves as a plain .npy.
py::array symmetric_to_numpy(Eigen::MatrixXd&& m);
// A copy in C order (small results: Jacobians, tensors).
py::array copy_array(const Eigen::Ref<const Eigen::MatrixXd>& m);
py::array copy_vector(const Eigen::Ref<const Eigen::VectorXd>& v);
py::array copy_rows(const RowMatrixXd& m);
// A writable view of a row-major matrix owned by `owner` (kept alive by the array).
py::array view(RowMatrixXd& m, py::handle owner);
// int vector -> int64 ndarray.
py::array int_array(const std::vector<int>& v);

// Throws a ValueError (through pybind11) with this message.
[[noreturn]] void value_error(const std::string& message);

// Registration of each part of the module (one file each).
// The measure keyword arguments that every measuring call takes (metric,
// segments, limits, regularization, max_seconds: the CLI's shared flags, the
// same defaults) as the library's one MeasureSpec, checked (ValueError).
MeasureSpec measure_spec_of(Metric metric, int segments, bool limits, double regularization, double max_seconds);

void init_errors(py::module_& m);
void init_skeleton(py::module_& m);
void init_io(py::module_& m);
void init_kinematics(py::module_& m);
void init_measures(py::module_& m);
void init_learn(py::module_& m);
void init_data(py::module_& m);
void init_load(py::module_& m);
void init_view(py::module_& m);
void init_search(py::module_& m);

}  // namespace posegeo::python
