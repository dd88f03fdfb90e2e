// The geodesic by posegeo's own Levenberg–Marquardt, a copy of Ceres' strategy
// (same trust-region radius rule, Jacobi-scaled Marquardt diagonal and stopping
// tests) that exploits two structures Ceres cannot see:
//  - pose-only F splits over the root's child subtrees (the root is fixed, so a
//    leg's joints depend on the leg's dofs alone): E is a sum of independent
//    energies, and the normal equations are block diagonal over those subtrees;
//  - per subtree, JᵀJ is block tridiagonal in n: diagonal blocks 2·JₙᵀJₙ,
//    off-diagonal −JₙᵀJₙ₊₁, factorised by a block Cholesky (Eigen LLT on the
//    dofs × dofs blocks) in O(N·dofs³) instead of O((N·dofs)³).
#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <vector>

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
  // Per interior pose i (index i − 1): J restricted to rows × dofs, the diagonal block
  // 2JᵢᵀJᵢ (lower triangle), the off-diagonal −JᵢᵀJᵢ₊₁, the gradient, the step.
  std::vector<Eigen::MatrixXd> J, A, B, L, C;
  std::vector<Eigen::VectorXd> g, x, Jx;
};

std::vector<Component> split_at_root(const Skeleton& s) {
  const int nb = s.num_bones();
  std::vector<int> top(nb);
  for (int b : s.order) top[b] = s.bones[b].parent < 0 ? b : top[s.bones[b].parent];  // parents first
  std::vector<Component> out;
  std::vector<int> which(nb, -1);
  for (int b = 0; b < nb; ++b) {
    if (top[b] != b) continue;
    Component c;
    for (int k = 0; k < nb; ++k) {
      if (top[k] != b) continue;
      for (int r = 0; r < 3; ++r) c.rows.push_back(3 * (k + 1) + r);
      for (std::size_t q = 0; q < s.bones[k].dofs.size(); ++q) c.dofs.push_back(s.bones[k].dof_offset + q);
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
      : p_(p), s_(p.skeleton), X_(p.curve), N_(static_cast<int>(p.curve.rows()) - 1), m_(3 * s_.joints()) {
    comps_ = split_at_root(s_);
    const int K = N_ - 1;
    for (Component& c : comps_) {
      const int d = static_cast<int>(c.dofs.size()), rows = static_cast<int>(c.rows.size());
      c.J.assign(K, Eigen::MatrixXd(rows, d));
      c.A.assign(K, Eigen::MatrixXd(d, d));
      c.L.assign(K, Eigen::MatrixXd(d, d));
      c.B.assign(std::max(K - 1, 0), Eigen::MatrixXd(d, d));
      c.C.assign(std::max(K - 1, 0), Eigen::MatrixXd(d, d));
      c.g.assign(K, Eigen::VectorXd(d));
      c.x.assign(K, Eigen::VectorXd(d));
      c.Jx.assign(K, Eigen::VectorXd(rows));
    }
    F_.assign(N_ + 1, Eigen::VectorXd(m_));
    Fc_.assign(N_ + 1, Eigen::VectorXd(m_));
    F_[0] = Fc_[0] = p.F0;
    F_[N_] = Fc_[N_] = p.FN;
    Jfull_.resize(m_, s_.dofs);
    candidate_ = X_;
    delta_.resize(N_ + 1, s_.dofs);
    delta_.setZero();
    w_.resize(m_);
  }

  GeodesicReport run() {
    const GeodesicOptions& o = p_.options;
    GeodesicReport r;
    evaluate_jacobians();
    double cost = cost_of(F_);
    if (gradient_max_norm() <= o.gradient_tolerance) return done(r, "Gradient tolerance reached.");
    double radius = kInitialRadius, decrease_factor = 2.0;
    int invalid_in_a_row = 0;
    const double x_norm_start = X_.middleRows(1, N_ - 1).norm();
    double x_norm = x_norm_start;
    while (true) {
      if (r.iterations >= o.max_iterations) {
        r.status = "max_iterations";
        r.message = "Maximum number of iterations reached.";
        return r;
      }
      if (radius < kMinRadius) return done(r, "Minimum trust region radius reached.");
      ++r.iterations;
      const bool valid = solve_step(1.0 / radius);
      double model_change = 0;
      if (valid) {
        take_projected_step();
        model_change = model_cost_change();
      }
      if (!valid || !(model_change > 0)) {
        if (++invalid_in_a_row >= kMaxConsecutiveInvalidSteps) {
          r.status = "failed";
          r.message = "Too many consecutive invalid steps.";
          return r;
        }
        radius /= decrease_factor;
        decrease_factor *= 2;
        continue;
      }
      invalid_in_a_row = 0;

      const double step_norm = delta_.norm();
      if (step_norm <= o.parameter_tolerance * (x_norm + o.parameter_tolerance))
        return done(r, "Parameter tolerance reached.");
      for (int n = 1; n < N_; ++n) forward_kinematics(s_, candidate_.row(n).transpose(), Fc_[n]);
      const double new_cost = cost_of(Fc_);
      const double change = cost - new_cost;
      if (!std::isfinite(new_cost)) {  // treat like a bad step
        radius /= decrease_factor;
        decrease_factor *= 2;
        continue;
      }
      if (std::abs(change) <= o.function_tolerance * cost) return done(r, "Function tolerance reached.");
      const double rho = change / model_change;
      if (rho > kMinRelativeDecrease) {
        ++r.successful_steps;
        X_.middleRows(1, N_ - 1) = candidate_.middleRows(1, N_ - 1);
        x_norm = X_.middleRows(1, N_ - 1).norm();
        cost = new_cost;
        radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
        decrease_factor = 2.0;
        evaluate_jacobians();
        if (gradient_max_norm() <= o.gradient_tolerance) return done(r, "Gradient tolerance reached.");
      } else {
        radius /= decrease_factor;
        decrease_factor *= 2;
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

  // F, J at every interior pose of X; the blocks of JᵀJ and the gradient Jᵀr.
  void evaluate_jacobians() {
    const int K = N_ - 1;
    for (int n = 1; n < N_; ++n) {
      jacobian(s_, X_.row(n).transpose(), Jfull_, &F_[n]);
      for (Component& c : comps_) c.J[n - 1] = Jfull_(c.rows, c.dofs);
    }
    for (Component& c : comps_) {
      for (int i = 0; i < K; ++i) {
        c.A[i].setZero();
        c.A[i].selfadjointView<Eigen::Lower>().rankUpdate(c.J[i].transpose(), 2.0);
        if (i + 1 < K) c.B[i].noalias() = -c.J[i].transpose() * c.J[i + 1];
      }
    }
    // g = Jᵀr at pose n: Jₙᵀ(rₙ₊₁ − rₙ) = Jₙᵀ(2Fₙ − Fₙ₋₁ − Fₙ₊₁).
    for (int n = 1; n < N_; ++n) {
      w_ = 2.0 * F_[n] - F_[n - 1] - F_[n + 1];
      for (Component& c : comps_) c.g[n - 1].noalias() = c.J[n - 1].transpose() * w_(c.rows);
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
          const double moved = project(k, x - c.g[n - 1][q]);
          worst = std::max(worst, std::abs(x - moved));
        }
    return worst;
  }

  double project(int k, double v) const {
    if (p_.lower) v = std::max(v, (*p_.lower)[k]);
    if (p_.upper) v = std::min(v, (*p_.upper)[k]);
    return v;
  }

  // (JᵀJ + μ·D) x = −Jᵀr per component by block-tridiagonal Cholesky; D is Ceres'
  // Jacobi-scaled Marquardt diagonal: max(‖colₖ‖², min_diagonal·(1 + ‖colₖ‖)²).
  bool solve_step(double mu) {
    const int K = N_ - 1;
    for (Component& c : comps_) {
      const int d = static_cast<int>(c.dofs.size());
      for (int i = 0; i < K; ++i) {
        Eigen::MatrixXd& S = c.L[i];
        S.triangularView<Eigen::Lower>() = c.A[i];
        for (int q = 0; q < d; ++q) {
          const double a = c.A[i](q, q), col = std::sqrt(a);
          const double diag = std::min(std::max(a, kMinDiagonal * (1 + col) * (1 + col)), kMaxDiagonal);
          S(q, q) += mu * diag;
        }
        if (i > 0) S.selfadjointView<Eigen::Lower>().rankUpdate(c.C[i - 1].transpose(), -1.0);
        Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(S);
        if (llt.info() != Eigen::Success) return false;
        if (i + 1 < K) {
          c.C[i] = c.B[i];
          S.triangularView<Eigen::Lower>().solveInPlace(c.C[i]);
        }
      }
      // Forward: yᵢ = Lᵢ⁻¹(−gᵢ − Cᵢ₋₁ᵀ yᵢ₋₁); back: xᵢ = Lᵢ⁻ᵀ(yᵢ − Cᵢ xᵢ₊₁).
      for (int i = 0; i < K; ++i) {
        c.x[i] = -c.g[i];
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

  // candidate = Π(X + x); delta_ = candidate − X (the step actually taken).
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

  // Decrease of the Gauss–Newton model ½‖r + J·δ‖² along the projected step δ.
  double model_cost_change() {
    double lin = 0, quad = 0;
    for (Component& c : comps_) {
      const int K = N_ - 1;
      for (int i = 0; i < K; ++i) {
        const auto step = delta_.row(i + 1)(c.dofs).transpose();
        c.x[i] = step;  // keep the taken step per component
        lin += c.g[i].dot(c.x[i]);
        c.Jx[i].noalias() = c.J[i] * c.x[i];
      }
      // J·δ over segment n is Jₙ₋₁δₙ₋₁ − Jₙδₙ (the ends do not move).
      for (int n = 1; n <= N_; ++n) {
        if (n == 1)
          quad += c.Jx[0].squaredNorm();
        else if (n == N_)
          quad += c.Jx[K - 1].squaredNorm();
        else
          quad += (c.Jx[n - 2] - c.Jx[n - 1]).squaredNorm();
      }
    }
    return -(lin + 0.5 * quad);
  }

  const GeodesicProblem& p_;
  const Skeleton& s_;
  RowMatrixXd& X_;
  const int N_, m_;
  std::vector<Component> comps_;
  std::vector<Eigen::VectorXd> F_, Fc_;
  Eigen::MatrixXd Jfull_;
  RowMatrixXd candidate_, delta_;
  Eigen::VectorXd w_;
};

}  // namespace

GeodesicReport solve_geodesic_block_tridiagonal(const GeodesicProblem& p) {
  Solver solver(p);
  return solver.run();
}

}  // namespace posegeo::detail
