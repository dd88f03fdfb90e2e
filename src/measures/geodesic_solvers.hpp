#pragma once
// Private to src/measures: the three minimisers of the discrete energy
// E(θ₁…θ_{N−1}) = Σₙ ‖F(θₙ₋₁) − F(θₙ)‖² (θ₀, θ_N fixed), plus the optional
// regularising term ε·Σₙ‖θₙ − θₙ₋₁‖². geodesic.cpp checks the
// arguments, builds the straight line, calls one of them and guards the result.
#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "posegeo/measures/geodesic.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

struct GeodesicProblem {
  const Skeleton& skeleton;
  RowMatrixXd& curve;            // (N + 1) × dofs: the start on entry, the result on return
  const Eigen::VectorXd& F0;     // F(θ₀), F(θ_N): the fixed ends
  const Eigen::VectorXd& FN;
  const Eigen::VectorXd* lower;  // per-dof box of the interior points; nullptr = none
  const Eigen::VectorXd* upper;
  const GeodesicOptions& options;
  // ε of the term ε·Σₙ‖θₙ − θₙ₋₁‖² (geodesic.hpp); 0 = no term.
  double regularization = 0;
};

struct GeodesicReport {
  int iterations = 0;        // steps tried
  int successful_steps = 0;  // steps accepted
  bool converged = false;
  GeodesicStatus status = GeodesicStatus::Failed;
  std::string message;
};

// The budget test both of posegeo's own solvers make before each step: true (with
// r's status and message set) once max_iterations steps were tried or max_seconds
// have passed since `started`.
inline bool out_of_budget(const GeodesicOptions& o, std::chrono::steady_clock::time_point started,
                          GeodesicReport& r) {
  if (r.iterations >= o.max_iterations) {
    r.status = GeodesicStatus::MaxIterations;
    r.message = "Maximum number of iterations reached.";
    return true;
  }
  if (o.max_seconds > 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >= o.max_seconds) {
    r.status = GeodesicStatus::TimeLimit;
    r.message = "Time limit reached.";
    return true;
  }
  return false;
}

// A stop at a tolerance (or with nothing left to move): status "converged".
inline GeodesicReport& converged(GeodesicReport& r, const char* why) {
  r.converged = true;
  r.status = GeodesicStatus::Converged;
  r.message = why;
  return r;
}

// Ceres' cost, half the energy, of the curve X with poses' positions F:
// ½ Σₙ ‖F(θₙ₋₁) − F(θₙ)‖² [+ ½ε Σₙ ‖θₙ − θₙ₋₁‖² where ε > 0] — the one both of
// posegeo's own solvers minimise.
inline double half_cost(const std::vector<Eigen::VectorXd>& F, const RowMatrixXd& X, double eps) {
  const int N = static_cast<int>(X.rows()) - 1;
  double e = 0;
  for (int n = 1; n <= N; ++n) e += (F[n - 1] - F[n]).squaredNorm();
  if (eps > 0)
    for (int n = 1; n <= N; ++n) e += eps * (X.row(n - 1) - X.row(n)).squaredNorm();
  return 0.5 * e;
}

// Both need N ≥ 2 (at least one interior pose) and a start inside the box.
GeodesicReport solve_geodesic_ceres(const GeodesicProblem& problem);
GeodesicReport solve_geodesic_block_tridiagonal(const GeodesicProblem& problem);
GeodesicReport solve_geodesic_gradient_descent(const GeodesicProblem& problem);

}  // namespace posegeo::detail
