// geodesic-approx matrices: the lane-parallel straight-line kernel (line_kernel.hpp).
#include "line_kernel.hpp"

#include <algorithm>
#include <memory>
#include <cmath>
#include <optional>
#include <vector>

#include "kinematics/fk_pass.hpp"
#include "pairwise_kernels.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "pairwise_scratch.hpp"
#include "pairwise_simd.hpp"
#include "pairwise_tiles.hpp"

namespace posegeo::detail {

using namespace simd;

LinePlan make_line_plan(const Skeleton& s) {
  LinePlan p;
  p.skeleton = s;
  p.dofs = s.dofs;
  p.joints = s.joints();
  p.all_points = s.points() == s.joints();
  p.point.resize(p.joints);
  for (int j = 0; j < p.joints; ++j) p.point[j] = s.is_point(j);
  p.fixed_pos.assign(3 * static_cast<std::size_t>(p.joints), 0.0);
  // Constant joints do not depend on θ: F(0) places them with the pass's own bits
  // (a joint that is no point of its own sits at its point's place).
  const Eigen::VectorXd F0 = forward_kinematics(s, Eigen::VectorXd::Zero(s.dofs));
  for (int b : plan(s).breadth_order) {
    if (!constant_bone(s, b)) {
      if (p.point[b + 1]) p.moving.push_back(b + 1);
      continue;
    }
    for (int r = 0; r < 3; ++r) p.fixed_pos[3 * (b + 1) + r] = F0[3 * s.joint_point[b + 1] + r];
  }
  return p;
}

LineFlops line_flops(const LinePlan& p) {
  LineFlops f;
  const double fma = 2, op = 1;
  const Skeleton& s = p.skeleton;
  const KinematicPlan& kp = plan(s);
  f.point = p.dofs * (2 * op + 2 * fma);  // recurrence
  for (int b : kp.breadth_order) {
    if (constant_bone(s, b)) continue;
    const JointPlan& L = kp.bones[b];
    const int nd = static_cast<int>(s.bones[b].dofs.size());
    if (L.has_offset && !L.fixed_parent) f.point += 3 * 3 * fma;  // s = p_parent + Q_parent·t
    if (!L.leaf) {
      if (!L.fixed_parent && !L.K_identity) f.point += 9 * (op + 2 * fma);
      f.point += nd * 6 * (op + fma);  // two columns, three rows, mul + FMA each
    } else {
      f.point += nd * 2 * (op + fma);  // one vector, mul + FMA per component
      if (!L.fixed_parent && !L.K_identity) f.point += 3 * (op + 2 * fma);
    }
    f.point += 3 * 3 * fma;     // p = s + Q·offset
    if (p.point[b + 1]) f.point += 3 * (op + fma);  // segment: difference, squared sum
  }
  f.point += 2 * op + op;       // x + y + z, √, running sum
  // Per dof: end − start, ·(1/N), sincos (reduction 4 FMA + 2 ops, kernels 12 FMA + 8 ops).
  f.setup = p.dofs * (2 * op + 4 * fma + 2 * op + 12 * fma + 8 * op);
  f.last = p.moving.size() * 3 * (op + fma) + 3 * op;
  return f;
}

namespace {

using P3 = lanes::Col<vd>;  // a 3-vector of W poses

// One interior point: forward kinematics of the lanes' θ (sin s, cos c per dof)
// into pos, returning Σ over the moving points of ‖pos − prev‖² per lane. One
// copy of this code computes every F (ends and interior points), so equal poses
// give equal bits. kAllPoints: every joint is a point (ASF), none is left out.
template <bool kAllPoints>
[[gnu::noinline]] vd line_point_pass(const LinePlan& p, const vd* __restrict s, const vd* __restrict c,
                                     P3* __restrict frames, P3* __restrict pos, const P3* __restrict prev) {
  vd sx = splat(0.0), sy = splat(0.0), sz = splat(0.0);
  fk_pass<vd, false, false, true>(p.skeleton, s, c, frames, pos, nullptr, nullptr, [&](int j, const P3& P) {
    if constexpr (!kAllPoints)
      if (!p.point[j]) return;
    const P3& Pp = prev[j];
    const vd dx = P.r[0] - Pp.r[0], dy = P.r[1] - Pp.r[1], dz = P.r[2] - Pp.r[2];
    sx = dx * dx + sx;
    sy = dy * dy + sy;
    sz = dz * dz + sz;
  });
  return sz + (sy + sx);
}

inline vd line_point(const LinePlan& p, const vd* s, const vd* c, P3* frames, P3* pos, const P3* prev) {
  return p.all_points ? line_point_pass<true>(p, s, c, frames, pos, prev)
                      : line_point_pass<false>(p, s, c, frames, pos, prev);
}

constexpr int kAnchor = 16;  // interior points between fresh sincos evaluations

struct Work {
  std::vector<vd> c, s, dc, ds, th0, dth;  // per dof: cos, sin of θ and of δ; θ₀; θ_N − θ₀
  std::vector<P3> frames, pos[2];
  explicit Work(const LinePlan& p) {
    for (auto* v : {&c, &s, &dc, &ds, &th0, &dth}) v->resize(p.dofs);
    frames.resize(fk_frames_size(p.skeleton));
    for (auto& b : pos) {
      b.resize(p.joints);
      for (int j = 0; j < p.joints; ++j) b[j] = lanes::col_const<vd>(&p.fixed_pos[3 * j]);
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
        w.c[k] = c;
        w.s[k] = s;
      }
      line_point(p, w.s.data(), w.c.data(), w.frames.data(), w.pos[0].data(), w.pos[1].data());
      for (std::size_t m = 0; m < p.moving.size(); ++m)
        for (int e = 0; e < 3; ++e) store(&f_t[(3 * m + e) * ld + g], w.pos[0][p.moving[m]].r[e]);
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
    vsincos_fast(delta, w.ds[k], w.dc[k]);
    w.c[k] = select(m, splat(csc[2 * k]), load(&L.cs_t[(2 * k) * L.ld + rb]));
    w.s[k] = select(m, splat(csc[2 * k + 1]), load(&L.cs_t[(2 * k + 1) * L.ld + rb]));
  }
  if (any(slow)) [[unlikely]]
    for (int k = 0; k < D; ++k) sincos_fix(w.dth[k] * inv_n, slow, w.ds[k], w.dc[k]);

  const double* fc = &B.f_r[c * B.fdims];
  P3* prev = w.pos[0].data();
  P3* cur = w.pos[1].data();
  for (std::size_t j = 0; j < p.moving.size(); ++j)
    for (int e = 0; e < 3; ++e)
      prev[p.moving[j]].r[e] = select(m, splat(fc[3 * j + e]), load(&L.f_t[(3 * j + e) * L.ld + rb]));

  vd total = splat(0.0);
  for (int n = 1; n < N; ++n) {
    if (n % kAnchor == 0) {
      const double f = static_cast<double>(n) / static_cast<double>(N);
      for (int k = 0; k < D; ++k) vsincos(w.th0[k] + f * w.dth[k], w.s[k], w.c[k]);
    } else {
      for (int k = 0; k < D; ++k) {
        const vd c0 = w.c[k], s0 = w.s[k], cd = w.dc[k], sd = w.ds[k];
        w.c[k] = c0 * cd - s0 * sd;
        w.s[k] = s0 * cd + c0 * sd;
      }
    }
    total += vsqrt(line_point(p, w.s.data(), w.c.data(), w.frames.data(), cur, prev));
    std::swap(prev, cur);
  }
  vd sx = splat(0.0), sy = splat(0.0), sz = splat(0.0);
  for (std::size_t j = 0; j < p.moving.size(); ++j) {
    const P3& P = prev[p.moving[j]];
    const vd e0 = select(m, load(&L.f_t[(3 * j) * L.ld + rb]), splat(fc[3 * j])) - P.r[0];
    const vd e1 = select(m, load(&L.f_t[(3 * j + 1) * L.ld + rb]), splat(fc[3 * j + 1])) - P.r[1];
    const vd e2 = select(m, load(&L.f_t[(3 * j + 2) * L.ld + rb]), splat(fc[3 * j + 2])) - P.r[2];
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
