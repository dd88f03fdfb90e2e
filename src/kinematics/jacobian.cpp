// Analytic Jacobian J = ∂F/∂θ and the metric tensor G = JᵀJ.
//
// Turning dof k (of bone b, world axis w_k) by dθ turns the whole subtree at and
// below b's end about the line through b's pivot s_b (its start point: the
// parent's end for ASF, the joint itself for BVH), so
//   ∂p_j/∂θ_k = w_k × (p_j − s_b)  for every joint j in that subtree, 0 elsewhere.
// fk_pass<kAxes> yields every w_k and s_b with the positions in one pass.
// GCC 12 flags Eigen's AVX-512 product kernel (used by metric_tensor) with
// false -Wmaybe-uninitialized warnings.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "fk_pass.hpp"
#include "scratch.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {

thread_local detail::Scratch scratch;
thread_local Eigen::MatrixXd jacobian_scratch;

// Positions and world axes of one pose ([joint][kPad], [dof][kPad]), in this
// thread's scratch.
struct PoseAxes {
  const double* pos;
  const double* axes;
  const double* pivots;
};

PoseAxes pose_axes(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta, const char* what) {
  if (theta.size() != s.dofs)
    throw std::invalid_argument(std::string(what) + ": θ has " + std::to_string(theta.size()) +
                                " entries, the skeleton " + std::to_string(s.dofs) + " dofs");
  const std::size_t nd = s.dofs;
  double* a[6];
  constexpr std::size_t pad = detail::kPad;
  scratch.get({nd, nd, pad * detail::fk_frames_size(s), pad * detail::fk_positions_size(s), pad * nd,
               pad * static_cast<std::size_t>(s.num_bones())},
              a);
  auto [sn, cs, frames, pos, axes, pivots] = a;
  detail::sincos_array(theta.data(), sn, cs, s.dofs);
  using detail::lanes::vec4;
  detail::fk_pass<double, true, false>(s, sn, cs, reinterpret_cast<vec4*>(frames), reinterpret_cast<vec4*>(pos),
                                       reinterpret_cast<vec4*>(axes), reinterpret_cast<vec4*>(pivots));
  return {pos, axes, pivots};
}

// Calls f(i, k, c0, c1, c2) with (c0, c1, c2) = w_k × (p_j − p_s) for every nonzero
// block of J (i: the point of joint j): per bone, each point of its subtree once,
// then each of its dofs. kAllPoints: every joint is a point (ASF), i = j.
template <bool kAllPoints, class F>
inline void blocks(const Skeleton& s, const PoseAxes& pa, F&& f) {
  const int n = s.num_bones();
  const std::vector<int>& subtree_end = detail::plan(s).subtree_end;
  for (int i = 0; i < n; ++i) {
    const Bone& B = s.bones[s.order[i]];
    const int nd = static_cast<int>(B.dofs.size());
    if (nd == 0) continue;
    const double* ps = pa.pivots + detail::kPad * s.order[i];
    const double* w = pa.axes + detail::kPad * B.dof_offset;
    for (int m = i; m < subtree_end[i]; ++m) {
      const int j = s.order[m] + 1;
      if constexpr (!kAllPoints)
        if (!s.is_point(j)) continue;  // a joint at an earlier one's place: not a row of its own
      const int row = kAllPoints ? j : s.joint_point[j];
      const double* p = pa.pos + detail::kPad * j;
      const double d0 = p[0] - ps[0], d1 = p[1] - ps[1], d2 = p[2] - ps[2];
      for (int k = 0; k < nd; ++k) {
        const double* a = w + detail::kPad * k;
        f(row, B.dof_offset + k, a[1] * d2 - a[2] * d1, a[2] * d0 - a[0] * d2, a[0] * d1 - a[1] * d0);
      }
    }
  }
}

template <class F>
inline void for_each_block(const Skeleton& s, const PoseAxes& pa, F&& f) {
  if (s.points() == s.joints()) blocks<true>(s, pa, f);
  else blocks<false>(s, pa, f);
}

}  // namespace

void jacobian(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::MatrixXd> J,
              Eigen::VectorXd* F) {
  const PoseAxes pa = pose_axes(s, theta, "jacobian");
  if (J.rows() != 3 * s.points() || J.cols() != s.dofs)
    throw std::invalid_argument("jacobian: J must be 3·points × dofs");
  J.setZero();
  double* const data = J.data();
  const Eigen::Index ld = J.outerStride();
  for_each_block(s, pa, [&](int j, int k, double c0, double c1, double c2) {
    double* e = data + k * ld + 3 * j;
    e[0] = c0;
    e[1] = c1;
    e[2] = c2;
  });
  if (F) {
    F->resize(3 * s.points());
    for (int i = 0; i < s.points(); ++i)
      for (int r = 0; r < 3; ++r) (*F)[3 * i + r] = pa.pos[detail::kPad * s.point_joints[i] + r];
  }
}

Eigen::MatrixXd jacobian(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  Eigen::MatrixXd J(3 * s.points(), s.dofs);
  jacobian(s, theta, J);
  return J;
}

Eigen::MatrixXd metric_tensor(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  Eigen::MatrixXd& J = jacobian_scratch;
  J.resize(3 * s.points(), s.dofs);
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
  // Three partial sums: one long chain of dependent additions would set the pace.
  double sum[3] = {0, 0, 0};
  for_each_block(s, pa, [&](int, int, double c0, double c1, double c2) {
    sum[0] = detail::madd(c0, c0, sum[0]);
    sum[1] = detail::madd(c1, c1, sum[1]);
    sum[2] = detail::madd(c2, c2, sum[2]);
  });
  return (sum[0] + sum[1]) + sum[2];
}

}  // namespace posegeo
