// The regularised geodesic (GeodesicOptions::regularization): each solver
// minimises E + w·Σₙ‖θₙ − θₙ₋₁‖² (w = ε·s, reported as regularization_weight),
// checked by finite differences of that cost at its result; a dof that moves
// nothing is pulled onto the line only by the term; lengths stay F's; on CMU
// pairs the default barely changes lengths and cuts the wander of flat dofs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "measures_test_skeletons.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {

using test::make_bone;
using test::make_skeleton;

GeodesicOptions with(GeodesicSolver solver, double regularization, bool tight = false) {
  GeodesicOptions o;
  o.solver = solver;
  o.regularization = regularization;
  if (tight) {
    o.function_tolerance = 1e-15;
    o.parameter_tolerance = 1e-15;
    o.gradient_tolerance = 1e-14;
  }
  return o;
}

Eigen::VectorXd frame(const test::Trial& t, int i) { return t.motion.theta.row(i).transpose(); }

// The solvers' objective: E + w·Σₙ‖θₙ − θₙ₋₁‖².
double cost(const Skeleton& s, const RowMatrixXd& c, double w) {
  const Eigen::Index N = c.rows() - 1;
  return curve_energy(s, c) + w * (c.bottomRows(N) - c.topRows(N)).squaredNorm();
}

// Its gradient with respect to the interior poses by central differences.
RowMatrixXd cost_gradient_fd(const Skeleton& s, const RowMatrixXd& curve, double w, double h = 1e-6) {
  RowMatrixXd g = RowMatrixXd::Zero(curve.rows(), curve.cols()), c = curve;
  for (Eigen::Index n = 1; n + 1 < curve.rows(); ++n)
    for (Eigen::Index k = 0; k < curve.cols(); ++k) {
      c(n, k) = curve(n, k) + h;
      const double up = cost(s, c, w);
      c(n, k) = curve(n, k) - h;
      const double down = cost(s, c, w);
      c(n, k) = curve(n, k);
      g(n, k) = (up - down) / (2 * h);
    }
  return g;
}

double wander(const Geodesic& g) {
  const Eigen::Index N = g.curve.rows() - 1;
  return (g.curve - straight_line(g.curve.row(0).transpose(), g.curve.row(N).transpose(), static_cast<int>(N)))
      .cwiseAbs()
      .maxCoeff();
}

TEST(GeodesicRegularization, OptionsAndWeight) {
  GeodesicOptions o;
  EXPECT_EQ(o.regularization, 1e-7);
  std::string why;
  for (double bad : {-1e-9, std::nan(""), std::numeric_limits<double>::infinity()}) {
    o.regularization = bad;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_NE(why.find("regularization"), std::string::npos) << why;
  }
  // w = ε·E(line)/Σₙ‖Δθₙ‖²(line), so the term at the line is ε·E(line).
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = frame(t, 60), b = frame(t, 260);
  const Geodesic g = geodesic(t.skeleton, a, b, with(GeodesicSolver::BlockTridiagonal, 1e-3));
  EXPECT_NEAR(g.summary.regularization_weight * (b - a).squaredNorm() / 10, 1e-3 * g.summary.line_energy,
              1e-12 * g.summary.line_energy);
  EXPECT_EQ(geodesic(t.skeleton, a, b, with(GeodesicSolver::BlockTridiagonal, 0)).summary.regularization_weight, 0);
}

// Each trust-region solver's result is a stationary point of the regularised
// cost (finite differences), not of E alone; the two reach the same cost, and
// the reported length and energy are the curve's own, F alone.
TEST(GeodesicRegularization, SolversMinimiseTheRegularisedCost) {
  const auto& t = test::cmu_trial("16_15");
  const Skeleton& s = t.skeleton;
  const Eigen::VectorXd a = frame(t, 60), b = frame(t, 260);
  const double eps = 1e-3;  // strong enough that E alone is visibly not stationary
  const RowMatrixXd line = straight_line(a, b, 10);
  double costs[2];
  for (GeodesicSolver solver : {GeodesicSolver::BlockTridiagonal, GeodesicSolver::Ceres}) {
    SCOPED_TRACE(std::string(geodesic_solver_name(solver)));
    const Geodesic g = geodesic(s, a, b, with(solver, eps, true));
    ASSERT_TRUE(g.summary.converged) << g.summary.message;
    const double w = g.summary.regularization_weight;
    ASSERT_GT(w, 0);
    const RowMatrixXd at_line = cost_gradient_fd(s, line, w), at_result = cost_gradient_fd(s, g.curve, w);
    EXPECT_GT(at_line.norm(), 1e-2);
    EXPECT_LT(at_result.norm(), 1e-5 * at_line.norm());
    EXPECT_GT(cost_gradient_fd(s, g.curve, 0).norm(), 1e3 * at_result.norm());  // E alone is not stationary
    EXPECT_EQ(g.summary.energy, curve_energy(s, g.curve));
    EXPECT_EQ(g.summary.length, curve_length(s, g.curve));
    costs[solver == GeodesicSolver::Ceres] = cost(s, g.curve, w);
  }
  EXPECT_NEAR(costs[0], costs[1], 1e-9 * costs[1]);
}

// A zero-length leaf bone with a dof (a zero column of J) beside a sphere: with
// ε = 0 nothing acts on that dof, so a solve started off the line leaves it
// exactly where it started (E is flat along it); with ε > 0 the term alone
// brings it back onto the line, and a solve from the line keeps it there.
TEST(GeodesicRegularization, ADofThatMovesNothingIsHeldOnTheLine) {
  const Skeleton s = make_skeleton({make_bone("arm", -1, Eigen::Vector3d::UnitY(), 1.5, {Axis::X, Axis::Z}),
                                    make_bone("nub", 0, Eigen::Vector3d::UnitX(), 0.0, {Axis::Y})});
  Eigen::VectorXd a(3), b(3);
  a << 0.3, -0.8, 0.4;
  b << -1.1, 1.0, 2.0;
  ASSERT_TRUE(jacobian(s, a).col(2).isZero(0));
  const RowMatrixXd line = straight_line(a, b, 10);
  RowMatrixXd start = line;
  for (int n = 1; n < 10; ++n) start(n, 2) += 0.7 * std::sin(M_PI * n / 10);
  for (GeodesicSolver solver :
       {GeodesicSolver::BlockTridiagonal, GeodesicSolver::Ceres, GeodesicSolver::GradientDescent}) {
    SCOPED_TRACE(std::string(geodesic_solver_name(solver)));
    GeodesicOptions bare = with(solver, 0, true), held = with(solver, 1e-3, true);
    bare.max_iterations = held.max_iterations = 5000;
    const Geodesic free = geodesic_from(s, a, b, start, bare);
    EXPECT_LT(free.summary.energy, free.summary.line_energy);
    EXPECT_TRUE(free.curve.col(2) == start.col(2));  // untouched, bit for bit
    const Geodesic back = geodesic_from(s, a, b, start, held);
    EXPECT_LT((back.curve.col(2) - line.col(2)).cwiseAbs().maxCoeff(), 1e-6);
    const Geodesic kept = geodesic(s, a, b, held);
    EXPECT_LT((kept.curve.col(2) - line.col(2)).cwiseAbs().maxCoeff(), 1e-12);
    // The sphere part is the same geodesic either way (the dofs do not couple).
    EXPECT_NEAR(kept.summary.length, free.summary.length, 1e-6 * free.summary.length);
  }
}

// The default ε on CMU pairs, one of a person's walk and one of two persons'
// frames that takes ~100 steps (16_35 run, 02_01 walk on subject 16's bones):
// lengths within 1e-6 relative of ε = 0 (docs/limits.md: at most 2e-7 over 100
// random pairs), and on the second pair the curve's wander off the line, a flat
// thumb dof turning tens of radians, drops severalfold.
TEST(GeodesicRegularization, DefaultKeepsCmuLengthsAndCutsTheWander) {
  const auto& t = test::cmu_trial("16_35");
  const Skeleton s02 = read_asf(test::cmu("subjects/02/02.asf"));
  const Motion walk = retarget(read_amc(test::cmu("subjects/02/02_01.amc.gz"), s02), s02, t.skeleton);
  const auto& w = test::cmu_trial("16_15");
  struct Pair {
    Eigen::VectorXd a, b;
  };
  const Pair pairs[] = {{frame(w, 60), frame(w, 260)}, {frame(t, 20), walk.theta.row(250).transpose()}};
  double wanders[2][2];
  for (int p = 0; p < 2; ++p) {
    SCOPED_TRACE(p);
    const Geodesic bare = geodesic(t.skeleton, pairs[p].a, pairs[p].b, with(GeodesicSolver::BlockTridiagonal, 0));
    const Geodesic reg = geodesic(t.skeleton, pairs[p].a, pairs[p].b);
    ASSERT_TRUE(bare.summary.converged && reg.summary.converged);
    EXPECT_NEAR(reg.summary.length, bare.summary.length, 1e-6 * bare.summary.length);
    EXPECT_NEAR(reg.summary.ratio, bare.summary.ratio, 1e-6);
    wanders[p][0] = wander(bare);
    wanders[p][1] = wander(reg);
  }
  EXPECT_GT(wanders[1][0], 20.0);  // 29 rad
  EXPECT_LT(wanders[1][1], wanders[1][0] / 5);  // 4 rad
}

}  // namespace
}  // namespace posegeo
