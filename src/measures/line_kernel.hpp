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
//   * the pass is forward kinematics' own (src/kinematics/fk_pass.hpp) over
//     vector lanes; bones with no dof between them and the root are constant
//     and skipped (their joints would add exact zeros to the sums);
//   * each segment's squared length is summed while the pass writes the joints.
// Every lane runs the same instructions, so a pair's value is the same bits in
// any lane, group or thread.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/kinematic_plan.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

// The straight-line kernel's view of a model: the points that move (the other
// joints, and the root, are placed once or repeat a point) and where the constant
// joints are.
struct LinePlan {
  Skeleton skeleton;              // the model the forward-kinematics pass runs on
  int dofs = 0;
  int joints = 0;
  bool all_points = true;         // every joint is a point of F (ASF): no joint to leave out of the sums
  std::vector<unsigned char> point;  // per joint: a point of F (the others repeat an earlier joint's place)
  std::vector<int> moving;        // points whose position varies, in the pass's order
  std::vector<double> fixed_pos;  // joints × 3: positions of the constant joints (0 for the others)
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
