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

#include "posegeo/core/error.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> real_files() {
  std::vector<std::string> files;
  for (const char* f : {"threejs_pirouette.bvh", "mixamo_freebvh.bvh", "mocapbank_walk.bvh",
                        "pymo_meredith_walk.bvh", "six_channel_constant.bvh", "bandai_namco_bow_active.bvh"})
    files.push_back((fs::path(POSEGEO_TEST_DATA) / "bvh" / f).string());
  return files;
}

double scale(const Eigen::VectorXd& F) { return std::max(1.0, F.cwiseAbs().maxCoeff()); }

TEST(BvhModel, GlobalFkIsTheFilesOwnJointPositions) {
  for (const std::string& path : real_files()) {
    const BvhMotion bvh = read_bvh(path);
    const Skeleton s = bvh_skeleton(bvh);
    const Motion m = bvh_motion(bvh, s);
    // The model's joints are the file's from the root on (the frame joints above it are no points).
    const int r = bvh_root_joint(bvh);
    ASSERT_EQ(s.joints(), bvh.num_joints() - r) << path;
    int frame_dofs = 0;
    for (int j = 1; j <= r; ++j)
      for (BvhChannel c : bvh.joints[j].channels) frame_dofs += static_cast<int>(c) >= 3;
    ASSERT_EQ(s.dofs, bvh.rotation_dofs() - frame_dofs) << path;
    for (int f = 0; f < bvh.frames(); f += std::max(1, bvh.frames() / 7)) {
      const auto all = bvh.positions(f);
      const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> P = all.bottomRows(all.rows() - r);
      const Eigen::VectorXd F =
          forward_kinematics_global(s, m.theta.row(f).transpose(), m.root.row(f).transpose());
      // Every joint of the file, the coincident ones too, is at its point of F.
      const Eigen::Map<const Eigen::VectorXd> ref(P.data(), P.size());
      double worst = 0;
      for (int j = 0; j < s.joints(); ++j)
        worst = std::max(worst, (F.segment<3>(3 * s.joint_point[j]) - ref.segment<3>(3 * j)).cwiseAbs().maxCoeff());
      EXPECT_LT(worst / scale(ref), 1e-12) << path << " frame " << f;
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
    const int n = s.points();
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
    Eigen::MatrixXd J(3 * s.points(), s.dofs);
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
    RowMatrixXd out(m.frames(), 3 * s.points());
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
      const Eigen::Vector3d seg =
          F.segment<3>(3 * s.joint_point[b + 1]) - F.segment<3>(3 * s.joint_point[s.bones[b].parent + 1]);
      if (s.bones[b].length == 0) continue;
      EXPECT_NEAR(seg.norm(), s.bones[b].length, 1e-9 * scale(F)) << path << " " << s.bones[b].name;
      EXPECT_LT((u.col(b) - seg / seg.norm()).norm(), 1e-9) << path << " " << s.bones[b].name;
    }
  }
}

std::string data(const char* name) { return (fs::path(POSEGEO_TEST_DATA) / "bvh" / name).string(); }

TEST(BvhModel, FHasEachDistinctPlaceOnce) {
  // Spine at OFFSET 0 (it turns, but sits on Hips), Neck's End Site at OFFSET 0, and LArm
  // at Neck's OFFSET under the same Chest: three joints where earlier ones are.
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "JOINT Spine\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "JOINT Chest\n{\nOFFSET 0 2 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "JOINT Neck\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 0 0\n}\n}\n"
      "JOINT LArm\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n}\n}\n"
      "JOINT Leg\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 -2 0\n}\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n"
      "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "1 2 3 10 20 30 40 -50 60 -70 80 15 25 -35 45 55 65 75 -85 95 5\n";
  const BvhMotion bvh = parse_bvh(text, "points.bvh");
  const Skeleton s = bvh_skeleton(bvh);
  const Motion m = bvh_motion(bvh, s);
  ASSERT_EQ(s.joints(), 9);
  EXPECT_EQ(s.point_joints, (std::vector<int>{0, 2, 3, 6, 7, 8}));
  EXPECT_EQ(s.joint_point, (std::vector<int>{0, 0, 1, 2, 2, 2, 3, 4, 5}));
  EXPECT_EQ(s.point_names(), (std::vector<std::string>{"Hips", "Chest", "Neck", s.joint_names()[6], "Leg",
                                                       s.joint_names()[8]}));
  // Spheres: one per segment of its own (Chest's segment is Neck's, not LArm's too).
  EXPECT_EQ(s.sphere_lengths, (std::vector<double>{0, 2, 1, 0, 0, 1, 1, 2}));
  // By evaluation, in the file's own reading: every joint is at its point, and the
  // points are distinct (Spine's turn moves Chest, though Spine sits on Hips).
  const auto P = bvh.positions(1);
  const Eigen::VectorXd F = forward_kinematics_global(s, m.theta.row(1).transpose(), m.root.row(1).transpose());
  ASSERT_EQ(F.size(), 3 * 6);
  for (int j = 0; j < s.joints(); ++j)
    EXPECT_LT((F.segment<3>(3 * s.joint_point[j]) - P.row(j).transpose()).norm(), 1e-12) << j;
  for (int a = 0; a < s.points(); ++a)
    for (int b = 0; b < a; ++b) EXPECT_GT((F.segment<3>(3 * a) - F.segment<3>(3 * b)).norm(), 0.1) << a << " " << b;
}

TEST(BvhModel, AsfModelsKeepOnePointPerJoint) {
  const Skeleton s = read_asf((fs::path(POSEGEO_TEST_DATA) / "mini.asf").string());
  ASSERT_EQ(s.points(), s.joints());
  for (int j = 0; j < s.joints(); ++j) EXPECT_EQ(s.point_joints[j], j);
  for (int b = 0; b < s.num_bones(); ++b) EXPECT_EQ(s.sphere_lengths[b], s.bones[b].length);
}

TEST(BvhModel, ConstantPositionChannelsReplaceTheOffsetAndVaryingOnesAreRefused) {
  // Blender's reading: a position channel's (constant) value in place of OFFSET on its axis.
  const BvhMotion c = read_bvh(data("six_channel_constant.bvh"));
  const Skeleton s = bvh_skeleton(c);
  int replaced = 0;
  for (std::size_t j = 1; j < c.joints.size(); ++j) {
    Eigen::Vector3d want = c.joints[j].offset;
    for (std::size_t k = 0; k < c.joints[j].channels.size(); ++k) {
      const int ch = static_cast<int>(c.joints[j].channels[k]);
      if (ch < 3) {
        want[ch] = c.values(0, c.joints[j].channel_offset + static_cast<Eigen::Index>(k));
        ++replaced;
      }
    }
    EXPECT_EQ((s.bones[j - 1].offset - want).norm(), 0.0) << c.joints[j].name;
    EXPECT_EQ(s.bones[j - 1].length, want.norm()) << c.joints[j].name;
  }
  EXPECT_EQ(replaced, 6);  // LeftElbow's and RightKnee's three each
  const BvhMotion v = read_bvh(data("six_channel_varying.bvh"));
  try {
    bvh_skeleton(v);
    FAIL() << "a varying non-root position channel was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("RightKnee"), std::string::npos) << what;
    EXPECT_NE(what.find("Yposition"), std::string::npos) << what;
    EXPECT_NE(what.find("--position-channels ignore"), std::string::npos) << what;
    EXPECT_GT(e.line(), 0);
  }
  // Ignored: rotations only, RightKnee placed by its first frame's channels.
  const Skeleton ig = bvh_skeleton(v, {.ignore_positions = true});
  const int knee = ig.find_bone("RightKnee");
  ASSERT_GE(knee, 0);
  const BvhJoint& kj = v.joints[knee + 1];
  ASSERT_EQ(kj.name, "RightKnee");
  for (int a = 0; a < 3; ++a)  // its position channels are the last three (make_six_channel.py)
    EXPECT_EQ(ig.bones[knee].offset[a], v.values(0, kj.channel_offset + 3 + a));
  EXPECT_EQ(ig.dofs, s.dofs);
}

TEST(BvhModel, StaticTopJointIsTheFrameAndNoiseIsPlacement) {
  // Bandai-Namco: joint_Root holds still above a moving Hips; every joint has six
  // channels, the non-root ones repeating OFFSET with ~1e-12 of noise.
  const BvhMotion b = read_bvh(data("bandai_namco_bow_active.bvh"));
  EXPECT_EQ(bvh_root_joint(b), 1);
  const Skeleton s = bvh_skeleton(b);
  EXPECT_EQ(s.root.name, "Hips");
  ASSERT_EQ(s.root.bvh_frame.size(), 1u);
  EXPECT_EQ(s.root.bvh_frame[0].name, "joint_Root");
  EXPECT_EQ(s.joints(), b.num_joints() - 1);
  EXPECT_EQ(s.dofs, 3 * (b.num_joints() - 2 - 5));  // all but joint_Root, Hips and the 5 End Sites
  // Bones as long as their OFFSETs: the channels repeat them (to ~1e-5, lengths to ~1e-11).
  for (std::size_t j = 2; j < b.joints.size(); ++j) {
    const Bone& bone = s.bones[j - 2];
    ASSERT_EQ(bone.name, b.joints[j].name);
    EXPECT_NEAR(bone.length, b.joints[j].offset.norm(), 1e-9 * std::max(1.0, bone.length)) << bone.name;
  }
  // The first frame's extent: the height the tolerance is relative to.
  const auto P = b.positions(0);
  double h = 0;
  for (int a = 0; a < 3; ++a) h = std::max(h, P.col(a).maxCoeff() - P.col(a).minCoeff());
  EXPECT_EQ(bvh_height(b), h);
  EXPECT_GT(h, 100.0);
  // With no tolerance the noise is motion: exit 3 naming the joint and the way past it.
  try {
    bvh_skeleton(b, {.position_tolerance = 0});
    FAIL() << "1e-12 of noise passed a tolerance of 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--position-channels ignore"), std::string::npos) << e.what();
  }
}

TEST(BvhModel, RootRuleByHand) {
  // top holds still; hips moves: hips is the root, top the frame (its translation (7, 0, 0)
  // and hips' channels in place of its OFFSET).
  const std::string two =
      "HIERARCHY\nROOT top\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zrotation\n"
      "JOINT hips\n{\nOFFSET 0 5 0\nCHANNELS 4 Xposition Yposition Zposition Zrotation\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n"
      "7 0 0 0 2 0 0\n7 0 0 1 2 0 90\n";
  const BvhMotion b = parse_bvh(two, "two.bvh");
  const Skeleton s = bvh_skeleton(b);
  EXPECT_EQ(s.root.name, "hips");
  EXPECT_EQ(s.joints(), 2);
  EXPECT_EQ(s.dofs, 0);
  EXPECT_EQ(s.root.offset, Eigen::Vector3d(7, 0, 0));
  const Motion m = bvh_motion(b, s);
  const Eigen::VectorXd G = forward_kinematics_global(s, m.theta.row(1).transpose(), m.root.row(1).transpose());
  EXPECT_LT((G - (Eigen::VectorXd(6) << 8, 2, 0, 7, 2, 0).finished()).cwiseAbs().maxCoeff(), 1e-15);
  // One frame: nothing moves, the top joint is the root.
  const BvhMotion one = parse_bvh(two.substr(0, two.find("Frames:")) + "Frames: 1\nFrame Time: 0.1\n7 0 0 0 2 0 0\n",
                                  "one.bvh");
  EXPECT_EQ(bvh_root_joint(one), 0);
  EXPECT_EQ(bvh_skeleton(one).root.name, "top");
  // A frame joint turned by a constant rotation: refused, naming it (not silently unturned).
  std::string turned = two;
  const std::string still = "7 0 0 0 2 0 0\n7 0 0 1 2 0 90";
  turned.replace(turned.find(still), still.size(), "7 0 30 0 2 0 0\n7 0 30 1 2 0 90");
  try {
    bvh_skeleton(parse_bvh(turned, "turned.bvh"));
    FAIL() << "a turned frame joint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'top'"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 3);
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
    // And it reads back as the same model: the same root, frame joints and placements.
    const Skeleton t = bvh_skeleton(again);
    EXPECT_EQ(t.root.name, s.root.name) << path;
    ASSERT_EQ(t.root.bvh_frame.size(), s.root.bvh_frame.size()) << path;
    for (std::size_t k = 0; k < s.root.bvh_frame.size(); ++k) {
      EXPECT_EQ(t.root.bvh_frame[k].name, s.root.bvh_frame[k].name);
      EXPECT_EQ(t.root.bvh_frame[k].values, s.root.bvh_frame[k].values);
    }
    EXPECT_EQ(t.root.offset, s.root.offset) << path;
    ASSERT_EQ(t.num_bones(), s.num_bones()) << path;
    for (int i = 0; i < s.num_bones(); ++i) {
      EXPECT_EQ(t.bones[i].offset, s.bones[i].offset) << path << " " << s.bones[i].name;
      EXPECT_EQ(t.bones[i].parent, s.bones[i].parent);
    }
  }
}

}  // namespace
}  // namespace posegeo
