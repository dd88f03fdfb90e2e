// Forward kinematics F(θ): single pose, global, bone directions, batches.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/kinematic_plan.hpp"
#include "fk_pass.hpp"
#include "scratch.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {

using detail::Scratch;

// Poses per batch pass: one vector register per quantity (8 with AVX-512, 4
// with AVX, 2 with SSE2): wider lanes, GCC vectors wider than any register,
// ran slower. Measured on Zen 4 (AVX-512), 1024 CMU poses
// take 145 µs at 8 lanes, 160 µs at 4 and 290 µs at 16.
#if defined(__AVX512F__)
constexpr int kBatchLanes = 8;
#elif defined(__AVX__)
constexpr int kBatchLanes = 4;
#else
constexpr int kBatchLanes = 2;
#endif
typedef double BatchLanes __attribute__((vector_size(8 * kBatchLanes)));  // 64-byte aligned (Scratch)
using detail::lanes::Col;
using detail::lanes::vec4;

thread_local Scratch scratch;

void check_theta(const Skeleton& s, Eigen::Index n, const char* what) {
  if (n != s.dofs)
    throw std::invalid_argument(std::string(what) + ": θ has " + std::to_string(n) + " entries, the skeleton " +
                                std::to_string(s.dofs) + " dofs");
}

}  // namespace

void forward_kinematics(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
                        Eigen::Ref<Eigen::VectorXd> F) {
  check_theta(s, theta.size(), "forward_kinematics");
  if (F.size() != 3 * s.points()) throw std::invalid_argument("forward_kinematics: F has the wrong size");
  const std::size_t nd = s.dofs;
  double* a[4];
  scratch.get({nd, nd, detail::kPad * detail::fk_frames_size(s), detail::kPad * detail::fk_positions_size(s)}, a);
  auto [sn, cs, frames, pos] = a;
  detail::sincos_array(theta.data(), sn, cs, s.dofs);
  detail::fk_pass<double, false, false>(s, sn, cs, reinterpret_cast<vec4*>(frames), reinterpret_cast<vec4*>(pos));
  // F: the pass's joints that are points (all of them in ASF models).
  if (s.points() == s.joints()) {
    for (int j = 0; j < s.joints(); ++j)
      for (int r = 0; r < 3; ++r) F[3 * j + r] = pos[detail::kPad * j + r];
  } else {
    for (int i = 0; i < s.points(); ++i)
      for (int r = 0; r < 3; ++r) F[3 * i + r] = pos[detail::kPad * s.point_joints[i] + r];
  }
}

Eigen::VectorXd forward_kinematics(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  Eigen::VectorXd F(3 * s.points());
  forward_kinematics(s, theta, F);
  return F;
}

Eigen::VectorXd forward_kinematics_global(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                          const Vector6d& root) {
  Eigen::VectorXd F = forward_kinematics(s, theta);
  // Every world rotation has R_root on its left, every position p_root added:
  // the global pose is the pose-only one moved rigidly.
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (int channel : s.root.order) {
    if (channel < 3 || channel >= 6) continue;
    const Eigen::Matrix3d Rc = axis_rotation(static_cast<Axis>(channel - 3), root[channel]);
    M = s.root.product == DofProduct::FirstAppliedFirst ? Eigen::Matrix3d(Rc * M) : Eigen::Matrix3d(M * Rc);
  }
  const Eigen::Matrix3d R = s.root.C * M * s.root.C.transpose();
  const Eigen::Vector3d p = s.root.offset + root.head<3>();
  for (int j = 0; j < s.points(); ++j) F.segment<3>(3 * j) = p + R * F.segment<3>(3 * j);
  return F;
}

void bone_directions(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
                     Eigen::Ref<Eigen::Matrix3Xd> u) {
  check_theta(s, theta.size(), "bone_directions");
  if (u.cols() != s.num_bones()) throw std::invalid_argument("bone_directions: u has the wrong size");
  const std::size_t nd = s.dofs;
  double* a[4];
  scratch.get({nd, nd, detail::kPad * detail::fk_frames_size(s), detail::kPad * detail::fk_positions_size(s)}, a);
  auto [sn, cs, frames, pos] = a;
  detail::sincos_array(theta.data(), sn, cs, s.dofs);
  detail::fk_pass<double, false, true>(s, sn, cs, reinterpret_cast<vec4*>(frames), reinterpret_cast<vec4*>(pos));
  // u_b = R_b·d_b = Q_b·C_b⁻¹·d_b, plus the placement's direction Q_parent·t̂_b
  // (BVH segments: parent joint to this one; ASF bones have t_b = 0).
  const detail::KinematicPlan& plan = detail::plan(s);
  for (int b = 0; b < s.num_bones(); ++b) {
    const double* Q = frames + 3 * detail::kPad * b;
    const detail::JointPlan& L = plan.bones[b];
    const Eigen::Vector3d& d = L.direction;
    for (int r = 0; r < 3; ++r) u(r, b) = Q[r] * d[0] + Q[detail::kPad + r] * d[1] + Q[2 * detail::kPad + r] * d[2];
    if (L.has_offset) {
      const Eigen::Vector3d& t = L.offset_direction;
      const int p = s.bones[b].parent;
      if (p < 0) {
        u.col(b) += t;
      } else {
        const double* Qp = frames + 3 * detail::kPad * p;
        for (int r = 0; r < 3; ++r)
          u(r, b) += Qp[r] * t[0] + Qp[detail::kPad + r] * t[1] + Qp[2 * detail::kPad + r] * t[2];
      }
    }
  }
}

void forward_kinematics_batch(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas,
                              Eigen::Ref<RowMatrixXd> out) {
  constexpr int W = kBatchLanes;
  check_theta(s, thetas.cols(), "forward_kinematics_batch");
  const int m = 3 * s.points();
  if (out.rows() != thetas.rows() || out.cols() != m)
    throw std::invalid_argument("forward_kinematics_batch: out must be poses × 3·points");
  const bool all_points = s.points() == s.joints();
  const std::size_t nd = s.dofs;
  double* a[5];
  constexpr std::size_t col = sizeof(Col<BatchLanes>) / sizeof(double);
  scratch.get({W * nd, W * nd, W * nd, col * detail::fk_frames_size(s), col * detail::fk_positions_size(s)}, a);
  auto [th, sn, cs, frames, pos] = a;
  const Eigen::Index poses = thetas.rows();
  // Full blocks of W lanes; a short last block, padded with copies of its last
  // pose, when it fills at least half the lanes, else pose by pose (the
  // single-pose pass computes the same bits).
  const Eigen::Index blocked = poses % W >= W / 2 ? poses : poses - poses % W;
  for (Eigen::Index p0 = 0; p0 < blocked; p0 += W) {
    const int lanes = static_cast<int>(std::min<Eigen::Index>(W, poses - p0));
    for (int l = 0; l < W; ++l) {  // transpose to [dof][lane]
      const double* row = thetas.data() + (p0 + std::min(l, lanes - 1)) * thetas.outerStride();
      for (std::size_t k = 0; k < nd; ++k) th[k * W + l] = row[k];
    }
    detail::sincos_array(th, sn, cs, static_cast<int>(W * nd));
    detail::fk_pass<BatchLanes, false, false>(s, reinterpret_cast<const BatchLanes*>(sn),
                                              reinterpret_cast<const BatchLanes*>(cs),
                                              reinterpret_cast<Col<BatchLanes>*>(frames),
                                              reinterpret_cast<Col<BatchLanes>*>(pos));
    for (int l = 0; l < lanes; ++l) {
      double* row = out.data() + (p0 + l) * out.outerStride();
      if (all_points) {
        for (int e = 0; e < m; ++e) row[e] = pos[e * W + l];
      } else {
        for (int i = 0; i < s.points(); ++i)
          for (int r = 0; r < 3; ++r) row[3 * i + r] = pos[(3 * s.point_joints[i] + r) * W + l];
      }
    }
  }
  for (Eigen::Index p = blocked; p < poses; ++p) {  // (reuses the scratch: the blocks are done)
    Eigen::Map<const Eigen::VectorXd> theta(thetas.data() + p * thetas.outerStride(), s.dofs);
    Eigen::Map<Eigen::VectorXd> F(out.data() + p * out.outerStride(), m);
    forward_kinematics(s, theta, F);
  }
}

}  // namespace posegeo
