// limits.hpp: the one range check, sizes as --max-memory reads them, and the
// memory limit counted as frames are parsed (AMC, BVH), checked at the exact
// frame count where the values reach the limit (16 bytes per value: parsed,
// then copied into the Motion).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/core/limits.hpp"

namespace posegeo {
namespace {

const std::string kData = POSEGEO_TEST_DATA;

TEST(Limits, CheckRangeRefusesNonFiniteAndOutOfRange) {
  EXPECT_EQ(check_range("--x", 2.5, 1, 3), 2.5);
  EXPECT_EQ(check_range("--x", 1, 1, 3), 1);  // bounds included
  EXPECT_EQ(check_range("--x", 3, 1, 3), 3);
  for (double bad : {0.5, 3.5, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), 4.9e-324})
    EXPECT_THROW(check_range("--x", bad, 1, 3), UsageError) << bad;
  try {
    check_range("--fps", 5.6e-8, kMinFrameRate, kMaxFrameRate, "Hz");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--fps 5.6e-08: must be between 0.001 and 1e+06 (Hz)");
  }
  EXPECT_EQ(range_problem("v", 2, 1, 3), "");
  EXPECT_EQ(range_problem("v", std::numeric_limits<double>::infinity(), 1, 3), "v inf: must be between 1 and 3");
  EXPECT_EQ(number_text(0.04), "0.04");
  EXPECT_EQ(number_text(1e308), "1e+308");
}

TEST(Limits, SizesAreBytesOrPowersOf1024) {
  EXPECT_EQ(parse_size("1"), 1u);
  EXPECT_EQ(parse_size("1e9"), 1000000000u);
  EXPECT_EQ(parse_size("64k"), 64u << 10);
  EXPECT_EQ(parse_size("512M"), 512u << 20);
  EXPECT_EQ(parse_size("512MB"), 512u << 20);
  EXPECT_EQ(parse_size("8G"), std::size_t{8} << 30);
  EXPECT_EQ(parse_size("1.5G"), std::size_t{3} << 29);
  EXPECT_EQ(parse_size("2T"), std::size_t{2} << 40);
  for (const char* bad : {"", "G", "abc", "0", "-1", "0.5", "1X", "1GG", "inf", "nan", "1e30"})
    EXPECT_THROW(parse_size(bad), UsageError) << bad;
  EXPECT_EQ(size_text(512), "512 bytes");
  EXPECT_EQ(size_text(3.0 * (1 << 30)), "3 GiB");
}

// An AMC of `frames` frames on tests/data/mini.asf (9 dofs + 6 root values).
std::string mini_amc(int frames) {
  std::string s = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int f = 1; f <= frames; ++f)
    s += std::to_string(f) + "\nroot 0 0 0 0 0 0\na 1 2 3\nb 4 5\nc 6\ne 7 8 9\n";
  return s;
}

// The limit set for one test, back to the default after it.
struct MemoryLimit {
  explicit MemoryLimit(std::size_t bytes) { set_memory_limit(bytes); }
  ~MemoryLimit() { set_memory_limit(0); }
};

TEST(Limits, AmcFramesAreCountedAgainstTheMemoryLimit) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  ASSERT_EQ(sk.dofs, 9);
  // Counted: the text, and per frame 8 bytes x (15 values + its frame number) in the
  // parser's vectors (old and new while they grow: below 2 per frame) and in the Motion.
  const std::size_t per_frame = 8 * (9 + 6 + 1);
  const std::string t40 = mini_amc(40);
  {
    const MemoryLimit limit(t40.size() + 3 * per_frame * 40);
    EXPECT_EQ(parse_amc(t40, sk, "m.amc").frames(), 40);
  }
  const std::size_t tight = t40.size() + 2 * per_frame * 40 - 1;  // not even the vectors and the Motion
  const MemoryLimit limit(tight);
  try {
    parse_amc(t40, sk, "m.amc");
    FAIL() << "40 frames passed a limit of less than their text and values";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "m.amc");
    EXPECT_GT(e.line(), 2);
    const std::string m = e.message();
    EXPECT_NE(m.find("memory limit of " + size_text(static_cast<double>(tight))), std::string::npos) << m;
    EXPECT_NE(m.find("--max-memory"), std::string::npos) << m;
    EXPECT_NE(m.find("POSEGEO_MAX_MEMORY"), std::string::npos) << m;
  }
}

TEST(Limits, BvhFramesAreCountedAgainstTheMemoryLimit) {
  // 9 channels; frames of zeros.
  const std::string text =
      "HIERARCHY\nROOT hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\nJOINT spine\n{\nOFFSET 0 1 0\nCHANNELS 3 Xrotation Yrotation Zrotation\nEnd Site\n{\nOFFSET 0 2 "
      "0\n}\n}\n}\nMOTION\n";
  auto bvh = [&](int frames) {
    std::string t = text + "Frames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
    for (int f = 0; f < frames; ++f) t += "0 0 0 0 0 0 0 0 0\n";
    return t;
  };
  // The frames are counted, not the header trusted: a header claiming 10^9 frames
  // fails at frame 26, not at the end of the file ("file ends after 26 of ...").
  std::string lying = bvh(26);
  lying.replace(lying.find("Frames: 26"), 10, "Frames: 1000000000");
  // The text (the longest of the three) and 25 frames' values twice.
  const MemoryLimit limit(lying.size() + 16 * 9 * 25);
  EXPECT_EQ(parse_bvh(bvh(25), "m.bvh").frames(), 25);
  for (const std::string& t : {bvh(26), lying}) {
    try {
      parse_bvh(t, "m.bvh");
      ADD_FAILURE() << "26 frames passed a limit of 25";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 18 + 26) << e.what();  // the 26th frame line
      EXPECT_NE(e.message().find("more than posegeo's memory limit"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace posegeo
