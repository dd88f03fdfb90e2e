#include "geodesic_curvature.hpp"

#include "core/kinematic_plan.hpp"

namespace posegeo::detail {

CurvatureTerm::CurvatureTerm(const Skeleton& s)
    : s_(s), R_(s.num_bones()), P_(s.num_bones()), A_(s.num_bones()), W_(s.num_bones()), axes_(3, s.dofs) {
  for (int b = 0; b < s.num_bones(); ++b) {
    const Bone& B = s.bones[b];
    const int nd = static_cast<int>(B.dofs.size());
    const bool first_applied_first = B.product == DofProduct::FirstAppliedFirst;
    for (int q = 0; q < nd; ++q) {
      const int l = B.dof_offset + q;
      // (k, l) with dof k applied after dof l (nearer the parent), l itself included.
      if (first_applied_first) {
        for (int k = l; k < B.dof_offset + nd; ++k) pairs_.push_back(k), pairs_.push_back(l);
      } else {
        for (int k = B.dof_offset; k <= l; ++k) pairs_.push_back(k), pairs_.push_back(l);
      }
      for (int a = B.parent; a >= 0; a = s.bones[a].parent)
        for (std::size_t r = 0; r < s.bones[a].dofs.size(); ++r)
          pairs_.push_back(s.bones[a].dof_offset + static_cast<int>(r)), pairs_.push_back(l);
    }
  }
}

void CurvatureTerm::compute(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& F,
                            const Eigen::Ref<const Eigen::VectorXd>& w, Eigen::Ref<Eigen::MatrixXd> S) {
  const Skeleton& s = s_;
  // World axes: with T = R_parent·C_b, ω of the dof that multiplies first (the
  // plan's first step; ASF: the last-listed) is T·e, and each later step sees the
  // earlier ones applied: for ASF ω_q = R_p·C·R_n⋯R_{q+1}·e_q.
  const KinematicPlan& kp = plan(s);
  for (int b : s.order) {
    const Bone& B = s.bones[b];
    Eigen::Matrix3d T = (B.parent < 0 ? Eigen::Matrix3d::Identity() : R_[B.parent]) * B.C;
    for (int i = 0; i < static_cast<int>(B.dofs.size()); ++i) {
      const int q = kp.bones[b].steps[i];
      const int axis = static_cast<int>(B.dofs[q]);
      axes_.col(B.dof_offset + q) = T.col(axis);
      T = T * axis_rotation(B.dofs[q], theta[B.dof_offset + q]);
    }
    R_[b] = T * B.C.transpose();
  }
  // Subtree sums, children before parents; F and w hold points, and a joint that
  // is no point of its own (skeleton.hpp) has no entry of w.
  for (int b = 0; b < s.num_bones(); ++b) {
    if (!s.is_point(b + 1)) {
      P_[b].setZero();
      W_[b].setZero();
      continue;
    }
    const int i = 3 * s.joint_point[b + 1];
    const Eigen::Vector3d p = F.segment<3>(i), wj = w.segment<3>(i);
    P_[b] = p * wj.transpose();
    W_[b] = wj;
  }
  for (auto it = s.order.rbegin(); it != s.order.rend(); ++it) {
    const int b = *it, parent = s.bones[b].parent;
    // The pivot: the parent's end, moved by the placement (BVH: the joint itself).
    Eigen::Vector3d o = F.segment<3>(3 * s.joint_point[parent + 1]);
    if (kp.bones[b].has_offset)
      o += parent < 0 ? s.bones[b].offset : Eigen::Vector3d(R_[parent] * s.bones[parent].C * s.bones[b].offset);
    Eigen::Matrix3d M = P_[b] - o * W_[b].transpose();
    A_[b] = M - M.trace() * Eigen::Matrix3d::Identity();
    if (parent >= 0) {
      P_[parent] += P_[b];
      W_[parent] += W_[b];
    }
  }
  S.setZero();
  for (std::size_t i = 0; i < pairs_.size(); i += 2) {
    const int k = pairs_[i], l = pairs_[i + 1];
    const double v = axes_.col(k).dot(A_[s.dof_bone[l]] * axes_.col(l));
    S(k, l) = v;
    S(l, k) = v;
  }
}

}  // namespace posegeo::detail
