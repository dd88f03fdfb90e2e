#pragma once
// The single-pose forward-kinematics pass (private), shared by forward_kinematics,
// bone_directions and the Jacobian. SIMD along x, y, z instead of across poses:
// frames are kept as three columns of 4 doubles (the 4th stays 0), so rotating
// two columns, the product with K and an end point are a few vector operations,
// in registers (a scalar pass that goes through memory between rotations runs
// into store-forwarding stalls and takes up to twice as long). Bones are taken
// level by level, so consecutive bones rarely depend on each other and their
// chains of dependent operations overlap.
//
// The recursion and its tables are those of the evaluation plan
// (src/core/kinematic_plan.hpp): Q_b = Q_parent·K_b·M_b, s_b = p_parent +
// Q_parent·t_b, p_b = s_b + Q_b·e_b, M_b applied as elementary rotations, each
// touching two columns. Special cases that save the 3×3 product: a parent whose
// R is the identity in every pose-only pose (Q_b starts as C_b), K_b = I, and
// leaves, whose end point only needs M_b applied to one vector.
//
// Per element these are the operations of fk_batch.hpp in the same order, with
// the same fused multiply-adds, so batch and single-pose results are bit-identical.
#include <cstddef>
#include <cstring>

#include "../core/kinematic_plan.hpp"
#include "posegeo/skeleton.hpp"
#include "sincos.hpp"

#ifdef __FMA__
#include <immintrin.h>
#endif

namespace posegeo::detail {

// Without AVX, GCC notes that passing a vec4 by value has another ABI; all
// functions here taking or returning one are inlined, so no call ever does.
// (The note comes where templates are instantiated, at the end of the including
// file, so it stays off for the rest of that file: private kinematics sources.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

typedef double vec4 __attribute__((vector_size(32)));

[[gnu::always_inline]] inline vec4 vload(const double* p) {
  vec4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void vstore(double* p, vec4 v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline vec4 vload3(const double* p) { return vec4{p[0], p[1], p[2], 0.0}; }
[[gnu::always_inline]] inline vec4 vsplat(double x) { return vec4{x, x, x, x}; }
// a·b + c per element, fused exactly when the scalar madd is.
[[gnu::always_inline]] inline vec4 vmadd(vec4 a, vec4 b, vec4 c) {
#ifdef __FMA__
  return reinterpret_cast<vec4>(_mm256_fmadd_pd(reinterpret_cast<__m256d>(a), reinterpret_cast<__m256d>(b),
                                                  reinterpret_cast<__m256d>(c)));
#else
  return a * b + c;
#endif
}

inline constexpr int kPad = 4;
inline std::size_t single_frames_size(const Skeleton& s) { return 3 * kPad * static_cast<std::size_t>(s.num_bones()); }
inline std::size_t single_positions_size(const Skeleton& s) { return kPad * static_cast<std::size_t>(s.joints()); }
inline std::size_t single_axes_size(const Skeleton& s) { return kPad * static_cast<std::size_t>(s.dofs); }
inline std::size_t single_pivots_size(const Skeleton& s) { return kPad * static_cast<std::size_t>(s.num_bones()); }

// Q·R_a(θ) on the columns: q_i' = c·q_i + s·q_j, q_j' = c·q_j − s·q_i.
[[gnu::always_inline]] inline void turn_columns(vec4& qi, vec4& qj, double s, double c) {
  const vec4 vs = vsplat(s), vc = vsplat(c), a = qi, b = qj;
  qi = vmadd(vc, a, vs * b);
  qj = vmadd(vc, b, -(vs * a));
}

// v ← R_a(θ)·v: v_i' = c·v_i − s·v_j, v_j' = s·v_i + c·v_j.
template <int A>
[[gnu::always_inline]] inline void turn_point(double* v, double s, double c) {
  constexpr int i = (A + 1) % 3, j = (A + 2) % 3;
  const double a = v[i], b = v[j];
  v[i] = madd(c, a, -(s * b));
  v[j] = madd(s, a, c * b);
}

// One pass over one pose.
//   sn, cs:  sin and cos of θ
//   frames:  Q_b, [bone][column][4]; written for every bone that has children,
//            and for all bones when kAllFrames or kAxes
//   pos:     joint positions, [joint][4] (joint 0, the root, is 0)
//   axes:    when kAxes, the world axis of every dof, [dof][4]
//   pivots:  when kAxes, the pivot s_b of every bone, [bone][4]
// Leaf end points always come from the vector form, so F agrees bit-for-bit
// between the variants (and with fk_batch_pass).
template <bool kAxes, bool kAllFrames>
void fk_single(const Skeleton& s, const double* __restrict sn, const double* __restrict cs,
               double* __restrict frames, double* __restrict pos, double* __restrict axes,
               double* __restrict pivots = nullptr) {
  const KinematicPlan& plan = detail::plan(s);
  vstore(pos, vsplat(0.0));
  // Level by level: consecutive bones rarely depend on each other, so their
  // chains of dependent operations overlap.
  for (int b : plan.breadth_order) {
    const Bone& B = s.bones[b];
    const JointPlan& L = plan.bones[b];
    const int nd = static_cast<int>(B.dofs.size());
    const Axis* dofs = B.dofs.data();
    vec4 P0 = vload(pos + kPad * (B.parent + 1));
    double* P = pos + kPad * (b + 1);
    const double* Qp = B.parent < 0 ? nullptr : frames + 3 * kPad * B.parent;
    const double* sb = sn + B.dof_offset;
    const double* cb = cs + B.dof_offset;
    const double o[3] = {L.end[0], L.end[1], L.end[2]};
    if (L.has_offset) {  // the pivot: p_parent + Q_parent·t
      if (L.fixed_parent) {
        P0 = P0 + vload3(L.fixed_offset.data());
      } else {
        P0 = vmadd(vload(Qp + 2 * kPad), vsplat(L.offset[2]),
                   vmadd(vload(Qp + kPad), vsplat(L.offset[1]), vmadd(vload(Qp), vsplat(L.offset[0]), P0)));
      }
    }
    if constexpr (kAxes) vstore(pivots + kPad * b, P0);

    if (!L.leaf || kAxes || kAllFrames) {
      // Q = Q_parent·K·M, M's rotations right-multiplied in the plan's step order.
      vec4 q[3];
      if (L.fixed_parent) {
        for (int c = 0; c < 3; ++c) q[c] = vload3(B.C.data() + 3 * c);
      } else if (L.K_identity) {
        for (int c = 0; c < 3; ++c) q[c] = vload(Qp + kPad * c);
      } else {
        const vec4 p0 = vload(Qp), p1 = vload(Qp + kPad), p2 = vload(Qp + 2 * kPad);
        for (int c = 0; c < 3; ++c)
          q[c] = vmadd(p2, vsplat(L.K(2, c)), vmadd(p1, vsplat(L.K(1, c)), p0 * vsplat(L.K(0, c))));
      }
      for (int i = 0; i < nd; ++i) {
        const int k = L.steps[i];
        // R_k turns about its own axis, so that column of Q_parent·K·R_n·…·R_k is
        // the world axis of dof k.
        [[maybe_unused]] double* w = kAxes ? axes + kPad * (B.dof_offset + k) : nullptr;
        switch (dofs[k]) {
          case Axis::X:
            turn_columns(q[1], q[2], sb[k], cb[k]);
            if constexpr (kAxes) vstore(w, q[0]);
            break;
          case Axis::Y:
            turn_columns(q[2], q[0], sb[k], cb[k]);
            if constexpr (kAxes) vstore(w, q[1]);
            break;
          case Axis::Z:
            turn_columns(q[0], q[1], sb[k], cb[k]);
            if constexpr (kAxes) vstore(w, q[2]);
            break;
        }
      }
      double* Q = frames + 3 * kPad * b;
      for (int c = 0; c < 3; ++c) vstore(Q + kPad * c, q[c]);
      if (!L.leaf) {
        vstore(P, vmadd(q[2], vsplat(o[2]), vmadd(q[1], vsplat(o[1]), vmadd(q[0], vsplat(o[0]), P0))));
        continue;
      }
    }
    // Leaf: p = s + Q_parent·K·(M·e), M's rotations applied to the vector last step first.
    double v[3] = {o[0], o[1], o[2]};
    for (int i = nd - 1; i >= 0; --i) {
      const int k = L.steps[i];
      switch (dofs[k]) {
        case Axis::X: turn_point<0>(v, sb[k], cb[k]); break;
        case Axis::Y: turn_point<1>(v, sb[k], cb[k]); break;
        case Axis::Z: turn_point<2>(v, sb[k], cb[k]); break;
      }
    }
    vec4 a[3];  // the columns that take v to world: C_b, or Q_parent after K
    if (L.fixed_parent) {
      for (int c = 0; c < 3; ++c) a[c] = vload3(B.C.data() + 3 * c);
    } else {
      if (!L.K_identity) {
        const vec4 k0 = vload3(L.K.data()), k1 = vload3(L.K.data() + 3), k2 = vload3(L.K.data() + 6);
        vec4 u = vmadd(k2, vsplat(v[2]), vmadd(k1, vsplat(v[1]), k0 * vsplat(v[0])));
        for (int r = 0; r < 3; ++r) v[r] = u[r];
      }
      for (int c = 0; c < 3; ++c) a[c] = vload(Qp + kPad * c);
    }
    vstore(P, vmadd(a[2], vsplat(v[2]), vmadd(a[1], vsplat(v[1]), vmadd(a[0], vsplat(v[0]), P0))));
  }
}

}  // namespace posegeo::detail
