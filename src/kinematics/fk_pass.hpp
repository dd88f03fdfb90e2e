#pragma once
// The forward-kinematics pass (private): the one implementation of F(θ) that
// forward_kinematics, forward_kinematics_batch, bone_directions, the Jacobian
// and the straight-line kernel of geodesic-approx (src/measures/line_kernel.cpp)
// all run, over a number type N (fk_lanes.hpp): one pose (N = double) or W
// poses side by side (N = a vector of W doubles).
//
// The recursion and its tables are those of the evaluation plan
// (src/core/kinematic_plan.hpp): Q_b = Q_parent·K_b·M_b, s_b = p_parent +
// Q_parent·t_b, p_b = s_b + Q_b·e_b, M_b applied as elementary rotations, each
// touching two columns. Special cases that save the 3×3 product: a parent whose
// R is the identity in every pose-only pose (Q_b starts as C_b), K_b = I, and
// leaves, whose end point only needs M_b applied to one vector. Bones are taken
// level by level, so consecutive bones rarely depend on each other and their
// chains of dependent operations overlap, from the plan's packed table
// (KinematicPlan::pass), so that it stays in L1 beside the frames.
//
// Leaf end points always come from the vector form, whatever the outputs asked
// for, so F is the same bits for every variant and every N.
#include <cstddef>

#include "core/kinematic_plan.hpp"
#include "fk_lanes.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

// Doubles per single-pose 3-vector in memory ({x, y, z, 0}).
inline constexpr int kPad = sizeof(lanes::vec4) / sizeof(double);

// Sizes of the pass's arrays, in Col<N>.
inline std::size_t fk_frames_size(const Skeleton& s) { return 3 * static_cast<std::size_t>(s.num_bones()); }
inline std::size_t fk_positions_size(const Skeleton& s) { return static_cast<std::size_t>(s.joints()); }

// Bones with no dof between the root and their end: their joints never move.
inline bool constant_bone(const Skeleton& s, int b) {
  return detail::plan(s).bones[b].fixed_parent && s.bones[b].dofs.empty();
}

struct NoJointHook {
  template <class C3>
  void operator()(int, const C3&) const {}
};

namespace lanes {

// Q·R_a(θ) on the columns: q_i' = c·q_i + s·q_j, q_j' = c·q_j − s·q_i.
template <class C3, class N>
POSEGEO_LANE_INLINE void turn_columns(C3& qi, C3& qj, N s, N c) {
  const C3 a = qi, b = qj;
  qi = col_fma(a, c, col_mul(b, s));
  qj = col_fma(b, c, col_neg(col_mul(a, s)));
}

// v ← R_a(θ)·v: v_i' = c·v_i − s·v_j, v_j' = s·v_i + c·v_j.
template <int A, class N>
POSEGEO_LANE_INLINE void turn_point(N* v, N s, N c) {
  constexpr int i = (A + 1) % 3, j = (A + 2) % 3;
  const N a = v[i], b = v[j];
  v[i] = fmadd(c, a, -(s * b));
  v[j] = fmadd(s, a, c * b);
}

// base + A·v, A given by its columns.
template <class C3, class N>
POSEGEO_LANE_INLINE C3 add_mul(const C3* A, const N* v, const C3& base) {
  return col_fma(A[2], v[2], col_fma(A[1], v[1], col_fma(A[0], v[0], base)));
}

}  // namespace lanes

// One pass.
//   sn, cs:   sin and cos of θ, one N per dof
//   frames:   Q_b, [bone][column]; written for every bone that has children,
//             and for all bones when kAllFrames or kAxes
//   pos:      joint positions, [joint] (joint 0, the root, is 0)
//   axes:     when kAxes, the world axis of every dof, [dof]
//   pivots:   when kAxes, the pivot s_b of every bone, [bone]
//   on_joint: called with (joint, p) as each joint is placed
// kSkipConstant: constant bones (constant_bone) are skipped; the caller has
// placed their joints and the root in pos once.
template <class N, bool kAxes, bool kAllFrames, bool kSkipConstant = false, class OnJoint = NoJointHook>
void fk_pass(const Skeleton& s, const N* __restrict sn, const N* __restrict cs, lanes::Col<N>* __restrict frames,
             lanes::Col<N>* __restrict pos, lanes::Col<N>* __restrict axes = nullptr,
             lanes::Col<N>* __restrict pivots = nullptr, OnJoint&& on_joint = {}) {
  using namespace lanes;
  using C3 = Col<N>;
  const KinematicPlan& plan = detail::plan(s);
  if constexpr (!kSkipConstant) {
    constexpr double zero[3] = {0, 0, 0};
    pos[0] = col_const<N>(zero);
  }
  const int* step_dof = plan.step_dof.data();
  const Axis* step_axis = plan.step_axis.data();
  for (const PassBone& L : plan.pass) {
    const int b = L.bone;
    const int nd = L.ndof;
    if constexpr (kSkipConstant)
      if (L.fixed_parent && nd == 0) continue;
    const int* steps = step_dof + L.first_step;
    const Axis* axis = step_axis + L.first_step;
    C3 P0 = pos[L.parent + 1];
    const C3* Qp = L.parent < 0 ? nullptr : frames + 3 * L.parent;
    const N* sb = sn + L.dof_offset;
    const N* cb = cs + L.dof_offset;
    const N o[3] = {splat<N>(L.end[0]), splat<N>(L.end[1]), splat<N>(L.end[2])};
    if (L.has_offset) {  // the pivot: p_parent + Q_parent·t
      if (L.fixed_parent) {
        P0 = col_add(P0, col_const<N>(L.t));
      } else {
        const N t[3] = {splat<N>(L.t[0]), splat<N>(L.t[1]), splat<N>(L.t[2])};
        P0 = add_mul(Qp, t, P0);
      }
    }
    if constexpr (kAxes) pivots[b] = P0;

    if (!L.leaf || kAxes || kAllFrames) {
      // Q = Q_parent·K·M (C_b·M when fixed_parent), M's rotations right-multiplied in the plan's step order.
      C3 q[3];
      if (L.fixed_parent) {
        for (int c = 0; c < 3; ++c) q[c] = col_const<N>(L.A + 3 * c);
      } else if (L.K_identity) {
        for (int c = 0; c < 3; ++c) q[c] = Qp[c];
      } else {
        for (int c = 0; c < 3; ++c)
          q[c] = col_fma(Qp[2], splat<N>(L.A[3 * c + 2]),
                         col_fma(Qp[1], splat<N>(L.A[3 * c + 1]), col_mul(Qp[0], splat<N>(L.A[3 * c]))));
      }
      for (int i = 0; i < nd; ++i) {
        const int k = steps[i];
        // R_k turns about its own axis, so that column of Q_parent·K·R_n·…·R_k is
        // the world axis of dof k.
        [[maybe_unused]] C3* w = kAxes ? axes + L.dof_offset + k : nullptr;
        switch (axis[i]) {
          case Axis::X:
            turn_columns(q[1], q[2], sb[k], cb[k]);
            if constexpr (kAxes) *w = q[0];
            break;
          case Axis::Y:
            turn_columns(q[2], q[0], sb[k], cb[k]);
            if constexpr (kAxes) *w = q[1];
            break;
          case Axis::Z:
            turn_columns(q[0], q[1], sb[k], cb[k]);
            if constexpr (kAxes) *w = q[2];
            break;
        }
      }
      C3* Q = frames + 3 * b;
      for (int c = 0; c < 3; ++c) Q[c] = q[c];
      if (!L.leaf) {
        const C3 P = add_mul(q, o, P0);
        pos[b + 1] = P;
        on_joint(b + 1, P);
        continue;
      }
    }
    // Leaf: p = s + Q_parent·K·(M·e), M's rotations applied to the vector last step first.
    N v[3] = {o[0], o[1], o[2]};
    for (int i = nd - 1; i >= 0; --i) {
      const int k = steps[i];
      switch (axis[i]) {
        case Axis::X: turn_point<0>(v, sb[k], cb[k]); break;
        case Axis::Y: turn_point<1>(v, sb[k], cb[k]); break;
        case Axis::Z: turn_point<2>(v, sb[k], cb[k]); break;
      }
    }
    C3 a[3];  // the columns that take v to world: C_b, or Q_parent after K
    if (L.fixed_parent) {
      for (int c = 0; c < 3; ++c) a[c] = col_const<N>(L.A + 3 * c);
    } else {
      if (!L.K_identity) {
        const C3 k[3] = {col_const<N>(L.A), col_const<N>(L.A + 3), col_const<N>(L.A + 6)};
        const C3 u = col_fma(k[2], v[2], col_fma(k[1], v[1], col_mul(k[0], v[0])));
        for (int r = 0; r < 3; ++r) v[r] = col_get(u, r);
      }
      for (int c = 0; c < 3; ++c) a[c] = Qp[c];
    }
    const C3 P = add_mul(a, v, P0);
    pos[b + 1] = P;
    on_joint(b + 1, P);
  }
}

}  // namespace posegeo::detail
