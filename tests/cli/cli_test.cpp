// The command line as a user runs it: JSON keys of cli.md, values checked against
// the library and the data files, exit codes and messages of conventions.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cmu_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using posegeo::test::cli;
using posegeo::test::quote;
using Json = nlohmann::json;

namespace {

struct CliTest : ::testing::Test {
  std::string asf16 = posegeo::test::cmu("subjects/16/16.asf");
  std::string run16 = posegeo::test::cmu("subjects/16/16_35.amc.gz");
  std::string walk02 = posegeo::test::cmu("subjects/02/02_01.amc.gz");
  fs::path tmp;
  void SetUp() override {
    tmp = fs::temp_directory_path() / ("posegeo_cli_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(tmp);
  }
  void TearDown() override { fs::remove_all(tmp); }
  Json json_of(const std::string& args) {
    auto r = cli(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return Json::parse(r.out);
  }
};

TEST_F(CliTest, InfoMatchesTheManifestAndTheSkeletonFile) {
  Json j = json_of("info --asf " + quote(asf16) + " " + quote(run16) + " --json");
  EXPECT_EQ(j["skeleton"]["joints"], 31);
  EXPECT_EQ(j["skeleton"]["bones"], 30);
  EXPECT_EQ(j["skeleton"]["dofs"], 56);
  EXPECT_EQ(j["skeleton"]["root_dofs"], 6);
  EXPECT_DOUBLE_EQ(j["skeleton"]["length_unit"].get<double>(), 0.45);
  EXPECT_EQ(j["skeleton"]["names"][0], "root");
  EXPECT_EQ(j["skeleton"]["names"][1], "lhipjoint");
  // The manifest counted the frames independently of posegeo.
  long frames = -1;
  for (const auto& e : posegeo::read_manifest(posegeo::test::cmu_dir()))
    if (e.trial == "16_35") frames = e.frames;
  EXPECT_EQ(j["motion"]["frames"], frames);
  EXPECT_EQ(j["motion"]["fps"], 120);
}

TEST_F(CliTest, InfoFindsTheSkeletonBesideTheMotion) {
  Json j = json_of("info " + quote(run16) + " --json");
  EXPECT_EQ(j["skeleton"]["dofs"], 56);
}

TEST_F(CliTest, FkJsonAndCsvAgreeAndKeepBoneLengths) {
  Json j = json_of("fk --asf " + quote(asf16) + " " + quote(run16) + " --frames 0,10,20 --json");
  ASSERT_EQ(j["frames"].size(), 3u);
  EXPECT_EQ(j["frames"][1]["index"], 10);
  auto s = posegeo::read_asf(asf16);
  for (const auto& f : j["frames"]) {
    const auto& p = f["positions"];
    ASSERT_EQ(p.size(), 31u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p[0][k].get<double>(), 0.0);  // pose only: root at 0
    for (int b = 0; b < s.num_bones(); ++b) {
      int parent = s.bones[b].parent + 1;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(p[b + 1][k].get<double>() - p[parent][k].get<double>(), 2);
      double norm_d = s.bones[b].direction.norm();
      EXPECT_NEAR(std::sqrt(d2), s.bones[b].length * norm_d, 1e-9) << s.bones[b].name;
    }
  }
  auto csv = cli("fk --asf " + quote(asf16) + " " + quote(run16) + " --frames 0,10,20");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  std::istringstream lines(csv.out);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("index,root_x,root_y,root_z,lhipjoint_x,", 0), 0u);
  std::getline(lines, row);
  std::getline(lines, row);  // frame 10
  std::vector<double> values;
  std::stringstream cells(row);
  for (std::string c; std::getline(cells, c, ',');) values.push_back(std::stod(c));
  ASSERT_EQ(values.size(), 1u + 93u);
  EXPECT_EQ(values[0], 10);
  for (int q = 0; q < 93; ++q) EXPECT_EQ(values[1 + q], j["frames"][1]["positions"][q / 3][q % 3].get<double>());
}

TEST_F(CliTest, FkGlobalPutsTheRootWhereTheFileSays) {
  // 16_35 frame 1 root line: "root 0.948937 18.0131 -32.5725 ..." (the data file itself).
  Json j = json_of("fk --asf " + quote(asf16) + " " + quote(run16) + " --frames 0 --global --json");
  const auto& root = j["frames"][0]["positions"][0];
  EXPECT_DOUBLE_EQ(root[0].get<double>(), 0.948937);
  EXPECT_DOUBLE_EQ(root[1].get<double>(), 18.0131);
  EXPECT_DOUBLE_EQ(root[2].get<double>(), -32.5725);
}

TEST_F(CliTest, DistanceReportsEveryMeasureAndTheGeodesic) {
  Json j = json_of("distance --asf " + quote(asf16) + " " + quote(run16 + "@0") + " " + quote(run16 + "@30") +
                   " --json");
  EXPECT_EQ(j["segments"], 10);
  for (const char* k : {"angle", "position", "spheres", "geodesic-approx", "geodesic"})
    ASSERT_TRUE(j["distances"].contains(k)) << k;
  for (const char* k : {"length", "line_length", "ratio", "energy", "iterations", "converged", "seconds"})
    ASSERT_TRUE(j["geodesic"].contains(k)) << k;
  auto s = posegeo::read_asf(asf16);
  auto m = posegeo::read_amc(run16, s);
  Eigen::VectorXd a = m.theta.row(0).transpose(), b = m.theta.row(30).transpose();
  EXPECT_NEAR(j["distances"]["angle"].get<double>(), (a - b).norm(), 1e-12);
  EXPECT_NEAR(j["distances"]["position"].get<double>(),
              (posegeo::forward_kinematics(s, a) - posegeo::forward_kinematics(s, b)).norm(), 1e-9);
  const double approx = j["distances"]["geodesic-approx"], geo = j["distances"]["geodesic"];
  const double pos = j["distances"]["position"];
  EXPECT_LE(pos, geo + 1e-9);  // a curve is never shorter than the chord
  EXPECT_LE(geo, approx + 1e-9);
  EXPECT_NEAR(j["geodesic"]["ratio"].get<double>(), geo / approx, 1e-12);
  EXPECT_LE(j["geodesic"]["energy"].get<double>(), j["geodesic"]["line_energy"].get<double>() + 1e-12);
}

TEST_F(CliTest, DistanceAcrossSubjectsUsesTheReferenceSkeleton) {
  // 02_01 is read with 02.asf, then mapped by bone name onto 16.asf.
  Json j = json_of("distance --asf " + quote(asf16) + " " + quote(run16 + "@0") + " " + quote(walk02 + "@0") +
                   " --metric angle,position --json");
  auto s16 = posegeo::read_asf(asf16);
  auto s02 = posegeo::read_asf(posegeo::test::cmu("subjects/02/02.asf"));
  auto m02 = posegeo::retarget(posegeo::read_amc(walk02, s02), s02, s16);
  auto m16 = posegeo::read_amc(run16, s16);
  EXPECT_NEAR(j["distances"]["angle"].get<double>(), (m16.theta.row(0) - m02.theta.row(0)).norm(), 1e-12);
}

TEST_F(CliTest, GeodesicWritesAPlayableMotion) {
  for (std::string ext : {".amc", ".bvh"}) {
    fs::path out = tmp / ("g" + ext);
    Json j = json_of("geodesic --asf " + quote(asf16) + " " + quote(run16 + "@0") + " " + quote(run16 + "@40") +
                     " --segments 8 --out " + quote(out.string()) + " --json");
    EXPECT_EQ(j["out"], out.string());
    ASSERT_TRUE(fs::exists(out));
    // A BVH is its own model (the ASF's names do not match its joints).
    Json info = json_of("info " + (ext == ".amc" ? "--asf " + quote(asf16) + " " : std::string()) +
                        quote(out.string()) + " --json");
    EXPECT_EQ(info["motion"]["frames"], 9);
  }
  // The AMC's end frames are the two poses.
  auto s = posegeo::read_asf(asf16);
  auto m = posegeo::read_amc(run16, s);
  auto g = posegeo::read_amc((tmp / "g.amc").string(), s);
  EXPECT_LT((g.theta.row(0) - m.theta.row(0)).norm(), 1e-12);
  EXPECT_LT((g.theta.row(8) - m.theta.row(40)).norm(), 1e-12);
  EXPECT_EQ(g.root.norm(), 0.0);
  // --line writes θ₀ + (n/N)(θ_N − θ₀).
  fs::path line = tmp / "line.amc";
  json_of("geodesic --asf " + quote(asf16) + " " + quote(run16 + "@0") + " " + quote(run16 + "@40") +
          " --segments 8 --line --out " + quote(line.string()) + " --json");
  auto l = posegeo::read_amc(line.string(), s);
  Eigen::RowVectorXd mid = 0.5 * (m.theta.row(0) + m.theta.row(40));
  EXPECT_LT((l.theta.row(4) - mid).norm(), 1e-12);
}

TEST_F(CliTest, MatrixIsTheLibrarysMeasureAndNumpyReadsIt) {
  fs::path out = tmp / "D.npy", labels = tmp / "labels.tsv";
  Json j = json_of("matrix --asf " + quote(asf16) + " " + quote(run16) + " " + quote(walk02) +
                   " --metric angle --frames 0:100 --fps 12 --out " + quote(out.string()) + " --labels " +
                   quote(labels.string()) + " --threads 2 --json");
  EXPECT_EQ(j["n"], 20);  // indices 0, 10, ..., 90 of each motion
  EXPECT_EQ(j["pairs"], 190);
  EXPECT_EQ(j["metric"], "angle");
  EXPECT_EQ(j["threads"], 2);
  auto D = posegeo::read_npy(out.string());
  ASSERT_EQ(D.rows(), 20);
  auto s = posegeo::read_asf(asf16);
  auto m = posegeo::read_amc(run16, s);
  EXPECT_NEAR(D(1, 3), (m.theta.row(10) - m.theta.row(30)).norm(), 1e-12);
  EXPECT_EQ(D(4, 4), 0.0);
  std::string tsv = posegeo::test::slurp(labels);
  EXPECT_EQ(tsv.rfind("row\tfile\tindex\ttime\ttrial\tlabel\n0\t", 0), 0u);
  // `file` is relative to the TSV's own folder (docs/cli.md).
  namespace fs = std::filesystem;
  const std::string rel02 = fs::weakly_canonical(walk02).lexically_relative(fs::weakly_canonical(labels.parent_path())).string();
  EXPECT_NE(tsv.find("\n11\t" + rel02 + "\t10\t" + std::to_string(10.0 / 120).substr(0, 6)), std::string::npos) << tsv.substr(0, 300);
  auto py = posegeo::test::run(std::string(POSEGEO_PYTHON3) + " -c " +
                               quote("import numpy as np,sys; D=np.load(sys.argv[1]); "
                                     "assert D.dtype==np.float64 and D.shape==(20,20); "
                                     "assert (D==D.T).all() and (np.diag(D)==0).all(); print(D[1,3])") +
                               " " + quote(out.string()));
  ASSERT_EQ(py.exit_code, 0) << py.err;
  EXPECT_NEAR(std::stod(py.out), D(1, 3), 1e-15);
}

TEST_F(CliTest, UsageErrorsExitWithTwo) {
  const std::string a = quote(run16 + "@0");
  struct Case {
    std::string args, message;
  } cases[] = {
      {"distance --asf " + quote(asf16) + " " + a + " " + quote(run16 + "@99999"), "is outside"},
      {"distance --asf " + quote(asf16) + " " + a + " " + quote(run16 + "@x"), "@"},
      {"distance --asf " + quote(asf16) + " " + a + " " + a + " --metric nonsense", "unknown metric"},
      {"distance --asf " + quote(asf16) + " " + a + " " + a + " --segments 0", "segments"},
      {"matrix --asf " + quote(asf16) + " " + quote(run16) + " --metric angle --out /nonexistent/D.npy",
       "does not exist"},
      {"matrix --asf " + quote(asf16) + " " + quote(run16) + " --metric angle --frames 99999:100000 --out " +
           quote((tmp / "D.npy").string()),
       "is outside"},
      {"nonsense", ""},
  };
  for (const auto& c : cases) {
    auto r = cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(fs::exists(tmp / "D.npy"));
}

TEST_F(CliTest, BadDataExitsWithThreeAndLeavesOutputsAlone) {
  // An AMC whose frame 2 names a bone the skeleton does not have.
  fs::path bad = tmp / "bad.amc";
  {
    std::ofstream f(bad);
    f << ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n2\nnosuchbone 1 2 3\n";
  }
  fs::path out = tmp / "D.npy";
  { std::ofstream(out) << "old contents"; }
  auto r = cli("matrix --asf " + quote(asf16) + " " + quote(bad.string()) + " --metric angle --out " +
               quote(out.string()));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: " + bad.string() + ":", 0), 0u) << r.err;
  EXPECT_EQ(posegeo::test::slurp(out), "old contents");
  // A motion of another topology is an input error, not a guess.
  auto missing = cli("info --asf " + quote((tmp / "none.asf").string()) + " --json");
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
}

}  // namespace
