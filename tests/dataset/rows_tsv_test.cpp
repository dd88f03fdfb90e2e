// The rows file (rows_tsv.hpp): one writer, one reader, paths relative to the TSV's folder.
#include "posegeo/dataset/rows_tsv.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "posegeo/core/error.hpp"
#include "scratch_dir.hpp"

namespace posegeo {
namespace {
namespace fs = std::filesystem;

std::vector<RowLabel> two_rows(const std::string& file) {
  return {{file, 0, 0.0, "16_35", "walk"}, {file, 10, 10 / 120.0, "16_35", "walk"}};
}

TEST(RowsTsv, HeaderAndColumnsAsCliMdSays) {
  const std::string tsv = rows_tsv(two_rows("a/16_35.amc.gz"), "rows.tsv");
  EXPECT_EQ(tsv.substr(0, tsv.find('\n')), "row\tfile\tindex\ttime\ttrial\tlabel");
  // time with the shortest digits that read back (10/120 = 0.08333333333333333)
  EXPECT_NE(tsv.find("\n1\ta/16_35.amc.gz\t10\t0.08333333333333333\t16_35\twalk\n"), std::string::npos) << tsv;
}

using RowsTsvFiles = test::ScratchDirTest;

TEST_F(RowsTsvFiles, FileIsRelativeToTheTsvsFolderAndReadsBackFromAnywhere) {
  const fs::path data = d / "data", out = d / "out" / "deep";
  fs::create_directories(data);
  fs::create_directories(out);
  const std::string motion = (data / "16_35.amc").string();
  std::ofstream(motion) << "x";
  const std::string tsv_path = (out / "rows.tsv").string();
  const std::string tsv = rows_tsv(two_rows(motion), tsv_path);
  EXPECT_NE(tsv.find("\t../../data/16_35.amc\t"), std::string::npos) << tsv;
  std::ofstream(tsv_path) << tsv;
  const std::vector<RowLabel> back = read_rows_tsv(tsv_path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(fs::equivalent(back[1].file, motion)) << back[1].file;
  EXPECT_EQ(back[1].index, 10);
  EXPECT_EQ(back[1].time, 10 / 120.0);  // bit for bit through to_chars/from_chars
  EXPECT_EQ(back[1].label, "walk");
  // An absolute file stays absolute.
  const std::vector<RowLabel> abs = parse_rows_tsv("row\tfile\tindex\ttime\ttrial\tlabel\n0\t/x/y.amc\t3\t0.5\ty\t\n", tsv_path);
  EXPECT_EQ(abs[0].file, "/x/y.amc");
  EXPECT_EQ(abs[0].label, "");
}

TEST(RowsTsv, NamesWithTabOrLineBreaksAreRefused) {
  for (const char* bad : {"a\tb.amc", "a\nb.amc", "a\rb.amc"}) {
    try {
      rows_tsv(two_rows(bad), "rows.tsv");
      FAIL() << "accepted " << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("would split its row"), std::string::npos) << e.what();
    }
  }
}

TEST(RowsTsv, BadFilesNameTheLine) {
  struct Case {
    const char* text;
    long line;
    const char* says;
  };
  const Case cases[] = {
      {"row\tfile\tindex\n0\ta.amc\t0\n", 1, "expected the header"},
      {"row\tfile\tindex\ttime\ttrial\tlabel\n0\ta.amc\t0\t0\n", 2, "expected 6 tab-separated columns"},
      {"row\tfile\tindex\ttime\ttrial\tlabel\n1\ta.amc\t0\t0\ta\t\n", 2, "out of order"},
      {"row\tfile\tindex\ttime\ttrial\tlabel\n0\ta.amc\t0\t0\ta\t\n1\ta.amc\t-2\t0\ta\t\n", 3, "whole numbers"},
      {"row\tfile\tindex\ttime\ttrial\tlabel\n0\ta.amc\t0\tsoon\ta\t\n", 2, "'time' must be a number"},
      {"row\tfile\tindex\ttime\ttrial\tlabel\n0\t\t0\t0\ta\t\n", 2, "empty file name"},
  };
  for (const Case& c : cases) {
    try {
      parse_rows_tsv(c.text, "r.tsv");
      FAIL() << "accepted " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), c.line) << c.text;
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("r.tsv"), std::string::npos) << e.what();
    }
  }
  // CRLF line ends read the same.
  EXPECT_EQ(parse_rows_tsv("row\tfile\tindex\ttime\ttrial\tlabel\r\n0\ta.amc\t2\t0\ta\tw\r\n", "r.tsv")[0].label, "w");
}

}  // namespace
}  // namespace posegeo
