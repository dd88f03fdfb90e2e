// Walks tests/data/bad/EXPECTED.tsv: every bad input gives an InputError with
// the right file, line and message; every valid oddity (0 frames, no final
// newline, 10^6-character lines, 10,000-bone chains) loads.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"

namespace posegeo {
namespace {

const std::string kBad = std::string(POSEGEO_TEST_DATA) + "/bad";

struct Case {
  std::string file, kind, asf, message;
  int exit_code = 0;
  long line = 0;
};

std::vector<Case> read_expected() {
  std::ifstream in(kBad + "/EXPECTED.tsv");
  std::vector<Case> cases;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "file\tkind\tasf\texit_code\tmessage\tline");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, '\t');) f.push_back(x);
    if (f.size() != 6) {
      ADD_FAILURE() << "bad EXPECTED.tsv line: " << line;
      continue;
    }
    cases.push_back({f[0], f[1], f[2], f[4], std::stoi(f[3]), std::stol(f[5])});
  }
  return cases;
}

// Loads the file as its kind says (an AMC with its skeleton).
void load(const Case& c) {
  const std::string path = kBad + "/" + c.file;
  if (c.kind == "asf") {
    read_asf(path);
  } else if (c.kind == "amc") {
    const Skeleton sk = read_asf(kBad + "/" + c.asf);
    read_amc(path, sk);
  } else if (c.kind == "bvh") {
    read_bvh(path);
  } else {
    FAIL() << "unknown kind " << c.kind;
  }
}

TEST(BadInput, EveryCaseOfExpectedTsv) {
  const auto cases = read_expected();
  ASSERT_GE(cases.size(), 60u);
  int errors = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = kBad + "/" + c.file;
    if (c.exit_code == 0) {
      EXPECT_NO_THROW(load(c));
      continue;
    }
    ASSERT_EQ(c.exit_code, 3);
    try {
      load(c);
      ADD_FAILURE() << "no error for " << c.file;
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.message(), c.message);
      // Line 0: the fault is in the file as a whole (a gzip trailer), not on a line.
      const std::string where = c.line == 0 ? path : path + ":" + std::to_string(c.line);
      EXPECT_EQ(std::string(e.what()), where + ": " + e.message());
    }
  }
  EXPECT_GE(errors, 50);
}

TEST(BadInput, ValidOdditiesLoadWithTheRightSizes) {
  const Skeleton mini = read_asf(kBad + "/../mini.asf");
  EXPECT_EQ(read_amc(kBad + "/zero_frames.amc", mini).frames(), 0);
  EXPECT_EQ(read_amc(kBad + "/header_only_comments.amc", mini).frames(), 0);
  EXPECT_EQ(read_amc(kBad + "/ends_mid_line.amc", mini).frames(), 3);
  EXPECT_EQ(read_amc(kBad + "/long_comment.amc.gz", mini).frames(), 3);
  const Skeleton deep = read_asf(kBad + "/deep_chain.asf.gz");
  EXPECT_EQ(deep.num_bones(), 10000);
  EXPECT_EQ(deep.dofs, 20000);
  EXPECT_EQ(deep.bones[9999].parent, 9998);
  const BvhMotion bvh = read_bvh(kBad + "/deep_chain.bvh.gz");
  EXPECT_EQ(bvh.num_joints(), 10002);
  EXPECT_EQ(bvh.channels, 10003);
  // All rotations 0: the End Site sits 10,001 units up the chain.
  const auto p = bvh.positions(0);
  EXPECT_DOUBLE_EQ(p(10001, 1), 10001.0);
  EXPECT_EQ(read_bvh(kBad + "/zero_frames.bvh").frames(), 0);
  EXPECT_EQ(read_bvh(kBad + "/ends_mid_line.bvh").frames(), 2);
  // CR-only line ends read like the LF twins: the same values.
  const Skeleton cr = read_asf(kBad + "/cr_only.asf");
  EXPECT_EQ(cr.num_bones(), mini.num_bones());
  EXPECT_EQ(cr.dofs, mini.dofs);
  const Motion lf_amc = read_amc(kBad + "/../mini.amc", mini), cr_amc = read_amc(kBad + "/cr_only.amc", mini);
  ASSERT_EQ(cr_amc.frames(), 3);
  EXPECT_EQ(cr_amc.theta, lf_amc.theta);
  EXPECT_EQ(cr_amc.root, lf_amc.root);
  const BvhMotion cr_bvh = read_bvh(kBad + "/cr_only.bvh"), lf_bvh = read_bvh(kBad + "/ends_mid_line.bvh");
  EXPECT_EQ(cr_bvh.values, lf_bvh.values);
  EXPECT_EQ(cr_bvh.num_joints(), lf_bvh.num_joints());
}

}  // namespace
}  // namespace posegeo
