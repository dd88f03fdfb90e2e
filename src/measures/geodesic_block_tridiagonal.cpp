// The geodesic by posegeo's own trust-region solver: Ceres' Levenberg–Marquardt
// (the same radius rule, Jacobi-scaled Marquardt diagonal and stopping tests)
// on two structures Ceres cannot see:
//  - pose-only F splits over the root's child subtrees (the root is fixed, so a
//    leg's joints depend on the leg's dofs alone): E is a sum of independent
//    energies and the normal equations are block diagonal over those subtrees;
//  - per subtree, the Hessian is block tridiagonal in n (diagonal blocks
//    2·JₙᵀJₙ [+ Sₙ], off-diagonal −JₙᵀJₙ₊₁), factorised by a block Cholesky
//    (Eigen LLT on dofs × dofs blocks) in O(N·dofs³) instead of O((N·dofs)³).
// With exact_hessian, Sₙ = Σ r·∇²F (geodesic_curvature.hpp) makes the steps
// Newton steps: Gauss–Newton converges only linearly here (the residuals, the
// curve's chords, do not vanish at the solution); a step whose damped Newton
// matrix is not positive definite falls back to Gauss–Newton.
// Eigen must not spread these small products over OpenMP threads (this layer is
// built with -fopenmp): callers parallelise over pairs, and one thread per solve
// keeps the bits independent of the thread count.
#ifndef EIGEN_DONT_PARALLELIZE
#define EIGEN_DONT_PARALLELIZE
#endif
#include <Eigen/Cholesky>

#include <algorithm>
#include <cstdio>  // DEVONLY
#include <cstdlib>  // DEVONLY
#include <cmath>
#include <vector>

#include "geodesic_curvature.hpp"
#include "geodesic_solvers.hpp"
#include "posegeo/kinematics.hpp"

namespace posegeo::detail {
namespace {

// Constants of Ceres' trust-region minimiser and Levenberg–Marquardt strategy.
constexpr double kInitialRadius = 1e4, kMaxRadius = 1e16, kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr int kMaxConsecutiveInvalidSteps = 5;

// One subtree of the root that has dofs: its dofs and the rows of F (3 per joint) they move.
struct Component {
  std::vector<int> dofs, rows;
  // Per interior pose (index n − 1): J restricted to rows × dofs; the Gauss–Newton
  // diagonal block 2JᵀJ and the curvature block S (lower triangles); the
  // off-diagonal −JₙᵀJₙ₊₁; the factor workspace; gradient, step and J·step.
  std::vector<Eigen::MatrixXd> J, A, S, B, L, C;
  std::vector<Eigen::VectorXd> g, x, Jx;
  // With bounds: 1 where a variable is free, 0 where it sits on a bound that the
  // gradient pushes it against (held fixed in the step, as in projected Newton).
  std::vector<Eigen::VectorXd> free;
};

std::vector<Component> split_at_root(const Skeleton& s) {
  const int nb = s.num_bones();
  std::vector<int> top(nb);
  for (int b : s.order) top[b] = s.bones[b].parent < 0 ? b : top[s.bones[b].parent];  // parents first
  std::vector<Component> out;
  for (int b = 0; b < nb; ++b) {
    if (top[b] != b) continue;
    Component c;
    for (int k = 0; k < nb; ++k) {
      if (top[k] != b) continue;
      for (int r = 0; r < 3; ++r) c.rows.push_back(3 * (k + 1) + r);
      for (std::size_t q = 0; q < s.bones[k].dofs.size(); ++q)
        c.dofs.push_back(s.bones[k].dof_offset + static_cast<int>(q));
    }
    if (!c.dofs.empty()) {
      std::sort(c.dofs.begin(), c.dofs.end());
      out.push_back(std::move(c));
    }
  }
  return out;
}

class Solver {
 public:
  explicit Solver(const GeodesicProblem& p)
      : p_(p), s_(p.skeleton), X_(p.curve), N_(static_cast<int>(p.curve.rows()) - 1), m_(3 * s_.joints()),
        newton_(p.options.exact_hessian), curvature_(s_) {
    comps_ = split_at_root(s_);
    const int K = N_ - 1;
    for (Component& c : comps_) {
      const int d = static_cast<int>(c.dofs.size()), rows = static_cast<int>(c.rows.size());
      c.J.assign(K, Eigen::MatrixXd(rows, d));
      c.A.assign(K, Eigen::MatrixXd(d, d));
      if (newton_) c.S.assign(K, Eigen::MatrixXd(d, d));
      c.L.assign(K, Eigen::MatrixXd(d, d));
      c.B.assign(std::max(K - 1, 0), Eigen::MatrixXd(d, d));
      c.C.assign(std::max(K - 1, 0), Eigen::MatrixXd(d, d));
      c.g.assign(K, Eigen::VectorXd(d));
      c.x.assign(K, Eigen::VectorXd(d));
      c.Jx.assign(K, Eigen::VectorXd(rows));
      c.free.assign(K, Eigen::VectorXd::Ones(d));
    }
    F_.assign(N_ + 1, Eigen::VectorXd(m_));
    Fc_.assign(N_ + 1, Eigen::VectorXd(m_));
    F_[0] = Fc_[0] = p.F0;
    F_[N_] = Fc_[N_] = p.FN;
    Jfull_.resize(m_, s_.dofs);
    if (newton_) Sfull_.resize(s_.dofs, s_.dofs);
    candidate_ = X_;
    delta_ = RowMatrixXd::Zero(N_ + 1, s_.dofs);
    w_.resize(m_);
  }

  // Iterations are counted as Ceres counts them: every step tried, accepted or
  // not, except the one whose size or cost change meets a tolerance.
  GeodesicReport run() {
    const GeodesicOptions& o = p_.options;
    GeodesicReport r;
    evaluate_derivatives();
    double cost = cost_of(F_);
    if (gradient_max_norm() <= o.gradient_tolerance) return done(r, "Gradient tolerance reached.");
    double radius = kInitialRadius, decrease_factor = 2.0;
    int invalid_in_a_row = 0;
    double x_norm = X_.middleRows(1, N_ - 1).norm();
    auto reject = [&] {
      ++r.iterations;
      radius /= decrease_factor;
      decrease_factor *= 2;
    };
    while (true) {
      if (r.iterations >= o.max_iterations) {
        r.status = "max_iterations";
        r.message = "Maximum number of iterations reached.";
        return r;
      }
      if (radius < kMinRadius) return done(r, "Minimum trust region radius reached.");
      const double mu = 1.0 / radius;
      if (p_.lower) find_active_bounds();
      bool with_curvature = newton_, valid = solve_step(mu, with_curvature);
      if (!valid && with_curvature) valid = solve_step(mu, with_curvature = false);
      if (!valid) {
        if (++invalid_in_a_row >= kMaxConsecutiveInvalidSteps) {
          r.status = "failed";
          r.message = "Too many consecutive invalid steps.";
          return r;
        }
        reject();
        continue;
      }
      invalid_in_a_row = 0;
      take_projected_step();
      // The projection onto the box can spoil the step's model decrease: then it
      // is a rejected step (a smaller one clips less).
      const double model_change = model_cost_change(with_curvature);
      if (!(model_change > 0)) {
        reject();
        continue;
      }

      if (delta_.norm() <= o.parameter_tolerance * (x_norm + o.parameter_tolerance))
        return done(r, "Parameter tolerance reached.");
      for (int n = 1; n < N_; ++n) forward_kinematics(s_, candidate_.row(n).transpose(), Fc_[n]);
      const double new_cost = cost_of(Fc_);
      if (!std::isfinite(new_cost)) {
        reject();
        continue;
      }
      const double change = cost - new_cost;
      if (std::abs(change) <= o.function_tolerance * cost) return done(r, "Function tolerance reached.");
      const double rho = change / model_change;
      if (std::getenv("POSEGEO_TRACE"))  // DEVONLY
        std::fprintf(stderr, "it %d cost %.15e change %.3e model %.3e rho %.4f radius %.3e curv %d\n", r.iterations, cost, change, model_change, rho, radius, int(with_curvature));
      if (rho > kMinRelativeDecrease) {
        ++r.iterations;
        ++r.successful_steps;
        X_.middleRows(1, N_ - 1) = candidate_.middleRows(1, N_ - 1);
        x_norm = X_.middleRows(1, N_ - 1).norm();
        cost = new_cost;
        radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
        decrease_factor = 2.0;
        evaluate_derivatives();
        if (gradient_max_norm() <= o.gradient_tolerance) return done(r, "Gradient tolerance reached.");
      } else {
        reject();
      }
    }
  }

 private:
  static GeodesicReport& done(GeodesicReport& r, const char* why) {
    r.converged = true;
    r.status = "converged";
    r.message = why;
    return r;
  }

  // ½ Σₙ ‖F(θₙ₋₁) − F(θₙ)‖² (Ceres' cost: half the energy).
  double cost_of(const std::vector<Eigen::VectorXd>& F) const {
    double e = 0;
    for (int n = 1; n <= N_; ++n) e += (F[n - 1] - F[n]).squaredNorm();
    return 0.5 * e;
  }

  // At X: F and J of every interior pose, the Hessian blocks and the gradient Jᵀr.
  void evaluate_derivatives() {
    const int K = N_ - 1;
    for (int n = 1; n < N_; ++n) {
      jacobian(s_, X_.row(n).transpose(), Jfull_, &F_[n]);
      for (Component& c : comps_) c.J[n - 1] = Jfull_(c.rows, c.dofs);
    }
    // With rₙ = F(θₙ₋₁) − F(θₙ), the gradient at pose n is Jₙᵀ(rₙ₊₁ − rₙ) = Jₙᵀwₙ,
    // wₙ = 2Fₙ − Fₙ₋₁ − Fₙ₊₁, and the curvature block is S(wₙ).
    for (int n = 1; n < N_; ++n) {
      w_ = 2.0 * F_[n] - F_[n - 1] - F_[n + 1];
      for (Component& c : comps_) c.g[n - 1].noalias() = c.J[n - 1].transpose() * w_(c.rows);
      if (newton_) {
        curvature_.compute(X_.row(n).transpose(), F_[n], w_, Sfull_);
        for (Component& c : comps_) c.S[n - 1] = Sfull_(c.dofs, c.dofs);
      }
    }
    for (Component& c : comps_) {
      for (int i = 0; i < K; ++i) {
        c.A[i].setZero();
        c.A[i].selfadjointView<Eigen::Lower>().rankUpdate(c.J[i].transpose(), 2.0);
        if (i + 1 < K) c.B[i].noalias() = -c.J[i].transpose() * c.J[i + 1];
      }
    }
  }

  // Ceres' test: ‖x − Π(x − g)‖∞, Π the projection onto the box.
  double gradient_max_norm() const {
    double worst = 0;
    for (const Component& c : comps_)
      for (int n = 1; n < N_; ++n)
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          const int k = c.dofs[q];
          const double x = X_(n, k);
          worst = std::max(worst, std::abs(x - project(k, x - c.g[n - 1][q])));
        }
    return worst;
  }

  // ε-active set: on (or within kActive of) a bound with −g pointing outside it.
  void find_active_bounds() {
    constexpr double kActive = 1e-10;
    for (Component& c : comps_)
      for (int n = 1; n < N_; ++n)
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          const int k = c.dofs[q];
          const double x = X_(n, k), g = c.g[n - 1][q];
          const bool held = (g > 0 && x - (*p_.lower)[k] <= kActive) || (g < 0 && (*p_.upper)[k] - x <= kActive);
          c.free[n - 1][q] = held ? 0.0 : 1.0;
        }
  }

  double project(int k, double v) const {
    if (p_.lower) v = std::max(v, (*p_.lower)[k]);
    if (p_.upper) v = std::min(v, (*p_.upper)[k]);
    return v;
  }

  // (H + μ·D) x = −Jᵀr per subtree by block-tridiagonal Cholesky, H = JᵀJ [+ S];
  // D is Ceres' Jacobi-scaled Marquardt diagonal max(‖colₖ‖², min_diagonal·(1 + ‖colₖ‖)²).
  bool solve_step(double mu, bool with_curvature) {
    const int K = N_ - 1;
    for (Component& c : comps_) {
      const int d = static_cast<int>(c.dofs.size());
      for (int i = 0; i < K; ++i) {
        Eigen::MatrixXd& S = c.L[i];
        S.triangularView<Eigen::Lower>() = c.A[i];
        if (with_curvature) S.triangularView<Eigen::Lower>() += c.S[i];
        for (int q = 0; q < d; ++q) {
          const double a = c.A[i](q, q), col = std::sqrt(a);
          S(q, q) += mu * std::min(std::max(a, kMinDiagonal * (1 + col) * (1 + col)), kMaxDiagonal);
        }
        if (p_.lower) hold_fixed(S, c.free[i]);
        if (i > 0) S.selfadjointView<Eigen::Lower>().rankUpdate(c.C[i - 1].transpose(), -1.0);
        Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(S);
        if (llt.info() != Eigen::Success) return false;
        if (i + 1 < K) {
          c.C[i] = c.B[i];
          if (p_.lower) c.C[i] = c.free[i].asDiagonal() * c.C[i] * c.free[i + 1].asDiagonal();
          S.triangularView<Eigen::Lower>().solveInPlace(c.C[i]);
        }
      }
      // Forward: yᵢ = Lᵢ⁻¹(−gᵢ − Cᵢ₋₁ᵀyᵢ₋₁); back: xᵢ = Lᵢ⁻ᵀ(yᵢ − Cᵢxᵢ₊₁).
      for (int i = 0; i < K; ++i) {
        c.x[i] = -c.g[i];
        if (p_.lower) c.x[i].array() *= c.free[i].array();
        if (i > 0) c.x[i].noalias() -= c.C[i - 1].transpose() * c.x[i - 1];
        c.L[i].triangularView<Eigen::Lower>().solveInPlace(c.x[i]);
      }
      for (int i = K - 1; i >= 0; --i) {
        if (i + 1 < K) c.x[i].noalias() -= c.C[i] * c.x[i + 1];
        c.L[i].triangularView<Eigen::Lower>().transpose().solveInPlace(c.x[i]);
      }
      for (int i = 0; i < K; ++i)
        if (!c.x[i].allFinite()) return false;
    }
    return true;
  }

  // A held variable's row and column become the identity's (lower triangle), so its step is 0.
  static void hold_fixed(Eigen::MatrixXd& S, const Eigen::VectorXd& free) {
    const Eigen::Index d = S.rows();
    for (Eigen::Index q = 0; q < d; ++q) {
      if (free[q] != 0) continue;
      S.row(q).head(q).setZero();
      S.col(q).tail(d - q).setZero();
      S(q, q) = 1.0;
    }
  }

  // candidate = Π(X + x); delta_ = candidate − X, the step actually taken.
  void take_projected_step() {
    for (Component& c : comps_)
      for (int n = 1; n < N_; ++n)
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          const int k = c.dofs[q];
          const double v = project(k, X_(n, k) + c.x[n - 1][q]);
          candidate_(n, k) = v;
          delta_(n, k) = v - X_(n, k);
        }
  }

  // Decrease of the quadratic model gᵀδ + ½(‖J·δ‖² [+ Σ δₙᵀSₙδₙ]) along the taken step δ.
  double model_cost_change(bool with_curvature) {
    double lin = 0, quad = 0;
    const int K = N_ - 1;
    for (Component& c : comps_) {
      for (int i = 0; i < K; ++i) {
        c.x[i] = delta_.row(i + 1)(c.dofs).transpose();
        lin += c.g[i].dot(c.x[i]);
        c.Jx[i].noalias() = c.J[i] * c.x[i];
        if (with_curvature) quad += c.x[i].dot(c.S[i].selfadjointView<Eigen::Lower>() * c.x[i]);
      }
      // J·δ on segment n is Jₙ₋₁δₙ₋₁ − Jₙδₙ (the ends do not move).
      quad += c.Jx[0].squaredNorm() + c.Jx[K - 1].squaredNorm();
      for (int i = 1; i < K; ++i) quad += (c.Jx[i - 1] - c.Jx[i]).squaredNorm();
    }
    return -(lin + 0.5 * quad);
  }

  const GeodesicProblem& p_;
  const Skeleton& s_;
  RowMatrixXd& X_;
  const int N_, m_;
  const bool newton_;
  CurvatureTerm curvature_;
  std::vector<Component> comps_;
  std::vector<Eigen::VectorXd> F_, Fc_;
  Eigen::MatrixXd Jfull_, Sfull_;
  RowMatrixXd candidate_, delta_;
  Eigen::VectorXd w_;
};

}  // namespace

GeodesicReport solve_geodesic_block_tridiagonal(const GeodesicProblem& p) {
  Solver solver(p);
  return solver.run();
}

}  // namespace posegeo::detail
