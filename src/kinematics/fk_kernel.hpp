#pragma once
// The forward-kinematics pass shared by every kinematics function (private).
//
// It runs W poses side by side: every quantity is W consecutive doubles (one per
// pose, "lanes") and every step is a loop over the lanes, which the compiler turns
// into SIMD for W > 1. W = 1 is the single-pose case; since both run the same
// operations in the same order, batch and single-pose results are bit-identical.
//
// With Q_b = R_b·C_b (the bone's own axes in world; conventions.md's
// R_b = R_parent·C_b·M_b·C_b⁻¹), the recursion needs no C_b⁻¹ at run time:
//   Q_b = Q_parent·K_b·M_b,   K_b = C_parent⁻¹·C_b (constant, Skeleton::finalize),
//   p_b = p_parent + Q_b·(l_b·C_b⁻¹·d_b),
// and M_b = R_n·…·R_1 (first-listed dof applied first) is applied as elementary
// rotations, each touching two columns. Special cases that save the 3×3 product:
// a parent whose R is the identity in every pose-only pose (Q_b starts as C_b),
// K_b = I, and leaves, whose end point only needs M_b applied to one vector.
#include <cstddef>
#include <vector>

#include "posegeo/skeleton.hpp"
#include "sincos.hpp"

namespace posegeo::detail {

// Per-thread scratch memory, grown on demand and then reused (no allocation per call).
struct Scratch {
  std::vector<double> buf;
  double* get(std::size_t n) {
    if (buf.size() < n) buf.resize(n);
    return buf.data();
  }
};

// How a bone's frame starts, before its own dofs: C_b (the parent's R is the
// identity in every pose-only pose), the parent's frame (K_b = I), or Q_parent·K_b.
enum class Base { kFixed, kCopy, kProduct };

inline Base base_of(const Bone& b) {
  return b.fixed_parent ? Base::kFixed : b.K_identity ? Base::kCopy : Base::kProduct;
}

// One row x of Q ← x·R_a(θ): with (i, j) the two axes after a,
// x_i' = c·x_i + s·x_j and x_j' = c·x_j − s·x_i.
template <int A>
[[gnu::always_inline]] inline void turn_row(double* x, double s, double c) {
  constexpr int i = (A + 1) % 3, j = (A + 2) % 3;
  const double a = x[i], b = x[j];
  x[i] = madd(c, a, s * b);
  x[j] = madd(c, b, -(s * a));
}

// v ← R_a(θ)·v: v_i' = c·v_i − s·v_j, v_j' = s·v_i + c·v_j.
template <int A>
[[gnu::always_inline]] inline void turn_vector(double* v, double s, double c) {
  constexpr int i = (A + 1) % 3, j = (A + 2) % 3;
  const double a = v[i], b = v[j];
  v[i] = madd(c, a, -(s * b));
  v[j] = madd(s, a, c * b);
}

// Everything one bone's step needs; arrays are [..][lane] with W lanes.
struct BoneStep {
  const double* C;   // C_b, column-major constants
  const double* K;   // K_b, column-major constants
  const double* Qp;  // parent frame
  const double* s;   // sin of this bone's dofs, [dof][lane]
  const double* c;
  double* Q;         // this bone's frame
  const double* P0;  // parent joint
  double* P;         // this bone's end, or null when not wanted here
  double* axes;      // world axes of this bone's dofs, [dof][xyz][lane] (kAxes)
  double o[3];       // l_b·C_b⁻¹·d_b
};

template <int W, Base kBase>
[[gnu::always_inline]] inline void load_base(const BoneStep& t, int r, int l, double* x) {
  if constexpr (kBase == Base::kFixed) {
    for (int c = 0; c < 3; ++c) x[c] = t.C[3 * c + r];
  } else if constexpr (kBase == Base::kCopy) {
    for (int c = 0; c < 3; ++c) x[c] = t.Qp[(3 * c + r) * W + l];
  } else {
    const double q0 = t.Qp[r * W + l], q1 = t.Qp[(3 + r) * W + l], q2 = t.Qp[(6 + r) * W + l];
    for (int c = 0; c < 3; ++c) x[c] = madd(q2, t.K[3 * c + 2], madd(q1, t.K[3 * c + 1], q0 * t.K[3 * c]));
  }
}

// The frame of a bone whose dof axes, in the order they are applied (last-listed
// first, since Q = base·R_n·…·R_1), are Ax: row by row (x·R only mixes a row's
// own entries), all in registers, and the end point from the same rows.
template <int W, bool kAxes, Base kBase, int... Ax>
[[gnu::always_inline]] inline void frame_rows(const BoneStep& t) {
  constexpr int n = sizeof...(Ax);
  for (int r = 0; r < 3; ++r) {
    for (int l = 0; l < W; ++l) {
      double x[3];
      load_base<W, kBase>(t, r, l, x);
      int k = n;
      ((--k, turn_row<Ax>(x, t.s[k * W + l], t.c[k * W + l]),
        // R_k turns about its own axis, so that column of base·R_n·…·R_k is
        // the world axis of dof k.
        kAxes ? void(t.axes[(3 * k + r) * W + l] = x[Ax]) : void()),
       ...);
      for (int c = 0; c < 3; ++c) t.Q[(3 * c + r) * W + l] = x[c];
      if (t.P) t.P[r * W + l] = madd(x[2], t.o[2], madd(x[1], t.o[1], madd(x[0], t.o[0], t.P0[r * W + l])));
    }
  }
}

// A leaf's end point needs no frame: p = p_parent + base·(R_n·…·R_1·o); Ax in
// dof order here (R_1 acts on o first).
template <int W, Base kBase, int... Ax>
[[gnu::always_inline]] inline void leaf_point(const BoneStep& t) {
  for (int l = 0; l < W; ++l) {
    double v[3] = {t.o[0], t.o[1], t.o[2]};
    int k = 0;
    ((turn_vector<Ax>(v, t.s[k * W + l], t.c[k * W + l]), ++k), ...);
    const double* A = kBase == Base::kFixed ? t.C : t.Qp;
    const int stride = kBase == Base::kFixed ? 0 : 1;  // constants vs. lanes
    if constexpr (kBase == Base::kProduct) {
      double u[3];
      for (int r = 0; r < 3; ++r) u[r] = madd(t.K[6 + r], v[2], madd(t.K[3 + r], v[1], t.K[r] * v[0]));
      for (int r = 0; r < 3; ++r) v[r] = u[r];
    }
    const int w = kBase == Base::kFixed ? 1 : W;
    for (int r = 0; r < 3; ++r)
      t.P[r * W + l] = madd(A[(6 + r) * w + l * stride], v[2],
                            madd(A[(3 + r) * w + l * stride], v[1], madd(A[r * w + l * stride], v[0], t.P0[r * W + l])));
  }
}

// Picks the instance for a bone's dof axes (up to three, any order). kFrame: the
// frame (and the end point when t.P); otherwise the leaf end point.
template <int W, bool kAxes, bool kFrame, Base kBase, int... Ax>
void bone_dispatch(const BoneStep& t, const Axis* dofs, int nd) {
  constexpr int depth = sizeof...(Ax);
  if (depth == nd) {
    if constexpr (kFrame) frame_rows<W, kAxes, kBase, Ax...>(t);
    else leaf_point<W, kBase, Ax...>(t);
    return;
  }
  if constexpr (depth < 3) {
    // Frames take the axes last-listed first, leaf points first-listed first.
    switch (dofs[kFrame ? nd - 1 - depth : depth]) {
      case Axis::X: return bone_dispatch<W, kAxes, kFrame, kBase, Ax..., 0>(t, dofs, nd);
      case Axis::Y: return bone_dispatch<W, kAxes, kFrame, kBase, Ax..., 1>(t, dofs, nd);
      case Axis::Z: return bone_dispatch<W, kAxes, kFrame, kBase, Ax..., 2>(t, dofs, nd);
    }
  }
}

template <int W, bool kAxes, bool kFrame>
inline void bone_step(const BoneStep& t, Base base, const Axis* dofs, int nd) {
  switch (base) {
    case Base::kFixed: return bone_dispatch<W, kAxes, kFrame, Base::kFixed>(t, dofs, nd);
    case Base::kCopy: return bone_dispatch<W, kAxes, kFrame, Base::kCopy>(t, dofs, nd);
    case Base::kProduct: return bone_dispatch<W, kAxes, kFrame, Base::kProduct>(t, dofs, nd);
  }
}

// Bones with more than three dofs (not in ASF files, but representable): one
// elementary rotation at a time, through memory.
template <int W, bool kAxes>
void many_dofs_step(const BoneStep& t, Base base, const Axis* dofs, int nd, bool leaf) {
  for (int r = 0; r < 3; ++r)
    for (int l = 0; l < W; ++l) {
      double x[3];
      if (base == Base::kFixed) load_base<W, Base::kFixed>(t, r, l, x);
      else if (base == Base::kCopy) load_base<W, Base::kCopy>(t, r, l, x);
      else load_base<W, Base::kProduct>(t, r, l, x);
      for (int c = 0; c < 3; ++c) t.Q[(3 * c + r) * W + l] = x[c];
    }
  for (int k = nd - 1; k >= 0; --k) {
    const int a = static_cast<int>(dofs[k]), i = (a + 1) % 3, j = (a + 2) % 3;
    for (int r = 0; r < 3; ++r)
      for (int l = 0; l < W; ++l) {
        double* qi = t.Q + (3 * i + r) * W;
        double* qj = t.Q + (3 * j + r) * W;
        const double s = t.s[k * W + l], c = t.c[k * W + l], x = qi[l], y = qj[l];
        qi[l] = madd(c, x, s * y);
        qj[l] = madd(c, y, -(s * x));
        if (kAxes) t.axes[(3 * k + r) * W + l] = t.Q[(3 * a + r) * W + l];
      }
  }
  (void)leaf;  // the end point from the frame, leaf or not
  for (int r = 0; r < 3; ++r)
    for (int l = 0; l < W; ++l)
      t.P[r * W + l] = madd(t.Q[(6 + r) * W + l], t.o[2],
                            madd(t.Q[(3 + r) * W + l], t.o[1], madd(t.Q[r * W + l], t.o[0], t.P0[r * W + l])));
}

// Sizes (in doubles) of the arrays fk_pass uses, per lane.
inline std::size_t frames_size(const Skeleton& s) { return 9 * static_cast<std::size_t>(s.num_bones()); }
inline std::size_t positions_size(const Skeleton& s) { return 3 * static_cast<std::size_t>(s.joints()); }
inline std::size_t axes_size(const Skeleton& s) { return 3 * static_cast<std::size_t>(s.dofs); }

// One FK pass over W poses.
//   sn, cs:  sin and cos of θ, [dof][lane]
//   frames:  Q_b, [bone][3×3 column-major][lane]; written for every bone that has
//            children, and for all bones when kAllFrames or kAxes
//   pos:     joint positions, [joint][xyz][lane] (joint 0, the root, is 0)
//   axes:    when kAxes, the world axis of every dof, [dof][xyz][lane]
// Leaf end points always come from the vector form, so F agrees bit-for-bit
// between the variants.
template <int W, bool kAxes, bool kAllFrames>
void fk_pass(const Skeleton& s, const double* __restrict sn, const double* __restrict cs,
             double* __restrict frames, double* __restrict pos, double* __restrict axes) {
  for (int l = 0; l < 3 * W; ++l) pos[l] = 0;
  const int n = s.num_bones();
  for (int i = 0; i < n; ++i) {
    const int b = s.order[i];
    const Bone& B = s.bones[b];
    const int nd = static_cast<int>(B.dofs.size());
    const bool leaf = s.subtree_end[i] == i + 1;
    BoneStep t;
    t.C = B.C.data();
    t.K = B.K.data();
    t.Qp = B.parent < 0 ? nullptr : frames + 9 * W * B.parent;
    t.s = sn + B.dof_offset * W;
    t.c = cs + B.dof_offset * W;
    t.Q = frames + 9 * W * b;
    t.P0 = pos + 3 * W * (B.parent + 1);
    t.P = pos + 3 * W * (b + 1);
    t.axes = kAxes ? axes + 3 * W * B.dof_offset : nullptr;
    for (int r = 0; r < 3; ++r) t.o[r] = B.length * B.local_direction[r];
    const Base base = base_of(B);
    if (nd > 3) {
      many_dofs_step<W, kAxes>(t, base, B.dofs.data(), nd, leaf);
      continue;
    }
    if (!leaf) {
      bone_step<W, kAxes, true>(t, base, B.dofs.data(), nd);
      continue;
    }
    if (kAxes || kAllFrames) {
      BoneStep f = t;
      f.P = nullptr;
      bone_step<W, kAxes, true>(f, base, B.dofs.data(), nd);
    }
    bone_step<W, false, false>(t, base, B.dofs.data(), nd);
  }
}

}  // namespace posegeo::detail
