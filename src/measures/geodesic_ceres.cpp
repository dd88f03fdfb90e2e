// The geodesic by Ceres: one residual block F(θₙ₋₁) − F(θₙ) per segment over the
// interior poses it touches (the ends are constants, not parameter blocks), with
// the analytic Jacobian blocks +J(θₙ₋₁) and −J(θₙ). Every interior pose sits in
// two blocks, so an EvaluationCallback computes each pose's F and J once per
// evaluation point and the blocks only copy them. The regularising term is one
// more (linear) residual block per segment, √ε(θₙ₋₁ − θₙ).
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "geodesic_solvers.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo::detail {
namespace {

using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// F and J of every pose of the curve at the point Ceres is about to evaluate.
class PoseCache final : public ceres::EvaluationCallback {
 public:
  PoseCache(const Skeleton& s, RowMatrixXd& curve, const Eigen::VectorXd& F0, const Eigen::VectorXd& FN)
      : s_(s), curve_(curve) {
    const int N = static_cast<int>(curve.rows()) - 1, m = 3 * s.points();
    F.assign(N + 1, Eigen::VectorXd(m));
    J.assign(N + 1, Eigen::MatrixXd(m, s.dofs));
    F[0] = F0;
    F[N] = FN;
    J[0].setZero();  // never read: the ends are constants
    J[N].setZero();
  }

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    // With a callback, Ceres writes the point into the user's parameter memory
    // (the curve's rows) before calling this.
    if (new_evaluation_point) have_f_ = have_j_ = false;
    const int N = static_cast<int>(curve_.rows()) - 1;
    if (evaluate_jacobians && !have_j_) {
      for (int n = 1; n < N; ++n) jacobian(s_, curve_.row(n).transpose(), J[n], &F[n]);
      have_j_ = have_f_ = true;
    } else if (!have_f_) {
      for (int n = 1; n < N; ++n) forward_kinematics(s_, curve_.row(n).transpose(), F[n]);
      have_f_ = true;
    }
  }

  std::vector<Eigen::VectorXd> F;
  std::vector<Eigen::MatrixXd> J;

 private:
  const Skeleton& s_;
  RowMatrixXd& curve_;
  bool have_f_ = false, have_j_ = false;
};

// r = F(θₙ₋₁) − F(θₙ); parameter blocks: θₙ₋₁ if interior, then θₙ if interior.
class SegmentCost final : public ceres::CostFunction {
 public:
  SegmentCost(const PoseCache& cache, int n, int N, int dofs) : cache_(cache), n_(n) {
    set_num_residuals(static_cast<int>(cache.F[0].size()));
    if (n - 1 >= 1) mutable_parameter_block_sizes()->push_back(dofs), blocks_.push_back(n - 1);
    if (n <= N - 1) mutable_parameter_block_sizes()->push_back(dofs), blocks_.push_back(n);
  }

  bool Evaluate(double const* const* /*parameters*/, double* residuals, double** jacobians) const override {
    const int m = num_residuals();
    Eigen::Map<Eigen::VectorXd>(residuals, m) = cache_.F[n_ - 1] - cache_.F[n_];
    if (jacobians) {
      for (std::size_t k = 0; k < blocks_.size(); ++k) {
        if (!jacobians[k]) continue;
        const int pose = blocks_[k];
        const Eigen::MatrixXd& Jp = cache_.J[pose];
        RowMajorMap out(jacobians[k], m, Jp.cols());
        if (pose == n_ - 1)
          out = Jp;
        else
          out = -Jp;
      }
    }
    return true;
  }

 private:
  const PoseCache& cache_;
  int n_;
  std::vector<int> blocks_;
};

// r = √ε(θₙ₋₁ − θₙ) (dofs residuals), with the ends as constants.
class StepCost final : public ceres::CostFunction {
 public:
  StepCost(double sqrt_eps, const double* first, const double* last, int n, int N, int d)
      : sqrt_eps_(sqrt_eps), first_(first), last_(last), from_(n - 1 >= 1), to_(n <= N - 1) {
    set_num_residuals(d);
    if (from_) mutable_parameter_block_sizes()->push_back(d);
    if (to_) mutable_parameter_block_sizes()->push_back(d);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int d = num_residuals();
    int k = 0;
    const double* prev = from_ ? parameters[k++] : first_;
    const double* next = to_ ? parameters[k] : last_;
    for (int q = 0; q < d; ++q) residuals[q] = sqrt_eps_ * (prev[q] - next[q]);
    if (jacobians) {
      for (int b = 0; b < (from_ ? 1 : 0) + (to_ ? 1 : 0); ++b) {
        if (!jacobians[b]) continue;
        const double sign = (from_ && b == 0) ? 1.0 : -1.0;
        RowMajorMap out(jacobians[b], d, d);
        out.setZero();
        for (int q = 0; q < d; ++q) out(q, q) = sign * sqrt_eps_;
      }
    }
    return true;
  }

 private:
  double sqrt_eps_;
  const double *first_, *last_;
  bool from_, to_;
};

ceres::LinearSolverType linear_solver(CeresLinearSolver choice) {
  switch (choice) {
    case CeresLinearSolver::DenseNormalCholesky: return ceres::DENSE_NORMAL_CHOLESKY;
    case CeresLinearSolver::DenseQR: return ceres::DENSE_QR;
    case CeresLinearSolver::SparseNormalCholesky: return ceres::SPARSE_NORMAL_CHOLESKY;
    case CeresLinearSolver::Auto: break;
  }
  // JᵀJ is block tridiagonal: a sparse factorisation does not fill it in.
  for (auto lib : {ceres::SUITE_SPARSE, ceres::EIGEN_SPARSE, ceres::CX_SPARSE, ceres::ACCELERATE_SPARSE})
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(lib)) return ceres::SPARSE_NORMAL_CHOLESKY;
  return ceres::DENSE_NORMAL_CHOLESKY;
}

ceres::SparseLinearAlgebraLibraryType sparse_library() {
  for (auto lib : {ceres::SUITE_SPARSE, ceres::EIGEN_SPARSE, ceres::CX_SPARSE, ceres::ACCELERATE_SPARSE})
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(lib)) return lib;
  return ceres::NO_SPARSE;
}

}  // namespace

GeodesicReport solve_geodesic_ceres(const GeodesicProblem& p) {
  const Skeleton& s = p.skeleton;
  RowMatrixXd& curve = p.curve;
  const int N = static_cast<int>(curve.rows()) - 1;
  const GeodesicOptions& o = p.options;

  PoseCache cache(s, curve, p.F0, p.FN);
  ceres::Problem::Options problem_options;
  problem_options.evaluation_callback = &cache;
  ceres::Problem problem(problem_options);
  for (int n = 1; n <= N; ++n) {
    std::vector<double*> blocks;
    if (n - 1 >= 1) blocks.push_back(curve.row(n - 1).data());
    if (n <= N - 1) blocks.push_back(curve.row(n).data());
    problem.AddResidualBlock(new SegmentCost(cache, n, N, s.dofs), nullptr, blocks);
  }
  // The ends' own copies: Ceres writes the parameter blocks, never these.
  const Eigen::VectorXd first = curve.row(0).transpose(), last = curve.row(N).transpose();
  if (p.regularization > 0)
    for (int n = 1; n <= N; ++n) {
      std::vector<double*> blocks;
      if (n - 1 >= 1) blocks.push_back(curve.row(n - 1).data());
      if (n <= N - 1) blocks.push_back(curve.row(n).data());
      problem.AddResidualBlock(new StepCost(std::sqrt(p.regularization), first.data(), last.data(), n, N, s.dofs),
                               nullptr, blocks);
    }
  if (p.lower && p.upper) {
    for (int n = 1; n < N; ++n) {
      double* x = curve.row(n).data();
      for (int k = 0; k < s.dofs; ++k) {
        if (std::isfinite((*p.lower)[k])) problem.SetParameterLowerBound(x, k, (*p.lower)[k]);
        if (std::isfinite((*p.upper)[k])) problem.SetParameterUpperBound(x, k, (*p.upper)[k]);
      }
    }
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = linear_solver(o.ceres_linear_solver);
  if (so.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY) so.sparse_linear_algebra_library_type = sparse_library();
  so.num_threads = 1;  // callers parallelise over pairs
  so.max_num_iterations = o.max_iterations;
  if (o.max_seconds > 0) so.max_solver_time_in_seconds = o.max_seconds;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  // Near the solution the radius grows towards Ceres' 1e16, the damping vanishes
  // and JᵀJ (dofs that barely move F) is singular to rounding: CHOLMOD then fails,
  // Ceres logs a warning and retries. A radius cap of 1e10 keeps the damping
  // (relative 1e-10) above the rounding and leaves the steps as they were.
  so.max_trust_region_radius = 1e10;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;

  GeodesicReport r;
  std::string why;
  if (!so.IsValid(&why)) {
    r.status = GeodesicStatus::Failed;
    r.message = "ceres: " + why;
    return r;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  // summary.iterations[0] is the start, which Ceres also counts as a successful step.
  r.iterations = summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
  r.successful_steps = std::max(summary.num_successful_steps - 1, 0);
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  // Ceres ends both the iteration and the time limit with NO_CONVERGENCE.
  const bool out_of_time = o.max_seconds > 0 && summary.total_time_in_seconds >= o.max_seconds;
  r.status = r.converged ? GeodesicStatus::Converged
             : summary.termination_type == ceres::NO_CONVERGENCE
                 ? (out_of_time ? GeodesicStatus::TimeLimit : GeodesicStatus::MaxIterations)
                 : GeodesicStatus::Failed;
  r.message = summary.message;
  return r;
}

}  // namespace posegeo::detail
