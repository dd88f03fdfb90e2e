// Every frame of every shared CMU trial: FK keeps each bone's length exactly.
#include <gtest/gtest.h>

#include "kinematics_test_util.hpp"
#include "posegeo/dataset/data_path.hpp"

namespace posegeo::test {
namespace {

TEST(CmuBoneLengths, KeptInEveryFrameOfEveryTrial) {
  const std::string dir = cmu_dir();
  const std::vector<ManifestEntry> trials = read_manifest(dir);
  ASSERT_EQ(trials.size(), 251u);
  long frames = 0;
  RowMatrixXd F;
  for (const ManifestEntry& t : trials) {
    const Skeleton& s = cmu_skeleton(t.subject);
    const Motion m = read_amc(dir + "/" + t.file, s);
    ASSERT_EQ(m.frames(), t.frames) << t.trial;
    F.resize(m.frames(), 3 * s.joints());
    forward_kinematics_batch(s, m.theta, F);
    ASSERT_TRUE(F.allFinite()) << t.trial;
    for (int b = 0; b < s.num_bones(); ++b) {
      const Bone& B = s.bones[b];
      const double len = B.length * B.direction.norm();  // d_b is not renormalised
      const auto seg = F.middleCols<3>(3 * (b + 1)) - F.middleCols<3>(3 * (B.parent + 1));
      const double worst = (seg.rowwise().norm().array() - len).abs().maxCoeff();
      ASSERT_LE(worst, 1e-9 * std::max(len, 1.0)) << t.trial << " bone " << B.name;
    }
    frames += m.frames();
  }
  EXPECT_EQ(frames, 352274);
}

}  // namespace
}  // namespace posegeo::test
