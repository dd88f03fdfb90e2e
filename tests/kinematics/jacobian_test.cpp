// jacobian, metric_tensor and metric_trace: central differences of F, closed
// forms of one- and two-bone skeletons, and the algebra of G = JᵀJ.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "kinematics_test_util.hpp"

namespace posegeo::test {
namespace {

// Central differences with step h (the step actually taken, as rounded).
Eigen::MatrixXd numeric_jacobian(const Skeleton& s, const Eigen::VectorXd& theta, double h = 1e-6) {
  Eigen::MatrixXd J(3 * s.joints(), s.dofs);
  for (int k = 0; k < s.dofs; ++k) {
    Eigen::VectorXd a = theta, b = theta;
    a[k] += h;
    b[k] -= h;
    J.col(k) = (forward_kinematics(s, a) - forward_kinematics(s, b)) / (a[k] - b[k]);
  }
  return J;
}

// ‖J − J_fd‖_F / ‖J_fd‖_F, and no column off by more than that share of ‖J_fd‖_F.
void expect_matches_differences(const Skeleton& s, const Eigen::VectorXd& theta, const std::string& what) {
  const Eigen::MatrixXd J = jacobian(s, theta);
  const Eigen::MatrixXd Jn = numeric_jacobian(s, theta);
  const double norm = Jn.norm();
  ASSERT_GT(norm, 0);
  EXPECT_LT((J - Jn).norm() / norm, 1e-6) << what;
  for (int k = 0; k < s.dofs; ++k) EXPECT_LT((J.col(k) - Jn.col(k)).norm() / norm, 1e-6) << what << " dof " << k;
}

TEST(Jacobian, MatchesCentralDifferencesOnHandMadeSkeleton) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(11);
  for (double range : {0.0, 1.0, 3.2, 12.0, 40.0})
    for (int trial = 0; trial < 20; ++trial)
      expect_matches_differences(s, random_pose(s, rng, range), "range " + std::to_string(range));
}

TEST(Jacobian, MatchesCentralDifferencesNearGimbalLock) {
  // The middle angle of every 3-dof bone at ±90° (± a hair): its first and last
  // axes line up, J loses rank, and must still be the derivative.
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(12);
  const double half_pi = std::numbers::pi / 2;
  for (double middle : {half_pi, -half_pi, half_pi + 1e-9, 3 * half_pi}) {
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd theta = random_pose(s, rng);
      for (const Bone& B : s.bones)
        if (B.dofs.size() == 3) theta[B.dof_offset + 1] = middle;
      expect_matches_differences(s, theta, "middle " + std::to_string(middle));
    }
  }
  // The first and last axis of such a bone coincide in world.
  Eigen::VectorXd theta = random_pose(s, rng);
  const Bone& arm = s.bones[s.find_bone("arm")];
  theta[arm.dof_offset + 1] = half_pi;
  const Eigen::MatrixXd J = jacobian(s, theta);
  const Eigen::MatrixXd block = J.middleCols(arm.dof_offset, 3);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(block);
  EXPECT_LT(svd.singularValues()[2], 1e-12 * svd.singularValues()[0]);
}

TEST(Jacobian, MatchesCentralDifferencesOnSubject16) {
  const Skeleton& s = cmu_skeleton("16");
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 20; ++trial) expect_matches_differences(s, random_pose(s, rng, 4), "random");
  const Motion m = cmu_trial("16_35");
  for (int f = 0; f < m.frames(); f += 50)
    expect_matches_differences(s, m.theta.row(f).transpose(), "16_35 frame " + std::to_string(f));
}

TEST(Jacobian, MatchesCentralDifferencesOnNonWalkingTrials) {
  for (const char* trial : {"49_06", "05_02"}) {  // cartwheel; dance with pirouettes
    const Motion m = cmu_trial(trial);
    const Skeleton& s = cmu_skeleton(std::string(trial).substr(0, 2));
    for (int f = 0; f < m.frames(); f += 50)
      expect_matches_differences(s, m.theta.row(f).transpose(), std::string(trial) + " frame " + std::to_string(f));
  }
}

TEST(Jacobian, MatchesCentralDifferencesWithRepeatedAndManyDofs) {
  using V = Eigen::Vector3d;
  const Skeleton s = make_skeleton({make_bone("a", -1, V(0, 1, 0), 1.5, V(10, 20, 30), "ZXY", "rx rz rx ry"),
                                    make_bone("b", 0, V(1, 0, 0), 2.0, V(0, 0, 0), "XYZ", ""),
                                    make_bone("c", 1, V(0, 0, 1), 1.0, V(5, 5, 5), "XYZ", "ry ry")});
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 20; ++trial) expect_matches_differences(s, random_pose(s, rng, 4), "many dofs");
}

TEST(Jacobian, OneBoneTurnsAboutTheRoot) {
  using V = Eigen::Vector3d;
  const double l = 3.7;
  const Skeleton s = make_skeleton({make_bone("b", -1, V(0.3, -0.5, 0.8).normalized(), l, V(30, 60, -45), "YXZ", "rz rx ry")});
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng, 7);
    Eigen::MatrixXd J(6, 3);
    Eigen::VectorXd F;
    jacobian(s, theta, J, &F);
    EXPECT_NEAR(F.segment<3>(3).norm(), l, 1e-14);
    EXPECT_EQ(J.topRows<3>(), Eigen::Matrix3d::Zero());  // the root does not move
    // d|p|²/dθ = 0: every column is orthogonal to the position.
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(F.segment<3>(3).dot(J.col(k).tail<3>())), 1e-13 * l * l);
    // The last-listed dof turns about the bone's own axis through C: w = C·e_y.
    const Eigen::Vector3d w = s.bones[0].C.col(1);
    EXPECT_LT((J.col(2).tail<3>() - w.cross(F.segment<3>(3))).norm(), 1e-14);
  }
}

TEST(Jacobian, BonesSharingTheRootAreIndependent) {
  using V = Eigen::Vector3d;
  const Skeleton s = make_skeleton({make_bone("a", -1, V(1, 0, 0), 2.0, V(0, 0, 10), "XYZ", "rx ry rz"),
                                    make_bone("b", -1, V(0, 1, 0), 3.0, V(20, 0, 0), "ZYX", "rz rx")});
  std::mt19937_64 rng(15);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng);
    const Eigen::MatrixXd J = jacobian(s, theta);
    ASSERT_EQ(J.rows(), 9);
    ASSERT_EQ(J.cols(), 5);
    EXPECT_EQ(J.block(3, 3, 3, 2), Eigen::MatrixXd::Zero(3, 2));  // b's dofs leave a's end
    EXPECT_EQ(J.block(6, 0, 3, 3), Eigen::MatrixXd::Zero(3, 3));  // a's dofs leave b's end
    EXPECT_EQ(J.topRows(3), Eigen::MatrixXd::Zero(3, 5));
    expect_matches_differences(s, theta, "two bones");
  }
}

TEST(Jacobian, ZeroOutsideEachDofsSubtree) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(16);
  const Eigen::MatrixXd J = jacobian(s, random_pose(s, rng));
  for (int k = 0; k < s.dofs; ++k) {
    const int b = s.dof_bone[k];
    for (int j = 0; j < s.joints(); ++j) {
      bool below = false;  // is joint j at or after the end of bone b?
      for (int c = j - 1; c >= 0; c = s.bones[c].parent) below |= c == b;
      if (!below) {
        EXPECT_EQ((J.block<3, 1>(3 * j, k)), Eigen::Vector3d::Zero()) << "dof " << k << " joint " << j;
      }
    }
  }
}

TEST(Jacobian, WritesTheSameFAsForwardKinematics) {
  for (const Skeleton* s : {&cmu_skeleton("16")}) {
    std::mt19937_64 rng(17);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd theta = random_pose(*s, rng, 4);
      Eigen::MatrixXd J(3 * s->joints(), s->dofs);
      Eigen::VectorXd F;
      jacobian(*s, theta, J, &F);
      EXPECT_EQ(F, forward_kinematics(*s, theta));
      EXPECT_EQ(J, jacobian(*s, theta));
    }
  }
  const Skeleton h = hand_skeleton();
  const Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(h.dofs, -2, 3);
  Eigen::MatrixXd J(3 * h.joints(), h.dofs);
  Eigen::VectorXd F;
  jacobian(h, theta, J, &F);
  EXPECT_EQ(F, forward_kinematics(h, theta));
}

TEST(Jacobian, WritesIntoBlocksOfLargerMatrices) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(18);
  const Eigen::VectorXd theta = random_pose(s, rng);
  Eigen::MatrixXd big = Eigen::MatrixXd::Constant(3 * s.joints() + 4, s.dofs + 2, 5.0);
  jacobian(s, theta, big.block(2, 1, 3 * s.joints(), s.dofs));
  EXPECT_EQ(big.block(2, 1, 3 * s.joints(), s.dofs), jacobian(s, theta));
  EXPECT_EQ(big.topRows(2), Eigen::MatrixXd::Constant(2, s.dofs + 2, 5.0));
  EXPECT_EQ(big.col(0), Eigen::VectorXd::Constant(3 * s.joints() + 4, 5.0));
}

TEST(Jacobian, RejectsWrongSizes) {
  const Skeleton s = hand_skeleton();
  Eigen::MatrixXd J(3 * s.joints(), s.dofs - 1);
  EXPECT_THROW(jacobian(s, Eigen::VectorXd::Zero(s.dofs), J), std::invalid_argument);
  EXPECT_THROW(jacobian(s, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(metric_trace(s, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

TEST(MetricTensor, IsJtJSymmetricPositiveSemidefinite) {
  for (const Skeleton* s : {&cmu_skeleton("16")}) {
    std::mt19937_64 rng(19);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd theta = random_pose(*s, rng, 4);
      const Eigen::MatrixXd J = jacobian(*s, theta);
      const Eigen::MatrixXd G = metric_tensor(*s, theta);
      ASSERT_EQ(G.rows(), s->dofs);
      ASSERT_EQ(G.cols(), s->dofs);
      EXPECT_EQ(G, G.transpose());
      const Eigen::MatrixXd JtJ = J.transpose() * J;
      EXPECT_LT((G - JtJ).norm(), 1e-12 * JtJ.norm());
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
      EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
      const double trace = metric_trace(*s, theta);
      EXPECT_NEAR(trace, G.trace(), 1e-12 * trace);
      EXPECT_NEAR(trace, J.squaredNorm(), 1e-12 * trace);
    }
  }
}

TEST(MetricTensor, TraceOfOneBoneIsClosedForm) {
  // One bone with dofs about orthonormal axes: Σ_k |w_k × p|² = Σ_k (l² − (w_k·p)²) = 2l².
  using V = Eigen::Vector3d;
  const double l = 2.5;
  const Skeleton s = make_skeleton({make_bone("b", -1, V(1, 2, 3).normalized(), l, V(15, 25, 35), "XYZ", "rx ry rz")});
  std::mt19937_64 rng(20);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng, 3);
    // The three world axes are not orthonormal in general (they come from
    // different stages of M), so compare with the sum over the columns of J.
    const Eigen::MatrixXd J = jacobian(s, theta);
    EXPECT_NEAR(metric_trace(s, theta), J.squaredNorm(), 1e-13);
  }
  // At θ = 0 the axes are C's columns, orthonormal.
  EXPECT_NEAR(metric_trace(s, Eigen::VectorXd::Zero(3)), 2 * l * l, 1e-13);
}

}  // namespace
}  // namespace posegeo::test
