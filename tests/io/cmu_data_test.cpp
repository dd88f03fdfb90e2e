// Every trial of the shared CMU data loads with the frame count its manifest says.
// Needs the data: fails (does not skip) when it is missing.
#include <gtest/gtest.h>

#include <map>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"

namespace posegeo {
namespace {

TEST(CmuData, EveryTrialLoadsWithItsManifestFrameCount) {
  const std::string dir = find_data_dir();
  const auto manifest = read_manifest(dir);
  ASSERT_EQ(manifest.size(), 251u);
  std::map<std::string, Skeleton> skeletons;
  long total = 0;
  for (const ManifestEntry& e : manifest) {
    SCOPED_TRACE(e.trial);
    auto it = skeletons.find(e.asf);
    if (it == skeletons.end()) it = skeletons.emplace(e.asf, read_asf(dir + "/" + e.asf)).first;
    const Skeleton& sk = it->second;
    ASSERT_EQ(sk.num_bones(), 30);
    ASSERT_EQ(sk.dofs, 56);
    const Motion m = read_amc(dir + "/" + e.file, sk, e.fps);
    ASSERT_EQ(m.frames(), e.frames);
    ASSERT_EQ(m.dofs(), 56);
    ASSERT_EQ(m.root.rows(), e.frames);
    // Frames are numbered 1..N without gaps (README).
    ASSERT_EQ(m.frame_numbers.front(), 1);
    ASSERT_EQ(m.frame_numbers.back(), e.frames);
    ASSERT_TRUE(m.theta.allFinite());
    total += m.frames();
  }
  EXPECT_EQ(skeletons.size(), 25u);
  EXPECT_EQ(total, 352274);  // README total
}

}  // namespace
}  // namespace posegeo
