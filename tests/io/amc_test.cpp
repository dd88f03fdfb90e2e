// AMC reader and writer: hand-written files against their literal values, the
// radians twin, round trips, CMU values against an independent Python parse,
// a generated 100,000-frame motion and an empty motion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "posegeo/dataset/data_path.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/text_file.hpp"

namespace posegeo {
namespace {

const std::string kData = POSEGEO_TEST_DATA;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Amc, MiniValuesAsWritten) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  const Motion m = read_amc(kData + "/mini.amc", sk, 60.0);
  ASSERT_EQ(m.frames(), 3);
  ASSERT_EQ(m.dofs(), 9);
  EXPECT_EQ(m.fps, 60.0);
  EXPECT_EQ(m.source, kData + "/mini.amc");
  EXPECT_EQ(m.frame_numbers, (std::vector<long>{1, 2, 3}));
  // θ: a rx ry rz | b rz rx | c ry | e rz ry rx (dof line orders).
  const double f0[9] = {10, -20, 30, 45, -5, 90, 1, 2, 3};
  const double f1[9] = {0, 0, 0, 0, 0, -45, -1.16413e-014, 0, 7.5};
  const double f2[9] = {-90, 90, 180, 1e-3, 20, 360, 12.5, -12.5, 0.125};
  for (int k = 0; k < 9; ++k) {
    EXPECT_DOUBLE_EQ(m.theta(0, k), f0[k] * kDeg) << k;
    EXPECT_DOUBLE_EQ(m.theta(1, k), f1[k] * kDeg) << k;
    EXPECT_DOUBLE_EQ(m.theta(2, k), f2[k] * kDeg) << k;
  }
  // Root order TX TY TZ RZ RY RX -> canonical TX TY TZ RX RY RZ.
  const double r0[6] = {0.5, 1.5, -2.5, 10 * kDeg, 20 * kDeg, 30 * kDeg};
  const double r2[6] = {1e2, -1e-2, 0, 1 * kDeg, 0.25 * kDeg, -179.5 * kDeg};
  for (int k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(m.root(0, k), r0[k]) << k;
    EXPECT_DOUBLE_EQ(m.root(1, k), 0.0) << k;
    EXPECT_DOUBLE_EQ(m.root(2, k), r2[k]) << k;
  }
}

// Largest |a - b| (a plain loop: Eigen's vectorised maxCoeff trips a GCC 12 warning).
double max_abs_diff(const RowMatrixXd& a, const RowMatrixXd& b) {
  double m = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a.data()[i] - b.data()[i]));
  return m;
}

TEST(Amc, RadiansCrlfTwinMatches) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  const Motion d = read_amc(kData + "/mini.amc", sk);
  const Motion r = read_amc(kData + "/mini_rad.amc", sk);
  ASSERT_EQ(r.frames(), 3);
  ASSERT_EQ(r.theta.size(), d.theta.size());
  EXPECT_LT(max_abs_diff(d.theta, r.theta), 1e-15);
  EXPECT_LT(max_abs_diff(d.root, r.root), 1e-15);
}

TEST(Amc, ZeroFramesIsValid) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  const Motion m = parse_amc("#!OML:ASF mini.asf\r\n:FULLY-SPECIFIED\r\n:DEGREES\r\n", sk, "empty.amc");
  EXPECT_EQ(m.frames(), 0);
  EXPECT_EQ(m.dofs(), 9);
  EXPECT_EQ(m.root.rows(), 0);
}

TEST(Amc, AngleUnitDefaultsToTheSkeletons) {
  const Skeleton sk = read_asf(kData + "/mini_rad.asf");  // angle rad, no :DEGREES in the AMC
  const Motion m = parse_amc("1\nroot 0 0 0 0 0 0\na 1 2 3\nb 0 0\nc 0.5\ne 0 0 0\n", sk, "x.amc");
  EXPECT_EQ(m.theta(0, 1), 2.0);
  EXPECT_EQ(m.theta(0, 5), 0.5);
}

TEST(Amc, RoundTripIsExact) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  const Motion m = read_amc(kData + "/mini.amc", sk);
  const Motion back = parse_amc(format_amc(m, sk), sk, "back.amc");
  ASSERT_EQ(back.frames(), m.frames());
  EXPECT_EQ(back.theta, m.theta);  // bit for bit
  EXPECT_EQ(back.root, m.root);
  EXPECT_EQ(back.frame_numbers, m.frame_numbers);
}

TEST(Amc, RoundTripOfCmuTrialIsExact) {
  const std::string dir = find_data_dir();
  const Skeleton sk = read_asf(dir + "/subjects/16/16.asf");
  const Motion m = read_amc(dir + "/subjects/16/16_35.amc.gz", sk);
  const std::string path = ::testing::TempDir() + "/amc_test_16_35.amc.gz";
  write_amc(path, m, sk);
  const Motion back = read_amc(path, sk);
  ASSERT_EQ(back.frames(), m.frames());
  EXPECT_EQ(back.theta, m.theta);
  EXPECT_EQ(back.root, m.root);
  std::remove(path.c_str());
}

TEST(Amc, RoundTripOfArbitraryRadiansIsNearestAndStable) {
  // Not every double in radians is the reading of a decimal in degrees: the
  // writer picks one whose reading is exact where one exists, else the nearest;
  // a second trip changes nothing.
  const Skeleton sk = read_asf(kData + "/mini.asf");
  Motion m;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-4, 4);
  m.theta.resize(200, sk.dofs);
  m.root.resize(200, 6);
  for (Eigen::Index i = 0; i < m.theta.size(); ++i) m.theta.data()[i] = u(rng);
  for (Eigen::Index i = 0; i < m.root.size(); ++i) m.root.data()[i] = u(rng);
  const Motion once = parse_amc(format_amc(m, sk), sk, "once.amc");
  const Motion twice = parse_amc(format_amc(once, sk), sk, "twice.amc");
  int exact = 0;
  for (Eigen::Index i = 0; i < m.theta.size(); ++i) {
    const double a = m.theta.data()[i], b = once.theta.data()[i];
    ASSERT_LE(std::abs(a - b), 2 * (std::nextafter(std::abs(a), HUGE_VAL) - std::abs(a)));
    exact += a == b;
  }
  EXPECT_GT(exact, m.theta.size() * 3 / 4);
  EXPECT_EQ(twice.theta, once.theta);
  EXPECT_EQ(once.root.leftCols(3), m.root.leftCols(3));  // lengths exact
}

TEST(Amc, AnglesTooLargeForDegreesAreWrittenInRadians) {
  // Fuzz finding AMC-1: 1.7e308 rad is past DBL_MAX in degrees. The writer then
  // switches the whole file to :RADIANS, and every value reads back exactly.
  const Skeleton sk = read_asf(kData + "/mini.asf");
  ASSERT_TRUE(sk.degrees);
  Motion m;
  m.theta = RowMatrixXd::Constant(2, sk.dofs, 0.25);
  m.root = RowMatrixXd::Zero(2, 6);
  m.theta(1, 0) = 1.74532925199432961e308;
  const std::string text = format_amc(m, sk);
  EXPECT_NE(text.find(":RADIANS"), std::string::npos);
  EXPECT_EQ(parse_amc(text, sk, "back.amc").theta, m.theta);
  m.theta(1, 0) = 3.0e306;  // still a finite number of degrees: degrees as usual
  EXPECT_NE(format_amc(m, sk).find(":DEGREES"), std::string::npos);
}

TEST(Amc, CmuValuesMatchAnIndependentParse) {
  const std::string dir = find_data_dir();
  const std::string asf = dir + "/subjects/16/16.asf", amc = dir + "/subjects/16/16_35.amc.gz";
  const Skeleton sk = read_asf(asf);
  const Motion m = read_amc(amc, sk);
  // Python reads the gzip itself and prints frame index, bone, values (degrees).
  const std::string script =
      "import gzip,sys\n"
      "frames=[];cur=None\n"
      "for l in gzip.open(sys.argv[1],'rt'):\n"
      "  t=l.split()\n"
      "  if not t or t[0][0] in '#:': continue\n"
      "  if t[0].isdigit(): cur={}; frames.append(cur); continue\n"
      "  cur[t[0]]=t[1:]\n"
      "for i in (0, 100, len(frames)-1):\n"
      "  for b,v in frames[i].items(): print(i, b, ' '.join(v))\n";
  const std::string cmd = std::string(POSEGEO_PYTHON3) + " -c \"$(cat <<'PYEOF'\n" + script + "PYEOF\n)\" '" + amc + "'";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  int checked = 0;
  while (std::fgets(buf, sizeof buf, p)) {
    int f = 0;
    char name[64];
    int n = 0;
    ASSERT_EQ(std::sscanf(buf, "%d %63s %n", &f, name, &n), 2);
    std::vector<double> v;
    const char* q = buf + n;
    char* e = nullptr;
    for (double x = std::strtod(q, &e); e != q; x = std::strtod(q, &e)) {
      v.push_back(x);
      q = e;
    }
    if (std::string(name) == "root") {
      ASSERT_EQ(v.size(), 6u);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.root(f, k), v[k]);
      for (int k = 3; k < 6; ++k) EXPECT_NEAR(m.root(f, k), v[k] * kDeg, 1e-15 * std::abs(v[k]) + 1e-300);
    } else {
      const int b = sk.find_bone(name);
      ASSERT_GE(b, 0) << name;
      const Bone& bone = sk.bones[b];
      ASSERT_EQ(v.size(), bone.dofs.size()) << name;
      for (std::size_t k = 0; k < v.size(); ++k)
        EXPECT_NEAR(m.theta(f, bone.dof_offset + k), v[k] * kDeg, 1e-15 * std::abs(v[k]) + 1e-300);
    }
    ++checked;
  }
  EXPECT_EQ(pclose(p), 0);
  EXPECT_EQ(checked, 3 * 29);  // root + 28 bones with dofs, three frames
}

TEST(Amc, HundredThousandFrameMotionLoads) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  const int n = 100000;
  std::string text = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int f = 1; f <= n; ++f) {
    const std::string v = std::to_string(f % 360);
    text += std::to_string(f) + "\nroot 1 2 3 0 0 " + v + "\na " + v + " 0 0\nb 0 " + v + "\nc 1\ne 0 0 -" + v + "\n";
  }
  const std::string path = ::testing::TempDir() + "/amc_test_long.amc";
  write_file_atomic(path, text);
  const Motion m = read_amc(path, sk);
  ASSERT_EQ(m.frames(), n);
  EXPECT_EQ(m.frame_numbers.back(), n);
  EXPECT_DOUBLE_EQ(m.theta(n - 1, 0), (n % 360) * kDeg);
  EXPECT_DOUBLE_EQ(m.theta(n - 1, 8), -((n % 360) * kDeg));
  EXPECT_DOUBLE_EQ(m.root(n - 1, 3), (n % 360) * kDeg);  // RX is the last of the root line
  std::remove(path.c_str());
}

TEST(Amc, FormatNeedsTheSkeletonsDofs) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  Motion m;
  m.theta.resize(2, 3);
  EXPECT_THROW(format_amc(m, sk), InputError);
}

}  // namespace
}  // namespace posegeo
