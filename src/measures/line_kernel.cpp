// geodesic-approx matrices: the lane-parallel straight-line kernel (line_kernel.hpp).
#include "line_kernel.hpp"

#include <algorithm>
#include <memory>
#include <cmath>
#include <optional>
#include <vector>

#include "pairwise_kernels.hpp"
#include "posegeo/error.hpp"
#include "pairwise_scratch.hpp"
#include "pairwise_simd.hpp"
#include "pairwise_tiles.hpp"

namespace posegeo::detail {

using namespace simd;

LinePlan make_line_plan(const Skeleton& s) {
  LinePlan p;
  p.dofs = s.dofs;
  p.joints = s.joints();
  p.fixed_pos.assign(3 * static_cast<std::size_t>(p.joints), 0.0);
  const int n = s.num_bones();
  std::vector<int> slot_of(n, -1);
  std::vector<bool> moving(n, false);
  const KinematicPlan& kp = plan(s);
  for (int i = 0; i < n; ++i) {
    const int b = s.order[i];
    const Bone& B = s.bones[b];
    const JointPlan& L = kp.bones[b];
    const int parent = B.parent;
    const bool leaf = kp.subtree_end[i] == i + 1;
    const Eigen::Vector3d& offset = L.end;
    moving[b] = !L.fixed_parent || !B.dofs.empty();
    if (!moving[b]) {
      // Constant: p_b = p_parent + C_parent·t_b + C_b·offset (Q_b = C_b), evaluated once here.
      const double* P0 = &p.fixed_pos[3 * (parent + 1)];
      for (int r = 0; r < 3; ++r)
        p.fixed_pos[3 * (b + 1) + r] = (P0[r] + L.fixed_offset[r]) + (B.C.row(r).dot(offset));
      continue;
    }
    LineStep st;
    st.leaf = leaf;
    st.parent_fixed = L.fixed_parent;
    st.K_identity = L.K_identity;
    st.has_offset = L.has_offset;
    st.ndof = static_cast<int>(B.dofs.size());
    if (st.ndof > LineStep::kMaxDofs)
      throw UsageError("geodesic-approx matrices: bone '" + B.name + "' has more than " +
                       std::to_string(LineStep::kMaxDofs) + " dofs");
    for (int k = 0; k < st.ndof; ++k) {
      st.dof[k] = L.steps[k];
      st.axis[k] = B.dofs[L.steps[k]];
    }
    st.dof0 = B.dof_offset;
    st.joint = b + 1;
    st.parent_joint = parent + 1;
    st.parent_slot = parent >= 0 ? slot_of[parent] : -1;
    for (int e = 0; e < 9; ++e) {
      st.C[e] = B.C.data()[e];
      st.K[e] = L.K.data()[e];
    }
    const Eigen::Vector3d offset_K = L.K * offset;
    for (int r = 0; r < 3; ++r) {
      st.offset[r] = offset[r];
      st.offset_K[r] = offset_K[r];
      st.t[r] = L.offset[r];
      st.t_fixed[r] = L.fixed_offset[r];
    }
    if (!leaf) {
      if (L.fixed_parent) {
        st.frame = LineStep::Frame::kFixed;
      } else if (L.K_identity) {
        st.frame = st.ndof == 0 ? LineStep::Frame::kAlias : LineStep::Frame::kCopy;
      } else {
        st.frame = LineStep::Frame::kMulK;
      }
      st.slot = st.frame == LineStep::Frame::kAlias ? st.parent_slot : p.slots++;
      slot_of[b] = st.slot;
    }
    p.steps.push_back(st);
    p.moving.push_back(b + 1);
  }
  return p;
}

LineFlops line_flops(const LinePlan& p) {
  LineFlops f;
  const double fma = 2, op = 1;
  f.point = p.dofs * (2 * op + 2 * fma);  // recurrence
  for (const LineStep& st : p.steps) {
    if (!st.leaf) {
      if (st.frame == LineStep::Frame::kMulK) f.point += 9 * (op + 2 * fma);
      f.point += st.ndof * 6 * (op + fma);  // two columns, three rows, mul + FMA each
      f.point += 3 * 3 * fma;               // p = p_parent + Q·offset
    } else {
      f.point += st.ndof * 2 * (op + fma);  // one vector, mul + FMA per component
      if (!st.parent_fixed && !st.K_identity && st.ndof > 0) f.point += 3 * (op + 2 * fma);
      f.point += 3 * 3 * fma;
    }
    f.point += 3 * (op + fma);  // segment: difference, squared sum
  }
  f.point += 2 * op + op;       // x + y + z, √, running sum
  // Per dof: end − start, ·(1/N), sincos (reduction 4 FMA + 2 ops, kernels 12 FMA + 8 ops).
  f.setup = p.dofs * (2 * op + 4 * fma + 2 * op + 12 * fma + 8 * op);
  f.last = p.moving.size() * 3 * (op + fma) + 3 * op;
  return f;
}

namespace {

// Q ← Q·R_a(θ): with (i, j) the two axes after a, q_i' = c·q_i + s·q_j, q_j' = c·q_j − s·q_i.
// Q is a local array indexed by constants only, so it lives in registers.
template <int I, int J>
POSEGEO_INLINE void rotate_columns(vd (&Q)[9], vd c, vd s) {
  for (int r = 0; r < 3; ++r) {
    const vd a = Q[3 * I + r], b = Q[3 * J + r];
    Q[3 * I + r] = c * a + s * b;
    Q[3 * J + r] = c * b - s * a;
  }
}

POSEGEO_INLINE void rotate_columns(vd (&Q)[9], Axis axis, vd c, vd s) {
  switch (axis) {
    case Axis::X: rotate_columns<1, 2>(Q, c, s); break;
    case Axis::Y: rotate_columns<2, 0>(Q, c, s); break;
    case Axis::Z: rotate_columns<0, 1>(Q, c, s); break;
  }
}

// v ← R_a(θ)·v: v_i' = c·v_i − s·v_j, v_j' = s·v_i + c·v_j.
template <int I, int J>
POSEGEO_INLINE void rotate_vector(vd (&v)[3], vd c, vd s) {
  const vd a = v[I], b = v[J];
  v[I] = c * a - s * b;
  v[J] = s * a + c * b;
}

POSEGEO_INLINE void rotate_vector(vd (&v)[3], Axis axis, vd c, vd s) {
  switch (axis) {
    case Axis::X: rotate_vector<1, 2>(v, c, s); break;
    case Axis::Y: rotate_vector<2, 0>(v, c, s); break;
    case Axis::Z: rotate_vector<0, 1>(v, c, s); break;
  }
}

// p = base + A·v, A column-major (lanes or constants).
template <class M, class V>
POSEGEO_INLINE void add_mul(const vd* base, const M& A, const V& v, vd& p0, vd& p1, vd& p2) {
  p0 = A[6] * v[2] + (A[3] * v[1] + (A[0] * v[0] + base[0]));
  p1 = A[7] * v[2] + (A[4] * v[1] + (A[1] * v[0] + base[1]));
  p2 = A[8] * v[2] + (A[5] * v[1] + (A[2] * v[0] + base[2]));
}

// One forward-kinematics pass over the lanes. cs: [dof][cos, sin]; frames:
// [slot][3×3 column-major]; pos: [joint][xyz] (constant joints already set).
// Returns Σ over the moving joints of ‖pos − prev‖² per lane. One copy of this
// code computes every F (ends and interior points), so equal poses give equal bits.
[[gnu::noinline]] vd fk_pass(const LinePlan& p, const vd* __restrict cs, vd* __restrict frames,
                             vd* __restrict pos, const vd* __restrict prev) {
  vd sx = splat(0.0), sy = splat(0.0), sz = splat(0.0);
  for (const LineStep& st : p.steps) {
    const vd* P0 = pos + 3 * st.parent_joint;
    const vd* t = cs + 2 * st.dof0;
    vd p0, p1, p2;
    vd pivot[3];
    if (st.has_offset) {  // s = p_parent + Q_parent·t
      if (st.parent_fixed) {
        for (int r = 0; r < 3; ++r) pivot[r] = P0[r] + st.t_fixed[r];
      } else {
        add_mul(P0, frames + 9 * st.parent_slot, st.t, pivot[0], pivot[1], pivot[2]);
      }
      P0 = pivot;
    }
    if (!st.leaf) {
      // Q = Q_parent·K·R_n·…·R_1 in registers, right-multiplied from the last dof to the first.
      vd Q[9];
      const vd* Qp = st.parent_slot >= 0 ? frames + 9 * st.parent_slot : nullptr;
      switch (st.frame) {
        case LineStep::Frame::kFixed:
          for (int e = 0; e < 9; ++e) Q[e] = splat(st.C[e]);
          break;
        case LineStep::Frame::kAlias:
        case LineStep::Frame::kCopy:
          for (int e = 0; e < 9; ++e) Q[e] = Qp[e];
          break;
        case LineStep::Frame::kMulK:
          for (int col = 0; col < 3; ++col)
            for (int r = 0; r < 3; ++r)
              Q[3 * col + r] = Qp[6 + r] * st.K[3 * col + 2] + (Qp[3 + r] * st.K[3 * col + 1] + Qp[r] * st.K[3 * col]);
          break;
      }
      for (int i = 0; i < st.ndof; ++i) rotate_columns(Q, st.axis[i], t[2 * st.dof[i]], t[2 * st.dof[i] + 1]);
      if (st.frame != LineStep::Frame::kAlias) {
        vd* out = frames + 9 * st.slot;
        for (int e = 0; e < 9; ++e) out[e] = Q[e];
      }
      add_mul(P0, Q, st.offset, p0, p1, p2);
    } else {
      // Leaf: p = p_parent + Q_parent·K·(R_n·…·R_1·offset).
      const double* o = st.ndof == 0 ? st.offset_K : st.offset;
      vd v[3] = {splat(o[0]), splat(o[1]), splat(o[2])};
      for (int i = st.ndof - 1; i >= 0; --i) rotate_vector(v, st.axis[i], t[2 * st.dof[i]], t[2 * st.dof[i] + 1]);
      if (st.parent_fixed) {
        add_mul(P0, st.C, v, p0, p1, p2);
      } else {
        if (!st.K_identity && st.ndof > 0) {
          const double* K = st.K;
          const vd u0 = K[6] * v[2] + (K[3] * v[1] + K[0] * v[0]);
          const vd u1 = K[7] * v[2] + (K[4] * v[1] + K[1] * v[0]);
          const vd u2 = K[8] * v[2] + (K[5] * v[1] + K[2] * v[0]);
          v[0] = u0, v[1] = u1, v[2] = u2;
        }
        add_mul(P0, frames + 9 * st.parent_slot, v, p0, p1, p2);
      }
    }
    vd* P = pos + 3 * st.joint;
    P[0] = p0, P[1] = p1, P[2] = p2;
    const vd* Pp = prev + 3 * st.joint;
    const vd dx = p0 - Pp[0], dy = p1 - Pp[1], dz = p2 - Pp[2];
    sx = dx * dx + sx;
    sy = dy * dy + sy;
    sz = dz * dz + sz;
  }
  return sz + (sy + sx);
}

constexpr int kAnchor = 16;  // interior points between fresh sincos evaluations

struct Work {
  std::vector<vd> cs, d, th0, dth, frames, pos[2];
  explicit Work(const LinePlan& p) {
    cs.resize(2 * p.dofs);
    d.resize(2 * p.dofs);
    th0.resize(p.dofs);
    dth.resize(p.dofs);
    frames.resize(9 * std::max(1, p.slots));
    for (auto& b : pos) {
      b.resize(3 * p.joints);
      for (int e = 0; e < 3 * p.joints; ++e) b[e] = splat(p.fixed_pos[e]);
    }
  }
};

// Per-pose tables of one pose set, in both layouts: transposed [item][pose]
// (padded, for lanes) and row-major [pose][item] (for the broadcast pose).
struct PoseTables {
  const Rows& theta;
  std::ptrdiff_t poses, ld;
  int dofs, fdims;
  ScratchBuffer th_t, cs_t;  // [dof][pose], [dof][cos, sin][pose]
  ScratchBuffer f_t;         // [3·moving][pose]
  ScratchBuffer cs_r, f_r;   // [pose][dof][cos, sin], [pose][3·moving]

  // Rows rows[0..m) of `src` (m ≤ W) as the lanes of one group, copied bit for bit
  // (lanes past m repeat the last); `th` holds those poses (for lex_less).
  PoseTables(const PoseTables& src, const Rows& th, const std::int64_t* rows, int m)
      : theta(th),
        poses(m),
        ld(W),
        dofs(src.dofs),
        fdims(src.fdims),
        th_t(dofs * W),
        cs_t(2 * dofs * W),
        f_t(fdims * W),
        cs_r(0),
        f_r(0) {
    // From the row layouts (contiguous per pose; the same values as the lanes').
    for (int l = 0; l < W; ++l) {
      const std::ptrdiff_t r = rows[std::min(l, m - 1)];
      const double* th = src.theta.data() + r * src.theta.outerStride();
      const double* cs = &src.cs_r[r * 2 * dofs];
      const double* f = &src.f_r[r * fdims];
      for (int k = 0; k < dofs; ++k) th_t[k * W + l] = th[k];
      for (int k = 0; k < 2 * dofs; ++k) cs_t[k * W + l] = cs[k];
      for (int k = 0; k < fdims; ++k) f_t[k * W + l] = f[k];
    }
  }

  PoseTables(const LinePlan& p, const Rows& th, Work& w)
      : theta(th),
        poses(th.rows()),
        ld(round_up(std::max<std::ptrdiff_t>(poses, 1), W)),
        dofs(p.dofs),
        fdims(3 * static_cast<int>(p.moving.size())),
        th_t(dofs * ld),
        cs_t(2 * dofs * ld),
        f_t(fdims * ld),
        cs_r(2 * dofs * poses),
        f_r(fdims * poses) {
    for (std::ptrdiff_t g = 0; g < ld; g += W) {
      // Lanes past the end repeat the last pose.
      for (int k = 0; k < dofs; ++k) {
        vd x;
        for (int l = 0; l < W; ++l) x[l] = theta(std::min<std::ptrdiff_t>(g + l, poses - 1), k);
        vd s, c;
        vsincos(x, s, c);
        store(&th_t[k * ld + g], x);
        store(&cs_t[(2 * k) * ld + g], c);
        store(&cs_t[(2 * k + 1) * ld + g], s);
        w.cs[2 * k] = c;
        w.cs[2 * k + 1] = s;
      }
      fk_pass(p, w.cs.data(), w.frames.data(), w.pos[0].data(), w.pos[1].data());
      for (std::size_t m = 0; m < p.moving.size(); ++m)
        for (int e = 0; e < 3; ++e) store(&f_t[(3 * m + e) * ld + g], w.pos[0][3 * p.moving[m] + e]);
    }
    for (std::ptrdiff_t i = 0; i < poses; ++i) {
      for (int k = 0; k < 2 * dofs; ++k) cs_r[i * 2 * dofs + k] = cs_t[k * ld + i];
      for (int k = 0; k < fdims; ++k) f_r[i * fdims + k] = f_t[k * ld + i];
    }
  }
};

// Lengths of the lines between lane poses rb… (table L) and pose c (table B).
[[gnu::noinline]] vd line_group(const LinePlan& p, Work& w, const PoseTables& L, std::ptrdiff_t rb,
                                const PoseTables& B, std::ptrdiff_t c, int N) {
  const int D = p.dofs;
  // Each lane's line starts at the lexicographically smaller pose (m: at c).
  vi m;
  const double* thc = B.theta.data() + c * B.theta.outerStride();
  for (int l = 0; l < W; ++l) {
    const std::ptrdiff_t r = std::min<std::ptrdiff_t>(rb + l, L.poses - 1);
    m[l] = lex_less(thc, L.theta.data() + r * L.theta.outerStride(), D) ? -1 : 0;
  }
  const double* csc = &B.cs_r[c * 2 * D];
  const double inv_n = 1.0 / N;
  vi slow = vi{} & 0;
  for (int k = 0; k < D; ++k) {
    const vd tr = load(&L.th_t[k * L.ld + rb]), tc = splat(thc[k]);
    const vd t0 = select(m, tc, tr), t1 = select(m, tr, tc);
    const vd dt = t1 - t0;
    w.th0[k] = t0;
    w.dth[k] = dt;
    const vd delta = dt * inv_n;
    slow |= sincos_slow_lanes(delta);
    vsincos_fast(delta, w.d[2 * k + 1], w.d[2 * k]);
    w.cs[2 * k] = select(m, splat(csc[2 * k]), load(&L.cs_t[(2 * k) * L.ld + rb]));
    w.cs[2 * k + 1] = select(m, splat(csc[2 * k + 1]), load(&L.cs_t[(2 * k + 1) * L.ld + rb]));
  }
  if (any(slow)) [[unlikely]]
    for (int k = 0; k < D; ++k) sincos_fix(w.dth[k] * inv_n, slow, w.d[2 * k + 1], w.d[2 * k]);

  const double* fc = &B.f_r[c * B.fdims];
  vd* prev = w.pos[0].data();
  vd* cur = w.pos[1].data();
  for (std::size_t j = 0; j < p.moving.size(); ++j)
    for (int e = 0; e < 3; ++e)
      prev[3 * p.moving[j] + e] = select(m, splat(fc[3 * j + e]), load(&L.f_t[(3 * j + e) * L.ld + rb]));

  vd total = splat(0.0);
  for (int n = 1; n < N; ++n) {
    if (n % kAnchor == 0) {
      const double f = static_cast<double>(n) / static_cast<double>(N);
      for (int k = 0; k < D; ++k) vsincos(w.th0[k] + f * w.dth[k], w.cs[2 * k + 1], w.cs[2 * k]);
    } else {
      for (int k = 0; k < D; ++k) {
        const vd c0 = w.cs[2 * k], s0 = w.cs[2 * k + 1], cd = w.d[2 * k], sd = w.d[2 * k + 1];
        w.cs[2 * k] = c0 * cd - s0 * sd;
        w.cs[2 * k + 1] = s0 * cd + c0 * sd;
      }
    }
    total += vsqrt(fk_pass(p, w.cs.data(), w.frames.data(), cur, prev));
    std::swap(prev, cur);
  }
  vd sx = splat(0.0), sy = splat(0.0), sz = splat(0.0);
  for (std::size_t j = 0; j < p.moving.size(); ++j) {
    const vd* P = prev + 3 * p.moving[j];
    const vd e0 = select(m, load(&L.f_t[(3 * j) * L.ld + rb]), splat(fc[3 * j])) - P[0];
    const vd e1 = select(m, load(&L.f_t[(3 * j + 1) * L.ld + rb]), splat(fc[3 * j + 1])) - P[1];
    const vd e2 = select(m, load(&L.f_t[(3 * j + 2) * L.ld + rb]), splat(fc[3 * j + 2])) - P[2];
    sx = e0 * e0 + sx;
    sy = e1 * e1 + sy;
    sz = e2 * e2 + sz;
  }
  total += vsqrt(sz + (sy + sx));
  return total;
}

}  // namespace

struct LinePairTables {
  LinePlan plan;
  std::shared_ptr<const Rows> a;
  Rows b;
  std::shared_ptr<const PoseTables> ta;  // shared by tables with the same a
  std::unique_ptr<PoseTables> tb;
  LinePairTables(const Skeleton& s, const Rows& ra, const Rows& rb)
      : plan(make_line_plan(s)), a(std::make_shared<const Rows>(ra)), b(rb) {
    Work w0(plan);
    ta = std::make_shared<const PoseTables>(plan, *a, w0);
    tb = std::make_unique<PoseTables>(plan, b, w0);
  }
  LinePairTables(const LinePairTables& base, const Rows& rb) : plan(base.plan), a(base.a), b(rb), ta(base.ta) {
    Work w0(plan);
    tb = std::make_unique<PoseTables>(plan, b, w0);
  }
};

std::shared_ptr<const LinePairTables> make_line_pair_tables(const Skeleton& s, const Rows& a, const Rows& b) {
  return std::make_shared<const LinePairTables>(s, a, b);
}

std::shared_ptr<const LinePairTables> make_line_pair_tables(const LinePairTables& base, const Rows& b) {
  return std::make_shared<const LinePairTables>(base, b);
}

void line_pair_distances(const LinePairTables& t, const std::int64_t* rows, std::size_t m, std::ptrdiff_t col,
                         int segments, double* out) {
  if (m == 0) return;
  // One Work per thread and tables, reused across calls (as run_tasks reuses it across tasks).
  thread_local const LinePairTables* owner = nullptr;
  thread_local std::unique_ptr<Work> cached;
  if (owner != &t || !cached) {
    cached = std::make_unique<Work>(t.plan);
    owner = &t;
  }
  Work& w = *cached;
  RowMatrixXd th(W, t.a->cols());
  for (std::size_t g = 0; g < m; g += W) {
    const int n = static_cast<int>(std::min<std::size_t>(W, m - g));
    for (int l = 0; l < n; ++l) th.row(l) = t.a->row(rows[g + l]);
    const Rows thr(th.topRows(n));
    const PoseTables L(*t.ta, thr, rows + g, n);
    const vd v = line_group(t.plan, w, L, 0, *t.tb, col, segments);
    for (int l = 0; l < n; ++l) out[g + l] = v[l];
  }
}

void line_distances(const Skeleton& s, const Rows& a, const Rows* b, int segments, const KernelRun& run) {
  const Shape sh{a.rows(), b ? b->rows() : a.rows(), b == nullptr, run.out};
  if (sh.rows == 0 || sh.cols == 0) return;
  const LinePlan plan = make_line_plan(s);
  Work w0(plan);
  const PoseTables ta(plan, a, w0);
  const std::optional<PoseTables> tb = b ? std::optional<PoseTables>(std::in_place, plan, *b, w0) : std::nullopt;
  const PoseTables& tc = b ? *tb : ta;

  zero_diagonal(sh);
  // Tasks: output columns, the longest first (symmetric: column c has c pairs).
  run_tasks(
      static_cast<std::size_t>(sh.cols), total_pairs(sh), run.threads, run.progress, [&] { return Work(plan); },
      [&](std::size_t task, Work& w) {
        const std::ptrdiff_t c = sh.symmetric ? sh.cols - 1 - static_cast<std::ptrdiff_t>(task)
                                              : static_cast<std::ptrdiff_t>(task);
        const std::ptrdiff_t r_end = sh.symmetric ? c : sh.rows;
        std::size_t pairs = 0;
        for (std::ptrdiff_t rb = 0; rb < r_end; rb += W) {
          const vd val[1] = {line_group(plan, w, ta, rb, tc, c, segments)};
          pairs += store_lanes<1>(sh, rb, c, val);
        }
        return pairs;
      });
}

}  // namespace posegeo::detail
