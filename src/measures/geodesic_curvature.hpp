#pragma once
// Private to src/measures: the curvature part of the Hessian of the geodesic
// energy, S(w)ₖₗ = Σⱼ wⱼ·∂²pⱼ/∂θₖ∂θₗ (w fixed, one 3-vector per joint), that
// Gauss–Newton drops. With it the block-tridiagonal solver takes Newton steps.
//
// For dof k outer to dof l (k on an ancestor bone of l's, or on the same bone and
// applied after l), ∂pⱼ/∂θₗ = ωₗ × (pⱼ − oₗ) and ∂ωₗ/∂θₖ = ωₖ × ωₗ, so by the
// Jacobi identity ∂²pⱼ/∂θₖ∂θₗ = ωₖ × (ωₗ × (pⱼ − oₗ)), and summed over the
// joints j below l's bone:  Sₖₗ = ωₖᵀ (Mₗ − tr(Mₗ)·I) ωₗ,  Mₗ = Σⱼ (pⱼ − oₗ) wⱼᵀ.
// ωₖ are the dofs' world axes, oₗ the start of l's bone. Dofs on different
// branches give 0.
#include <Eigen/Core>
#include <vector>

#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

class CurvatureTerm {
 public:
  explicit CurvatureTerm(const Skeleton& s);

  // S (dofs × dofs, both triangles) at θ, with F = F(θ) (the kinematics' own) and
  // w of length 3·joints (joint 0's entries are ignored).
  void compute(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& F,
               const Eigen::Ref<const Eigen::VectorXd>& w, Eigen::Ref<Eigen::MatrixXd> S);

 private:
  const Skeleton& s_;
  std::vector<int> pairs_;  // (k, l) with k outer to or equal to l, flattened
  std::vector<Eigen::Matrix3d> R_, P_, A_;  // per bone: world rotation R_b, Σ pⱼwⱼᵀ, Mₗ − tr·I
  std::vector<Eigen::Vector3d> W_;          // per bone: Σ wⱼ below it
  Eigen::Matrix3Xd axes_;                   // per dof: world axis ω
};

}  // namespace posegeo::detail
