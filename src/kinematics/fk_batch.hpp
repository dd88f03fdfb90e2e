#pragma once
// The forward-kinematics pass of forward_kinematics_batch (private): W poses side
// by side. Every quantity is W consecutive doubles (one per pose, "lanes") and
// every step a loop over the lanes, which the compiler turns into SIMD. Per lane
// these are the operations of fk_single.hpp in the same order, with the same
// fused multiply-adds (madd), so a batch gives single-pose results bit-for-bit.
//
// The recursion and its tables are those of the evaluation plan
// (src/core/kinematic_plan.hpp). Special cases that save the 3×3 product: a
// parent whose R is the identity in every pose-only pose (Q_b starts as C_b),
// K_b = I, and leaves, whose end point only needs M_b applied to one vector.
#include <cstddef>

#include "../core/kinematic_plan.hpp"
#include "posegeo/skeleton.hpp"
#include "sincos.hpp"

namespace posegeo::detail {

// Q ← Q·R_a(θ): with (i, j) the two axes after a, column i becomes c·q_i + s·q_j
// and column j becomes c·q_j − s·q_i.
template <int W, int I, int J>
[[gnu::always_inline]] inline void rotate_columns(double* __restrict Q, const double* __restrict s,
                                                  const double* __restrict c) {
  for (int r = 0; r < 3; ++r) {
    double* qi = Q + (3 * I + r) * W;
    double* qj = Q + (3 * J + r) * W;
    for (int l = 0; l < W; ++l) {
      const double a = qi[l], b = qj[l];
      qi[l] = madd(c[l], a, s[l] * b);
      qj[l] = madd(c[l], b, -(s[l] * a));
    }
  }
}

template <int W>
[[gnu::always_inline]] inline void rotate_columns(double* Q, Axis axis, const double* s, const double* c) {
  switch (axis) {
    case Axis::X: rotate_columns<W, 1, 2>(Q, s, c); break;
    case Axis::Y: rotate_columns<W, 2, 0>(Q, s, c); break;
    case Axis::Z: rotate_columns<W, 0, 1>(Q, s, c); break;
  }
}

// v ← R_a(θ)·v: v_i' = c·v_i − s·v_j, v_j' = s·v_i + c·v_j.
template <int W, int I, int J>
[[gnu::always_inline]] inline void rotate_vector(double* __restrict v, const double* __restrict s,
                                                 const double* __restrict c) {
  double* vi = v + I * W;
  double* vj = v + J * W;
  for (int l = 0; l < W; ++l) {
    const double a = vi[l], b = vj[l];
    vi[l] = madd(c[l], a, -(s[l] * b));
    vj[l] = madd(s[l], a, c[l] * b);
  }
}

template <int W>
[[gnu::always_inline]] inline void rotate_vector(double* v, Axis axis, const double* s, const double* c) {
  switch (axis) {
    case Axis::X: rotate_vector<W, 1, 2>(v, s, c); break;
    case Axis::Y: rotate_vector<W, 2, 0>(v, s, c); break;
    case Axis::Z: rotate_vector<W, 0, 1>(v, s, c); break;
  }
}

// out = A·K (A: lanes, K: constant, column-major).
template <int W>
[[gnu::always_inline]] inline void mul_const(const double* __restrict A, const Eigen::Matrix3d& K,
                                             double* __restrict out) {
  for (int col = 0; col < 3; ++col)
    for (int r = 0; r < 3; ++r) {
      const double k0 = K(0, col), k1 = K(1, col), k2 = K(2, col);
      const double* a0 = A + r * W;
      const double* a1 = A + (3 + r) * W;
      const double* a2 = A + (6 + r) * W;
      double* o = out + (3 * col + r) * W;
      for (int l = 0; l < W; ++l) o[l] = madd(a2[l], k2, madd(a1[l], k1, a0[l] * k0));
    }
}

// out = base + A·v (A, v, base: lanes).
template <int W>
[[gnu::always_inline]] inline void add_mul(const double* __restrict base, const double* __restrict A,
                                           const double* __restrict v, double* __restrict out) {
  for (int r = 0; r < 3; ++r) {
    const double* a0 = A + r * W;
    const double* a1 = A + (3 + r) * W;
    const double* a2 = A + (6 + r) * W;
    const double* b = base + r * W;
    double* o = out + r * W;
    for (int l = 0; l < W; ++l) o[l] = madd(a2[l], v[2 * W + l], madd(a1[l], v[W + l], madd(a0[l], v[l], b[l])));
  }
}

// out = base + A·v with a constant v.
template <int W>
[[gnu::always_inline]] inline void add_mul_const(const double* __restrict base, const double* __restrict A,
                                                 const Eigen::Vector3d& v, double* __restrict out) {
  for (int r = 0; r < 3; ++r) {
    const double* a0 = A + r * W;
    const double* a1 = A + (3 + r) * W;
    const double* a2 = A + (6 + r) * W;
    const double* b = base + r * W;
    double* o = out + r * W;
    for (int l = 0; l < W; ++l) o[l] = madd(a2[l], v[2], madd(a1[l], v[1], madd(a0[l], v[0], b[l])));
  }
}

// Sizes (in doubles) of the arrays fk_batch_pass uses, per lane.
inline std::size_t batch_frames_size(const Skeleton& s) { return 9 * static_cast<std::size_t>(s.num_bones()); }
inline std::size_t batch_positions_size(const Skeleton& s) { return 3 * static_cast<std::size_t>(s.joints()); }

// One pass over W poses.
//   sn, cs:  sin and cos of θ, [dof][lane]
//   frames:  Q_b of every bone that has children, [bone][3×3 column-major][lane]
//   pos:     joint positions, [joint][xyz][lane] (joint 0, the root, is 0)
template <int W>
void fk_batch_pass(const Skeleton& s, const double* __restrict sn, const double* __restrict cs,
                   double* __restrict frames, double* __restrict pos) {
  const KinematicPlan& plan = detail::plan(s);
  for (int l = 0; l < 3 * W; ++l) pos[l] = 0;
  for (int b : s.order) {
    const Bone& B = s.bones[b];
    const JointPlan& L = plan.bones[b];
    const int nd = static_cast<int>(B.dofs.size());
    const double* P0 = pos + 3 * W * (B.parent + 1);
    double* P = pos + 3 * W * (b + 1);
    const double* Qp = B.parent < 0 ? nullptr : frames + 9 * W * B.parent;
    const double* sb = sn + B.dof_offset * W;
    const double* cb = cs + B.dof_offset * W;
    const Eigen::Vector3d& offset = L.end;
    alignas(64) double pivot[3 * W];
    if (L.has_offset) {  // s = p_parent + Q_parent·t
      if (L.fixed_parent) {
        for (int r = 0; r < 3; ++r)
          for (int l = 0; l < W; ++l) pivot[r * W + l] = P0[r * W + l] + L.fixed_offset[r];
      } else {
        add_mul_const<W>(P0, Qp, L.offset, pivot);
      }
      P0 = pivot;
    }

    if (!L.leaf) {
      // Q = Q_parent·K·M, M's rotations right-multiplied in the plan's step order.
      double* Q = frames + 9 * W * b;
      if (L.fixed_parent) {
        for (int e = 0; e < 9; ++e)
          for (int l = 0; l < W; ++l) Q[e * W + l] = B.C.data()[e];
      } else if (L.K_identity) {
        for (int e = 0; e < 9 * W; ++e) Q[e] = Qp[e];
      } else {
        mul_const<W>(Qp, L.K, Q);
      }
      for (int i = 0; i < nd; ++i) {
        const int k = L.steps[i];
        rotate_columns<W>(Q, B.dofs[k], sb + k * W, cb + k * W);
      }
      add_mul_const<W>(P0, Q, offset, P);
      continue;
    }
    // Leaf: p = s + Q_parent·K·(M·e), M's rotations applied to the vector last step first.
    alignas(64) double v[3 * W];
    for (int r = 0; r < 3; ++r)
      for (int l = 0; l < W; ++l) v[r * W + l] = offset[r];
    for (int i = nd - 1; i >= 0; --i) {
      const int k = L.steps[i];
      rotate_vector<W>(v, B.dofs[k], sb + k * W, cb + k * W);
    }
    if (L.fixed_parent) {
      for (int r = 0; r < 3; ++r)
        for (int l = 0; l < W; ++l)
          P[r * W + l] = madd(B.C(r, 2), v[2 * W + l], madd(B.C(r, 1), v[W + l], madd(B.C(r, 0), v[l], P0[r * W + l])));
      continue;
    }
    if (!L.K_identity) {
      alignas(64) double u[3 * W];
      for (int r = 0; r < 3; ++r)
        for (int l = 0; l < W; ++l)
          u[r * W + l] = madd(L.K(r, 2), v[2 * W + l], madd(L.K(r, 1), v[W + l], L.K(r, 0) * v[l]));
      for (int e = 0; e < 3 * W; ++e) v[e] = u[e];
    }
    add_mul<W>(P0, Qp, v, P);
  }
}

}  // namespace posegeo::detail
