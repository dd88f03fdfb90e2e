#pragma once
// The pieces of experiment 5 (fig. 1b), exposed for the tests.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::experiments {

// d(a, b) = geodesic-approx with N segments and, when grad is given, ∂d/∂a:
// θₙ = a + (n/N)(b − a), so ∂θₙ/∂a = (1 − n/N)·I and
// ∂d/∂a = Σₙ ((1 − (n−1)/N)·J(θₙ₋₁) − (1 − n/N)·J(θₙ))ᵀ uₙ,
// uₙ = (F(θₙ₋₁) − F(θₙ)) / ‖F(θₙ₋₁) − F(θₙ)‖ (terms with a zero step left out).
double geodesic_approx_with_gradient(const Skeleton& s, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                     int segments, Eigen::VectorXd* grad);

struct IntrinsicMean {
  Eigen::VectorXd theta;
  double objective = 0;        // Σᵢ d(θ, θᵢ)² at theta
  double start_objective = 0;  // the same at the start (the mean of the angles)
  int iterations = 0;          // BFGS iterations
  bool converged = false;
  std::string message;         // the solver's own words
};

// Minimises f(θ) = Σᵢ d(θ, θᵢ)², d = geodesic-approx, from the mean of the angles:
// BFGS with a line search (Ceres' GradientProblemSolver) on the closed-form
// gradient above. BFGS because the objective has long, curved valleys (arm Euler
// angles) where gradient steps, even scaled by the metric G = JᵀJ, crawl.
// A local minimum: the intrinsic mean need not be unique.
IntrinsicMean intrinsic_mean(const Skeleton& s, const RowMatrixXd& thetas, int segments, int max_iterations,
                             int threads);

// Per bone with length > 0: |‖p_child − p_parent‖ − l_b‖d_b‖| / (l_b‖d_b‖) for a
// stacked joint-position vector F (3·joints).
std::vector<double> bone_length_errors(const Skeleton& s, const Eigen::VectorXd& F);

}  // namespace posegeo::experiments
