// posegeo knn (cli.md, knn): its neighbours and distances against `posegeo
// matrix` on the same rows (brute force, bit for bit), the three outputs, the
// exclusions and the argument errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/io/npy.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using posegeo::test::cli;
using posegeo::test::quote;

namespace {

// An int64 C-order .npy (as numpy writes it and knn writes its indices).
std::vector<std::int64_t> read_int64_npy(const fs::path& p, long& rows, long& cols) {
  const std::string data = posegeo::test::slurp(p);
  EXPECT_EQ(data.substr(0, 6), "\x93NUMPY");
  const std::size_t hlen = static_cast<unsigned char>(data[8]) | (static_cast<unsigned char>(data[9]) << 8);
  const std::string header = data.substr(10, hlen);
  EXPECT_NE(header.find("'<i8'"), std::string::npos) << header;
  EXPECT_EQ(std::sscanf(header.c_str() + header.find("'shape': (") + 10, "%ld, %ld", &rows, &cols), 2) << header;
  std::vector<std::int64_t> v(static_cast<std::size_t>(rows * cols));
  std::memcpy(v.data(), data.data() + 10 + hlen, v.size() * sizeof(std::int64_t));
  return v;
}

struct KnnCli : ::testing::Test {
  std::string asf16 = posegeo::test::cmu("subjects/16/16.asf");
  std::string walk = posegeo::test::cmu("subjects/16/16_15.amc.gz");
  std::string run = posegeo::test::cmu("subjects/16/16_35.amc.gz");
  std::string walk02 = posegeo::test::cmu("subjects/02/02_01.amc.gz");
  fs::path tmp;
  void SetUp() override {
    tmp = fs::temp_directory_path() / ("posegeo_knn_cli_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(tmp);
  }
  void TearDown() override { fs::remove_all(tmp); }
  std::string db() const { return "--asf " + quote(asf16) + " " + quote(walk) + " " + quote(run) + " " + quote(walk02); }
};

TEST_F(KnnCli, GraphEqualsMatrixBitForBit) {
  for (const char* metric : {"angle", "spheres", "geodesic-approx"}) {
    const std::string sel = std::string(" --metric ") + metric + " --frames 0:160 --fps 30 --threads 2";
    auto m = cli("matrix " + db() + sel + " --out " + quote((tmp / "D.npy").string()));
    ASSERT_EQ(m.exit_code, 0) << m.err;
    const auto D = posegeo::read_npy((tmp / "D.npy").string());
    const std::string prefix = (tmp / "g").string();
    auto r = cli("knn " + db() + sel + " --k 4 --exclude-trial --out " + quote(prefix) + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["queries"], D.rows());
    EXPECT_EQ(j["k"], 4);
    EXPECT_EQ(j["metric"], metric);
    EXPECT_EQ(j["pairs_total"], D.rows() * (D.rows() - 1));
    EXPECT_LE(j["pairs_evaluated"].get<long>(), j["pairs_total"].get<long>());
    long rows = 0, cols = 0;
    const auto idx = read_int64_npy(prefix + ".indices.npy", rows, cols);
    const auto dist = posegeo::read_npy(prefix + ".distances.npy");
    ASSERT_EQ(rows, D.rows());
    ASSERT_EQ(cols, 4);
    // The rows are 40 frames of each motion, in order: motion = row / 40.
    ASSERT_EQ(D.rows(), 120);
    for (long q = 0; q < rows; ++q) {
      std::vector<std::pair<double, long>> c;
      for (long i = 0; i < D.rows(); ++i)
        if (i / 40 != q / 40) c.emplace_back(D(q, i), i);
      std::sort(c.begin(), c.end());
      for (long i = 0; i < 4; ++i) {
        ASSERT_EQ(idx[q * 4 + i], c[i].second) << metric << " query " << q;
        ASSERT_EQ(dist(q, i), c[i].first) << metric << " query " << q;
      }
    }
    const std::string tsv = posegeo::test::slurp(prefix + ".rows.tsv");
    EXPECT_EQ(tsv.substr(0, tsv.find('\n')), "row\tfile\tindex\ttime\ttrial\tlabel");
    // `file` is relative to the TSV's own folder (docs/cli.md).
    namespace fs = std::filesystem;
    const std::string rel = fs::weakly_canonical(run).lexically_relative(fs::weakly_canonical(fs::path(prefix).parent_path())).string();
    EXPECT_NE(tsv.find("\n41\t" + rel + "\t4\t0.03333333333333333\t16_35\trun\n"), std::string::npos) << tsv.substr(0, 300);
  }
}

TEST_F(KnnCli, QueriesWindowAndTable) {
  const std::string prefix = (tmp / "q").string();
  auto r = cli("knn " + db() + " --fps 30 --query " + quote(run + "@60") + " " + quote(walk + "@8") +
               " --k 3 --metric geodesic-approx --exclude-window 16 --out " + quote(prefix));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("query 0: 16_35@60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("description"), std::string::npos) << r.out;
  long rows = 0, cols = 0;
  const auto idx = read_int64_npy(prefix + ".indices.npy", rows, cols);
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(cols, 3);
  // Neighbours of 16_35@60 within ±16 frames of 16_35 are excluded; the table lists them.
  const std::string tsv = posegeo::test::slurp(prefix + ".rows.tsv");
  for (long i = 0; i < 3; ++i) {
    const std::string key = "\n" + std::to_string(idx[i]) + "\t";
    const auto at = tsv.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::string line = tsv.substr(at + 1, tsv.find('\n', at + 1) - at - 1);
    if (line.find(run) != std::string::npos) {
      const long frame = std::stol(line.substr(line.find(run) + run.size() + 1));
      EXPECT_GT(std::labs(frame - 60), 16) << line;
    }
  }
}

TEST_F(KnnCli, BadArgumentsAreUsageErrorsAndWriteNothing) {
  const std::string prefix = (tmp / "bad").string();
  EXPECT_EQ(cli("knn " + db() + " --k 0 --metric angle --out " + quote(prefix)).exit_code, 2);
  EXPECT_EQ(cli("knn " + db() + " --k 3 --metric nope --out " + quote(prefix)).exit_code, 2);
  EXPECT_EQ(cli("knn " + db() + " --k 3 --metric angle --exclude-trial --exclude-window 3 --out " + quote(prefix))
                .exit_code,
            2);
  EXPECT_EQ(cli("knn " + db() + " --frames 0:3 --k 9 --metric angle --out " + quote(prefix)).exit_code, 2);
  EXPECT_FALSE(fs::exists(prefix + ".indices.npy"));
  EXPECT_FALSE(fs::exists(prefix + ".rows.tsv"));
}

}  // namespace
