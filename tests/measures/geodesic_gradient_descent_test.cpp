// The first-order solver (GeodesicSolver::GradientDescent): every accepted step
// lowers the cost, so E after k steps falls with k and never exceeds the line's;
// with many steps it approaches the trust-region solver's energy; closed forms on
// a sphere, the box of joint limits, its stops.
#include <gtest/gtest.h>

#include <string>

#include "measures_test_skeletons.hpp"
#include "posegeo/measures/geodesic.hpp"

namespace posegeo {
namespace {

using test::angle_between;
using test::discrete_great_circle;
using test::make_bone;
using test::make_skeleton;
using test::sphere_direction;
using test::sphere_skeleton;

GeodesicOptions descent(int iterations, double regularization = 0) {
  GeodesicOptions o;
  o.solver = GeodesicSolver::GradientDescent;
  o.max_iterations = iterations;
  o.regularization = regularization;
  return o;
}

Eigen::VectorXd frame(const test::Trial& t, int i) { return t.motion.theta.row(i).transpose(); }

TEST(GeodesicGradientDescent, Name) {
  EXPECT_EQ(geodesic_solver_name(GeodesicSolver::GradientDescent), "gradient-descent");
  EXPECT_EQ(parse_geodesic_solver("gradient-descent"), GeodesicSolver::GradientDescent);
  EXPECT_TRUE(descent(10).IsValid(nullptr));
}

// k steps are the first k of k + 1 (the same deterministic steps), so E(k) is
// non-increasing in k, and each run stops at its budget.
TEST(GeodesicGradientDescent, EnergyFallsWithEveryIterationOnACmuPair) {
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = frame(t, 60), b = frame(t, 260);
  double previous = geodesic(t.skeleton, a, b, descent(1)).summary.line_energy;
  for (int k : {1, 2, 3, 5, 8, 13, 20, 50, 100}) {
    SCOPED_TRACE(k);
    const Geodesic g = geodesic(t.skeleton, a, b, descent(k));
    EXPECT_EQ(geodesic_status_name(g.summary.status), "max_iterations") << g.summary.message;
    EXPECT_FALSE(g.summary.converged);
    EXPECT_EQ(g.summary.iterations, k);
    EXPECT_EQ(g.summary.successful_steps, k);
    EXPECT_LT(g.summary.energy, previous);
    EXPECT_EQ(g.summary.energy, curve_energy(t.skeleton, g.curve));
    EXPECT_LE(g.summary.ratio, 1.0);
    previous = g.summary.energy;
  }
  // With the regularising term the solver's cost (E + w·Σ‖Δθ‖²) falls instead.
  auto cost = [&](const Geodesic& g) {
    const double w = g.summary.regularization_weight;
    return g.summary.energy + w * (g.curve.bottomRows(10) - g.curve.topRows(10)).squaredNorm();
  };
  double last = INFINITY;
  for (int k : {1, 4, 16, 64}) {
    const Geodesic g = geodesic(t.skeleton, a, b, descent(k, 1e-3));
    EXPECT_LT(cost(g), last) << k;
    last = cost(g);
  }
}

// First order on an ill-conditioned problem (thumbs and toes barely move F): far
// from converged after 200 steps, closer after 5000; it stops by the function
// tolerance with E ~1 % above the trust-region solver's.
TEST(GeodesicGradientDescent, ApproachesTheTrustRegionEnergy) {
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = frame(t, 60), b = frame(t, 260);
  const Geodesic ref = geodesic(t.skeleton, a, b);
  ASSERT_TRUE(ref.summary.converged);
  auto gap = [&](int k) {
    return (geodesic(t.skeleton, a, b, descent(k)).summary.energy - ref.summary.energy) / ref.summary.energy;
  };
  const double g20 = gap(20), g200 = gap(200), g5000 = gap(5000);
  EXPECT_GT(g20, g200);
  EXPECT_GT(g200, g5000);
  EXPECT_LT(g5000, 0.03);
  EXPECT_GT(g5000, -1e-9);  // the same basin: not below the local minimum
}

TEST(GeodesicGradientDescent, SphereIsTheDiscreteGreatCircle) {
  const Skeleton s = sphere_skeleton(2.0);
  Eigen::VectorXd a(2), b(2);
  a << 0.4, -0.7;
  b << -0.5, 0.9;
  GeodesicOptions o = descent(20000);
  o.function_tolerance = 0;
  o.gradient_tolerance = 1e-12;
  const Geodesic g = geodesic(s, a, b, o);
  EXPECT_TRUE(g.summary.converged) << g.summary.message;
  const double alpha = angle_between(sphere_direction(a[0], a[1]), sphere_direction(b[0], b[1]));
  EXPECT_NEAR(g.summary.length, discrete_great_circle(2.0, alpha, 10), 1e-9);
}

// The box of conventions.md: every step is projected into it, and the result
// lies on the bound that the free geodesic would cross.
TEST(GeodesicGradientDescent, StaysInsideTheLimits) {
  Bone bone = make_bone("b", -1, Eigen::Vector3d::UnitY(), 1.0, {Axis::X, Axis::Z});
  bone.limits[0] = {-0.5, 0.6};
  const Skeleton s = make_skeleton({bone});
  Eigen::VectorXd a(2), b(2);
  a << 0.5, -1.2;
  b << 0.5, 1.2;
  GeodesicOptions o = descent(20000);
  o.limits = true;
  GeodesicOptions ref;
  ref.limits = true;
  ref.function_tolerance = 1e-15;
  const Geodesic g = geodesic(s, a, b, o), r = geodesic(s, a, b, ref);
  EXPECT_LE(g.curve.col(0).maxCoeff(), 0.6);
  EXPECT_GE(g.curve.col(0).minCoeff(), -0.5);
  EXPECT_NEAR(g.curve.col(0).maxCoeff(), 0.6, 1e-6);
  EXPECT_NEAR(g.summary.energy, r.summary.energy, 1e-6 * r.summary.energy);
}

TEST(GeodesicGradientDescent, TimeLimitAndTrivialCases) {
  const auto& t = test::cmu_trial("16_15");
  GeodesicOptions o = descent(500);
  o.max_seconds = 1e-9;
  const Geodesic g = geodesic(t.skeleton, frame(t, 10), frame(t, 300), o);
  EXPECT_EQ(geodesic_status_name(g.summary.status), "time_limit");
  // A zero-length leaf's dofs (zero columns of J) have no gradient: untouched.
  const Skeleton s = make_skeleton({make_bone("arm", -1, Eigen::Vector3d::UnitY(), 1.5, {Axis::X, Axis::Z}),
                                    make_bone("nub", 0, Eigen::Vector3d::UnitX(), 0.0, {Axis::X, Axis::Y})});
  Eigen::VectorXd a(4), b(4);
  a << 0.3, -0.8, 0.0, 1.0;
  b << -1.1, 1.0, 3.0, -1.0;
  const Geodesic d = geodesic(s, a, b, descent(500));
  const RowMatrixXd line = straight_line(a, b, 10);
  EXPECT_TRUE(d.curve.rightCols(2) == line.rightCols(2));
  EXPECT_LT(d.summary.energy, d.summary.line_energy);
}

}  // namespace
}  // namespace posegeo
