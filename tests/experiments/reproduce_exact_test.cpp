// `reproduce --exact` (quick): results.json's "exact" object, whose status counts
// cover every distinct pair of the exact-geodesic matrix, and its numbers the
// same for any thread count (the warm-started rows are one task each).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/experiments/reproduce.hpp"

namespace posegeo {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json quick_exact(int threads) {
  const fs::path out = fs::temp_directory_path() / ("posegeo-exact-" + std::to_string(getpid()) + "-" +
                                                    std::to_string(threads));
  fs::remove_all(out);
  ReproduceOptions o;
  o.data_dir = find_data_dir();
  o.out_dir = out.string();
  o.quick = true;
  o.exact = true;
  o.figures = false;
  o.threads = threads;
  json r = json::parse(reproduce(o));
  fs::remove_all(out);
  return r;
}

TEST(ReproduceExact, ResultsSayHowTheExactMatrixWasComputed) {
  json r = quick_exact(2);
  const json& e = r.at("exact");
  ASSERT_TRUE(e.is_object()) << e.dump();
  EXPECT_TRUE(e.at("enabled").get<bool>());
  EXPECT_EQ(e.at("frame_rate").get<double>(), 1.0);  // quick; the full run is at 12 Hz
  EXPECT_TRUE(e.at("warm_start").get<bool>());
  EXPECT_GE(e.at("seconds").get<double>(), 0.0);
  long solves = 0;
  for (const auto& [status, n] : e.at("status_counts").items()) solves += n.get<long>();
  const long frames = r.at("classification_exact").at("frames").get<long>();
  EXPECT_EQ(solves, frames * (frames - 1) / 2);
  EXPECT_TRUE(r.at("classification_exact").contains("geodesic"));

  json one = quick_exact(1);
  for (json* j : {&one, &r}) {
    j->erase("seconds");
    j->erase("timing");
    j->erase("threads");
    (*j)["exact"].erase("seconds");
    (*j)["data"].erase("dir");
  }
  EXPECT_EQ(one.dump(), r.dump());
}

}  // namespace
}  // namespace posegeo
