// `reproduce` end to end: a quick run on the shared data (keys of cli.md, numbers in
// range, files written), skipping on a reduced data folder, the same numbers for
// any thread count, and the trials following the seed.
#include "posegeo/experiments/reproduce.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/core/error.hpp"

namespace posegeo {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("posegeo-exp-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_unit(const json& j, const std::string& key, const std::string& where) {
  ASSERT_TRUE(j.contains(key) && j[key].is_number()) << where << "." << key << " missing: " << j.dump().substr(0, 300);
  const double v = j[key].get<double>();
  EXPECT_GE(v, 0.0) << where << "." << key;
  EXPECT_LE(v, 1.0) << where << "." << key;
}

// Everything but the clocks.
json without_timing(json j) {
  j.erase("seconds");
  j.erase("timing");
  j.erase("threads");
  j["data"].erase("dir");
  return j;
}

ReproduceOptions quick_options(const std::string& data, const std::string& out) {
  ReproduceOptions o;
  o.data_dir = data;
  o.out_dir = out;
  o.quick = true;
  return o;
}

class QuickRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(temp_dir("quick"));
    results_ = new json(json::parse(reproduce(quick_options(find_data_dir(), *out_))));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
    delete results_;
  }
  static std::string* out_;
  static json* results_;
};
std::string* QuickRun::out_ = nullptr;
json* QuickRun::results_ = nullptr;

TEST_F(QuickRun, HasTheKeysOfCliMdWithSaneValues) {
  const json& r = *results_;
  EXPECT_EQ(r["data"]["trials"], 251);
  EXPECT_EQ(r["data"]["frames"], 352274);
  EXPECT_EQ(r["seed"], 2012);
  EXPECT_TRUE(r["seconds"].is_number());

  const json& ratio = r["ratio"];
  ASSERT_FALSE(ratio.contains("skipped")) << ratio.dump();
  EXPECT_EQ(ratio["segments"], 10);
  EXPECT_EQ(ratio["pairs"], 20);
  for (const char* k : {"min", "median", "max"}) {
    EXPECT_GT(ratio[k].get<double>(), 0.0) << k;
    EXPECT_LE(ratio[k].get<double>(), 1.0 + 1e-12) << k;  // the geodesic is never longer than the line
  }
  EXPECT_LE(ratio["min"].get<double>(), ratio["median"].get<double>());
  EXPECT_LE(ratio["median"].get<double>(), ratio["max"].get<double>());

  const json& fc = r["mds_first_component"];
  ASSERT_FALSE(fc.contains("skipped")) << fc.dump();
  EXPECT_EQ(fc["sequences"], 24);
  expect_unit(fc["angle"], "median", "mds_first_component.angle");
  expect_unit(fc["geodesic-approx"], "median", "mds_first_component.geodesic-approx");
  expect_unit(fc, "mann_whitney_p", "mds_first_component");

  const json& tp = r["mds_two_persons"];
  ASSERT_FALSE(tp.contains("skipped")) << tp.dump();
  for (const char* m : {"angle", "geodesic-approx"}) {
    const double s = tp[m]["person_silhouette"].get<double>();
    EXPECT_TRUE(s >= -1 && s <= 1) << m;
  }
  EXPECT_NE(tp["persons"][0], tp["persons"][1]);

  for (const char* key : {"classification", "classification_one_person"}) {
    const json& c = r[key];
    ASSERT_FALSE(c.contains("skipped")) << key << ": " << c.dump();
    EXPECT_EQ(c["fps"], 12);
    EXPECT_GT(c["frames"].get<int>(), 0);
    for (const char* m : {"angle", "position", "spheres", "geodesic-approx"}) {
      expect_unit(c[m], "frame_accuracy", std::string(key) + "." + m);
      expect_unit(c[m], "sequence_accuracy", std::string(key) + "." + m);
    }
    expect_unit(c["baseline"], "frame_accuracy", key);
    EXPECT_FALSE(c.contains("geodesic"));  // only with options.exact
  }
  EXPECT_EQ(r["classification"]["walk"], 4);
  EXPECT_EQ(r["classification"]["run"], 4);
  EXPECT_EQ(r["classification_one_person"]["subject"], "16");

  for (const char* key : {"clustering", "clustering_one_person"}) {
    const json& c = r[key];
    ASSERT_FALSE(c.contains("skipped")) << key;
    EXPECT_GT(c["tasks"].get<int>(), 0);
    for (const char* m : {"angle", "position", "spheres", "geodesic-approx"}) {
      const json& x = c[m];
      EXPECT_EQ(x["tasks_with_two_clusters"].get<int>() + x["tasks_without_two_clusters"].get<int>(), c["tasks"]);
      if (!x["mean_accuracy"].is_null()) expect_unit(x, "mean_accuracy", std::string(key) + "." + m);
    }
  }
  EXPECT_EQ(r["clustering"]["tasks"], 16);

  const json& mp = r["mean_pose"];
  ASSERT_FALSE(mp.contains("skipped")) << mp.dump();
  // The Euclidean mean of positions shortens bones (the intrinsic mean's are exact by
  // construction, and its objective cannot rise from its start: neither is tested).
  EXPECT_GT(mp["euclidean_mean"]["max_relative_bone_error"].get<double>(), 0.01);
}

TEST_F(QuickRun, WritesResultsReportAndFigures) {
  const json on_disk = json::parse(slurp(*out_ + "/results.json"));
  EXPECT_EQ(on_disk["ratio"], (*results_)["ratio"]);
  const std::string report = slurp(*out_ + "/report.md");
  EXPECT_NE(report.find("mocap.cs.cmu.edu"), std::string::npos);
  EXPECT_NE(report.find("NSF EIA-0196217"), std::string::npos);
  for (const char* section : {"§3.1", "§3.2", "§3.3", "§3.4", "fig. 1b"})
    EXPECT_NE(report.find(section), std::string::npos) << section;
  const json& fig = (*results_)["figures"];
  ASSERT_EQ(fig["status"], "ok") << fig.dump();
  for (const char* f : {"fig1b.png", "fig3a.png", "fig3b.png", "fig4a.png", "fig4b.png", "fig4c.png"}) {
    const std::string p = *out_ + "/figures/" + f;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 5000u) << p;
    EXPECT_EQ(slurp(p).substr(1, 3), "PNG") << p;
    EXPECT_NE(report.find(std::string("(figures/") + f + ")"), std::string::npos) << f;
  }
}

// A folder with a few shared trials: walks of one person only (subject 16), two
// runs of 16 and one of 09, no jumping jacks.
std::string reduced_folder() {
  const std::string src = fs::absolute(find_data_dir()).string();
  const std::string dir = temp_dir("reduced");
  std::ifstream in(src + "/manifest.tsv");
  std::ofstream out(dir + "/manifest.tsv");
  std::string line;
  std::getline(in, line);
  out << line << '\n';
  const std::vector<std::string> keep{"16_15", "16_21", "16_35", "16_36", "09_01"};
  while (std::getline(in, line)) {
    const std::string trial = line.substr(0, line.find('\t'));
    if (std::find(keep.begin(), keep.end(), trial) == keep.end()) continue;
    out << line << '\n';
    const std::string subject = trial.substr(0, trial.find('_'));
    fs::create_directories(dir + "/subjects/" + subject);
    for (const std::string& f : {trial + ".amc.gz", subject + ".asf"}) {
      const std::string to = dir + "/subjects/" + subject + "/" + f;
      if (!fs::exists(fs::symlink_status(to))) fs::create_symlink(src + "/subjects/" + subject + "/" + f, to);
    }
  }
  return dir;
}

TEST(Reproduce, SkipsWhatAReducedFolderCannotSupport) {
  const std::string data = reduced_folder();
  const std::string out1 = temp_dir("reduced-out1"), out2 = temp_dir("reduced-out2");
  ReproduceOptions o = quick_options(data, out1);
  o.figures = false;
  o.threads = 1;
  const json a = json::parse(reproduce(o));
  EXPECT_EQ(a["data"]["trials"], 5);
  EXPECT_FALSE(a["ratio"].contains("skipped"));
  EXPECT_FALSE(a["mds_first_component"].contains("skipped"));
  EXPECT_EQ(a["mds_first_component"]["sequences"], 5);
  EXPECT_TRUE(a["mds_two_persons"].contains("skipped"));
  EXPECT_TRUE(a["classification"].contains("skipped"));
  EXPECT_TRUE(a["clustering"].contains("skipped"));
  EXPECT_TRUE(a["mean_pose"].contains("skipped"));
  EXPECT_NE(a["mean_pose"]["skipped"].get<std::string>().find("jumping"), std::string::npos);
  // Subject 16 has two walks and two runs here: the control runs.
  ASSERT_FALSE(a["classification_one_person"].contains("skipped")) << a["classification_one_person"].dump();
  EXPECT_EQ(a["classification_one_person"]["walk"], 2);
  EXPECT_EQ(a["clustering_one_person"]["tasks"], 4);
  EXPECT_EQ(a["figures"]["status"], "disabled");
  const std::string report = slurp(out1 + "/report.md");
  EXPECT_NE(report.find("Skipped:"), std::string::npos);
  EXPECT_NE(report.find(a["classification"]["skipped"].get<std::string>()), std::string::npos);

  // Two threads: the same numbers.
  o.out_dir = out2;
  o.threads = 2;
  const json b = json::parse(reproduce(o));
  EXPECT_EQ(without_timing(a).dump(), without_timing(b).dump());

  // Another seed: other pairs in the ratio experiment.
  o.seed = 7;
  const json c = json::parse(reproduce(o));
  EXPECT_EQ(c["seed"], 7);
  EXPECT_NE(c["ratio"]["frame_pairs"], a["ratio"]["frame_pairs"]);
  for (const auto& d : {data, out1, out2}) fs::remove_all(d);
}

TEST(Reproduce, ReportsMissingPythonAndGoesOn) {
  const std::string data = reduced_folder();
  const std::string out = temp_dir("nopython");
  ReproduceOptions o = quick_options(data, out);
  const char* old = std::getenv("POSEGEO_PYTHON3");
  const std::string saved = old ? old : "";
  setenv("POSEGEO_PYTHON3", "/nonexistent/python3", 1);
  const json r = json::parse(reproduce(o));
  if (old) setenv("POSEGEO_PYTHON3", saved.c_str(), 1);
  else unsetenv("POSEGEO_PYTHON3");
  EXPECT_EQ(r["figures"]["status"], "unavailable");
  EXPECT_NE(r["figures"]["reason"].get<std::string>().find("/nonexistent/python3"), std::string::npos);
  EXPECT_FALSE(r["ratio"].contains("skipped"));
  EXPECT_TRUE(fs::exists(out + "/results.json"));
  EXPECT_NE(slurp(out + "/report.md").find("was not drawn"), std::string::npos);
  for (const auto& d : {data, out}) fs::remove_all(d);
}

TEST(Reproduce, ReportsAMissingManifestAsInputError) {
  const std::string empty = temp_dir("empty");
  ReproduceOptions o = quick_options(empty, empty + "/out");
  EXPECT_THROW(reproduce(o), InputError);
  o.data_dir.clear();
  EXPECT_THROW(reproduce(o), UsageError);
  fs::remove_all(empty);
}

}  // namespace
}  // namespace posegeo
