// MotionLoader and PoseSet: every format onto one reference model by joint name,
// checked against the readers called directly.
#include <gtest/gtest.h>

#include <filesystem>

#include "cmu_data.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/dataset/motion_loader.hpp"
#include "posegeo/dataset/pose_set.hpp"
#include "posegeo/dataset/rows_tsv.hpp"

namespace posegeo {
namespace {

namespace fs = std::filesystem;
using test::cmu;

std::string bvh_file(const char* name) { return (fs::path(POSEGEO_TEST_DATA) / "bvh" / name).string(); }

TEST(MotionLoader, AmcOfAnotherSubjectIsReadByBoneNameOntoTheReference) {
  MotionLoader loader({cmu("subjects/16/16.asf"), std::nullopt});
  const Motion& m = loader.motion(cmu("subjects/02/02_01.amc.gz"));
  const Skeleton s02 = read_asf(cmu("subjects/02/02.asf"));
  const Motion own = read_amc(cmu("subjects/02/02_01.amc.gz"), s02);
  const Skeleton& ref = loader.model();
  ASSERT_EQ(m.frames(), own.frames());
  for (const Bone& b : ref.bones) {
    const Bone& o = s02.bones[s02.find_bone(b.name)];
    for (std::size_t k = 0; k < b.dofs.size(); ++k)
      EXPECT_EQ(m.theta(7, b.dof_offset + k), own.theta(7, o.dof_offset + k)) << b.name;
  }
}

TEST(MotionLoader, BvhIsItsOwnModelAndItsFramesAreTheFilesChannels) {
  const std::string path = bvh_file("mocapbank_walk.bvh");
  MotionLoader loader;
  const Skeleton& s = loader.model(path);
  EXPECT_EQ(s.format, ModelFormat::Bvh);
  const BvhMotion bvh = read_bvh(path);
  const Motion& m = loader.motion(path);
  EXPECT_EQ(m.frames(), bvh.frames());
  EXPECT_DOUBLE_EQ(m.fps, 1.0 / bvh.frame_time);
  // θ is every non-root rotation channel, in file order, in radians.
  int k = 0;
  for (std::size_t j = 1; j < bvh.joints.size(); ++j)
    for (std::size_t c = 0; c < bvh.joints[j].channels.size(); ++c)
      if (static_cast<int>(bvh.joints[j].channels[c]) >= 3)
        EXPECT_DOUBLE_EQ(m.theta(3, k++), bvh.values(3, bvh.joints[j].channel_offset + c) * M_PI / 180);
  EXPECT_EQ(k, s.dofs);
  EXPECT_EQ(loader.pose(path + "@-1"), m.theta.row(m.frames() - 1).transpose());
  EXPECT_THROW(loader.pose(path + "@" + std::to_string(m.frames())), UsageError);
}

TEST(MotionLoader, SourceFpsOnABvhIsAUsageError) {
  MotionLoader loader({"", 60.0});
  EXPECT_THROW(loader.motion(bvh_file("mocapbank_walk.bvh")), UsageError);
  EXPECT_THROW(MotionLoader({"", 0.0}), UsageError);
}

TEST(MotionLoader, DifferentHierarchiesAreAnErrorListingTheJoints) {
  MotionLoader loader({bvh_file("mocapbank_walk.bvh"), std::nullopt});
  try {
    loader.motion(bvh_file("mixamo_freebvh.bvh"));
    FAIL() << "joints that differ were accepted";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("joints missing from the second"), std::string::npos) << w;
    EXPECT_NE(w.find("joints only in the second"), std::string::npos) << w;
  }
  // An AMC motion without an ASF beside it cannot be put on a BVH model.
  MotionLoader amc_on_bvh({bvh_file("mocapbank_walk.bvh"), std::nullopt});
  EXPECT_THROW(amc_on_bvh.motion(std::string(POSEGEO_TEST_DATA) + "/bad/zero_frames.amc"), InputError);
}

TEST(PoseSet, RowsLabelsAndFramesFollowTheSelection) {
  MotionLoader loader;
  FrameSelection every_other;
  every_other.stride = 2;
  const std::vector<std::string> files = {cmu("subjects/16/16_35.amc.gz"), cmu("subjects/16/16_15.amc.gz")};
  const PoseSet set = load_pose_set(loader, files, every_other, 2);
  const Motion& a = loader.motion(files[0]);
  const Motion& b = loader.motion(files[1]);
  ASSERT_EQ(set.size(), (a.frames() + 1) / 2 + (b.frames() + 1) / 2);
  const int second = (a.frames() + 1) / 2;
  EXPECT_EQ(set.rows[second].motion, 1);
  EXPECT_EQ(set.rows[second + 3].frame, 6);
  EXPECT_DOUBLE_EQ(set.rows[second + 3].time, 6 / 120.0);
  EXPECT_EQ(set.theta.row(second + 3), b.theta.row(6));
  EXPECT_EQ(set.trials[1], "16_15");
  // Its rows file read back names the same frames (the file's own path from here).
  const std::vector<RowLabel> rows = parse_rows_tsv(rows_tsv(set), "rows.tsv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(set.size()));
  EXPECT_TRUE(std::filesystem::equivalent(rows[second + 3].file, files[1]));
  EXPECT_EQ(rows[second + 3].index, 6);
  EXPECT_EQ(rows[second + 3].trial, "16_15");
}

}  // namespace
}  // namespace posegeo
