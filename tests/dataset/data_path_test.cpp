// find_data_dir and read_manifest.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/core/error.hpp"

namespace posegeo {
namespace {

std::string tmpdir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/data_path_test_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}

TEST(DataPath, FindsTheSharedDataFromTheRepositoryRoot) {
  // Tests run with cwd = repository root; the data is ../shared/data/cmu there
  // (or wherever $POSEGEO_DATA points).
  const std::string dir = find_data_dir();
  EXPECT_EQ(std::ifstream(dir + "/manifest.tsv").good(), true);
}

TEST(DataPath, ExplicitAndEnvironment) {
  const std::string d = tmpdir("explicit");
  EXPECT_THROW(find_data_dir(d), InputError);  // no manifest.tsv
  EXPECT_THROW(find_data_dir(d + "/missing"), InputError);
  std::ofstream(d + "/manifest.tsv") << "trial\tsubject\tfile\tasf\tframes\n";
  EXPECT_EQ(find_data_dir(d), d);
  const char* old = std::getenv("POSEGEO_DATA");
  const std::string saved = old ? old : "";
  ::setenv("POSEGEO_DATA", d.c_str(), 1);
  EXPECT_EQ(find_data_dir(), d);
  ::setenv("POSEGEO_DATA", (d + "/missing").c_str(), 1);
  EXPECT_NE(find_data_dir(), d + "/missing");  // falls through to the next candidate
  if (old) ::setenv("POSEGEO_DATA", saved.c_str(), 1);
  else ::unsetenv("POSEGEO_DATA");
}

TEST(Manifest, SharedManifest) {
  const auto m = read_manifest(find_data_dir());
  ASSERT_EQ(m.size(), 251u);
  EXPECT_EQ(m[0].trial, "01_01");
  EXPECT_EQ(m[0].subject, "01");
  EXPECT_EQ(m[0].file, "subjects/01/01_01.amc.gz");
  EXPECT_EQ(m[0].asf, "subjects/01/01.asf");
  EXPECT_EQ(m[0].frames, 2751);
  EXPECT_EQ(m[0].label, "playground");
  EXPECT_EQ(m[0].description, "playground - forward jumps, turn around");
  EXPECT_EQ(m[0].fps, 120.0);
  long total = 0;
  for (const auto& e : m) total += e.frames;
  EXPECT_EQ(total, 352274);
}

TEST(Manifest, ColumnsByHeaderNameAndErrorsWithLines) {
  const std::string d = tmpdir("manifest");
  auto write = [&](const std::string& s) { std::ofstream(d + "/manifest.tsv", std::ios::binary) << s; };
  write("fps\tframes\tasf\tfile\ttrial\tsubject\tdescription\r\n60\t10\ta.asf\tm.amc\t1_1\t1\twalk,  fast \r\n\n");
  auto m = read_manifest(d);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].fps, 60.0);
  EXPECT_EQ(m[0].frames, 10);
  EXPECT_EQ(m[0].trial, "1_1");
  EXPECT_EQ(m[0].description, "walk,  fast ");
  EXPECT_EQ(m[0].label, "");
  struct Bad {
    std::string text;
    long line;
    std::string message;
  };
  const Bad bad[] = {
      {"trial\tsubject\tfile\tasf\n", 1, "header has no 'frames' column"},
      {"trial\tsubject\tfile\tasf\tframes\nx\t1\tm\ta\t5\nx\t1\tm\ta\n", 3, "line has 4 columns, the header 5"},
      {"trial\tsubject\tfile\tasf\tframes\nx\t1\tm\ta\t-5\n", 2, "frames is not a non-negative integer: '-5'"},
      {"trial\tsubject\tfile\tasf\tframes\tfps\nx\t1\tm\ta\t5\tfast\n", 2, "fps is not a positive number: 'fast'"},
      {"trial\ttrial\n", 1, "column 'trial' appears twice in the header"},
      {"", 1, "empty file"},
  };
  for (const Bad& b : bad) {
    write(b.text);
    try {
      read_manifest(d);
      ADD_FAILURE() << b.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), d + "/manifest.tsv");
      EXPECT_EQ(e.line(), b.line) << b.text;
      EXPECT_EQ(e.message(), b.message);
    }
  }
}

}  // namespace
}  // namespace posegeo
