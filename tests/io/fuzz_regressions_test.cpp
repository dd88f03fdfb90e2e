// Replays every fuzzing finding (fuzz/regressions/<target>/*) and every seed
// (fuzz/corpus/<target>/*) in the normal build, through the same harness the
// libFuzzer targets use (fuzz/harness.hpp): each input must be read or rejected
// with posegeo::InputError (UsageError for pose references), never crash, never
// throw anything else, never break the write-then-read round trip. The fuzz
// build replays the same files under ASan/UBSan (ctest -L fuzz, fuzz/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "fuzz/harness.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kFuzzDir = fs::path(POSEGEO_SOURCE_DIR) / "fuzz";

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<fs::path> inputs(const std::string& kind, const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = kFuzzDir / kind / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string().rfind("README", 0) != 0) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Runs `run` on every input of the target; InputError is the one expected error.
template <class Run>
int replay(const std::string& target, Run run) {
  int n = 0;
  for (const char* kind : {"regressions", "corpus"}) {
    for (const fs::path& p : inputs(kind, target)) {
      SCOPED_TRACE(p.string());
      const std::string data = bytes(p);
      try {
        run(std::string_view(data));
      } catch (const posegeo::InputError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << p << ": unexpected " << typeid(e).name() << ": " << e.what();
      }
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegressions, Asf) {
  EXPECT_GT(replay("asf", [](std::string_view d) { posegeo::fuzz::run_asf(d); }), 0);
}

TEST(FuzzRegressions, Amc) {
  const posegeo::Skeleton cmu = posegeo::read_asf((kFuzzDir / "amc_skeleton.asf").string());
  EXPECT_GT(replay("amc", [&](std::string_view d) { posegeo::fuzz::run_amc(d, cmu); }), 0);
}

TEST(FuzzRegressions, Bvh) {
  EXPECT_GT(replay("bvh", [](std::string_view d) { posegeo::fuzz::run_bvh(d); }), 0);
}

TEST(FuzzRegressions, PoseRef) {
  // Pose references reject with UsageError only.
  int n = 0;
  for (const char* kind : {"regressions", "corpus"})
    for (const fs::path& p : inputs(kind, "pose_ref")) {
      SCOPED_TRACE(p.string());
      const std::string data = bytes(p);
      try {
        posegeo::fuzz::run_pose_ref(data);
      } catch (const posegeo::UsageError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << p << ": unexpected " << typeid(e).name() << ": " << e.what();
      }
      ++n;
    }
  EXPECT_GT(n, 0);
}

// The harness's own oracle must work: a known-good input passes it, and the
// seeds include inputs that must be rejected.
TEST(FuzzRegressions, HarnessAcceptsGoodAndRejectsBad) {
  EXPECT_NO_THROW(posegeo::fuzz::run_bvh(bytes(fs::path(POSEGEO_TEST_DATA) / "mini.bvh")));
  EXPECT_NO_THROW(posegeo::fuzz::run_asf(bytes(fs::path(POSEGEO_TEST_DATA) / "mini.asf")));
  EXPECT_NO_THROW(posegeo::fuzz::run_pose_ref("x.amc@-1"));  // from the end
  EXPECT_THROW(posegeo::fuzz::run_pose_ref("x.amc@-"), posegeo::UsageError);
  EXPECT_THROW(posegeo::fuzz::run_bvh("HIERARCHY\nROOT a\n{\n"), posegeo::InputError);
}

}  // namespace
