// scripts/fetch-cmu against a local copy of a few trials (plain AMC, laid out
// like mocap.cs.cmu.edu/subjects): the folder it writes must match the shared
// data for those trials, file for file and manifest line for manifest line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/io/text_file.hpp"

namespace posegeo {
namespace {

const std::string kScript = std::string(POSEGEO_SOURCE_DIR) + "/scripts/fetch-cmu";

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::map<std::string, std::string> manifest_lines(const std::string& path) {
  std::map<std::string, std::string> out;
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  out["header"] = line;
  while (std::getline(in, line)) out[line.substr(0, line.find('\t'))] = line;
  return out;
}

class FetchCmu : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = find_data_dir();
    root_ = ::testing::TempDir() + "/fetch_cmu_test_" + std::to_string(::getpid());
    server_ = root_ + "/server/subjects";
    ASSERT_EQ(sh("rm -rf '" + root_ + "' && mkdir -p '" + server_ + "'"), 0);
    // A two-digit subject, another, and a three-digit one.
    for (const auto& [s, t] : std::vector<std::pair<std::string, std::string>>{
             {"16", "16_35"}, {"02", "02_01"}, {"135", "135_02"}, {"16", "16_36"}}) {
      ASSERT_EQ(sh("mkdir -p '" + server_ + "/" + s + "' && cp '" + data_ + "/subjects/" + s + "/" + s + ".asf' '" +
                   server_ + "/" + s + "/' && gzip -dc '" + data_ + "/subjects/" + s + "/" + t + ".amc.gz' > '" +
                   server_ + "/" + s + "/" + t + ".amc'"),
                0);
    }
  }
  void TearDown() override { sh("rm -rf '" + root_ + "'"); }

  void expect_matches_shared(const std::string& out, const std::vector<std::string>& trials) {
    const auto mine = manifest_lines(out + "/manifest.tsv");
    const auto shared = manifest_lines(data_ + "/manifest.tsv");
    EXPECT_EQ(mine.at("header"), "trial\tsubject\tfile\tasf\tframes\tlabel\tdescription\tfps");
    EXPECT_EQ(mine.size(), trials.size() + 1);
    for (const std::string& t : trials) {
      ASSERT_TRUE(mine.count(t)) << t;
      EXPECT_EQ(mine.at(t), shared.at(t));
      const std::string s = t.substr(0, t.find('_'));
      const std::string amc = "/subjects/" + s + "/" + t + ".amc.gz", asf = "/subjects/" + s + "/" + s + ".asf";
      EXPECT_EQ(slurp(out + asf), slurp(data_ + asf)) << asf;
      // Same text inside, and a gzip header without name or time stamp (gzip -n).
      EXPECT_EQ(read_file(out + amc), read_file(data_ + amc)) << amc;
      const std::string gz = slurp(out + amc);
      ASSERT_GT(gz.size(), 10u);
      EXPECT_EQ(gz.substr(0, 3), std::string("\x1f\x8b\x08", 3));
      EXPECT_EQ(gz[3] & 0x08, 0) << "no file name";
      EXPECT_EQ(gz.substr(4, 4), std::string(4, '\0')) << "time stamp 0";
    }
  }

  std::string data_, root_, server_;
};

TEST_F(FetchCmu, NamedTrialsFromAFileUrl) {
  const std::string out = root_ + "/out";
  ASSERT_EQ(sh(kScript + " --quiet --out '" + out + "' --base-url 'file://" + server_ + "' --index '" + data_ +
               "/cmu_trials_index.tsv' 16_35 2_1 135_02"),
            0);
  expect_matches_shared(out, {"16_35", "02_01", "135_02"});
  // A second run adds to the manifest and keeps it sorted (subject, trial).
  ASSERT_EQ(sh(kScript + " --quiet --out '" + out + "' --base-url '" + server_ + "' --index '" + data_ +
               "/cmu_trials_index.tsv' 16_36"),
            0);
  expect_matches_shared(out, {"16_35", "02_01", "135_02", "16_36"});
  const std::string m = slurp(out + "/manifest.tsv");
  EXPECT_LT(m.find("\n02_01\t"), m.find("\n16_35\t"));
  EXPECT_LT(m.find("\n16_36\t"), m.find("\n135_02\t"));
}

TEST_F(FetchCmu, TrialsOfAManifestFromALocalFolder) {
  const std::string out = root_ + "/out2", list = root_ + "/list.tsv";
  std::ofstream(list) << "trial\tlabel\n16_35\trun\n135_02\tx\n";
  ASSERT_EQ(sh(kScript + " --quiet --out '" + out + "' --base-url '" + server_ + "' --index '" + data_ +
               "/cmu_trials_index.tsv' --manifest '" + list + "'"),
            0);
  expect_matches_shared(out, {"16_35", "135_02"});
  // The manifest it wrote is one posegeo reads.
  const auto entries = read_manifest(out);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].frames, 162);
}

TEST_F(FetchCmu, WithoutIndexLabelsAreUnknown) {
  const std::string out = root_ + "/out3";
  ASSERT_EQ(sh(kScript + " --quiet --out '" + out + "' --base-url '" + server_ + "' 16_35 2>/dev/null"), 0);
  const auto mine = manifest_lines(out + "/manifest.tsv");
  EXPECT_EQ(mine.at("16_35"), "16_35\t16\tsubjects/16/16_35.amc.gz\tsubjects/16/16.asf\t162\tunknown\tunknown\t120");
}

TEST_F(FetchCmu, FailuresAndBadArguments) {
  const std::string out = root_ + "/out4";
  // A trial the server lacks: exit 1, nothing half written, the others kept.
  EXPECT_EQ(sh(kScript + " --quiet --out '" + out + "' --base-url '" + server_ + "' 16_35 16_99 2>/dev/null"), 1);
  EXPECT_FALSE(std::ifstream(out + "/subjects/16/16_99.amc.gz").good());
  EXPECT_TRUE(std::ifstream(out + "/subjects/16/16_35.amc.gz").good());
  EXPECT_EQ(manifest_lines(out + "/manifest.tsv").size(), 2u);
  EXPECT_EQ(sh("ls -A '" + out + "/subjects/16' | grep -q fetch-cmu"), 1) << "a temporary file was left";
  EXPECT_EQ(sh(kScript + " --out '" + out + "' not-a-trial 2>/dev/null"), 2);
  EXPECT_EQ(sh(kScript + " --out '" + out + "' 2>/dev/null"), 2);
}

}  // namespace
}  // namespace posegeo
