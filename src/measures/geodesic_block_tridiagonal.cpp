// The geodesic by posegeo's own trust-region solver: Ceres' Levenberg–Marquardt
// (the same radius rule, Jacobi-scaled Marquardt diagonal and stopping tests)
// on structures Ceres cannot see:
//  - pose-only F splits over the root's child subtrees (the root is fixed, so a
//    leg's joints depend on the leg's dofs alone): E is a sum of independent
//    energies and the normal equations are block diagonal over those subtrees;
//  - per subtree, the Hessian is block tridiagonal in n (diagonal blocks
//    2·JₙᵀJₙ [+ Sₙ], off-diagonal −JₙᵀJₙ₊₁), factorised by a block Cholesky
//    (Eigen LLT on dofs × dofs blocks) in O(N·dofs³) instead of O((N·dofs)³);
//  - J itself is sparse: a joint moves with the dofs on its path to the root
//    only, so the products are sums over row groups (RowGroup) of small ones.
// With exact_hessian, Sₙ = Σ r·∇²F (geodesic_curvature.hpp) makes the steps
// Newton steps (Gauss–Newton converges only linearly here: the residuals, the
// curve's chords, do not vanish at the solution); a step whose damped Newton
// matrix is not positive definite falls back to Gauss–Newton.
// With bounds, the steps are projected-Newton steps (find_active_bounds).
// The regularising term ε·Σₙ‖θₙ − θₙ₋₁‖² is linear least squares: it adds
// ε(2θₙ − θₙ₋₁ − θₙ₊₁) to the gradient, 2ε to the diagonal blocks' diagonals and
// −ε to the off-diagonal blocks' (exact, so Gauss–Newton and Newton alike), and
// couples no dofs, so the split over subtrees stays. Without it (ε = 0) none of
// these terms is formed: the same operations, bit for bit, as before it existed.
// Unbounded Gauss–Newton solves may take up to factor_reuse steps from the last
// factorisation (the new gradient, the old H + μD: a "chord" step, checked by the
// same ratio ρ of actual to predicted decrease with the current J): assembling and
// factorising H is nine tenths of a step's cost, and near the solution H barely
// changes. A stale step that fails is followed by a fresh one; a small one ends
// the solve only if its predicted decrease is as small (else a fresh step judges).
#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "geodesic_curvature.hpp"
#include "geodesic_solvers.hpp"
#include "geodesic_structure.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo::detail {
namespace {

// Constants of Ceres' trust-region minimiser and Levenberg–Marquardt strategy
// (the radius capped at 1e10 as in geodesic_ceres.cpp, where 1e16 lets JᵀJ go
// numerically singular).
constexpr double kInitialRadius = 1e4, kMaxRadius = 1e10, kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr int kMaxConsecutiveInvalidSteps = 5;

class Solver {
 public:
  explicit Solver(const GeodesicProblem& p)
      : p_(p), s_(p.skeleton), X_(p.curve), N_(static_cast<int>(p.curve.rows()) - 1), K_(N_ - 1),
        m_(3 * s_.points()), newton_(p.options.exact_hessian), bounded_(p.lower != nullptr),
        regularized_(p.regularization > 0), eps_(p.regularization), curvature_(s_) {
    comps_ = split_at_root(s_);
    for (Component& c : comps_) {
      const int d = static_cast<int>(c.dofs.size());
      for (auto* v : {&c.A, &c.L}) v->assign(K_, Eigen::MatrixXd(d, d));
      if (newton_) c.S.assign(K_, Eigen::MatrixXd(d, d));
      for (auto* v : {&c.B, &c.C}) v->assign(std::max(K_ - 1, 0), Eigen::MatrixXd(d, d));
      for (auto* v : {&c.g, &c.x, &c.Hv}) v->assign(K_, Eigen::VectorXd(d));
      c.free.assign(K_, Eigen::VectorXd::Ones(d));
      c.fixed.assign(K_, Eigen::VectorXd::Zero(d));
      for (RowGroup& g : c.groups) {
        const int rows = static_cast<int>(g.rows.size()), cols = static_cast<int>(g.cols.size());
        g.J.assign(K_, Eigen::MatrixXd(rows, cols));
        g.Jx.assign(K_, Eigen::VectorXd(rows));
        g.product.resize(cols, cols);
        g.in.resize(cols);
        g.out.resize(cols);
        g.u.resize(rows);
      }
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
    double cost = half_cost(F_, X_, eps_);
    if (gradient_max_norm() <= o.gradient_tolerance) return converged(r, "Gradient tolerance reached.");
    const int max_reuse = (bounded_ || newton_) ? 0 : o.factor_reuse;
    double radius = kInitialRadius, decrease_factor = 2.0;
    int invalid_in_a_row = 0, reused = 0;
    bool may_reuse = false;  // L, C factorise an earlier point's H + μD: try a step from them
    double x_norm = X_.middleRows(1, N_ - 1).norm();
    auto reject = [&] {
      ++r.iterations;
      radius /= decrease_factor;
      decrease_factor *= 2;
    };
    const auto started = std::chrono::steady_clock::now();
    while (true) {
      if (out_of_budget(o, started, r)) return r;
      if (radius < kMinRadius) return converged(r, "Minimum trust region radius reached.");
      const double mu = 1.0 / radius;
      const bool stale = may_reuse;
      bool with_curvature = newton_ && !stale;
      bool valid;
      if (stale) {
        valid = substitute_all();
      } else {
        if (!assembled_) assemble();
        if (bounded_) find_active_bounds(mu);
        valid = solve_step(mu, with_curvature);
        if (!valid && with_curvature) valid = solve_step(mu, with_curvature = false);
      }
      if (!valid) {
        if (stale) {  // try again with a fresh factorisation
          may_reuse = false;
          continue;
        }
        if (++invalid_in_a_row >= kMaxConsecutiveInvalidSteps) {
          r.status = GeodesicStatus::Failed;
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
        if (stale) {
          ++r.iterations;
          may_reuse = false;
          continue;
        }
        reject();
        continue;
      }

      // A stale step ends the solve only when both its actual and its predicted
      // (current J and gradient) decrease are below the function tolerance: near
      // the solution it is then as small as a fresh step would be, which saves
      // the last factorisation. Otherwise a small stale step is retried fresh.
      const bool tiny_step = delta_.norm() <= o.parameter_tolerance * (x_norm + o.parameter_tolerance);
      if (tiny_step && !stale) return converged(r, "Parameter tolerance reached.");
      double new_cost = cost;
      if (!tiny_step) {
        for (int n = 1; n < N_; ++n) forward_kinematics(s_, candidate_.row(n).transpose(), Fc_[n]);
        new_cost = half_cost(Fc_, candidate_, eps_);
      }
      const double change = cost - new_cost;
      const bool small_change = std::isfinite(new_cost) && std::abs(change) <= o.function_tolerance * cost;
      if (small_change && !stale) return converged(r, "Function tolerance reached.");
      if (small_change && stale && model_change <= o.function_tolerance * cost) {
        if (change > 0) X_.middleRows(1, N_ - 1) = candidate_.middleRows(1, N_ - 1);
        return converged(r, "Function tolerance reached.");
      }
      const double rho = std::isfinite(new_cost) && !small_change ? change / model_change : -1.0;
      if (rho > kMinRelativeDecrease) {
        ++r.iterations;
        ++r.successful_steps;
        X_.middleRows(1, N_ - 1) = candidate_.middleRows(1, N_ - 1);
        x_norm = X_.middleRows(1, N_ - 1).norm();
        cost = new_cost;
        radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
        decrease_factor = 2.0;
        evaluate_derivatives();
        // The factor in hand may serve the next step while the model keeps proving good.
        reused = stale ? reused + 1 : 0;
        may_reuse = rho > 0.75 && reused < max_reuse && !with_curvature;
        if (gradient_max_norm() <= o.gradient_tolerance) return converged(r, "Gradient tolerance reached.");
      } else if (stale) {
        ++r.iterations;  // a stale step failed or was too small: the next one is fresh, the radius stays
        may_reuse = false;
      } else {
        reject();
      }
    }
  }

 private:
  // At X: F and J of every interior pose (by row group), the gradient Jᵀr and,
  // with exact_hessian, the curvature blocks. With rₙ = F(θₙ₋₁) − F(θₙ) the
  // gradient at pose n is Jₙᵀ(rₙ₊₁ − rₙ) = Jₙᵀwₙ, wₙ = 2Fₙ − Fₙ₋₁ − Fₙ₊₁.
  void evaluate_derivatives() {
    for (int n = 1; n < N_; ++n) {
      jacobian(s_, X_.row(n).transpose(), Jfull_, &F_[n]);
      for (Component& c : comps_)
        for (RowGroup& g : c.groups) g.J[n - 1] = Jfull_(g.rows, g.cols);
    }
    for (int n = 1; n < N_; ++n) {
      w_ = 2.0 * F_[n] - F_[n - 1] - F_[n + 1];
      for (Component& c : comps_) {
        c.g[n - 1].setZero();
        for (RowGroup& g : c.groups) {
          g.u = w_(g.rows);
          g.out.noalias() = g.J[n - 1].transpose() * g.u;
          for (std::size_t a = 0; a < g.local.size(); ++a) c.g[n - 1][g.local[a]] += g.out[a];
        }
        if (regularized_)
          for (std::size_t q = 0; q < c.dofs.size(); ++q) {
            const int k = c.dofs[q];
            c.g[n - 1][q] += eps_ * (2 * X_(n, k) - X_(n - 1, k) - X_(n + 1, k));
          }
      }
      if (newton_) {
        curvature_.compute(X_.row(n).transpose(), F_[n], w_, Sfull_);
        for (Component& c : comps_) c.S[n - 1] = Sfull_(c.dofs, c.dofs);
      }
    }
    assembled_ = false;
  }

  // Aᵢ = 2JᵢᵀJᵢ (lower triangle) and Bᵢ = −JᵢᵀJᵢ₊₁, group by group.
  void assemble() {
    for (Component& c : comps_) {
      for (int i = 0; i < K_; ++i) {
        c.A[i].setZero();
        if (i + 1 < K_) c.B[i].setZero();
        for (RowGroup& g : c.groups) {
          const auto& lc = g.local;
          const int n = static_cast<int>(lc.size());
          g.product.setZero();
          g.product.selfadjointView<Eigen::Lower>().rankUpdate(g.J[i].transpose(), 2.0);
          for (int b = 0; b < n; ++b)
            for (int a = b; a < n; ++a) c.A[i](lc[a], lc[b]) += g.product(a, b);
          if (i + 1 < K_) {
            g.product.noalias() = g.J[i].transpose() * g.J[i + 1];
            for (int b = 0; b < n; ++b)
              for (int a = 0; a < n; ++a) c.B[i](lc[a], lc[b]) -= g.product(a, b);
          }
        }
        if (regularized_)
          for (std::size_t q = 0; q < c.dofs.size(); ++q) {
            c.A[i](q, q) += 2 * eps_;
            if (i + 1 < K_) c.B[i](q, q) -= eps_;
          }
      }
    }
    assembled_ = true;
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

  // Projected Newton (Bertsekas 1982): a variable within ε of a bound that −g
  // pushes it against is held out of the Newton system and moves by the scaled
  // gradient step −g/h instead (h its damped Gauss–Newton diagonal), which the
  // projection turns into "onto the bound". ε = min(kMaxActive, the largest such
  // scaled projected-gradient step), so the set settles as the solver converges.
  void find_active_bounds(double mu) {
    constexpr double kMaxActive = 1e-2;
    double eps = 0;
    for (Component& c : comps_)
      for (int i = 0; i < K_; ++i)
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          const int k = c.dofs[q];
          const double x = X_(i + 1, k);
          eps = std::max(eps, std::abs(x - project(k, x - c.g[i][q] / diagonal(c, i, q, mu))));
        }
    eps = std::min(eps, kMaxActive);
    for (Component& c : comps_)
      for (int i = 0; i < K_; ++i)
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          const int k = c.dofs[q];
          const double x = X_(i + 1, k), g = c.g[i][q];
          const bool held = (g > 0 && x - (*p_.lower)[k] <= eps) || (g < 0 && (*p_.upper)[k] - x <= eps);
          c.free[i][q] = held ? 0.0 : 1.0;
        }
  }

  // The Gauss–Newton diagonal plus Ceres' Jacobi-scaled Marquardt damping
  // μ·max(‖colₖ‖², min_diagonal·(1 + ‖colₖ‖)²): always > 0.
  double diagonal(const Component& c, int i, std::size_t q, double mu) const {
    const double a = c.A[i](q, q), col = std::sqrt(a);
    return a + mu * std::min(std::max(a, kMinDiagonal * (1 + col) * (1 + col)), kMaxDiagonal);
  }

  double project(int k, double v) const {
    if (p_.lower) v = std::max(v, (*p_.lower)[k]);
    if (p_.upper) v = std::min(v, (*p_.upper)[k]);
    return v;
  }

  // (H + μ·D) x = −Jᵀr per subtree by block-tridiagonal Cholesky, H = JᵀJ [+ S].
  bool solve_step(double mu, bool with_curvature) {
    for (Component& c : comps_)
      if (!solve_component(c, mu, with_curvature)) return false;
    return true;
  }

  // The step from the factorisation in hand, for the current gradient.
  bool substitute_all() {
    for (Component& c : comps_) {
      for (int i = 0; i < K_; ++i) c.x[i] = -c.g[i];
      substitute(c);
      for (int i = 0; i < K_; ++i)
        if (!c.x[i].allFinite()) return false;
    }
    return true;
  }

  // With bounds the held variables' steps are known: they move to the right-hand
  // side, −g_F − H_FB·x_B, and the free ones solve the rest. A free variable whose
  // step would cross its bound is then held too, landing on the bound, and the
  // free ones are solved again: the step is the model's minimiser on that face.
  bool solve_component(Component& c, double mu, bool with_curvature) {
    constexpr int kMaxPasses = 8;
    const int d = static_cast<int>(c.dofs.size());
    bool any_held = false;
    if (bounded_)
      for (int i = 0; i < K_; ++i)
        for (int q = 0; q < d; ++q) {
          const int k = c.dofs[q];
          const double x = X_(i + 1, k);
          c.fixed[i][q] = c.free[i][q] != 0 ? 0.0 : project(k, x - c.g[i][q] / diagonal(c, i, q, mu)) - x;
          any_held |= c.free[i][q] == 0;
        }
    for (int pass = 0;; ++pass) {
      if (!factor(c, mu, with_curvature)) return false;
      for (int i = 0; i < K_; ++i) c.x[i] = -c.g[i];
      if (any_held) {
        hessian_times(c, c.fixed, with_curvature);
        for (int i = 0; i < K_; ++i) c.x[i] -= c.Hv[i];
      }
      if (bounded_)
        for (int i = 0; i < K_; ++i) c.x[i].array() *= c.free[i].array();
      substitute(c);
      if (!bounded_) break;
      bool crossed = false;
      for (int i = 0; i < K_; ++i)
        for (int q = 0; q < d; ++q) {
          if (c.free[i][q] == 0) {
            c.x[i][q] = c.fixed[i][q];
            continue;
          }
          const int k = c.dofs[q];
          const double x = X_(i + 1, k), v = x + c.x[i][q], to = project(k, v);
          if (to != v && pass < kMaxPasses) {
            c.free[i][q] = 0;
            c.fixed[i][q] = to - x;
            crossed = any_held = true;
          }
        }
      if (!crossed) break;
    }
    for (int i = 0; i < K_; ++i)
      if (!c.x[i].allFinite()) return false;
    return true;
  }

  // Block Cholesky of H + μ·D, held variables' rows and columns replaced by the identity's.
  bool factor(Component& c, double mu, bool with_curvature) {
    const int d = static_cast<int>(c.dofs.size());
    for (int i = 0; i < K_; ++i) {
      Eigen::MatrixXd& S = c.L[i];
      S.triangularView<Eigen::Lower>() = c.A[i];
      if (with_curvature) S.triangularView<Eigen::Lower>() += c.S[i];
      for (int q = 0; q < d; ++q) S(q, q) += diagonal(c, i, q, mu) - c.A[i](q, q);
      if (bounded_) hold_fixed(S, c.free[i]);
      if (i > 0) S.selfadjointView<Eigen::Lower>().rankUpdate(c.C[i - 1].transpose(), -1.0);
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(S);
      if (llt.info() != Eigen::Success) return false;
      if (i + 1 < K_) {
        c.C[i] = c.B[i];
        if (bounded_) c.C[i] = c.free[i].asDiagonal() * c.C[i] * c.free[i + 1].asDiagonal();
        S.triangularView<Eigen::Lower>().solveInPlace(c.C[i]);
      }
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

  // x ← (LLᵀ)⁻¹x. Forward: yᵢ = Lᵢ⁻¹(xᵢ − Cᵢ₋₁ᵀyᵢ₋₁); back: xᵢ = Lᵢ⁻ᵀ(yᵢ − Cᵢxᵢ₊₁).
  void substitute(Component& c) {
    for (int i = 0; i < K_; ++i) {
      if (i > 0) c.x[i].noalias() -= c.C[i - 1].transpose() * c.x[i - 1];
      c.L[i].triangularView<Eigen::Lower>().solveInPlace(c.x[i]);
    }
    for (int i = K_ - 1; i >= 0; --i) {
      if (i + 1 < K_) c.x[i].noalias() -= c.C[i] * c.x[i + 1];
      c.L[i].triangularView<Eigen::Lower>().transpose().solveInPlace(c.x[i]);
    }
  }

  // g.Jx[i] = Jᵢ·v[i] for every row group of c.
  void jacobian_times(Component& c, const std::vector<Eigen::VectorXd>& v) {
    for (RowGroup& g : c.groups)
      for (int i = 0; i < K_; ++i) {
        g.in = v[i](g.local);
        g.Jx[i].noalias() = g.J[i] * g.in;
      }
  }

  // c.Hv = (JᵀJ [+ S])·v: (JᵀJv)ᵢ = Jᵢᵀ(2Jᵢvᵢ − Jᵢ₋₁vᵢ₋₁ − Jᵢ₊₁vᵢ₊₁).
  void hessian_times(Component& c, const std::vector<Eigen::VectorXd>& v, bool with_curvature) {
    jacobian_times(c, v);
    for (int i = 0; i < K_; ++i) {
      c.Hv[i].setZero();
      for (RowGroup& g : c.groups) {
        g.u = 2 * g.Jx[i];
        if (i > 0) g.u -= g.Jx[i - 1];
        if (i + 1 < K_) g.u -= g.Jx[i + 1];
        g.out.noalias() = g.J[i].transpose() * g.u;
        for (std::size_t a = 0; a < g.local.size(); ++a) c.Hv[i][g.local[a]] += g.out[a];
      }
      if (with_curvature) c.Hv[i].noalias() += c.S[i].selfadjointView<Eigen::Lower>() * v[i];
      if (regularized_)
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          double d = 2 * v[i][q];
          if (i > 0) d -= v[i - 1][q];
          if (i + 1 < K_) d -= v[i + 1][q];
          c.Hv[i][q] += eps_ * d;
        }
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
    for (Component& c : comps_) {
      for (int i = 0; i < K_; ++i) {
        c.x[i] = delta_.row(i + 1)(c.dofs).transpose();
        lin += c.g[i].dot(c.x[i]);
        if (with_curvature) quad += c.x[i].dot(c.S[i].selfadjointView<Eigen::Lower>() * c.x[i]);
      }
      // J·δ on segment n is Jₙ₋₁δₙ₋₁ − Jₙδₙ (the ends do not move).
      jacobian_times(c, c.x);
      for (const RowGroup& g : c.groups) {
        quad += g.Jx[0].squaredNorm() + g.Jx[K_ - 1].squaredNorm();
        for (int i = 1; i < K_; ++i) quad += (g.Jx[i - 1] - g.Jx[i]).squaredNorm();
      }
      if (regularized_)  // ε Σₙ ‖δₙ₋₁ − δₙ‖² over the segments, δ₀ = δ_N = 0
        for (std::size_t q = 0; q < c.dofs.size(); ++q) {
          double sq = c.x[0][q] * c.x[0][q] + c.x[K_ - 1][q] * c.x[K_ - 1][q];
          for (int i = 1; i < K_; ++i) sq += (c.x[i - 1][q] - c.x[i][q]) * (c.x[i - 1][q] - c.x[i][q]);
          quad += eps_ * sq;
        }
    }
    return -(lin + 0.5 * quad);
  }

  const GeodesicProblem& p_;
  const Skeleton& s_;
  RowMatrixXd& X_;
  const int N_, K_, m_;
  const bool newton_, bounded_, regularized_;
  const double eps_;  // ε of the regularising term (0: none)
  CurvatureTerm curvature_;
  std::vector<Component> comps_;
  std::vector<Eigen::VectorXd> F_, Fc_;
  Eigen::MatrixXd Jfull_, Sfull_;
  RowMatrixXd candidate_, delta_;
  Eigen::VectorXd w_;
  bool assembled_ = false;  // A and B belong to the current J
};

}  // namespace

GeodesicReport solve_geodesic_block_tridiagonal(const GeodesicProblem& p) {
  Solver solver(p);
  return solver.run();
}

}  // namespace posegeo::detail
