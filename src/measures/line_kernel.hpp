#pragma once
// geodesic-approx for many pairs at once (private to src/measures).
//
// The length Σₙ ‖F(θₙ₋₁) − F(θₙ)‖ of the straight line θₙ = θ₀ + n·δ,
// δ = (θ_N − θ₀)/N, for several pairs side by side, one per vector lane (8 with AVX-512):
//   * sin/cos of θ₀ come from a per-pose table; those of δ from one vectorised
//     sincos per pair and dof; every further point by the angle-addition
//     recurrence (cₙ, sₙ) = (cₙ₋₁·c_δ − sₙ₋₁·s_δ, sₙ₋₁·c_δ + cₙ₋₁·s_δ),
//     re-anchored with a fresh sincos every kAnchor points so long lines do
//     not drift;
//   * F of the two ends comes from a per-pose table; only the N − 1 interior
//     points are evaluated, by a forward-kinematics pass over the lanes;
//   * the pass follows a plan fixed per skeleton: bones with no dof between
//     them and the root are constant (their joints drop out of the sums as
//     exact zeros), K_b = I products are skipped, pose-only root bones start
//     from the constant C_b, leaves only rotate one vector;
//   * each segment's squared length is summed while the pass writes the joints.
// Every lane runs the same instructions, so a pair's value is the same bits in
// any lane, group or thread.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "../core/kinematic_plan.hpp"
#include "posegeo/motion.hpp"
#include "posegeo/skeleton.hpp"

namespace posegeo::detail {

struct LineStep {
  enum class Frame : std::uint8_t { kAlias, kFixed, kCopy, kMulK };
  Frame frame = Frame::kAlias;  // how Q_b starts (non-leaves): Q_parent itself, C_b, a copy of Q_parent, Q_parent·K
  bool leaf = false;            // no child: only the end point is needed
  bool parent_fixed = false;    // R_parent ≡ I (pose-only): Q_b starts as C_b
  bool K_identity = true;
  bool has_offset = false;      // the pivot is p_parent + Q_parent·t (BVH placements)
  int ndof = 0;
  static constexpr int kMaxDofs = 8;
  Axis axis[kMaxDofs]{};        // in the order they right-multiply Q (the plan's steps)
  int dof[kMaxDofs]{};          // their dofs, relative to dof0
  int dof0 = 0;                 // first dof in θ
  int joint = 0, parent_joint = 0;
  int slot = -1, parent_slot = -1;  // frame slots (Q of this bone, of the parent)
  double C[9]{}, K[9]{};        // column-major
  double offset[3]{};           // l_b·C_b⁻¹·d_b
  double offset_K[3]{};         // K·offset (leaves without dofs)
  double t[3]{};                // placement t_b in the parent's axes
  double t_fixed[3]{};          // C_parent·t_b (parent_fixed)
};

struct LinePlan {
  int dofs = 0;
  int joints = 0;
  int slots = 0;                  // frame slots
  std::vector<LineStep> steps;    // moving bones, parents first
  std::vector<int> moving;        // joints whose position varies, in step order
  std::vector<double> fixed_pos;  // joints × 3: positions of the constant joints
};

LinePlan make_line_plan(const Skeleton& s);

// Floating-point operations per lane (mul, add, sub, div, sqrt 1; FMA 2) for
// the README's roofline: one interior point (recurrence, pass, segment sum),
// the per-pair set-up (δ, sincos(δ)) and the last segment.
struct LineFlops {
  double point = 0, setup = 0, last = 0;
  double per_pair(int segments) const { return setup + (segments - 1) * point + last; }
};
LineFlops line_flops(const LinePlan& plan);

// Chosen pairs (for PairDistances, pairwise.hpp): the per-pose tables of `a` and
// `b` built once (the matrix's own tables, so the same bits), then any pairs
// (a row, b col) evaluated in lane groups of gathered rows by the matrix's kernel.
// The tables keep references to `a` and `b` (Eigen::Ref views of the caller's matrices).
struct LinePairTables;
std::shared_ptr<const LinePairTables> make_line_pair_tables(const Skeleton& s,
                                                            const Eigen::Ref<const RowMatrixXd>& a,
                                                            const Eigen::Ref<const RowMatrixXd>& b);
// The same a (its tables shared with `base`), another b.
std::shared_ptr<const LinePairTables> make_line_pair_tables(const LinePairTables& base,
                                                            const Eigen::Ref<const RowMatrixXd>& b);
// out[i] = geodesic-approx(a_{rows[i]}, b_col) with N = segments; thread-safe.
void line_pair_distances(const LinePairTables& t, const std::int64_t* rows, std::size_t m, std::ptrdiff_t col,
                         int segments, double* out);

}  // namespace posegeo::detail
