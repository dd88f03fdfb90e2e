// BVH as a kinematic model: the Skeleton that bvh_skeleton() builds from a real
// BVH file gives the file's own joint positions (BvhMotion::positions, a
// separate matrix-product evaluation of the hierarchy), its Jacobian matches
// central differences, the batch equals the single-pose pass bit for bit, and
// bone directions are the segments' directions.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "posegeo/error.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/kinematics.hpp"

namespace posegeo {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> real_files() {
  std::vector<std::string> files;
  for (const char* f : {"threejs_pirouette.bvh", "mixamo_freebvh.bvh", "mocapbank_walk.bvh",
                        "pymo_meredith_walk.bvh", "six_channel_constant.bvh"})
    files.push_back((fs::path(POSEGEO_TEST_DATA) / "bvh" / f).string());
  return files;
}

double scale(const Eigen::VectorXd& F) { return std::max(1.0, F.cwiseAbs().maxCoeff()); }

TEST(BvhModel, GlobalFkIsTheFilesOwnJointPositions) {
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    ASSERT_EQ(s.joints(), bvh.num_joints()) << path;
    ASSERT_EQ(s.dofs, bvh.rotation_dofs()) << path;
    for (int f = 0; f < bvh.frames(); f += std::max(1, bvh.frames() / 7)) {
      const auto P = bvh.positions(f);
      const Eigen::VectorXd F =
          forward_kinematics_global(s, m.theta.row(f).transpose(), m.root.row(f).transpose());
      const Eigen::Map<const Eigen::VectorXd> ref(P.data(), P.size());
      EXPECT_LT((F - ref).cwiseAbs().maxCoeff() / scale(ref), 1e-12) << path << " frame " << f;
    }
  }
}

TEST(BvhModel, PoseOnlyIsTheGlobalPoseWithTheRootRemoved) {
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    const int f = bvh.frames() - 1;
    const Eigen::VectorXd G = forward_kinematics_global(s, m.theta.row(f).transpose(), m.root.row(f).transpose());
    const Eigen::VectorXd F = forward_kinematics(s, m.theta.row(f).transpose());
    // G = p + R·F for one rigid motion (p, R): the root's position, and R from
    // the least-squares fit of the two point sets (Kabsch).
    const int n = s.joints();
    Eigen::Matrix3Xd A(3, n), B(3, n);
    for (int j = 0; j < n; ++j) {
      A.col(j) = F.segment<3>(3 * j);
      B.col(j) = G.segment<3>(3 * j) - G.head<3>();
    }
    EXPECT_EQ(F.head<3>().norm(), 0.0) << path;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(B * A.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
    if (R.determinant() < 0) {
      Eigen::Matrix3d U = svd.matrixU();
      U.col(2) *= -1;
      R = U * svd.matrixV().transpose();
    }
    EXPECT_LT((R * A - B).cwiseAbs().maxCoeff() / scale(G), 1e-9) << path;
  }
}

TEST(BvhModel, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    Eigen::VectorXd theta = m.theta.row(0).transpose();
    for (int k = 0; k < theta.size(); ++k) theta[k] += u(rng);
    Eigen::VectorXd F;
    Eigen::MatrixXd J(3 * s.joints(), s.dofs);
    jacobian(s, theta, J, &F);
    const double h = 1e-6;
    double worst = 0;
    for (int k = 0; k < s.dofs; ++k) {
      Eigen::VectorXd a = theta, b = theta;
      a[k] += h;
      b[k] -= h;
      const Eigen::VectorXd d = (forward_kinematics(s, a) - forward_kinematics(s, b)) / (2 * h);
      worst = std::max(worst, (d - J.col(k)).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst / scale(F), 1e-7) << path;
    EXPECT_EQ((F - forward_kinematics(s, theta)).cwiseAbs().maxCoeff(), 0.0) << path;
  }
}

TEST(BvhModel, BatchEqualsSinglePoseBitForBit) {
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    RowMatrixXd out(m.frames(), 3 * s.joints());
    forward_kinematics_batch(s, m.theta, out);
    for (int f = 0; f < m.frames(); ++f)
      ASSERT_EQ((out.row(f).transpose() - forward_kinematics(s, m.theta.row(f).transpose())).cwiseAbs().maxCoeff(),
                0.0)
          << path << " frame " << f;
  }
}

TEST(BvhModel, BoneDirectionsAreTheSegmentsFromTheParentJoint) {
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    const Eigen::VectorXd theta = m.theta.row(m.frames() / 2).transpose();
    const Eigen::VectorXd F = forward_kinematics(s, theta);
    Eigen::Matrix3Xd u(3, s.num_bones());
    bone_directions(s, theta, u);
    for (int b = 0; b < s.num_bones(); ++b) {
      const Eigen::Vector3d seg = F.segment<3>(3 * (b + 1)) - F.segment<3>(3 * (s.bones[b].parent + 1));
      if (s.bones[b].length == 0) continue;
      EXPECT_NEAR(seg.norm(), s.bones[b].length, 1e-9 * scale(F)) << path << " " << s.bones[b].name;
      EXPECT_LT((u.col(b) - seg / seg.norm()).norm(), 1e-9) << path << " " << s.bones[b].name;
    }
  }
}

TEST(BvhModel, ConstantPositionChannelsJoinTheOffsetAndVaryingOnesAreRefused) {
  const BvhMotion c = read_bvh((fs::path(POSEGEO_TEST_DATA) / "bvh" / "six_channel_constant.bvh").string());
  const Skeleton s = bvh_skeleton(c);
  for (std::size_t j = 1; j < c.joints.size(); ++j) {
    Eigen::Vector3d extra = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < c.joints[j].channels.size(); ++k) {
      const int ch = static_cast<int>(c.joints[j].channels[k]);
      if (ch < 3) extra[ch] = c.values(0, c.joints[j].channel_offset + static_cast<Eigen::Index>(k));
    }
    EXPECT_EQ((s.bones[j - 1].offset - (c.joints[j].offset + extra)).norm(), 0.0) << c.joints[j].name;
  }
  const BvhMotion v = read_bvh((fs::path(POSEGEO_TEST_DATA) / "bvh" / "six_channel_varying.bvh").string());
  try {
    bvh_skeleton(v);
    FAIL() << "a varying non-root position channel was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("RightKnee"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Yposition"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
}

TEST(BvhModel, WrittenBackKeepsTheRigAndThePositions) {
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    const BvhMotion again = parse_bvh(format_bvh(make_bvh(m, s)), "again");
    ASSERT_EQ(again.num_joints(), bvh.num_joints()) << path;
    for (int j = 0; j < bvh.num_joints(); ++j) {
      EXPECT_EQ(again.joints[j].name, bvh.joints[j].name);
      EXPECT_EQ(again.joints[j].parent, bvh.joints[j].parent);
      EXPECT_EQ(again.joints[j].channels, bvh.joints[j].channels) << bvh.joints[j].name;
      EXPECT_LT((again.joints[j].offset - bvh.joints[j].offset).norm(), 1e-12);
    }
    for (int f = 0; f < bvh.frames(); f += std::max(1, bvh.frames() / 5)) {
      const auto P = bvh.positions(f), Q = again.positions(f);
      EXPECT_LT((P - Q).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, P.cwiseAbs().maxCoeff())) << path;
    }
  }
}

}  // namespace
}  // namespace posegeo
