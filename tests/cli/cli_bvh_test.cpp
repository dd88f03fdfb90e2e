// Every command on BVH files, as a user runs them: the numbers are the library's
// (checked against BvhMotion's own evaluation and the measures called directly).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "posegeo/io/bvh.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::json;
using posegeo::test::cli;
using posegeo::test::quote;

namespace {

struct CliBvh : ::testing::Test {
  std::string walk = (fs::path(POSEGEO_TEST_DATA) / "bvh" / "mocapbank_walk.bvh").string();
  std::string meredith = (fs::path(POSEGEO_TEST_DATA) / "bvh" / "pymo_meredith_walk.bvh").string();
  fs::path tmp;
  void SetUp() override {
    tmp = fs::temp_directory_path() /
          ("posegeo_clibvh_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(tmp);
  }
  void TearDown() override { fs::remove_all(tmp); }
  Json json_of(const std::string& args) {
    auto r = cli(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return r.exit_code == 0 ? Json::parse(r.out) : Json::object();
  }
};

TEST_F(CliBvh, InfoCountsJointsBonesAndDofsOfTheModel) {
  const posegeo::BvhMotion b = posegeo::read_bvh(walk);
  Json j = json_of("info " + quote(walk) + " --json");
  EXPECT_EQ(j["skeleton"]["joints"], b.num_joints());
  EXPECT_EQ(j["skeleton"]["bones"], b.num_joints() - 1);
  EXPECT_EQ(j["skeleton"]["dofs"], b.rotation_dofs());
  EXPECT_EQ(j["skeleton"]["format"], "bvh");
  // F's points: Neck, LeftCollar and RightCollar hang at one OFFSET from Chest2 (one place).
  EXPECT_EQ(j["skeleton"]["points"], b.num_joints() - 2);
  ASSERT_EQ(j["skeleton"]["point_names"].size(), b.num_joints() - 2);
  EXPECT_EQ(j["skeleton"]["point_names"][0], b.joints[0].name);
  EXPECT_EQ(j["motion"]["frames"], b.frames());
  EXPECT_DOUBLE_EQ(j["motion"]["fps"].get<double>(), 1.0 / b.frame_time);
}

TEST_F(CliBvh, DistanceIsTheLibrarysMeasureOnTheBvhModel) {
  const posegeo::BvhMotion b = posegeo::read_bvh(walk);
  const posegeo::Skeleton s = posegeo::bvh_skeleton(b);
  const posegeo::Motion m = posegeo::bvh_motion(b, s);
  Json j = json_of("distance " + quote(walk + "@3") + " " + quote(walk + "@-1") + " --json");
  const Eigen::VectorXd x = m.theta.row(3).transpose(), y = m.theta.row(m.frames() - 1).transpose();
  EXPECT_NEAR(j["distances"]["angle"].get<double>(), (x - y).norm(), 1e-12);
  EXPECT_NEAR(j["distances"]["position"].get<double>(),
              (posegeo::forward_kinematics(s, x) - posegeo::forward_kinematics(s, y)).norm(), 1e-9);
  const double approx = j["distances"]["geodesic-approx"], geo = j["distances"]["geodesic"];
  const double pos = j["distances"]["position"];
  EXPECT_LE(pos, geo * (1 + 1e-12));     // the chord bounds every curve
  EXPECT_LE(geo, approx * (1 + 1e-9));   // the geodesic is no longer than the line
  EXPECT_GT(j["distances"]["spheres"].get<double>(), 0.0);
}

TEST_F(CliBvh, MatrixOfTwoFilesOnOneModelWithAMetricList) {
  fs::path out = tmp / "D.npy";
  Json j = json_of("matrix " + quote(walk) + " " + quote(walk) + " --metric angle,position --stride 30 --out " +
                   quote(out.string()) + " --json");
  const posegeo::BvhMotion b = posegeo::read_bvh(walk);
  const int per = (b.frames() + 29) / 30;
  EXPECT_EQ(j["n"], 2 * per);
  const auto A = posegeo::read_npy((tmp / "D.angle.npy").string());
  const auto P = posegeo::read_npy((tmp / "D.position.npy").string());
  ASSERT_EQ(A.rows(), 2 * per);
  EXPECT_EQ(A(0, per), 0.0);  // the same frame of the same file
  EXPECT_GT(P(0, 1), 0.0);
}

TEST_F(CliBvh, GeodesicWrittenAsBvhKeepsTheRig) {
  fs::path out = tmp / "g.bvh";
  Json j = json_of("geodesic " + quote(walk + "@0") + " " + quote(walk + "@40") + " --segments 6 --out " +
                   quote(out.string()) + " --json");
  const posegeo::BvhMotion in = posegeo::read_bvh(walk), g = posegeo::read_bvh(out.string());
  ASSERT_EQ(g.num_joints(), in.num_joints());
  EXPECT_EQ(g.frames(), 7);
  for (int k = 0; k < in.num_joints(); ++k) {
    EXPECT_EQ(g.joints[k].name, in.joints[k].name);
    EXPECT_EQ(g.joints[k].channels, in.joints[k].channels);
  }
  // The curve's ends are the two poses (pose-only: the root at the origin).
  const posegeo::Skeleton s = posegeo::bvh_skeleton(in);
  const posegeo::Motion a = posegeo::bvh_motion(in, s), c = posegeo::bvh_motion(g, s);
  EXPECT_LT((c.theta.row(0) - a.theta.row(0)).norm(), 1e-9);
  EXPECT_LT((c.theta.row(6) - a.theta.row(40)).norm(), 1e-9);
  // An AMC needs an ASF model.
  auto r = cli("geodesic " + quote(walk + "@0") + " " + quote(walk + "@40") + " --out " + quote((tmp / "g.amc").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("needs an ASF model"), std::string::npos) << r.err;
}

TEST_F(CliBvh, EveryCommandMeasuresASixChannelFileWithAStaticTopJoint) {
  // Bandai-Namco (tests/data/README.md): six channels on every joint, the non-root ones
  // repeating OFFSET with ~1e-12 of noise, joint_Root holding still above Hips.
  const std::string bow = (fs::path(POSEGEO_TEST_DATA) / "bvh" / "bandai_namco_bow_active.bvh").string();
  const posegeo::BvhMotion b = posegeo::read_bvh(bow);
  const posegeo::Skeleton s = posegeo::bvh_skeleton(b);
  const posegeo::Motion m = posegeo::bvh_motion(b, s);
  Json j = json_of("info " + quote(bow) + " --json");
  EXPECT_EQ(j["skeleton"]["joints"], b.num_joints() - 1);  // joint_Root is the frame, no point
  EXPECT_EQ(j["bvh"]["root"], "Hips");
  EXPECT_EQ(j["bvh"]["frame_joints"], Json::array({"joint_Root"}));
  EXPECT_EQ(j["bvh"]["position_channels"], posegeo::kBvhPositionReading);
  j = json_of("fk " + quote(bow) + " --frames 0,7 --json");
  EXPECT_EQ(j["frames"].size(), 2u);
  j = json_of("distance " + quote(bow + "@0") + " " + quote(bow + "@7") + " --json");
  const Eigen::VectorXd x = m.theta.row(0).transpose(), y = m.theta.row(7).transpose();
  EXPECT_NEAR(j["distances"]["angle"].get<double>(), (x - y).norm(), 1e-12);
  EXPECT_NEAR(j["distances"]["position"].get<double>(),
              (posegeo::forward_kinematics(s, x) - posegeo::forward_kinematics(s, y)).norm(), 1e-9);
  EXPECT_GT(j["distances"]["geodesic"].get<double>(), 0.0);
  const fs::path g = tmp / "g.bvh";
  json_of("geodesic " + quote(bow + "@0") + " " + quote(bow + "@7") + " --segments 4 --out " + quote(g.string()) +
          " --json");
  const posegeo::BvhMotion back = posegeo::read_bvh(g.string());
  ASSERT_EQ(back.num_joints(), b.num_joints());  // joint_Root written back above Hips
  EXPECT_EQ(back.joints[0].name, "joint_Root");
  EXPECT_EQ(posegeo::bvh_skeleton(back).root.name, "Hips");
  json_of("matrix " + quote(bow) + " --metric position --out " + quote((tmp / "D.npy").string()) + " --json");
  EXPECT_EQ(posegeo::read_npy((tmp / "D.npy").string()).rows(), b.frames());
  json_of("knn " + quote(bow) + " --k 2 --metric angle --out " + quote((tmp / "nn").string()) + " --json");
  auto r = cli("view motion " + quote(bow) + " --out " + quote((tmp / "v.html").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CliBvh, RequestsThatCannotBeMetSaySo) {
  auto r = cli("fk " + quote(walk) + " --source-fps 60");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("own Frame Time"), std::string::npos) << r.err;
  r = cli("matrix " + quote(walk) + " --metric angle --fps 500 --out " + quote((tmp / "D.npy").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("above the frame rate"), std::string::npos) << r.err;
  r = cli("distance " + quote(walk + "@0") + " " + quote(meredith + "@0"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("joints"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "D.npy"));
}

TEST_F(CliBvh, FkOutWritesTheCsvAndQuotesNames) {
  fs::path out = tmp / "f.csv";
  auto r = cli("fk " + quote(walk) + " --frames 0:3 --out " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::string text = posegeo::test::slurp(out);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);  // header + 3 frames
}

}  // namespace
