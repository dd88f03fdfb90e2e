// FILE@INDEX pose references.
#include <gtest/gtest.h>

#include "posegeo/core/error.hpp"
#include "posegeo/core/pose_ref.hpp"

namespace posegeo {
namespace {

TEST(PoseRef, Parses) {
  EXPECT_EQ(parse_pose_ref("a.amc").file, "a.amc");
  EXPECT_EQ(parse_pose_ref("a.amc").index, 0);
  EXPECT_EQ(parse_pose_ref("a.amc@12").file, "a.amc");
  EXPECT_EQ(parse_pose_ref("a.amc@12").index, 12);
  // The last '@' separates: names may hold '@'.
  const PoseRef r = parse_pose_ref("dir@x/b@c.amc.gz@007");
  EXPECT_EQ(r.file, "dir@x/b@c.amc.gz");
  EXPECT_EQ(r.index, 7);
  EXPECT_EQ(parse_pose_ref("f@9223372036854775807").index, 9223372036854775807L);
  // Negative indices count from the end, as in Python (resolved by MotionLoader).
  EXPECT_EQ(parse_pose_ref("f@-1").index, -1);
  EXPECT_EQ(parse_pose_ref("f@-12").index, -12);
}

TEST(PoseRef, MalformedIsAUsageError) {
  for (const char* bad : {"", "@3", "a.amc@", "a.amc@-", "a.amc@--1", "a.amc@+1", "a.amc@1.5", "a.amc@ 1", "a.amc@1x",
                          "a.amc@9223372036854775808", "name@with.at.amc"})
    EXPECT_THROW(parse_pose_ref(bad), UsageError) << bad;
  try {
    parse_pose_ref("a.amc@x");
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "pose reference 'a.amc@x': frame index 'x' is not an integer (0-based, or negative from the end)");
  }
}

}  // namespace
}  // namespace posegeo
