#pragma once
// Forward kinematics F(θ), its analytic Jacobian J = ∂F/∂θ and the metric tensor
// G = JᵀJ (conventions.md). Free functions over the const Skeleton; no allocation
// per call in the Ref-output overloads.
//
// F stacks the 3-D positions of every joint: joint 0 is the root, joint b+1 the
// end of bone b, so F.segment<3>(3*j) is joint j (length 3·joints).
#include <Eigen/Core>

#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Pose-only F(θ): root at the origin, identity root orientation.
void forward_kinematics(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
                        Eigen::Ref<Eigen::VectorXd> F);
Eigen::VectorXd forward_kinematics(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta);

// Global F: root channels TX TY TZ RX RY RZ (radians), composed in the root's order.
Eigen::VectorXd forward_kinematics_global(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
                                          const Vector6d& root);

// World direction u_b = R_b·d_b of every bone (3 × bones), pose-only.
void bone_directions(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
                     Eigen::Ref<Eigen::Matrix3Xd> u);

// J = ∂F/∂θ (3·joints × dofs); also writes F when F is non-null (one pass).
void jacobian(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta,
              Eigen::Ref<Eigen::MatrixXd> J, Eigen::VectorXd* F = nullptr);
Eigen::MatrixXd jacobian(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta);

// G(θ) = JᵀJ (dofs × dofs) and its trace.
Eigen::MatrixXd metric_tensor(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta);
double metric_trace(const Skeleton& s, const Eigen::Ref<const Eigen::VectorXd>& theta);

// F of many poses: `thetas` is poses × dofs, `out` poses × 3·joints (row-major).
void forward_kinematics_batch(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas,
                              Eigen::Ref<RowMatrixXd> out);

}  // namespace posegeo
