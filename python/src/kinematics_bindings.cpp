// Skeleton.fk / jacobian / metric_tensor / metric_trace / bone_directions.
#include <memory>
#include <optional>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo::python {

namespace {

using SkeletonClass = py::class_<Skeleton, std::shared_ptr<Skeleton>>;

// theta (dofs,) -> points × 3; thetas (frames, dofs) -> frames × points × 3.
py::array fk(const Skeleton& s, const CArray& theta, std::optional<CArray> root) {
  const py::ssize_t J = s.points();
  if (theta.ndim() == 1) {
    auto t = as_pose(theta, s, "theta");
    py::array_t<double> out({J, py::ssize_t(3)});
    Eigen::Map<Eigen::VectorXd> F(out.mutable_data(), 3 * J);
    if (root) {
      auto r = as_vector(*root, "root", 6);
      F = forward_kinematics_global(s, t, Vector6d(r));
    } else {
      forward_kinematics(s, t, F);
    }
    return out;
  }
  if (theta.ndim() != 2)
    value_error("theta: expected an array of shape (" + std::to_string(s.dofs) + ",) or (frames, " +
                std::to_string(s.dofs) + "), got shape " + shape_text(theta));
  auto T = as_poses(theta, s, "theta");
  const py::ssize_t n = T.rows();
  py::array_t<double> out({n, J, py::ssize_t(3)});
  Eigen::Map<RowMatrixXd> F(out.mutable_data(), n, 3 * J);
  if (root) {
    auto R = as_matrix(*root, "root", 6);
    if (R.rows() != n)
      value_error("root: expected an array of shape (" + std::to_string(n) + ", 6), got shape " +
                  shape_text(*root));
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i)
      F.row(i) = forward_kinematics_global(s, T.row(i).transpose(), Vector6d(R.row(i).transpose())).transpose();
  } else {
    py::gil_scoped_release release;
    forward_kinematics_batch(s, T, F);
  }
  return out;
}

py::array jacobian_of(const Skeleton& s, const CArray& theta) {
  auto t = as_pose(theta, s, "theta");
  Eigen::MatrixXd J(3 * s.points(), s.dofs);
  jacobian(s, t, J);
  return copy_array(J);
}

py::array bone_directions_of(const Skeleton& s, const CArray& theta) {
  auto t = as_pose(theta, s, "theta");
  Eigen::Matrix3Xd u(3, s.num_bones());
  bone_directions(s, t, u);
  // Column-major 3 × bones is row-major bones × 3: the same bytes.
  py::array_t<double> out({py::ssize_t(s.num_bones()), py::ssize_t(3)});
  std::copy(u.data(), u.data() + u.size(), out.mutable_data());
  return out;
}

}  // namespace

void init_kinematics(py::module_& m) {
  auto cls = py::reinterpret_borrow<SkeletonClass>(m.attr("Skeleton"));
  cls.def("fk", &fk, py::arg("theta"), py::arg("root") = py::none(),
          R"doc(fk(theta, root=None) -> ndarray

Forward kinematics F(θ): the 3-D position of every point (root first, then the
end of each bone; BVH: each distinct place once, ``point_names``), pose only
(root at the origin, identity orientation).

theta: one pose (dofs,) -> points × 3, or a batch (frames, dofs) -> frames ×
points × 3 (computed without the GIL). `root` (6,) or (frames, 6): TX TY TZ RX
RY RZ (radians) gives the global pose instead (like the CLI's ``--global``).)doc");
  cls.def("jacobian", &jacobian_of, py::arg("theta"),
          R"doc(jacobian(theta) -> ndarray

Analytic Jacobian J = ∂F/∂θ of the pose-only F, (3·points) × dofs; row 3i+k is
coordinate k of point i.)doc");
  cls.def(
      "metric_tensor",
      [](const Skeleton& s, const CArray& theta) { return copy_array(metric_tensor(s, as_pose(theta, s, "theta"))); },
      py::arg("theta"), "metric_tensor(theta) -> ndarray\n\nThe metric tensor G(θ) = JᵀJ (dofs × dofs).");
  cls.def(
      "metric_trace",
      [](const Skeleton& s, const CArray& theta) { return metric_trace(s, as_pose(theta, s, "theta")); },
      py::arg("theta"), "metric_trace(theta) -> float\n\ntrace(G(θ)), the paper's curvature colour (fig. 3a).");
  cls.def("bone_directions", &bone_directions_of, py::arg("theta"),
          R"doc(bone_directions(theta) -> ndarray

World direction u_b = R_b·d_b of every bone (bones × 3), pose only; the vectors
the `spheres` measure compares.)doc");
}

}  // namespace posegeo::python
