// BVH reader/writer: a hand-written file against positions worked out by hand,
// and ASF+AMC -> BVH -> text -> read_bvh against a reference ASF FK.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "reference_fk.hpp"

namespace posegeo {
namespace {

const std::string kData = POSEGEO_TEST_DATA;

TEST(Bvh, MiniStructure) {
  const BvhMotion b = read_bvh(kData + "/mini.bvh");
  ASSERT_EQ(b.num_joints(), 5);
  EXPECT_EQ(b.joints[0].name, "hips");
  EXPECT_EQ(b.joints[2].name, "spine_end");
  EXPECT_TRUE(b.joints[2].end_site);
  EXPECT_EQ(b.joints[3].parent, 0);
  EXPECT_EQ(b.joints[4].parent, 3);
  EXPECT_EQ(b.channels, 11);
  EXPECT_EQ(b.joints[3].channel_offset, 9);
  EXPECT_EQ(b.joints[3].channels, (std::vector<BvhChannel>{BvhChannel::Zrotation, BvhChannel::Xposition}));
  EXPECT_EQ(b.frames(), 2);
  EXPECT_DOUBLE_EQ(b.fps(), 25.0);
  EXPECT_EQ(b.rotation_dofs(), 4);  // spine 3 + leg 1 (root excluded)
  EXPECT_EQ(b.values(1, 10), 0.5);
}

TEST(Bvh, MiniPositionsByHand) {
  const BvhMotion b = read_bvh(kData + "/mini.bvh");
  auto p = b.positions(0);
  // The leg's Xposition channel is its x in place of OFFSET's 1 (Blender's reading).
  const double rest[5][3] = {{0, 0, 0}, {0, 1, 0}, {0, 3, 0}, {0, 0, 0}, {0, -3, 0}};
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p(j, k), rest[j][k], 1e-15);
  // Frame 2: root at (10,20,30) turned 90° about z; spine another 90° about z;
  // leg at 0.5 along the root's x (turned to +y) and turned 90° about z.
  p = b.positions(1);
  const double moved[5][3] = {{10, 20, 30}, {9, 20, 30}, {9, 18, 30}, {10, 20.5, 30}, {10, 23.5, 30}};
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p(j, k), moved[j][k], 1e-13) << j << "," << k;
  EXPECT_THROW(b.positions(2), std::out_of_range);
}

TEST(Bvh, WriteReadKeepsEverything) {
  const BvhMotion b = read_bvh(kData + "/mini.bvh");
  const BvhMotion c = parse_bvh(format_bvh(b), "again.bvh");
  ASSERT_EQ(c.num_joints(), b.num_joints());
  for (int j = 0; j < b.num_joints(); ++j) {
    EXPECT_EQ(c.joints[j].name, b.joints[j].name);
    EXPECT_EQ(c.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(c.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(c.joints[j].channels, b.joints[j].channels);
  }
  EXPECT_EQ(c.values, b.values);
  EXPECT_EQ(c.frame_time, b.frame_time);
}

// The BVH of an ASF motion puts every ASF joint where the ASF FK puts it: the
// root, each bone's start (a BVH JOINT) and each leaf's end (an End Site).
void expect_same_joints(const Skeleton& sk, const Motion& m, const std::string& where) {
  const BvhMotion direct = to_bvh(m, sk);
  const std::string path = ::testing::TempDir() + "/bvh_test.bvh";
  write_bvh(path, direct);
  const BvhMotion b = read_bvh(path);
  std::remove(path.c_str());
  ASSERT_EQ(b.frames(), m.frames());
  EXPECT_DOUBLE_EQ(b.fps(), m.fps);
  std::vector<int> children(sk.num_bones(), 0);
  for (const Bone& bone : sk.bones)
    if (bone.parent >= 0) ++children[bone.parent];
  for (int f = 0; f < m.frames(); f += std::max(1, m.frames() / 7)) {
    const Eigen::MatrixXd P = test::ref_fk(sk, m, f);  // joint 0 root, b+1 end of bone b
    const auto Q = b.positions(f);
    double scale = 1;  // a plain loop: Eigen's vectorised maxCoeff trips a GCC 12 warning
    for (Eigen::Index i = 0; i < P.size(); ++i) scale = std::max(scale, 1 + std::abs(P.data()[i]));
    int checked = 0;
    for (int j = 0; j < b.num_joints(); ++j) {
      const BvhJoint& jt = b.joints[j];
      Eigen::Vector3d want;
      if (j == 0) {
        want = P.row(0).transpose();
      } else if (jt.end_site) {
        const int bone = sk.find_bone(b.joints[jt.parent].name);
        ASSERT_GE(bone, 0);
        EXPECT_EQ(children[bone], 0);
        want = P.row(bone + 1).transpose();
      } else {
        const int bone = sk.find_bone(jt.name);
        ASSERT_GE(bone, 0) << jt.name;
        const int parent = sk.bones[bone].parent;
        want = P.row(parent + 1).transpose();  // start = parent's end (root: the root)
      }
      EXPECT_LT((Q.row(j).transpose() - want).norm(), 1e-12 * scale) << where << " frame " << f << " joint " << jt.name;
      ++checked;
    }
    EXPECT_EQ(checked, b.num_joints());
  }
}

TEST(Bvh, FromAsfMiniMatchesReferenceFk) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  Motion m = read_amc(kData + "/mini.amc", sk, 30.0);
  expect_same_joints(sk, m, "mini");
  // Gimbal lock of the ZXY decomposition (X = ±90°) still gives the right points.
  m.theta.setZero();
  m.theta(0, 0) = std::numbers::pi / 2;
  m.root(0, 4) = -std::numbers::pi / 2;
  expect_same_joints(sk, m, "mini gimbal");
}

TEST(Bvh, FromCmuTrialMatchesReferenceFk) {
  const std::string dir = find_data_dir();
  const Skeleton sk = read_asf(dir + "/subjects/16/16.asf");
  const Motion m = read_amc(dir + "/subjects/16/16_35.amc.gz", sk);
  const BvhMotion b = to_bvh(m, sk);
  // One JOINT per bone, one End Site per leaf (CMU: 30 bones, 5 leaves... fingers, thumbs, toes, head).
  // Bones without dofs turn nothing: lhipjoint and rhipjoint (children of the root)
  // get no JOINT of their own, their children hang from the root.
  int ends = 0;
  for (const BvhJoint& j : b.joints) ends += j.end_site;
  EXPECT_EQ(b.num_joints(), 1 + 28 + ends);
  EXPECT_EQ(ends, 7);  // ltoes rtoes head lfingers lthumb rfingers rthumb
  for (const BvhJoint& j : b.joints) {
    EXPECT_NE(j.name, "lhipjoint");
    if (j.name == "lfemur") {
      EXPECT_EQ(j.parent, 0);
      EXPECT_EQ(j.offset, sk.bones[sk.find_bone("lhipjoint")].length * sk.bones[sk.find_bone("lhipjoint")].direction);
    }
    if (!j.end_site && j.parent >= 0) {
      EXPECT_EQ(j.channels.size(), 3u) << j.name;
    }
  }
  expect_same_joints(sk, m, "16_35");
}

// Frame-to-frame changes of more than 90° in any rotation channel (spins, branch flips).
int big_jumps(const BvhMotion& b) {
  int n = 0;
  for (const BvhJoint& j : b.joints)
    for (std::size_t k = 0; k < j.channels.size(); ++k) {
      if (static_cast<int>(j.channels[k]) < 3) continue;
      const int c = j.channel_offset + static_cast<int>(k);
      for (int f = 1; f < b.frames(); ++f) n += std::abs(b.values(f, c) - b.values(f - 1, c)) > 90;
    }
  return n;
}

// A BVH written from CMU 01_01 is as smooth as CMU's own BVH conversion of that trial
// (which has 2 jumps above 90°): each frame's angles are the Euler solution nearest the
// previous frame's. Its joints, read back from the text, are still F(θ) in every frame.
TEST(Bvh, FromCmuTrialIsSmoothAndExact) {
  const std::string dir = find_data_dir();
  const Skeleton sk = read_asf(dir + "/subjects/01/01.asf");
  const Motion m = read_amc(dir + "/subjects/01/01_01.amc.gz", sk);
  const BvhMotion direct = to_bvh(m, sk);
  const int jumps = big_jumps(direct);
  std::printf("01_01 as BVH: %d frame-to-frame rotation-channel jumps above 90 degrees\n", jumps);
  EXPECT_LE(jumps, 2);
  for (const BvhJoint& j : direct.joints) {  // the middle angle stays in range
    if (j.channels.size() < 3) continue;
    const int middle = j.channel_offset + static_cast<int>(j.channels.size()) - 2;
    for (int f = 0; f < direct.frames(); ++f) ASSERT_LE(std::abs(direct.values(f, middle)), 180.0) << j.name;
  }
  const BvhMotion b = parse_bvh(format_bvh(direct), "01_01.bvh");
  EXPECT_EQ(big_jumps(b), jumps);
  ASSERT_EQ(b.frames(), m.frames());
  double worst = 0;
  for (int f = 0; f < m.frames(); ++f) {
    const Eigen::MatrixXd P = test::ref_fk(sk, m, f);
    const auto Q = b.positions(f);
    const auto D = direct.positions(f);
    double scale = 1;
    for (Eigen::Index i = 0; i < P.size(); ++i) scale = std::max(scale, std::abs(P.data()[i]));
    for (int j = 0; j < b.num_joints(); ++j) {
      const BvhJoint& jt = b.joints[j];
      int row = 0;  // the ASF joint this BVH joint sits on
      if (jt.end_site) row = sk.find_bone(b.joints[jt.parent].name) + 1;
      else if (j > 0) row = sk.bones[sk.find_bone(jt.name)].parent + 1;
      worst = std::max(worst, (Q.row(j) - P.row(row)).norm() / scale);
      ASSERT_LT((Q.row(j) - D.row(j)).norm(), 1e-9 * scale) << "frame " << f << " " << jt.name;
    }
  }
  std::printf("01_01 as BVH, read back: largest |BVH joint - F(theta)| / scale %.3g\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(Bvh, ToBvhNeedsTheSkeletonsDofs) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  Motion m;
  m.theta.resize(1, 2);
  EXPECT_THROW(to_bvh(m, sk), InputError);
}


// A written file reads back as the same skeleton (issue 22): a leaf JOINT with CHANNELS 0
// keeps its name (it is not written as an End Site, which reads back as "<parent>_end"),
// and a name the BVH reader cannot carry is refused at write time, naming the bone.
TEST(BvhWrite, ALeafJointWithNoChannelsKeepsItsName) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "JOINT Head\n{\nOFFSET 0 2 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "JOINT HeadTop\n{\nOFFSET 0 1 0\nCHANNELS 0\n}\n"
      "End Site\n{\nOFFSET 1 0 0\n}\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0 0 0 0\n10 20 30 40 50 60\n";
  const BvhMotion bvh = parse_bvh(text, "leaf.bvh");
  const Skeleton s = bvh_skeleton(bvh);
  const BvhMotion back = parse_bvh(format_bvh(make_bvh(bvh_motion(bvh, s), s)), "back.bvh");
  ASSERT_EQ(back.num_joints(), bvh.num_joints());
  for (int j = 0; j < bvh.num_joints(); ++j) {
    EXPECT_EQ(back.joints[j].name, bvh.joints[j].name) << j;
    EXPECT_EQ(back.joints[j].end_site, bvh.joints[j].end_site) << j;
  }
  std::string why;
  EXPECT_TRUE(same_topology(bvh_skeleton(back), s, &why)) << why;
}

TEST(BvhWrite, ANameBvhCannotCarryIsRefusedNamingTheBone) {
  Skeleton sk = read_asf(kData + "/mini.asf");
  const Motion m = read_amc(kData + "/mini.amc", sk);
  for (const char* bad : {"{", "two words"}) {
    Skeleton renamed = sk;
    renamed.bones[0].name = bad;
    renamed.finalize();
    try {
      format_bvh(to_bvh(m, renamed));
      FAIL() << "wrote a bone named '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("bone '") + bad + "' cannot be written to BVH"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace posegeo
