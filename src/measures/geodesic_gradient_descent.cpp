// The geodesic by projected gradient descent with a backtracking (Armijo) line
// search: a first-order reference, there to show what the ratio is after a given
// effort (max_iterations), not to be fast. A step costs the N − 1 Jacobians of the
// gradient and one forward-kinematics pass over the interior poses per trial of
// the line search.
//
// The cost is Ceres' (half the energy, plus the regularising term's half):
// f = ½Σₙ‖F(θₙ₋₁) − F(θₙ)‖² + ½ε·Σₙ‖θₙ − θₙ₋₁‖², with gradient at pose n
// Jₙᵀ(2Fₙ − Fₙ₋₁ − Fₙ₊₁) + ε(2θₙ − θₙ₋₁ − θₙ₊₁). A step is x⁺ = Π(x − t·g), Π the
// projection onto the box, accepted when f(x⁺) ≤ f(x) − c·gᵀ(x − x⁺) (c = 1e-4),
// else t is halved. The first t is 1/(4·(maxₙ‖Jₙ‖²_F + ε)), at most the inverse of
// the Gauss–Newton Hessian's largest eigenvalue; each step then tries twice the
// last accepted t, so t follows the curve's own scale. The tolerances are the
// trust-region solvers': a step that changes f by less than function_tolerance·f,
// a projected gradient below gradient_tolerance, or a step below
// parameter_tolerance·‖x‖ ends the solve as converged. Every iteration is an
// accepted step, so f never increases.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "geodesic_solvers.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo::detail {
namespace {

constexpr double kArmijo = 1e-4;
constexpr double kGrowth = 2.0;
constexpr int kMaxBacktracks = 60;

class GradientDescent {
 public:
  explicit GradientDescent(const GeodesicProblem& p)
      : p_(p), s_(p.skeleton), X_(p.curve), N_(static_cast<int>(p.curve.rows()) - 1), eps_(p.regularization) {
    const int m = 3 * s_.points();
    F_.assign(N_ + 1, Eigen::VectorXd(m));
    Fc_.assign(N_ + 1, Eigen::VectorXd(m));
    F_[0] = Fc_[0] = p.F0;
    F_[N_] = Fc_[N_] = p.FN;
    J_.resize(m, s_.dofs);
    G_ = RowMatrixXd::Zero(N_ + 1, s_.dofs);
    candidate_ = X_;
    w_.resize(m);
  }

  GeodesicReport run() {
    const GeodesicOptions& o = p_.options;
    GeodesicReport r;
    for (int n = 1; n < N_; ++n) forward_kinematics(s_, X_.row(n).transpose(), F_[n]);
    const double largest = 4.0 * (gradient() + eps_);  // ≥ the Gauss–Newton Hessian's norm
    double cost = half_cost(F_, X_, eps_);
    if (projected_gradient_norm() <= o.gradient_tolerance) return converged(r, "Gradient tolerance reached.");
    double t = largest > 0 ? 1.0 / largest : 1.0;
    const auto started = std::chrono::steady_clock::now();
    while (true) {
      if (out_of_budget(o, started, r)) return r;
      double new_cost = cost, decrease = 0;
      bool accepted = false;
      for (int tries = 0; tries < kMaxBacktracks; ++tries, t *= 0.5) {
        decrease = take_step(t);  // gᵀ(x − x⁺) ≥ 0
        if (!(decrease > 0)) break;  // the step rounds to nothing
        for (int n = 1; n < N_; ++n) forward_kinematics(s_, candidate_.row(n).transpose(), Fc_[n]);
        new_cost = half_cost(Fc_, candidate_, eps_);
        if (new_cost <= cost - kArmijo * decrease) {
          accepted = true;
          break;
        }
      }
      if (!accepted) return converged(r, "Line search found no decrease.");
      ++r.iterations;
      ++r.successful_steps;
      const double step = (candidate_.middleRows(1, N_ - 1) - X_.middleRows(1, N_ - 1)).norm();
      const double x_norm = X_.middleRows(1, N_ - 1).norm();
      X_.middleRows(1, N_ - 1) = candidate_.middleRows(1, N_ - 1);
      F_.swap(Fc_);  // the ends are the same in both
      const double change = cost - new_cost;
      cost = new_cost;
      if (change <= o.function_tolerance * (cost + change)) return converged(r, "Function tolerance reached.");
      if (step <= o.parameter_tolerance * (x_norm + o.parameter_tolerance))
        return converged(r, "Parameter tolerance reached.");
      gradient();
      if (projected_gradient_norm() <= o.gradient_tolerance) return converged(r, "Gradient tolerance reached.");
      t *= kGrowth;
    }
  }

 private:
  // G at X (F_ must be X's); returns maxₙ‖Jₙ‖²_F.
  double gradient() {
    double largest = 0;
    for (int n = 1; n < N_; ++n) {
      jacobian(s_, X_.row(n).transpose(), J_);
      largest = std::max(largest, J_.squaredNorm());
      w_ = 2.0 * F_[n] - F_[n - 1] - F_[n + 1];
      G_.row(n).noalias() = (J_.transpose() * w_).transpose();
      if (eps_ > 0) G_.row(n) += eps_ * (2.0 * X_.row(n) - X_.row(n - 1) - X_.row(n + 1));
    }
    return largest;
  }

  double projected_gradient_norm() const {
    double worst = 0;
    for (int n = 1; n < N_; ++n)
      for (int k = 0; k < s_.dofs; ++k) worst = std::max(worst, std::abs(X_(n, k) - project(k, X_(n, k) - G_(n, k))));
    return worst;
  }

  double project(int k, double v) const {
    if (p_.lower) v = std::max(v, (*p_.lower)[k]);
    if (p_.upper) v = std::min(v, (*p_.upper)[k]);
    return v;
  }

  // candidate = Π(X − t·G); returns gᵀ(X − candidate).
  double take_step(double t) {
    double decrease = 0;
    for (int n = 1; n < N_; ++n)
      for (int k = 0; k < s_.dofs; ++k) {
        const double x = X_(n, k), v = project(k, x - t * G_(n, k));
        candidate_(n, k) = v;
        decrease += G_(n, k) * (x - v);
      }
    return decrease;
  }

  const GeodesicProblem& p_;
  const Skeleton& s_;
  RowMatrixXd& X_;
  const int N_;
  const double eps_;
  std::vector<Eigen::VectorXd> F_, Fc_;
  Eigen::MatrixXd J_;
  RowMatrixXd G_, candidate_;
  Eigen::VectorXd w_;
};

}  // namespace

GeodesicReport solve_geodesic_gradient_descent(const GeodesicProblem& p) {
  GradientDescent solver(p);
  return solver.run();
}

}  // namespace posegeo::detail
