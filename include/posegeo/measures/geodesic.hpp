#pragma once
// The geodesic on the kinematic manifold M = {F(θ)}: the discrete curve θ₀…θ_N
// (ends fixed) minimising E = Σₙ ‖F(θₙ₋₁) − F(θₙ)‖², started from the straight
// line, by a trust-region method (Ceres, or posegeo's own on the same problem;
// see GeodesicSolver). Shaped after Ceres' Options/Summary.
//
// geodesic() throws UsageError on invalid options, on poses of the wrong size or
// with non-finite angles. It never returns a curve with more energy than the
// line; singular or flat problems stop with a status (max_iterations bounds
// every solve). Thread-safe: callers parallelise over pairs.
#include <Eigen/Core>
#include <string>
#include <string_view>

#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

// Who minimises E: Ceres (the reference: Levenberg–Marquardt, sparse normal
// Cholesky) or posegeo's own Levenberg–Marquardt on the block-tridiagonal normal
// equations (Ceres' radius rule and stopping tests, about 20 times faster on
// CMU pairs; bench/geodesic_bench.cpp). Both reach the same E to ~1e-9.
// GradientDescent: projected gradient descent with Armijo backtracking from the
// same start, the same energy and tolerances; a first-order reference for
// what a given effort (max_iterations) reaches, far slower to converge.
enum class GeodesicSolver { Ceres, BlockTridiagonal, GradientDescent };
// The linear solver Ceres uses for each step (Auto: sparse normal Cholesky when
// Ceres has a sparse library, else dense normal Cholesky).
enum class CeresLinearSolver { Auto, DenseNormalCholesky, DenseQR, SparseNormalCholesky };

// "ceres", "block-tridiagonal", "gradient-descent"; parse throws UsageError listing them.
std::string_view geodesic_solver_name(GeodesicSolver solver);
GeodesicSolver parse_geodesic_solver(std::string_view name);

struct GeodesicOptions {
  int segments = 10;          // N ≥ 1 (at most 10000)
  bool limits = false;        // interior points inside [min(lo,θ₀,θ_N), max(hi,θ₀,θ_N)] per dof
  // Trust-region steps, rejected and reused-factor ones included (GradientDescent:
  // accepted steps, each with its line search). An unconverged solve still returns
  // its lower-energy curve (how many steps CMU pairs take: docs/limits.md, "Time").
  int max_iterations = 500;
  // Converged when a step changes E by less than this fraction (Ceres' test; what
  // the default costs and gives: docs/limits.md, "The exact geodesic").
  double function_tolerance = 1e-8;
  double gradient_tolerance = 1e-12;  // max-norm of the (projected) gradient of E/2
  double parameter_tolerance = 1e-12;  // step norm relative to ‖θ₁…θ_{N−1}‖
  GeodesicSolver solver = GeodesicSolver::BlockTridiagonal;
  CeresLinearSolver ceres_linear_solver = CeresLinearSolver::Auto;  // solver == Ceres only
  // BlockTridiagonal only: Newton steps on JᵀJ plus the curvature term Σ r·∇²F
  // (fewer iterations on hard pairs, dearer ones); false = Gauss–Newton, the
  // steps Ceres takes (the default; bench/README.md compares them).
  bool exact_hessian = false;
  // BlockTridiagonal, Gauss–Newton, no limits: after a step whose model proved
  // good (ρ > 0.75), up to this many steps reuse the last factorisation with the
  // new gradient (a tenth of a step's cost); 0 = factorise every step, as Ceres.
  int factor_reuse = 2;
  // > 0: a solve stops after this many seconds (status "time_limit") and returns
  // its curve so far, which never has more energy than the line; the result then
  // depends on the machine's speed. 0 = no limit. Without one, geodesic() refuses
  // (InputError) a problem whose max_iterations steps could exceed
  // kMaxGeodesicWork flops (geodesic_step_flops), so a very long chain is refused
  // instead of running for minutes (docs/limits.md, "Time").
  double max_seconds = 0;
  // The metric's flat directions: dofs that barely move F (fingers, thumbs, toes,
  // short wrists) leave E flat along them, so its minimiser is not unique there
  // and the curve wanders. Every solver minimises E + ε·Σₙ‖θₙ − θₙ₋₁‖² instead,
  // ε = regularization × s, s = E(line) / Σₙ‖θₙ − θₙ₋₁‖²(line) (the metric's scale
  // along the pair, length unit² / rad²; at the line the term is regularization ×
  // E(line)). The line minimises the added term, so the curve is the one among
  // E's near-minimisers nearest the line; a dof that moves nothing stays on it.
  // length, energy and ratio stay those of F alone (the curve's, not the term's).
  // What the default does to lengths and to the wander: docs/limits.md, "The exact
  // geodesic"; 0 = the bare E, bit for bit the solve without the term.
  double regularization = 1e-7;
  // Checks the options; on failure writes the reason to *error (if given) and returns false.
  bool IsValid(std::string* error) const;
  bool operator==(const GeodesicOptions&) const = default;
};

// How a solve ended (GeodesicSummary::status); JSON and Python give its name.
enum class GeodesicStatus {
  Converged,       // a tolerance was met, or nothing was left to move (N = 1, or F constant along the line)
  MaxIterations,   // max_iterations steps
  TimeLimit,       // max_seconds
  IdenticalPoses,  // a == b: the constant curve, no solve
  Failed           // the solver gave up, or its curve had more energy than the line (then returned)
};
// "converged", "max_iterations", "time_limit", "identical_poses", "failed".
std::string_view geodesic_status_name(GeodesicStatus status);

struct GeodesicSummary {
  double length = 0;       // Σ ‖F(θₙ₋₁) − F(θₙ)‖ along the geodesic
  double line_length = 0;  // the same along the straight line (= geodesic-approx)
  double ratio = 1;        // length / line_length (1 when line_length = 0)
  double energy = 0;       // E of the geodesic, never above line_energy
  double line_energy = 0;
  // Trust-region steps tried, accepted or not, not counting the one that met a
  // tolerance (Ceres: summary.iterations.size() − 1); reused-factor steps count.
  int iterations = 0;
  int successful_steps = 0;  // of those, the accepted ones
  double regularization_weight = 0;  // ε·s of the term used (0 without it)
  bool converged = false;
  GeodesicStatus status = GeodesicStatus::Failed;  // (geodesic_status_name)
  std::string message;     // the solver's own words
  double seconds = 0;      // the solve alone
};

struct Geodesic {
  RowMatrixXd curve;  // (segments + 1) × dofs, curve.row(0) = a, curve.row(N) = b
  GeodesicSummary summary;
};

Geodesic geodesic(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a,
                  const Eigen::Ref<const Eigen::VectorXd>& b, const GeodesicOptions& options = {});

// The same minimisation started from `start` ((N + 1) × dofs; its interior rows
// are used, clipped into the box with limits) instead of the straight line: a
// warm start, e.g. from a neighbouring pair's curve in a matrix of geodesics
// (PairwiseOptions::geodesic_warm_start). A start whose cost (E plus the
// regularising term) is above the line's is replaced by the line, so an
// unrelated curve costs nothing. line_length, ratio and the never-more-energy-
// than-the-line guarantee still refer to the line. E is not convex: another
// start may end in another local minimum (on CMU pairs up to 2.5e-3 relative in
// length, docs/limits.md); geodesic()'s bits only from the line itself.
Geodesic geodesic_from(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& a,
                       const Eigen::Ref<const Eigen::VectorXd>& b, const Eigen::Ref<const RowMatrixXd>& start,
                       const GeodesicOptions& options = {});

// An upper bound of the flops of one solver step on skeleton s: the Jacobians of
// the N + 1 poses and the factorisation of N − 1 blocks of dofs × dofs (one chain
// holding every dof). Times max_iterations, it is what geodesic() bounds.
double geodesic_step_flops(const Skeleton& s, const GeodesicOptions& options);
inline constexpr double kMaxGeodesicWork = 1e12;  // flops (docs/limits.md, "Time")

// θₙ = a + (n/N)(b − a), n = 0…N: (N + 1) × dofs.
RowMatrixXd straight_line(const Eigen::Ref<const Eigen::VectorXd>& a,
                          const Eigen::Ref<const Eigen::VectorXd>& b, int segments);
// Σ ‖F(θₙ₋₁) − F(θₙ)‖ and Σ ‖F(θₙ₋₁) − F(θₙ)‖² of a discrete curve (rows are poses).
double curve_length(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& curve);
double curve_energy(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& curve);

}  // namespace posegeo
