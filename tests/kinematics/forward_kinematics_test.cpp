// forward_kinematics, forward_kinematics_global, bone_directions and
// forward_kinematics_batch against the literal formula of conventions.md.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <stdexcept>

#include "kinematics_test_util.hpp"

namespace posegeo::test {
namespace {

constexpr double kTol = 1e-12;  // relative to the skeleton's size (its F is O(10))

// Largest joint distance between two F's, over the largest |F| entry.
double rel_err(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return max_abs(a - b) / std::max(1.0, max_abs(b));
}

TEST(ForwardKinematics, MatchesReferenceOnHandMadeSkeleton) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(1);
  // Angles inside ±180°, far beyond it, and large enough for the slow sin/cos path.
  for (double range : {0.0, 0.3, 3.2, 40.0, 1e4, 1e7}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd theta = random_pose(s, rng, range);
      const Eigen::VectorXd F = forward_kinematics(s, theta);
      const RefPose ref = reference_fk(s, theta);
      ASSERT_LT(rel_err(F, ref.F), kTol) << "range " << range;
    }
  }
}

TEST(ForwardKinematics, RestPoseIsTheChainOfDirections) {
  const Skeleton s = hand_skeleton();
  const Eigen::VectorXd F = forward_kinematics(s, Eigen::VectorXd::Zero(s.dofs));
  for (int b = 0; b < s.num_bones(); ++b) {
    const Bone& B = s.bones[b];
    const Eigen::Vector3d expect = F.segment<3>(3 * (B.parent + 1)) + B.length * B.direction;
    EXPECT_LT((F.segment<3>(3 * (b + 1)) - expect).norm(), 1e-13) << B.name;
  }
  EXPECT_EQ(F.head<3>(), Eigen::Vector3d::Zero());
}

TEST(ForwardKinematics, DofOrderFirstListedAppliedFirst) {
  // One bone, "rz rx": M = Rx(b)·Rz(a); "rx rz": M = Rz(b)·Rx(a).
  using V = Eigen::Vector3d;
  for (const char* dofs : {"rz rx", "rx rz"}) {
    const Skeleton s = make_skeleton({make_bone("b", -1, V(1, 0, 0), 2.0, V(0, 0, 0), "XYZ", dofs)});
    const Eigen::Vector2d theta(0.7, -1.1);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(std::string(dofs) == "rz rx" ? theta[0] : theta[1], V::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(std::string(dofs) == "rz rx" ? theta[1] : theta[0], V::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d M = std::string(dofs) == "rz rx" ? Eigen::Matrix3d(Rx * Rz) : Eigen::Matrix3d(Rz * Rx);
    const Eigen::VectorXd F = forward_kinematics(s, theta);
    EXPECT_LT((F.segment<3>(3) - 2.0 * M * V(1, 0, 0)).norm(), 1e-15) << dofs;
  }
}

TEST(ForwardKinematics, AxisLineTurnsTheDofAxes) {
  // axis 0 0 90 XYZ: C = Rz(90°), so rx turns about world y.
  using V = Eigen::Vector3d;
  const Skeleton s = make_skeleton({make_bone("b", -1, V(0, 0, 1), 3.0, V(0, 0, 90), "XYZ", "rx")});
  const double a = 0.4;
  const Eigen::VectorXd F = forward_kinematics(s, Eigen::VectorXd::Constant(1, a));
  const V expect = 3.0 * (Eigen::AngleAxisd(a, V::UnitY()) * V(0, 0, 1));
  EXPECT_LT((F.segment<3>(3) - expect).norm(), 1e-15);
}

TEST(ForwardKinematics, DirectionIsNotRenormalised) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(2);
  const int foot = s.find_bone("foot");
  const Bone& B = s.bones[foot];
  ASSERT_GT(std::abs(B.direction.norm() - 1), 1e-3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd F = forward_kinematics(s, random_pose(s, rng));
    const double len = (F.segment<3>(3 * (foot + 1)) - F.segment<3>(3 * (B.parent + 1))).norm();
    EXPECT_NEAR(len, B.length * B.direction.norm(), 1e-13);
  }
}

TEST(ForwardKinematics, OneBoneMovesOnASphere) {
  using V = Eigen::Vector3d;
  const Skeleton s = make_skeleton({make_bone("b", -1, V(0.2, 0.3, -0.9).normalized(), 4.5, V(20, -40, 60), "ZXY", "ry rx rz")});
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd F = forward_kinematics(s, random_pose(s, rng, 10));
    EXPECT_NEAR(F.segment<3>(3).norm(), 4.5, 1e-14);
  }
}

TEST(ForwardKinematics, MatchesReferenceOnSubject16) {
  const Skeleton& s = cmu_skeleton("16");
  ASSERT_EQ(s.joints(), 31);
  ASSERT_EQ(s.dofs, 56);
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng, trial < 100 ? 3.2 : 30);
    ASSERT_LT(rel_err(forward_kinematics(s, theta), reference_fk(s, theta).F), kTol);
  }
  const Motion m = cmu_trial("16_35");
  for (int f = 0; f < m.frames(); f += 5) {
    const Eigen::VectorXd theta = m.theta.row(f).transpose();
    ASSERT_LT(rel_err(forward_kinematics(s, theta), reference_fk(s, theta).F), kTol) << "frame " << f;
  }
}

TEST(ForwardKinematics, GlobalIsTheRootMotionComposedByHand) {
  Skeleton s = hand_skeleton();
  // A root with its own axis and a channel order other than the default.
  s.root.order = {3, 5, 0, 4, 1, 2};  // RX RZ TX RY TY TZ
  s.root.axis_order = axes_of("ZXY");
  s.root.orientation = Eigen::Vector3d(10, -25, 40) * kDeg;
  s.finalize();
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng);
    Vector6d root;
    root << 3.0, -1.5, 20.0, 0.3, -2.0, 1.2;
    using A = Eigen::AngleAxisd;
    using V = Eigen::Vector3d;
    // Channels RX, RZ, RY in that order: M = Ry·Rz·Rx.
    const Eigen::Matrix3d M = (A(root[4], V::UnitY()) * A(root[5], V::UnitZ()) * A(root[3], V::UnitX())).toRotationMatrix();
    const Eigen::Matrix3d C = ref_rotation(s.root.axis_order, s.root.orientation.data());
    const Eigen::Matrix3d R = C * M * C.transpose();
    const RefPose ref = reference_fk(s, theta, R, root.head<3>());
    EXPECT_LT(rel_err(forward_kinematics_global(s, theta, root), ref.F), 1e-12);
    // And it is the pose-only F moved rigidly.
    const Eigen::VectorXd F = forward_kinematics(s, theta);
    const Eigen::VectorXd G = forward_kinematics_global(s, theta, root);
    for (int j = 0; j < s.joints(); ++j)
      EXPECT_LT((G.segment<3>(3 * j) - (root.head<3>() + R * F.segment<3>(3 * j))).norm(), 1e-12);
  }
  // Zero root channels and orientation: the global F is the pose-only one.
  s.root.orientation.setZero();
  s.finalize();
  const Eigen::VectorXd theta = random_pose(s, rng);
  EXPECT_LT(rel_err(forward_kinematics_global(s, theta, Vector6d::Zero()), forward_kinematics(s, theta)), 1e-15);
}

TEST(BoneDirections, AreWorldRotationsOfTheRestDirections) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(6);
  Eigen::Matrix3Xd u(3, s.num_bones());
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng, 5);
    bone_directions(s, theta, u);
    const RefPose ref = reference_fk(s, theta);
    for (int b = 0; b < s.num_bones(); ++b) {
      const Bone& B = s.bones[b];
      EXPECT_LT((u.col(b) - ref.R[b] * B.direction).norm(), 1e-14) << B.name;
      if (B.length > 0) {
        const Eigen::Vector3d seg = ref.F.segment<3>(3 * (b + 1)) - ref.F.segment<3>(3 * (B.parent + 1));
        EXPECT_LT((u.col(b) - seg / B.length).norm(), 1e-13) << B.name;
      }
    }
  }
}

void expect_batch_equals_single(const Skeleton& s) {
  std::mt19937_64 rng(7);
  for (int poses : {0, 1, 5, 8, 9, 23, 64}) {
    RowMatrixXd thetas(poses, s.dofs);
    for (int p = 0; p < poses; ++p) thetas.row(p) = random_pose(s, rng, p % 3 == 0 ? 100 : 3).transpose();
    if (poses > 2) thetas(1, 0) = 3e6;  // one angle on the slow sin/cos path
    RowMatrixXd out(poses, 3 * s.joints());
    forward_kinematics_batch(s, thetas, out);
    for (int p = 0; p < poses; ++p) {
      const Eigen::VectorXd F = forward_kinematics(s, thetas.row(p).transpose());
      for (int e = 0; e < F.size(); ++e) ASSERT_EQ(out(p, e), F[e]) << "pose " << p << " entry " << e;
    }
  }
}

TEST(ForwardKinematicsBatch, EqualsSinglePoseBitForBit) {
  expect_batch_equals_single(hand_skeleton());
  expect_batch_equals_single(cmu_skeleton("16"));
}

TEST(ForwardKinematicsBatch, TakesBlocksOfLargerMatrices) {
  const Skeleton s = hand_skeleton();
  std::mt19937_64 rng(8);
  RowMatrixXd big(20, s.dofs + 4);
  for (int p = 0; p < 20; ++p) big.row(p) << random_pose(s, rng).transpose(), 1, 2, 3, 4;
  RowMatrixXd out_big = RowMatrixXd::Constant(20, 3 * s.joints() + 2, -7.0);
  forward_kinematics_batch(s, big.block(3, 2, 11, s.dofs), out_big.block(4, 1, 11, 3 * s.joints()));
  for (int p = 0; p < 11; ++p) {
    const Eigen::VectorXd F = forward_kinematics(s, big.row(3 + p).segment(2, s.dofs).transpose());
    EXPECT_EQ(out_big.row(4 + p).segment(1, 3 * s.joints()).transpose(), F);
    EXPECT_EQ(out_big(4 + p, 0), -7.0);
    EXPECT_EQ(out_big(4 + p, 3 * s.joints() + 1), -7.0);
  }
  EXPECT_EQ(out_big.row(3), RowMatrixXd::Constant(1, 3 * s.joints() + 2, -7.0));
  EXPECT_EQ(out_big.row(15), RowMatrixXd::Constant(1, 3 * s.joints() + 2, -7.0));
}

// Not in ASF files, but representable: a bone with a dof listed twice and four
// dofs in all, and a chain without any dofs.
Skeleton many_dofs_skeleton() {
  using V = Eigen::Vector3d;
  return make_skeleton({make_bone("a", -1, V(0, 1, 0), 1.5, V(10, 20, 30), "ZXY", "rx rz rx ry"),
                        make_bone("b", 0, V(1, 0, 0), 2.0, V(0, 0, 0), "XYZ", ""),
                        make_bone("c", 1, V(0, 0, 1), 1.0, V(5, 5, 5), "XYZ", "ry ry"),
                        make_bone("d", -1, V(0, 0, -1), 0.7, V(1, 2, 3), "YXZ", "")});
}

TEST(ForwardKinematics, RepeatedAndManyDofs) {
  const Skeleton s = many_dofs_skeleton();
  ASSERT_EQ(s.dofs, 6);
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd theta = random_pose(s, rng, 4);
    EXPECT_LT(rel_err(forward_kinematics(s, theta), reference_fk(s, theta).F), kTol);
  }
  expect_batch_equals_single(s);
}

TEST(ForwardKinematics, RejectsWrongSizes) {
  const Skeleton s = hand_skeleton();
  Eigen::VectorXd F(3 * s.joints());
  EXPECT_THROW(forward_kinematics(s, Eigen::VectorXd::Zero(s.dofs + 1), F), std::invalid_argument);
  Eigen::VectorXd small(3);
  EXPECT_THROW(forward_kinematics(s, Eigen::VectorXd::Zero(s.dofs), small), std::invalid_argument);
  RowMatrixXd thetas(2, s.dofs), out(3, 3 * s.joints());
  EXPECT_THROW(forward_kinematics_batch(s, thetas, out), std::invalid_argument);
  Eigen::Matrix3Xd u(3, 2);
  EXPECT_THROW(bone_directions(s, Eigen::VectorXd::Zero(s.dofs), u), std::invalid_argument);
}

TEST(ForwardKinematics, NonFiniteAnglesGiveNonFiniteJointsOnly) {
  // No crash and no garbage elsewhere: bones above the bad dof stay exact.
  const Skeleton s = hand_skeleton();
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(s.dofs);
  const int head = s.find_bone("head");
  theta[s.bones[head].dof_offset] = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd F = forward_kinematics(s, theta);
  EXPECT_FALSE(F.segment<3>(3 * (head + 1)).allFinite());
  const RefPose ref = reference_fk(s, Eigen::VectorXd::Zero(s.dofs));
  for (int b = 0; b < s.num_bones(); ++b)
    if (b != head) {
      EXPECT_LT((F.segment<3>(3 * (b + 1)) - ref.F.segment<3>(3 * (b + 1))).norm(), 1e-13);
    }
}

}  // namespace
}  // namespace posegeo::test
