// Analytic Jacobian J = ∂F/∂θ and the metric tensor G = JᵀJ.
//
// Turning dof k (of bone b, world axis w_k) by dθ turns the whole subtree at and
// below b's end about the line through b's start point p_s, so
//   ∂p_j/∂θ_k = w_k × (p_j − p_s)  for every joint j in that subtree, 0 elsewhere.
// fk_pass<.., kAxes> yields every w_k with the positions in one pass.
#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "fk_kernel.hpp"
#include "posegeo/kinematics.hpp"

namespace posegeo {
namespace {

thread_local detail::Scratch scratch;
thread_local Eigen::MatrixXd jacobian_scratch;

// Positions (3·joints) and world axes (3·dofs) of one pose, in this thread's scratch.
struct PoseAxes {
  const double* pos;
  const double* axes;
};

PoseAxes pose_axes(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta, const char* what) {
  if (theta.size() != s.dofs)
    throw std::invalid_argument(std::string(what) + ": θ has " + std::to_string(theta.size()) +
                                " entries, the skeleton " + std::to_string(s.dofs) + " dofs");
  const std::size_t nd = s.dofs;
  double* sn = scratch.get(2 * nd + detail::frames_size(s) + detail::positions_size(s) + detail::axes_size(s));
  double* cs = sn + nd;
  double* frames = cs + nd;
  double* pos = frames + detail::frames_size(s);
  double* axes = pos + detail::positions_size(s);
  detail::sincos_array(theta.data(), sn, cs, s.dofs);
  detail::fk_pass<1, true, false>(s, sn, cs, frames, pos, axes);
  return {pos, axes};
}

inline Eigen::Vector3d cross_offset(const double* w, const double* p, const double* ps) {
  const double d0 = p[0] - ps[0], d1 = p[1] - ps[1], d2 = p[2] - ps[2];
  return {w[1] * d2 - w[2] * d1, w[2] * d0 - w[0] * d2, w[0] * d1 - w[1] * d0};
}

}  // namespace

void jacobian(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::MatrixXd> J,
              Eigen::VectorXd* F) {
  const PoseAxes pa = pose_axes(s, theta, "jacobian");
  if (J.rows() != 3 * s.joints() || J.cols() != s.dofs)
    throw std::invalid_argument("jacobian: J must be 3·joints × dofs");
  J.setZero();
  const int n = s.num_bones();
  for (int i = 0; i < n; ++i) {
    const Bone& B = s.bones[s.order[i]];
    const double* ps = pa.pos + 3 * (B.parent + 1);
    for (std::size_t k = 0; k < B.dofs.size(); ++k) {
      const int dof = B.dof_offset + static_cast<int>(k);
      const double* w = pa.axes + 3 * dof;
      auto col = J.col(dof);
      for (int m = i; m < s.subtree_end[i]; ++m) {
        const int j = s.order[m] + 1;
        col.segment<3>(3 * j) = cross_offset(w, pa.pos + 3 * j, ps);
      }
    }
  }
  if (F) {
    F->resize(3 * s.joints());
    std::copy(pa.pos, pa.pos + 3 * s.joints(), F->data());
  }
}

Eigen::MatrixXd jacobian(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  Eigen::MatrixXd J(3 * s.joints(), s.dofs);
  jacobian(s, theta, J);
  return J;
}

Eigen::MatrixXd metric_tensor(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  Eigen::MatrixXd& J = jacobian_scratch;
  J.resize(3 * s.joints(), s.dofs);
  jacobian(s, theta, J);
  // Lower triangle by a rank update, mirrored: G is symmetric bit-for-bit.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(s.dofs, s.dofs);
  G.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
  for (int c = 1; c < s.dofs; ++c)
    for (int r = 0; r < c; ++r) G(r, c) = G(c, r);
  return G;
}

double metric_trace(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  // trace(JᵀJ) = ‖J‖_F², summed over J's nonzero entries only.
  const PoseAxes pa = pose_axes(s, theta, "metric_trace");
  double sum = 0;
  const int n = s.num_bones();
  for (int i = 0; i < n; ++i) {
    const Bone& B = s.bones[s.order[i]];
    const double* ps = pa.pos + 3 * (B.parent + 1);
    for (std::size_t k = 0; k < B.dofs.size(); ++k) {
      const double* w = pa.axes + 3 * (B.dof_offset + static_cast<int>(k));
      for (int m = i; m < s.subtree_end[i]; ++m)
        sum += cross_offset(w, pa.pos + 3 * (s.order[m] + 1), ps).squaredNorm();
    }
  }
  return sum;
}

}  // namespace posegeo
