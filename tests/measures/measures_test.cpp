// The measures of conventions.md ("Measures"): names, closed forms on small
// skeletons built in code, and properties on real frames.
#include <gtest/gtest.h>

#include <random>

#include "measures_test_skeletons.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"

namespace posegeo {
namespace {

using test::angle_between;
using test::make_bone;
using test::make_skeleton;
using test::sphere_direction;
using test::sphere_skeleton;

TEST(MeasuresMetricNames, RoundTripAndOrder) {
  const auto& all = all_metrics();
  ASSERT_EQ(all.size(), 5u);
  const char* names[] = {"angle", "position", "spheres", "geodesic-approx", "geodesic"};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(metric_name(all[i]), names[i]);
    EXPECT_EQ(parse_metric(names[i]), all[i]);
  }
}

TEST(MeasuresMetricNames, UnknownNameListsTheValidOnes) {
  try {
    parse_metric("geodesics");
    FAIL() << "no UsageError";
  } catch (const UsageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'geodesics'"), std::string::npos) << what;
    for (const char* n : {"angle", "position", "spheres", "geodesic-approx", "geodesic"})
      EXPECT_NE(what.find(n), std::string::npos) << what;
  }
  EXPECT_THROW(parse_metric("all"), UsageError);  // a list word, not a metric
  EXPECT_THROW(parse_metric(""), UsageError);
  EXPECT_THROW(parse_metric("Angle"), UsageError);
}

TEST(MeasuresMetricNames, Lists) {
  EXPECT_EQ(parse_metric_list("all"), all_metrics());
  EXPECT_EQ(parse_metric_list("spheres,angle,spheres"), (std::vector<Metric>{Metric::Spheres, Metric::Angle}));
  EXPECT_EQ(parse_metric_list("geodesic"), (std::vector<Metric>{Metric::Geodesic}));
  EXPECT_EQ(parse_metric_list("angle,all"), (std::vector<Metric>{Metric::Angle, Metric::Position, Metric::Spheres,
                                                                 Metric::GeodesicApprox, Metric::Geodesic}));
  for (const char* bad : {"", ",", "angle,", ",angle", "angle,,spheres", "angle,bogus"})
    EXPECT_THROW(parse_metric_list(bad), UsageError) << bad;
  try {
    parse_metric_list("angle,bogus");
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("all"), std::string::npos) << e.what();
  }
}

TEST(MeasuresClosedForms, AngleIsTheEuclideanNorm) {
  Eigen::VectorXd a(3), b(3);
  a << 0.1, -0.2, 0.3;
  b << 0.4, 0.2, 0.3;
  EXPECT_DOUBLE_EQ(angle_distance(a, b), std::sqrt(0.09 + 0.16));
  EXPECT_THROW(angle_distance(a, Eigen::VectorXd(2)), UsageError);
}

TEST(MeasuresClosedForms, OneBoneSphere) {
  // The end of one bone moves on a sphere of radius l: position is the chord
  // 2l·sin(α/2), spheres the arc l·α, α the angle between the end directions.
  const double l = 1.7;
  const Skeleton s = sphere_skeleton(l);
  Eigen::VectorXd a(2), b(2);
  a << 0.3, -0.8;
  b << -1.1, 1.0;
  const double alpha = angle_between(sphere_direction(a[0], a[1]), sphere_direction(b[0], b[1]));
  ASSERT_GT(alpha, 1.0);
  EXPECT_NEAR(position_distance(s, a, b), 2 * l * std::sin(alpha / 2), 1e-12);
  EXPECT_NEAR(spheres_distance(s, a, b), l * alpha, 1e-12);
  // Antipodal ends: the arc is l·π.
  Eigen::VectorXd c(2), d(2);
  c << 0, 0;
  d << M_PI, 0;
  EXPECT_NEAR(spheres_distance(s, c, d), l * M_PI, 1e-12);
  EXPECT_NEAR(position_distance(s, c, d), 2 * l, 1e-12);
}

TEST(MeasuresClosedForms, OneDofGeodesicApproxIsTheDiscreteGreatCircle) {
  // One rz dof turns the bone in a plane: the line in angle space runs along the
  // great circle at constant speed, so its N chords are equal.
  const double l = 2.5;
  const Skeleton s = make_skeleton({make_bone("b", -1, Eigen::Vector3d::UnitX(), l, {Axis::Z})});
  Eigen::VectorXd a(1), b(1);
  a << -0.4;
  b << 1.9;
  for (int N : {1, 2, 7, 10, 64})
    EXPECT_NEAR(geodesic_approx_distance(s, a, b, N), test::discrete_great_circle(l, 2.3, N), 1e-12) << N;
}

TEST(MeasuresClosedForms, ChainOfTwoBones) {
  // Bone 1 (y, length 2, rz), bone 2 (x, length 1, rz) hanging from it; a bone of
  // length 0 with dofs hangs from bone 2 and must not count in spheres.
  const Skeleton s = make_skeleton({make_bone("upper", -1, Eigen::Vector3d::UnitY(), 2.0, {Axis::Z}),
                                    make_bone("lower", 0, Eigen::Vector3d::UnitX(), 1.0, {Axis::Z}),
                                    make_bone("nub", 1, Eigen::Vector3d::UnitX(), 0.0, {Axis::X, Axis::Y})});
  Eigen::VectorXd a(4), b(4);
  a << 0.2, 0.5, 0.0, 0.0;
  b << -0.3, 1.3, 0.7, -2.0;
  // World angles: bone 1 turns by φ1, bone 2 by φ1 + φ2, all about z.
  const double d1 = 0.5, d2 = std::abs((-0.3 + 1.3) - (0.2 + 0.5));
  EXPECT_NEAR(spheres_distance(s, a, b), std::hypot(2.0 * d1, 1.0 * d2), 1e-12);
  auto ends = [](double f1, double f2) {
    const Eigen::Vector2d p1(-2 * std::sin(f1), 2 * std::cos(f1));
    const Eigen::Vector2d p2 = p1 + Eigen::Vector2d(std::cos(f1 + f2), std::sin(f1 + f2));
    return std::pair{p1, p2};
  };
  const auto [pa1, pa2] = ends(0.2, 0.5);
  const auto [pb1, pb2] = ends(-0.3, 1.3);
  // Joints: root, upper end, lower end, nub end (= lower end).
  const double expect = std::sqrt((pa1 - pb1).squaredNorm() + 2 * (pa2 - pb2).squaredNorm());
  EXPECT_NEAR(position_distance(s, a, b), expect, 1e-12);
  EXPECT_DOUBLE_EQ(angle_distance(a, b), (a - b).norm());
}

TEST(MeasuresProperties, GeodesicApproxRefinesAndConverges) {
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = t.motion.theta.row(40).transpose(), b = t.motion.theta.row(300).transpose();
  // The 2N line holds the N line's points (n/N = 2n/2N exactly), so by the
  // triangle inequality its length never decreases; the increments shrink like 1/N².
  double previous = geodesic_approx_distance(t.skeleton, a, b, 1), previous_step = 0;
  EXPECT_DOUBLE_EQ(previous, position_distance(t.skeleton, a, b));
  for (int N = 2; N <= 1024; N *= 2) {
    const double L = geodesic_approx_distance(t.skeleton, a, b, N);
    const double step = L - previous;
    EXPECT_GE(step, -1e-12 * L) << N;
    if (N >= 8) {
      EXPECT_LE(step, 0.5 * previous_step + 1e-12) << N;
    }
    previous = L;
    previous_step = step;
  }
  EXPECT_LT(previous_step, 1e-5 * previous);
}

TEST(MeasuresProperties, PrecomputedEndsGiveTheSameBits) {
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = t.motion.theta.row(3).transpose(), b = t.motion.theta.row(222).transpose();
  const Eigen::VectorXd Fa = forward_kinematics(t.skeleton, a), Fb = forward_kinematics(t.skeleton, b);
  for (int N : {1, 2, 10, 33})
    EXPECT_EQ(geodesic_approx_distance(t.skeleton, a, b, Fa, Fb, N), geodesic_approx_distance(t.skeleton, a, b, N));
  // The same as the straight line's length that geodesic() reports.
  GeodesicOptions o;
  EXPECT_EQ(geodesic(t.skeleton, a, b, o).summary.line_length, geodesic_approx_distance(t.skeleton, a, b, 10));
  EXPECT_THROW(geodesic_approx_distance(t.skeleton, a, b, Fa, Fb.head(10), 10), UsageError);
}

TEST(MeasuresProperties, ZeroOnIdenticalPosesSymmetricAndOrdered) {
  const auto& t = test::cmu_trial("16_15");
  const Skeleton& s = t.skeleton;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> frame(0, t.motion.frames() - 1);
  const MeasureOptions options;
  for (int k = 0; k < 8; ++k) {
    const Eigen::VectorXd a = t.motion.theta.row(frame(rng)).transpose();
    const Eigen::VectorXd b = t.motion.theta.row(frame(rng)).transpose();
    for (Metric m : all_metrics()) {
      SCOPED_TRACE(std::string(metric_name(m)));
      EXPECT_EQ(distance(s, m, a, a, options), 0.0);
      const double ab = distance(s, m, a, b, options), ba = distance(s, m, b, a, options);
      EXPECT_GE(ab, 0.0);
      if (m == Metric::Geodesic)
        EXPECT_NEAR(ab, ba, 1e-6 * ab);  // two solves from mirrored starts
      else
        EXPECT_NEAR(ab, ba, 1e-12 * (1 + ab));
    }
    // A polyline from F(a) to F(b) is never shorter than the chord; the geodesic
    // is never longer than the line it starts from.
    const double chord = position_distance(s, a, b);
    const double line = geodesic_approx_distance(s, a, b, 10);
    const double geo = distance(s, Metric::Geodesic, a, b, options);
    EXPECT_LE(chord, geo * (1 + 1e-12));
    EXPECT_LE(geo, line * (1 + 1e-12));
  }
}

TEST(MeasuresProperties, DispatcherMatchesTheFunctions) {
  const auto& t = test::cmu_trial("16_15");
  const Skeleton& s = t.skeleton;
  const Eigen::VectorXd a = t.motion.theta.row(10).transpose(), b = t.motion.theta.row(90).transpose();
  MeasureOptions o;
  o.segments = 7;
  EXPECT_EQ(distance(s, Metric::Angle, a, b, o), angle_distance(a, b));
  EXPECT_EQ(distance(s, Metric::Position, a, b, o), position_distance(s, a, b));
  EXPECT_EQ(distance(s, Metric::Spheres, a, b, o), spheres_distance(s, a, b));
  EXPECT_EQ(distance(s, Metric::GeodesicApprox, a, b, o), geodesic_approx_distance(s, a, b, 7));
  GeodesicOptions g;
  g.segments = 7;
  EXPECT_EQ(distance(s, Metric::Geodesic, a, b, o), geodesic(s, a, b, g).summary.length);
}

TEST(MeasuresErrors, BadArgumentsAreUsageErrors) {
  const Skeleton s = sphere_skeleton(1.0);
  Eigen::VectorXd a(2), b(2), wrong(3), nan(2);
  a << 0.1, 0.2;
  b << 0.3, 0.4;
  wrong.setZero();
  nan << 0.0, std::nan("");
  for (Metric m : all_metrics()) {
    SCOPED_TRACE(std::string(metric_name(m)));
    EXPECT_THROW(distance(s, m, a, wrong), UsageError);
    EXPECT_THROW(distance(s, m, nan, b), UsageError);
  }
  MeasureOptions zero;
  zero.segments = 0;
  EXPECT_THROW(distance(s, Metric::GeodesicApprox, a, b, zero), UsageError);
  EXPECT_THROW(distance(s, Metric::Geodesic, a, b, zero), UsageError);
  EXPECT_THROW(geodesic_approx_distance(s, a, b, -3), UsageError);
  EXPECT_THROW(geodesic_approx_distance(s, a, b, 2000000000), UsageError);
}

}  // namespace
}  // namespace posegeo
