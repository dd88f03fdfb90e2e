// knn's three files (knn_files.hpp): written from plain arrays, read back checked.
#include "posegeo/dataset/knn_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "posegeo/core/error.hpp"
#include "posegeo/io/npy.hpp"
#include "scratch_dir.hpp"

namespace posegeo {
namespace {

using KnnFilesTest = test::ScratchDirTest;

TEST_F(KnnFilesTest, RoundTripBitForBit) {
  RowMatrixXi64 idx(2, 2);
  idx << 1, 2, 0, 2;
  RowMatrixXd dist(2, 2);
  dist << 0.1, 1.0 / 3.0, 0.25, 2.5e-300;
  const std::string motion = p("m.amc");
  spit(motion, "x");
  const std::vector<RowLabel> rows = {{motion, 0, 0, "m", ""}, {motion, 1, 0.5, "m", ""}, {motion, 2, 1, "m", "walk"}};
  write_knn_files(p("sub_prefix"), idx, dist, rows);
  EXPECT_EQ(names(), (std::vector<std::string>{"m.amc", "sub_prefix.distances.npy", "sub_prefix.indices.npy",
                                               "sub_prefix.rows.tsv"}));
  const KnnFiles k = read_knn_files(p("sub_prefix"));
  EXPECT_EQ(k.indices, idx);
  EXPECT_EQ(k.distances, dist);
  ASSERT_EQ(k.rows.size(), 3u);
  EXPECT_TRUE(std::filesystem::equivalent(k.rows[2].file, motion));
  EXPECT_EQ(k.rows[2].label, "walk");
}

TEST_F(KnnFilesTest, PrefixThatIsAFolderOrEmptyIsAUsageError) {
  for (const std::string& bad : {std::string(), p("") + "/", d.string()}) {
    try {
      knn_paths(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("give a file prefix"), std::string::npos) << e.what();
    }
  }
}

TEST_F(KnnFilesTest, IndicesOutsideTheRowsAreNamed) {
  RowMatrixXi64 idx(1, 1);
  idx << 5;
  RowMatrixXd dist(1, 1);
  dist << 1;
  write_knn_files(p("k"), idx, dist, {{p("m.amc"), 0, 0, "m", ""}});
  try {
    read_knn_files(p("k"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row number 5 is not a row of"), std::string::npos) << e.what();
  }
  write_npy(p("k.distances.npy"), RowMatrixXd::Zero(2, 1));
  try {
    read_knn_files(p("k"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not match"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace posegeo
