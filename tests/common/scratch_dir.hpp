#pragma once
// A fresh folder per test, removed after it, for tests that write files and then
// check what the folder holds (a leftover temporary shows in names()).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace posegeo::test {

struct ScratchDirTest : ::testing::Test {
  std::filesystem::path d;
  void SetUp() override {
    d = std::filesystem::path(::testing::TempDir()) /
        ("posegeo_" + std::to_string(::getpid()) + "_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
  }
  void TearDown() override { std::filesystem::remove_all(d); }
  std::string p(const std::string& name) const { return (d / name).string(); }
  static void spit(const std::filesystem::path& f, const std::string& s) {
    std::ofstream(f, std::ios::binary) << s;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (const auto& e : std::filesystem::directory_iterator(d)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
};

}  // namespace posegeo::test
