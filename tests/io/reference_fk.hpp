#pragma once
// A small reference forward kinematics for the io tests, written from
// conventions.md with its own rotation matrices (independent of src/kinematics
// and of posegeo::euler_rotation).
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::test {

inline Eigen::Matrix3d ref_rot(Axis a, double t) {
  const double c = std::cos(t), s = std::sin(t);
  Eigen::Matrix3d R;
  switch (a) {
    case Axis::X: R << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case Axis::Y: R << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: R << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return R;
}

// First listed applied first: R = R_n ··· R_2 · R_1.
inline Eigen::Matrix3d ref_euler(const std::vector<Axis>& order, const double* v) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < order.size(); ++i) R = ref_rot(order[i], v[i]) * R;
  return R;
}

// Joint positions (root, then bone ends in :bonedata order) of frame f, global.
inline Eigen::MatrixXd ref_fk(const Skeleton& sk, const Motion& m, int f) {
  const int n = sk.num_bones();
  Eigen::MatrixXd P(n + 1, 3);
  const Eigen::Vector3d rp = m.root.row(f).head<3>().transpose();
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (int c : sk.root.order)
    if (c >= 3) M = ref_rot(static_cast<Axis>(c - 3), m.root(f, c)) * M;
  const Eigen::Matrix3d Cr = ref_euler(sk.root.axis_order, sk.root.orientation.data());
  const Eigen::Matrix3d Rroot = Cr * M * Cr.transpose();
  std::vector<Eigen::Matrix3d> R(n);
  std::vector<Eigen::Vector3d> p(n);
  std::vector<bool> done(n, false);
  P.row(0) = rp.transpose();
  // Parents first, without recursion: sweep until every bone is placed.
  for (int pass = 0, left = n; left > 0 && pass <= n; ++pass)
    for (int b = 0; b < n; ++b) {
      const Bone& bone = sk.bones[b];
      if (done[b] || (bone.parent >= 0 && !done[bone.parent])) continue;
      const Eigen::Matrix3d& Rp = bone.parent < 0 ? Rroot : R[bone.parent];
      const Eigen::Vector3d pp = bone.parent < 0 ? rp : p[bone.parent];
      const Eigen::Matrix3d C = ref_euler(bone.axis_order, bone.axis_angles.data());
      const Eigen::Matrix3d Mb = ref_euler(bone.dofs, m.theta.row(f).data() + bone.dof_offset);
      R[b] = Rp * C * Mb * C.transpose();
      p[b] = pp + bone.length * R[b] * bone.direction;
      P.row(b + 1) = p[b].transpose();
      done[b] = true;
      --left;
    }
  return P;
}

}  // namespace posegeo::test
