// Walks the bad-input corpus tests/data/bad/EXPECTED.tsv through the command line:
// each file gives exactly `posegeo: FILE:LINE: message` and its exit code, or loads.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "run_process.hpp"

using posegeo::test::cli;
using posegeo::test::quote;

namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, '\t');) cells.push_back(c);
  while (cells.size() < 6) cells.emplace_back();
  return cells;
}

TEST(CliBadInput, EveryCorpusFileGivesItsMessageAndExitCode) {
  const std::string dir = std::string(POSEGEO_TEST_DATA) + "/bad/";
  std::ifstream in(dir + "EXPECTED.tsv");
  ASSERT_TRUE(in) << "missing " << dir << "EXPECTED.tsv";
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto c = split_tabs(line);
    const std::string file = dir + c[0], kind = c[1];
    const int code = std::stoi(c[3]);
    std::string args;
    if (kind == "asf") args = "info --asf " + quote(file) + " --json";
    if (kind == "amc") args = "info --asf " + quote(dir + c[2]) + " " + quote(file) + " --json";
    if (kind == "bvh") args = "info " + quote(file) + " --json";
    ASSERT_FALSE(args.empty()) << line;
    auto r = cli(args);
    ++rows;
    EXPECT_EQ(r.exit_code, code) << c[0] << ": " << r.err;
    if (code == 0) {
      EXPECT_EQ(r.out.front(), '{') << c[0];
      continue;
    }
    const std::string where = c[5] == "0" ? file : file + ":" + c[5];
    EXPECT_EQ(r.err, "posegeo: " + where + ": " + c[4] + "\n") << c[0];
    EXPECT_TRUE(r.out.empty()) << c[0];
  }
  EXPECT_GE(rows, 30);
}

}  // namespace
