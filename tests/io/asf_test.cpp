// ASF reader: every field of hand-written files against the literal values
// written in them, unit conversion, CRLF/comments/gzip, and CMU 16.asf.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "posegeo/core/error.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/text_file.hpp"
#include "reference_fk.hpp"
#include "posegeo/dataset/data_path.hpp"

namespace posegeo {
namespace {

const std::string kData = POSEGEO_TEST_DATA;
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d v3(double a, double b, double c) { return {a, b, c}; }

TEST(Asf, MiniSkeletonFields) {
  const Skeleton sk = read_asf(kData + "/mini.asf");
  EXPECT_EQ(sk.name, "mini");
  EXPECT_EQ(sk.source, kData + "/mini.asf");
  EXPECT_DOUBLE_EQ(sk.mass, 2.5);
  EXPECT_DOUBLE_EQ(sk.length_unit, 0.5);
  EXPECT_TRUE(sk.degrees);
  EXPECT_EQ(sk.root.order, (std::vector<int>{0, 1, 2, 5, 4, 3}));
  EXPECT_EQ(sk.root.axis_order, (std::vector<Axis>{Axis::Z, Axis::Y, Axis::X}));
  EXPECT_EQ(sk.root.position, v3(1, 2, 3));
  // Stored in the axis order's letters (ZYX): (z, y, x) of "orientation 10 20 30".
  EXPECT_NEAR((sk.root.orientation - v3(30, 20, 10) * kDeg).norm(), 0, 1e-15);

  ASSERT_EQ(sk.num_bones(), 5);
  const char* names[] = {"a", "b", "c", "d", "e"};
  const int parents[] = {-1, 0, -1, 2, 3};
  const long lines[] = {17, 28, 37, 46, 53};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(sk.bones[i].name, names[i]);
    EXPECT_EQ(sk.bones[i].id, i + 1);
    EXPECT_EQ(sk.bones[i].parent, parents[i]) << names[i];
    EXPECT_EQ(sk.bones[i].source_line, lines[i]) << names[i];
  }
  const Bone& a = sk.bones[0];
  const Bone& b = sk.bones[1];
  const Bone& c = sk.bones[2];
  const Bone& d = sk.bones[3];
  const Bone& e = sk.bones[4];
  EXPECT_EQ(a.direction, v3(0, -1, 0));
  EXPECT_EQ(b.direction, v3(0.6, 0.8, 0));
  EXPECT_DOUBLE_EQ(b.length, 3);
  EXPECT_DOUBLE_EQ(c.length, 1.5);
  EXPECT_EQ(a.axis_order, (std::vector<Axis>{Axis::X, Axis::Y, Axis::Z}));
  EXPECT_EQ(b.axis_order, (std::vector<Axis>{Axis::Z, Axis::Y, Axis::X}));
  EXPECT_EQ(c.axis_order, (std::vector<Axis>{Axis::Y, Axis::Z, Axis::X}));
  EXPECT_EQ(e.axis_order, (std::vector<Axis>{Axis::X, Axis::Z, Axis::Y}));
  // "axis 10 20 30 ZYX": angles about x, y, z, kept in the order's letters (z, y, x).
  EXPECT_NEAR((b.axis_angles - v3(30, 20, 10) * kDeg).norm(), 0, 1e-15);
  EXPECT_EQ(a.dofs, (std::vector<Axis>{Axis::X, Axis::Y, Axis::Z}));
  EXPECT_EQ(b.dofs, (std::vector<Axis>{Axis::Z, Axis::X}));
  EXPECT_EQ(c.dofs, (std::vector<Axis>{Axis::Y}));
  EXPECT_TRUE(d.dofs.empty());
  EXPECT_EQ(e.dofs, (std::vector<Axis>{Axis::Z, Axis::Y, Axis::X}));
  // Limits: multi-line, several pairs on one line, infinities, absent.
  ASSERT_EQ(a.limits.size(), 3u);
  EXPECT_DOUBLE_EQ(a.limits[0][0], -160 * kDeg);
  EXPECT_DOUBLE_EQ(a.limits[2][1], 70 * kDeg);
  ASSERT_EQ(b.limits.size(), 2u);
  EXPECT_DOUBLE_EQ(b.limits[1][0], -15 * kDeg);
  EXPECT_DOUBLE_EQ(b.limits[1][1], 15 * kDeg);
  EXPECT_EQ(c.limits[0][0], -HUGE_VAL);
  EXPECT_EQ(c.limits[0][1], HUGE_VAL);
  ASSERT_EQ(e.limits.size(), 3u);
  EXPECT_EQ(e.limits[1][0], -HUGE_VAL);

  // Derived: θ layout and C from explicit matrices (b: ZYX, first letter first).
  EXPECT_EQ(sk.dofs, 9);
  EXPECT_EQ(b.dof_offset, 3);
  EXPECT_EQ(e.dof_offset, 6);
  // C of "axis ax ay az ORDER": first letter applied first (conventions.md).
  const Eigen::Matrix3d Cb = test::ref_rot(Axis::X, 10 * kDeg) * test::ref_rot(Axis::Y, 20 * kDeg) *
                             test::ref_rot(Axis::Z, 30 * kDeg);
  EXPECT_LT((b.C - Cb).norm(), 1e-15);
  const Eigen::Matrix3d Cc = test::ref_rot(Axis::X, -90 * kDeg) * test::ref_rot(Axis::Z, 45 * kDeg) *
                             test::ref_rot(Axis::Y, 0);
  EXPECT_LT((c.C - Cc).norm(), 1e-15);
  const Eigen::Matrix3d Cr = test::ref_rot(Axis::X, 10 * kDeg) * test::ref_rot(Axis::Y, 20 * kDeg) *
                             test::ref_rot(Axis::Z, 30 * kDeg);
  // e: "axis 5 -15 25 XZY" -> C = Ry(-15)·Rz(25)·Rx(5).
  const Eigen::Matrix3d Ce = test::ref_rot(Axis::Y, -15 * kDeg) * test::ref_rot(Axis::Z, 25 * kDeg) *
                             test::ref_rot(Axis::X, 5 * kDeg);
  EXPECT_LT((e.C - Ce).norm(), 1e-15);
  EXPECT_LT((sk.root.C - Cr).norm(), 1e-15);
}

TEST(Asf, RadiansCrlfCommentsGiveTheSameSkeleton) {
  const Skeleton deg = read_asf(kData + "/mini.asf");
  const Skeleton rad = read_asf(kData + "/mini_rad.asf");
  EXPECT_FALSE(rad.degrees);
  ASSERT_EQ(rad.num_bones(), deg.num_bones());
  EXPECT_EQ(rad.name, "mini");  // no '\r' kept
  EXPECT_LT((rad.root.orientation - deg.root.orientation).norm(), 1e-15);
  for (int i = 0; i < deg.num_bones(); ++i) {
    const Bone &x = deg.bones[i], &y = rad.bones[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.dofs, y.dofs);
    EXPECT_EQ(x.axis_order, y.axis_order);
    EXPECT_LT((x.axis_angles - y.axis_angles).norm(), 1e-15) << x.name;
    EXPECT_LT((x.direction - y.direction).norm(), 1e-15) << x.name;
    ASSERT_EQ(x.limits.size(), y.limits.size());
    for (std::size_t k = 0; k < x.limits.size(); ++k)
      for (int s = 0; s < 2; ++s)
        if (std::isinf(x.limits[k][s])) EXPECT_EQ(x.limits[k][s], y.limits[k][s]);
        else EXPECT_NEAR(x.limits[k][s], y.limits[k][s], 1e-15);
  }
}

TEST(Asf, GzippedAsfLoads) {
  const std::string text = read_file(kData + "/mini.asf");
  const std::string gz = ::testing::TempDir() + "/mini_asf_test.asf.gz";
  ASSERT_EQ(std::system(("gzip -c '" + kData + "/mini.asf' > '" + gz + "'").c_str()), 0);
  const Skeleton a = read_asf(gz), b = parse_asf(text, "mini.asf");
  EXPECT_EQ(a.num_bones(), b.num_bones());
  EXPECT_EQ(a.dofs, b.dofs);
  EXPECT_EQ(a.source, gz);
}

// A bone without `axis` keeps XYZ 0 0 0; dof orders "ry rz" / "rz" alone, CMU style spacing.
TEST(Asf, MinimalFileWithDefaults) {
  const std::string text =
      ":bonedata\n begin\n name x\n direction 1 0 0\n length 1\n dof rz   ry\n end\n"
      ":hierarchy\n begin\n root x\n end";  // no final newline
  const Skeleton sk = parse_asf(text, "inline.asf");
  ASSERT_EQ(sk.num_bones(), 1);
  EXPECT_EQ(sk.bones[0].dofs, (std::vector<Axis>{Axis::Z, Axis::Y}));
  EXPECT_EQ(sk.bones[0].limits[0][0], -HUGE_VAL);
  EXPECT_EQ(sk.root.order, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_LT((sk.bones[0].C - Eigen::Matrix3d::Identity()).norm(), 0.0 + 1e-300);
}

TEST(Asf, ByteOrderMarkIsSkipped) {
  const std::string text = read_file(kData + "/mini.asf");
  const Skeleton sk = parse_asf("\xEF\xBB\xBF" + text, "bom.asf");
  EXPECT_EQ(sk.num_bones(), 5);
  EXPECT_EQ(sk.bones[0].source_line, 17);
}

TEST(Asf, TranslationDofsAreRejectedClearly) {
  const std::string text =
      ":bonedata\n begin\n name x\n direction 1 0 0\n length 1\n dof rx tx\n end\n"
      ":hierarchy\n begin\n root x\n end\n";
  try {
    parse_asf(text, "t.asf");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.asf");
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(e.message().find("dof 'tx' is not supported"), std::string::npos) << e.what();
  }
}

TEST(Asf, DeepChainOfTenThousandBones) {
  // No recursion anywhere: reading and finalize() of a 10,000-bone chain.
  std::string text = ":units\n angle deg\n:bonedata\n";
  const int n = 10000;
  for (int i = 0; i < n; ++i)
    text += " begin\n id " + std::to_string(i + 1) + "\n name b" + std::to_string(i) +
            "\n direction 0 1 0\n length 0.01\n axis 0 0 1 XYZ\n dof rx\n end\n";
  text += ":hierarchy\n begin\n root b0\n";
  for (int i = 1; i < n; ++i) text += " b" + std::to_string(i - 1) + " b" + std::to_string(i) + "\n";
  text += " end\n";
  const Skeleton sk = parse_asf(text, "deep.asf");
  EXPECT_EQ(sk.num_bones(), n);
  EXPECT_EQ(sk.dofs, n);
  EXPECT_EQ(sk.bones[n - 1].parent, n - 2);
  ASSERT_EQ(sk.order.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ASSERT_EQ(sk.order[i], i);
}

TEST(Asf, Cmu16MatchesItsText) {
  const std::string dir = find_data_dir();
  const Skeleton sk = read_asf(dir + "/subjects/16/16.asf");
  EXPECT_EQ(sk.name, "VICON");
  EXPECT_DOUBLE_EQ(sk.length_unit, 0.45);
  ASSERT_EQ(sk.num_bones(), 30);
  EXPECT_EQ(sk.dofs, 56);
  // Values as printed in 16.asf (lfoot: "axis -90 7.62852e-016 20 XYZ", "dof rx rz").
  const Bone& lfoot = sk.bones[sk.find_bone("lfoot")];
  EXPECT_EQ(lfoot.id, 4);
  EXPECT_EQ(lfoot.direction, v3(0.0943956, -0.25935, 0.961159));
  EXPECT_DOUBLE_EQ(lfoot.length, 2.21094);
  EXPECT_DOUBLE_EQ(lfoot.axis_angles[1], 7.62852e-016 * kDeg);
  EXPECT_EQ(lfoot.dofs, (std::vector<Axis>{Axis::X, Axis::Z}));
  EXPECT_DOUBLE_EQ(lfoot.limits[1][0], -70 * kDeg);
  EXPECT_EQ(sk.bones[sk.find_bone("lhipjoint")].dofs.size(), 0u);
  EXPECT_EQ(sk.bones[sk.find_bone("lhipjoint")].parent, -1);
  EXPECT_EQ(sk.bones[sk.find_bone("lthumb")].parent, sk.find_bone("lwrist"));
  EXPECT_EQ(sk.bones[sk.find_bone("lclavicle")].parent, sk.find_bone("thorax"));
}

}  // namespace
}  // namespace posegeo
