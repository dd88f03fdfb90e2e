// The geodesic (conventions.md): closed forms on spheres built in code, the
// vanishing gradient checked by finite differences, Ceres as the reference for
// posegeo's own solver, joint limits, degenerate problems, real CMU pairs and a
// scipy cross-check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <sstream>

#include "measures/geodesic_curvature.hpp"
#include "measures/geodesic_structure.hpp"
#include "measures_test_skeletons.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"

namespace posegeo {
namespace {

using test::angle_between;
using test::discrete_great_circle;
using test::make_bone;
using test::make_skeleton;
using test::sphere_direction;
using test::sphere_skeleton;

const GeodesicSolver kSolvers[] = {GeodesicSolver::BlockTridiagonal, GeodesicSolver::Ceres};

GeodesicOptions with_solver(GeodesicSolver solver, bool exact_hessian = false) {
  GeodesicOptions o;
  o.solver = solver;
  o.exact_hessian = exact_hessian;
  return o;
}

std::string label(const GeodesicOptions& o) {
  if (o.solver == GeodesicSolver::Ceres) return "ceres";
  return std::string(geodesic_solver_name(o.solver)) + (o.exact_hessian ? " newton" : " gauss-newton") +
         " reuse " + std::to_string(o.factor_reuse);
}

// The ways of solving: ours (Gauss–Newton with factor reuse, the default; Newton;
// Gauss–Newton factorising every step) and Ceres.
std::vector<GeodesicOptions> all_solvers() {
  GeodesicOptions every_step = with_solver(GeodesicSolver::BlockTridiagonal);
  every_step.factor_reuse = 0;
  return {with_solver(GeodesicSolver::BlockTridiagonal), with_solver(GeodesicSolver::BlockTridiagonal, true),
          every_step, with_solver(GeodesicSolver::Ceres)};
}

// Closed forms are checked on the curve's points, which the default function
// tolerance (1e-8 on E) fixes only to ~1e-4: converge fully there.
GeodesicOptions tight(GeodesicOptions o) {
  o.function_tolerance = 1e-15;
  o.parameter_tolerance = 1e-15;
  o.gradient_tolerance = 1e-14;
  return o;
}

Eigen::VectorXd frame(const test::Trial& t, int i) { return t.motion.theta.row(i).transpose(); }

// ∂E/∂θₙ of every interior pose by central differences of curve_energy.
RowMatrixXd energy_gradient_fd(const Skeleton& s, const RowMatrixXd& curve, double h = 1e-6) {
  RowMatrixXd g = RowMatrixXd::Zero(curve.rows(), curve.cols());
  RowMatrixXd c = curve;
  for (Eigen::Index n = 1; n + 1 < curve.rows(); ++n)
    for (Eigen::Index k = 0; k < curve.cols(); ++k) {
      c(n, k) = curve(n, k) + h;
      const double up = curve_energy(s, c);
      c(n, k) = curve(n, k) - h;
      const double down = curve_energy(s, c);
      c(n, k) = curve(n, k);
      g(n, k) = (up - down) / (2 * h);
    }
  return g;
}

// The curvature term Σ w·∇²F at θ against central differences of Jᵀw; returns it.
Eigen::MatrixXd expect_curvature_is_the_derivative_of_jtw(const Skeleton& s, const Eigen::VectorXd& theta,
                                                          const Eigen::VectorXd& w, int i) {
  detail::CurvatureTerm term(s);
  Eigen::MatrixXd S(s.dofs, s.dofs), fd(s.dofs, s.dofs);
  term.compute(theta, forward_kinematics(s, theta), w, S);
  const double h = 1e-6;
  for (int k = 0; k < s.dofs; ++k) {
    Eigen::VectorXd up = theta, down = theta;
    up[k] += h;
    down[k] -= h;
    fd.col(k) = (jacobian(s, up).transpose() * w - jacobian(s, down).transpose() * w) / (2 * h);
  }
  EXPECT_LT((S - fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + fd.cwiseAbs().maxCoeff())) << i;
  return S;
}

TEST(GeodesicOptions, IsValid) {
  std::string why;
  EXPECT_TRUE(GeodesicOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(GeodesicOptions{}.IsValid(nullptr));
  auto bad = [](auto change) {
    GeodesicOptions o;
    change(o);
    std::string reason;
    const bool ok = o.IsValid(&reason);
    EXPECT_FALSE(reason.empty());
    return ok;
  };
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.segments = 0; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.segments = -1; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.segments = 20000; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.max_iterations = 0; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.function_tolerance = -1e-3; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.gradient_tolerance = std::nan(""); }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.parameter_tolerance = INFINITY; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.max_seconds = -1; }));
  EXPECT_FALSE(bad([](GeodesicOptions& o) { o.max_seconds = std::nan(""); }));
  GeodesicOptions zero;
  zero.function_tolerance = zero.gradient_tolerance = zero.parameter_tolerance = 0;
  zero.segments = 1;
  zero.max_iterations = 1;
  EXPECT_TRUE(zero.IsValid(nullptr));
}

TEST(GeodesicOptions, SolverNames) {
  EXPECT_EQ(parse_geodesic_solver("ceres"), GeodesicSolver::Ceres);
  EXPECT_EQ(parse_geodesic_solver("block-tridiagonal"), GeodesicSolver::BlockTridiagonal);
  EXPECT_EQ(geodesic_solver_name(GeodesicSolver::Ceres), "ceres");
  EXPECT_THROW(parse_geodesic_solver("lm"), UsageError);
}

TEST(GeodesicErrors, BadArgumentsAreUsageErrors) {
  const Skeleton s = sphere_skeleton(1.0);
  Eigen::VectorXd a(2), b(2);
  a << 0.1, 0.2;
  b << 0.3, 0.4;
  GeodesicOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(geodesic(s, a, b, o), UsageError);
  EXPECT_THROW(geodesic(s, a, Eigen::VectorXd::Zero(3)), UsageError);
  EXPECT_THROW(geodesic(s, Eigen::VectorXd::Zero(1), b), UsageError);
  Eigen::VectorXd inf = b;
  inf[1] = INFINITY;
  EXPECT_THROW(geodesic(s, a, inf), UsageError);
  EXPECT_THROW(straight_line(a, b, 0), UsageError);
  EXPECT_THROW(curve_length(s, RowMatrixXd::Zero(3, 5)), UsageError);
}

TEST(GeodesicTrivial, IdenticalPoses) {
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = frame(t, 17);
  for (const auto& o : all_solvers()) {
    const Geodesic g = geodesic(t.skeleton, a, a, o);
    EXPECT_EQ(geodesic_status_name(g.summary.status), "identical_poses");
    EXPECT_TRUE(g.summary.converged);
    EXPECT_EQ(g.summary.length, 0.0);
    EXPECT_EQ(g.summary.energy, 0.0);
    EXPECT_EQ(g.summary.ratio, 1.0);
    EXPECT_EQ(g.summary.iterations, 0);
    ASSERT_EQ(g.curve.rows(), 11);
    for (int n = 0; n <= 10; ++n) EXPECT_EQ(Eigen::VectorXd(g.curve.row(n).transpose()), a);
  }
}

TEST(GeodesicTrivial, OneSegmentIsTheChord) {
  const auto& t = test::cmu_trial("16_15");
  const Eigen::VectorXd a = frame(t, 1), b = frame(t, 200);
  GeodesicOptions o;
  o.segments = 1;
  const Geodesic g = geodesic(t.skeleton, a, b, o);
  EXPECT_TRUE(g.summary.converged);
  EXPECT_EQ(g.summary.iterations, 0);
  EXPECT_DOUBLE_EQ(g.summary.length, position_distance(t.skeleton, a, b));
  EXPECT_EQ(g.summary.ratio, 1.0);
}

TEST(GeodesicTrivial, StraightLineAndCurveMeasures) {
  Eigen::VectorXd a(2), b(2);
  a << 0.25, -1.0;
  b << -0.5, 2.0;
  const RowMatrixXd line = straight_line(a, b, 3);
  ASSERT_EQ(line.rows(), 4);
  EXPECT_EQ(Eigen::VectorXd(line.row(0).transpose()), a);
  EXPECT_EQ(Eigen::VectorXd(line.row(3).transpose()), b);
  EXPECT_NEAR(line(1, 0), 0.0, 1e-16);
  EXPECT_NEAR(line(2, 1), 1.0, 1e-15);
  // A planar 1-dof bone: every chord 2l·sin(Δ/2).
  const Skeleton s = make_skeleton({make_bone("b", -1, Eigen::Vector3d::UnitY(), 2.0, {Axis::Z})});
  RowMatrixXd c(3, 1);
  c << 0.0, 0.5, 1.5;
  const double c1 = 4 * std::sin(0.25), c2 = 4 * std::sin(0.5);
  EXPECT_NEAR(curve_length(s, c), c1 + c2, 1e-14);
  EXPECT_NEAR(curve_energy(s, c), c1 * c1 + c2 * c2, 1e-14);
}

// The end of one bone moves on a sphere of radius l. The discrete curve of least
// energy between two points is N equal chords on the great circle: the path's
// angles φₙ sum to at least α and Σ(1 − cos φₙ) is least for equal φₙ = α/N.
// (rx, rz) are spherical coordinates, so the straight line between them is not
// a great circle and the solver has to move it.
TEST(GeodesicClosedForms, SphereIsTheDiscreteGreatCircle) {
  const double l = 1.7;
  const Skeleton s = sphere_skeleton(l);
  Eigen::VectorXd a(2), b(2);
  a << 0.3, -0.8;
  b << -1.1, 1.0;
  const Eigen::Vector3d ua = sphere_direction(a[0], a[1]), ub = sphere_direction(b[0], b[1]);
  const double alpha = angle_between(ua, ub);
  const Eigen::Vector3d normal = ua.cross(ub).normalized();
  for (int N : {2, 5, 10}) {
    const double chord = 2 * l * std::sin(alpha / (2 * N));
    for (GeodesicOptions o : all_solvers()) {
      SCOPED_TRACE(label(o) + " N=" + std::to_string(N));
      o = tight(o);
      o.segments = N;
      const Geodesic g = geodesic(s, a, b, o);
      EXPECT_TRUE(g.summary.converged) << g.summary.message;
      EXPECT_LT(g.summary.ratio, 1.0 - 1e-3);  // the line was not a great circle
      EXPECT_NEAR(g.summary.length, discrete_great_circle(l, alpha, N), 1e-7);
      EXPECT_NEAR(g.summary.energy, N * chord * chord, 1e-9);
      for (int n = 1; n < N; ++n) {
        const Eigen::Vector3d u = sphere_direction(g.curve(n, 0), g.curve(n, 1));
        EXPECT_NEAR(normal.dot(u), 0.0, 1e-6);                      // on the great circle
        EXPECT_NEAR(angle_between(ua, u), n * alpha / N, 1e-6);     // equally spaced
      }
    }
  }
  // The other measures on the same pair.
  EXPECT_NEAR(position_distance(s, a, b), 2 * l * std::sin(alpha / 2), 1e-12);
  EXPECT_NEAR(spheres_distance(s, a, b), l * alpha, 1e-12);
}

// Two bones hanging from the fixed root: E = E₁ + E₂ with independent variables,
// so each part is its own discrete great circle, every segment's chord in F-space
// is (a₁, a₂) with aᵢ = 2lᵢ·sin(αᵢ/2N), and L = N·sqrt(a₁² + a₂²), E = N(a₁² + a₂²).
TEST(GeodesicClosedForms, TwoSpheresSharingTheRoot) {
  const double l1 = 1.0, l2 = 3.0;
  const Skeleton s = make_skeleton({make_bone("left", -1, Eigen::Vector3d::UnitY(), l1, {Axis::X, Axis::Z}),
                                    make_bone("right", -1, Eigen::Vector3d::UnitY(), l2, {Axis::X, Axis::Z})});
  Eigen::VectorXd a(4), b(4);
  a << 0.3, -0.8, -0.2, 0.4;
  b << -1.1, 1.0, 0.9, -1.3;
  const double alpha1 = angle_between(sphere_direction(a[0], a[1]), sphere_direction(b[0], b[1]));
  const double alpha2 = angle_between(sphere_direction(a[2], a[3]), sphere_direction(b[2], b[3]));
  const int N = 10;
  const double a1 = 2 * l1 * std::sin(alpha1 / (2 * N)), a2 = 2 * l2 * std::sin(alpha2 / (2 * N));
  for (const auto& o : all_solvers()) {
    SCOPED_TRACE(label(o));
    const Geodesic g = geodesic(s, a, b, tight(o));
    EXPECT_TRUE(g.summary.converged) << g.summary.message;
    EXPECT_NEAR(g.summary.length, N * std::hypot(a1, a2), 1e-7);
    EXPECT_NEAR(g.summary.energy, N * (a1 * a1 + a2 * a2), 1e-9);
  }
}

TEST(GeodesicGradient, AnalyticFormulaAndVanishingAtTheResult) {
  const auto& t = test::cmu_trial("16_15");
  const Skeleton& s = t.skeleton;
  const Eigen::VectorXd a = frame(t, 60), b = frame(t, 260);
  const Geodesic g = geodesic(s, a, b, tight(GeodesicOptions{}));
  ASSERT_TRUE(g.summary.converged) << g.summary.message;
  const RowMatrixXd line = straight_line(a, b, 10);
  const RowMatrixXd g_line = energy_gradient_fd(s, line), g_geo = energy_gradient_fd(s, g.curve);
  // ∂E/∂θₙ = 2·Jₙᵀ(2F(θₙ) − F(θₙ₋₁) − F(θₙ₊₁)) (the paper's 2(F(θₙ₋₁) − F(θₙ₊₁))ᵀJ
  // is not this gradient).
  for (int n = 1; n < 10; ++n) {
    const Eigen::VectorXd analytic =
        2 * jacobian(s, line.row(n).transpose()).transpose() *
        (2 * forward_kinematics(s, line.row(n).transpose()) - forward_kinematics(s, line.row(n - 1).transpose()) -
         forward_kinematics(s, line.row(n + 1).transpose()));
    EXPECT_LT((analytic - g_line.row(n).transpose()).norm(), 1e-6 * (1 + analytic.norm())) << n;
  }
  EXPECT_GT(g_line.norm(), 1e-2);
  EXPECT_LT(g_geo.norm(), 1e-5 * g_line.norm());
}

TEST(GeodesicCurvature, MatchesFiniteDifferencesOfTheJacobian) {
  // S(w)ₖₗ = ∂(J(θ)ᵀw)ₖ/∂θₗ for a fixed w.
  const auto& t = test::cmu_trial("16_15");
  const Skeleton& s = t.skeleton;
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss;
  for (int i : {0, 123, 400}) {
    Eigen::VectorXd theta = frame(t, i);
    Eigen::VectorXd w(3 * s.points());
    for (auto& x : w) x = gauss(rng);
    const Eigen::MatrixXd S = expect_curvature_is_the_derivative_of_jtw(s, theta, w, i);
    EXPECT_LT((S - S.transpose()).norm(), 1e-15 * (1 + S.norm()));
  }
}

TEST(GeodesicCurvature, MatchesFiniteDifferencesOnABvhModel) {
  // BVH joints pivot about themselves and compose their channels as listed: the
  // curvature term Σ r·∇²F must still be the derivative of Jᵀw.
  const BvhMotion bvh = read_bvh(std::string(POSEGEO_TEST_DATA) + "/bvh/mocapbank_walk.bvh");
  const Skeleton s = bvh_skeleton(bvh);
  const Motion m = bvh_motion(bvh, s);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss;
  for (int i : {0, 50}) {
    const Eigen::VectorXd theta = m.theta.row(i).transpose();
    Eigen::VectorXd w(3 * s.points());
    for (auto& x : w) x = gauss(rng);
    expect_curvature_is_the_derivative_of_jtw(s, theta, w, i);
  }
  // Newton steps and Gauss-Newton steps reach the same energy on a BVH pair.
  GeodesicOptions gn, newton;
  newton.exact_hessian = true;
  const Eigen::VectorXd a = m.theta.row(0).transpose(), b = m.theta.row(60).transpose();
  const double e_gn = geodesic(s, a, b, gn).summary.energy, e_newton = geodesic(s, a, b, newton).summary.energy;
  EXPECT_NEAR(e_newton, e_gn, 1e-6 * e_gn);
}

TEST(GeodesicStructure, SubtreesAndRowGroupsCoverJ) {
  // Every dof is in one subtree; J's rows are split among the row groups, and a
  // group's rows are zero outside its columns (checked on J at a real pose).
  const auto& t = test::cmu_trial("16_15");
  const Skeleton& s = t.skeleton;
  const Eigen::MatrixXd J = jacobian(s, frame(t, 77));
  const auto comps = detail::split_at_root(s);
  EXPECT_EQ(comps.size(), 3u);  // two legs and the upper body
  std::vector<int> dof_seen(s.dofs, 0), row_seen(J.rows(), 0);
  for (const auto& c : comps) {
    for (int k : c.dofs) ++dof_seen[k];
    for (const auto& g : c.groups) {
      for (int r : g.rows) ++row_seen[r];
      for (int k = 0; k < s.dofs; ++k) {
        if (std::find(g.cols.begin(), g.cols.end(), k) != g.cols.end()) continue;
        for (int r : g.rows) EXPECT_EQ(J(r, k), 0.0) << r << " " << k;
      }
      for (std::size_t a = 0; a < g.cols.size(); ++a) EXPECT_EQ(c.dofs[g.local[a]], g.cols[a]);
    }
  }
  for (int k = 0; k < s.dofs; ++k) EXPECT_EQ(dof_seen[k], 1) << k;
  for (int r = 0; r < J.rows(); ++r) {
    if (J.row(r).squaredNorm() > 0) {
      EXPECT_EQ(row_seen[r], 1) << r;  // rows that move
    }
    EXPECT_LE(row_seen[r], 1) << r;
  }
}

TEST(GeodesicRealData, NeverMoreEnergyThanTheLine) {
  const auto& t = test::cmu_trial("16_15");
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, t.motion.frames() - 1);
  int converged = 0;
  for (int k = 0; k < 50; ++k) {
    const int i = pick(rng), j = pick(rng);
    const Geodesic g = geodesic(t.skeleton, frame(t, i), frame(t, j));
    SCOPED_TRACE(std::to_string(i) + "-" + std::to_string(j) + ": " + g.summary.message);
    EXPECT_LE(g.summary.energy, g.summary.line_energy);
    EXPECT_LE(g.summary.length, g.summary.line_length * (1 + 1e-12));
    EXPECT_GT(g.summary.ratio, 0.5);
    EXPECT_LE(g.summary.ratio, 1.0 + 1e-12);
    EXPECT_NEAR(g.summary.energy, curve_energy(t.skeleton, g.curve), 1e-12 * (1 + g.summary.energy));
    EXPECT_NEAR(g.summary.length, curve_length(t.skeleton, g.curve), 1e-12 * (1 + g.summary.length));
    EXPECT_EQ(Eigen::VectorXd(g.curve.row(0).transpose()), frame(t, i));
    EXPECT_EQ(Eigen::VectorXd(g.curve.row(10).transpose()), frame(t, j));
    converged += g.summary.converged;
  }
  EXPECT_EQ(converged, 50);
}

// A time limit shorter than one step: both solvers stop at their first check
// with status time_limit, not converged, and the curve they return still has no
// more energy than the line (the guarantee geodesic() keeps for any stop).
TEST(GeodesicRealData, ATimeLimitStopsEitherSolver) {
  const auto& t = test::cmu_trial("16_15");
  for (const GeodesicSolver solver : kSolvers) {
    GeodesicOptions o = with_solver(solver);
    o.max_seconds = 1e-9;
    const Geodesic g = geodesic(t.skeleton, frame(t, 10), frame(t, 300), o);
    SCOPED_TRACE(g.summary.message);
    EXPECT_EQ(geodesic_status_name(g.summary.status), "time_limit");
    EXPECT_FALSE(g.summary.converged);
    EXPECT_LE(g.summary.energy, g.summary.line_energy);
  }
}

// The work bound (geodesic_step_flops × max_iterations ≤ kMaxGeodesicWork without
// a time limit): the closed form of the step bound on subject 16 (56 dofs, 31
// joints), far inside the bound for CMU skeletons.
TEST(GeodesicOptions, StepFlopsBound) {
  const auto& t = test::cmu_trial("16_15");
  GeodesicOptions o;
  const double d = 56, m = 93;
  EXPECT_EQ(geodesic_step_flops(t.skeleton, o), 2 * 11 * m * d * d + 9 * d * d * d);
  EXPECT_LT(geodesic_step_flops(t.skeleton, o) * o.max_iterations * 100, kMaxGeodesicWork);
}

TEST(GeodesicRealData, OursAgreesWithCeres) {
  const auto& t = test::cmu_trial("16_15");
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, t.motion.frames() - 1);
  for (int k = 0; k < 5; ++k) {
    const int i = pick(rng), j = pick(rng);
    SCOPED_TRACE(std::to_string(i) + "-" + std::to_string(j));
    const Geodesic ref = geodesic(t.skeleton, frame(t, i), frame(t, j), with_solver(GeodesicSolver::Ceres));
    ASSERT_TRUE(ref.summary.converged) << ref.summary.message;
    const Geodesic ref_tight = geodesic(t.skeleton, frame(t, i), frame(t, j), tight(with_solver(GeodesicSolver::Ceres)));
    for (const GeodesicOptions& o : all_solvers()) {
      if (o.solver == GeodesicSolver::Ceres) continue;
      SCOPED_TRACE(label(o));
      // At the default tolerances: the same length and energy.
      const Geodesic g = geodesic(t.skeleton, frame(t, i), frame(t, j), o);
      EXPECT_TRUE(g.summary.converged) << g.summary.message;
      EXPECT_NEAR(g.summary.length, ref.summary.length, 1e-6 * ref.summary.length);
      EXPECT_NEAR(g.summary.energy, ref.summary.energy, 1e-7 * ref.summary.energy);
      // Fully converged: the same curve in F (some dofs barely move F, so θ may differ more).
      const Geodesic gt = geodesic(t.skeleton, frame(t, i), frame(t, j), tight(o));
      EXPECT_NEAR(gt.summary.length, ref_tight.summary.length, 1e-9 * ref_tight.summary.length);
      for (int n = 1; n < 10; ++n)
        EXPECT_LT((forward_kinematics(t.skeleton, gt.curve.row(n).transpose()) -
                   forward_kinematics(t.skeleton, ref_tight.curve.row(n).transpose()))
                      .norm(),
                  1e-5)
            << n;
    }
  }
}

TEST(GeodesicRealData, RunningPairsOf16_35) {
  const auto& t = test::cmu_trial("16_35");
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> pick(0, t.motion.frames() - 1);
  for (int k = 0; k < 20; ++k) {
    const int i = pick(rng), j = pick(rng);
    if (i == j) continue;
    const Geodesic g = geodesic(t.skeleton, frame(t, i), frame(t, j));
    SCOPED_TRACE(std::to_string(i) + "-" + std::to_string(j));
    EXPECT_TRUE(g.summary.converged) << g.summary.message;
    EXPECT_GT(g.summary.ratio, 0.5);
    EXPECT_LE(g.summary.ratio, 1.0);
  }
}

// A pair of different persons' frames (16_35 run, 02_01 walk, on subject 16's
// bones) that needs about 215 steps: it converges within the default
// max_iterations, to Ceres' energy, and stops with a status when cut short.
TEST(GeodesicRealData, HardCrossPersonPairConvergesWithinTheDefaultBudget) {
  const auto& t = test::cmu_trial("16_35");
  const Skeleton s02 = read_asf(test::cmu("subjects/02/02.asf"));
  const Motion walk = retarget(read_amc(test::cmu("subjects/02/02_01.amc.gz"), s02), s02, t.skeleton);
  const Eigen::VectorXd a = frame(t, 0), b = walk.theta.row(1).transpose();
  const Geodesic g = geodesic(t.skeleton, a, b);
  EXPECT_TRUE(g.summary.converged) << g.summary.message;
  EXPECT_GT(g.summary.iterations, 100);
  EXPECT_LE(g.summary.iterations, GeodesicOptions{}.max_iterations);
  const Geodesic ref = geodesic(t.skeleton, a, b, with_solver(GeodesicSolver::Ceres));
  ASSERT_TRUE(ref.summary.converged) << ref.summary.message;
  EXPECT_NEAR(g.summary.energy, ref.summary.energy, 1e-6 * ref.summary.energy);
  EXPECT_NEAR(g.summary.length, ref.summary.length, 1e-6 * ref.summary.length);
  GeodesicOptions few;
  few.max_iterations = 50;
  const Geodesic cut = geodesic(t.skeleton, a, b, few);
  EXPECT_FALSE(cut.summary.converged);
  EXPECT_EQ(geodesic_status_name(cut.summary.status), "max_iterations");
  EXPECT_EQ(cut.summary.iterations, 50);
  EXPECT_LT(cut.summary.energy, cut.summary.line_energy);
}

TEST(GeodesicRealData, SameBitsEveryTime) {
  const auto& t = test::cmu_trial("16_15");
  for (const auto& o : all_solvers()) {
    const Geodesic g1 = geodesic(t.skeleton, frame(t, 5), frame(t, 305), o);
    const Geodesic g2 = geodesic(t.skeleton, frame(t, 5), frame(t, 305), o);
    EXPECT_EQ(g1.curve, g2.curve) << label(o);
    EXPECT_EQ(g1.summary.length, g2.summary.length);
    EXPECT_EQ(g1.summary.iterations, g2.summary.iterations);
  }
}

// The box [min(lo, θ₀, θ_N), max(hi, θ₀, θ_N)] holds every interior value.
void expect_inside_box(const Skeleton& s, const Geodesic& g) {
  const int N = static_cast<int>(g.curve.rows()) - 1;
  const Eigen::VectorXd lo = s.lower_limits().cwiseMin(g.curve.row(0).transpose()).cwiseMin(g.curve.row(N).transpose());
  const Eigen::VectorXd hi = s.upper_limits().cwiseMax(g.curve.row(0).transpose()).cwiseMax(g.curve.row(N).transpose());
  for (int n = 1; n < N; ++n)
    for (int k = 0; k < s.dofs; ++k) {
      EXPECT_GE(g.curve(n, k), lo[k] - 1e-12) << n << " " << k;
      EXPECT_LE(g.curve(n, k), hi[k] + 1e-12) << n << " " << k;
    }
}

TEST(GeodesicLimits, ABoxThatBindsOnASphere) {
  // Both ends at elevation rx = 0.5, 2.4 rad of longitude apart: the great circle
  // between them climbs to about 0.98; the limit rx ≤ 0.6 stops it on the way.
  Bone bone = make_bone("b", -1, Eigen::Vector3d::UnitY(), 1.0, {Axis::X, Axis::Z});
  bone.limits[0] = {-0.5, 0.6};
  const Skeleton s = make_skeleton({bone});
  Eigen::VectorXd a(2), b(2);
  a << 0.5, -1.2;
  b << 0.5, 1.2;
  const Geodesic free = geodesic(s, a, b);
  EXPECT_GT(free.curve.col(0).maxCoeff(), 0.9);
  double ours = 0, ceres = 0;
  for (GeodesicOptions o : all_solvers()) {
    SCOPED_TRACE(label(o));
    o = tight(o);
    o.limits = true;
    const Geodesic g = geodesic(s, a, b, o);
    EXPECT_TRUE(g.summary.converged) << g.summary.message;
    expect_inside_box(s, g);
    EXPECT_NEAR(g.curve.col(0).maxCoeff(), 0.6, 1e-12);  // on the bound
    EXPECT_LT(g.summary.energy, g.summary.line_energy);
    EXPECT_GT(g.summary.energy, free.summary.energy);
    if (o.solver == GeodesicSolver::Ceres) {
      ceres = g.summary.energy;
    } else {
      if (ours != 0) {
        EXPECT_NEAR(g.summary.energy, ours, 1e-12);  // our variants agree
      }
      ours = g.summary.energy;
    }
  }
  // Ceres' projected steps stall on the bound here (E 0.40966 vs 0.40947):
  // ours must be at least as low, and not far off.
  EXPECT_LE(ours, ceres * (1 + 1e-12));
  EXPECT_NEAR(ours, ceres, 1e-3 * ceres);
}

TEST(GeodesicLimits, RealPairsStayInTheBox) {
  const auto& t = test::cmu_trial("16_15");
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> pick(0, t.motion.frames() - 1);
  for (int k = 0; k < 6; ++k) {
    const int i = pick(rng), j = pick(rng);
    SCOPED_TRACE(std::to_string(i) + "-" + std::to_string(j));
    const Geodesic free = geodesic(t.skeleton, frame(t, i), frame(t, j));
    double energy[2] = {0, 0};
    for (GeodesicSolver solver : kSolvers) {
      GeodesicOptions o = with_solver(solver);
      o.limits = true;
      const Geodesic g = geodesic(t.skeleton, frame(t, i), frame(t, j), o);
      EXPECT_TRUE(g.summary.converged) << g.summary.message;
      expect_inside_box(t.skeleton, g);
      EXPECT_LE(g.summary.energy, g.summary.line_energy);
      EXPECT_GE(g.summary.energy, free.summary.energy * (1 - 1e-6));
      energy[solver == GeodesicSolver::Ceres] = g.summary.energy;
    }
    EXPECT_LE(energy[0], energy[1] * (1 + 1e-6));  // ours never stops above Ceres
    EXPECT_NEAR(energy[0], energy[1], 1e-4 * energy[1]);
  }
}

TEST(GeodesicDegenerate, ZeroLengthBonesMakeEFlat) {
  const Skeleton s = make_skeleton({make_bone("a", -1, Eigen::Vector3d::UnitY(), 0.0, {Axis::X, Axis::Z}),
                                    make_bone("b", 0, Eigen::Vector3d::UnitX(), 0.0, {Axis::Y})});
  Eigen::VectorXd a(3), b(3);
  a << 0.1, 0.2, 0.3;
  b << -1.0, 2.0, 0.5;
  for (const auto& o : all_solvers()) {
    const Geodesic g = geodesic(s, a, b, o);
    EXPECT_TRUE(g.summary.converged) << label(o);
    EXPECT_EQ(geodesic_status_name(g.summary.status), "converged");
    EXPECT_FALSE(g.summary.message.empty());
    EXPECT_EQ(g.summary.iterations, 0);
    EXPECT_EQ(g.summary.length, 0.0);
    EXPECT_EQ(g.summary.energy, 0.0);
    EXPECT_EQ(g.summary.ratio, 1.0);
  }
}

TEST(GeodesicDegenerate, DofsThatMoveNothing) {
  // A zero-length leaf bone with dofs (zero columns in J) beside a sphere: the
  // solver must stop, and the sphere part is still its great circle.
  const Skeleton s = make_skeleton({make_bone("arm", -1, Eigen::Vector3d::UnitY(), 1.5, {Axis::X, Axis::Z}),
                                    make_bone("nub", 0, Eigen::Vector3d::UnitX(), 0.0, {Axis::X, Axis::Y, Axis::Z})});
  Eigen::VectorXd a(5), b(5);
  a << 0.3, -0.8, 0.0, 1.0, -2.0;
  b << -1.1, 1.0, 3.0, -1.0, 2.0;
  const double alpha = angle_between(sphere_direction(a[0], a[1]), sphere_direction(b[0], b[1]));
  for (const auto& o : all_solvers()) {
    SCOPED_TRACE(label(o));
    const Geodesic g = geodesic(s, a, b, o);
    EXPECT_NE(geodesic_status_name(g.summary.status), "failed") << g.summary.message;
    EXPECT_LE(g.summary.iterations, o.max_iterations);
    EXPECT_LE(g.summary.energy, g.summary.line_energy);
    // The sphere joint appears twice in F (arm end and nub end).
    EXPECT_NEAR(g.summary.length, std::sqrt(2.0) * discrete_great_circle(1.5, alpha, 10), 1e-6);
  }
}

TEST(GeodesicDegenerate, SingularStartAndOneIteration) {
  // At rx = π/2 the bone points along z and rz moves nothing: J is rank deficient
  // at the start.
  const Skeleton s = sphere_skeleton(1.0);
  Eigen::VectorXd a(2), b(2), c(2);
  a << M_PI / 2, 0.0;
  b << 0.3, 1.0;
  c << M_PI / 2, 1.0;  // same point as a: F is constant along the line a–c
  for (GeodesicOptions o : all_solvers()) {
    SCOPED_TRACE(label(o));
    const Geodesic g = geodesic(s, a, b, o);
    EXPECT_TRUE(g.summary.converged) << g.summary.message;
    const double alpha = angle_between(sphere_direction(a[0], a[1]), sphere_direction(b[0], b[1]));
    EXPECT_NEAR(g.summary.length, discrete_great_circle(1.0, alpha, 10), 1e-6);
    const Geodesic flat = geodesic(s, a, c, o);
    EXPECT_TRUE(flat.summary.converged);
    EXPECT_LT(flat.summary.length, 1e-15);
    o.max_iterations = 1;
    const Geodesic one = geodesic(s, a, b, o);
    EXPECT_LE(one.summary.iterations, 1);
    EXPECT_TRUE(geodesic_status_name(one.summary.status) == "max_iterations" || geodesic_status_name(one.summary.status) == "converged") << geodesic_status_name(one.summary.status);
    EXPECT_LE(one.summary.energy, one.summary.line_energy);
  }
}

// scipy.optimize.minimize (BFGS) on the same energy, with FK written in numpy
// from conventions.md, for a two-bone chain with axis rotations.
TEST(GeodesicCrossCheck, Scipy) {
  const Skeleton s = make_skeleton(
      {make_bone("upper", -1, Eigen::Vector3d(0.6, 0.8, 0.0), 2.0, {Axis::X, Axis::Z}, Eigen::Vector3d(10, -20, 30)),
       make_bone("lower", 0, Eigen::Vector3d(0.0, 0.6, 0.8), 1.5, {Axis::Y, Axis::X}, Eigen::Vector3d(-5, 15, 40))});
  Eigen::VectorXd a(4), b(4);
  a << 0.4, -0.9, 0.2, 0.7;
  b << -1.0, 0.8, 1.3, -0.6;
  const int N = 4;
  GeodesicOptions o = tight(GeodesicOptions{});
  o.segments = N;
  const Geodesic g = geodesic(s, a, b, o);
  ASSERT_TRUE(g.summary.converged) << g.summary.message;
  const std::string script = R"(
import sys, numpy as np
from scipy.optimize import minimize
def R(axis, t):
    c, s = np.cos(t), np.sin(t)
    return {'x': np.array([[1,0,0],[0,c,-s],[0,s,c]]), 'y': np.array([[c,0,s],[0,1,0],[-s,0,c]]),
            'z': np.array([[c,-s,0],[s,c,0],[0,0,1]])}[axis]
def euler(angles):  # XYZ, first letter first
    return R('z', angles[2]) @ R('y', angles[1]) @ R('x', angles[0])
bones = [dict(d=np.array([0.6,0.8,0.0]), l=2.0, C=euler(np.radians([10,-20,30])), dofs='xz', parent=-1),
         dict(d=np.array([0.0,0.6,0.8]), l=1.5, C=euler(np.radians([-5,15,40])), dofs='yx', parent=0)]
def fk(theta):
    out, rots, pos, k = [np.zeros(3)], [], [], 0
    for b in bones:
        M = np.eye(3)
        for ax in b['dofs']:
            M = R(ax, theta[k]) @ M; k += 1
        Rp = np.eye(3) if b['parent'] < 0 else rots[b['parent']]
        pp = np.zeros(3) if b['parent'] < 0 else pos[b['parent']]
        Rb = Rp @ b['C'] @ M @ b['C'].T
        rots.append(Rb); pos.append(pp + b['l'] * Rb @ b['d']); out.append(pos[-1])
    return np.concatenate(out)
a = np.array([0.4, -0.9, 0.2, 0.7]); b = np.array([-1.0, 0.8, 1.3, -0.6]); N = 4
Fa, Fb = fk(a), fk(b)
def curve(x): return [Fa] + [fk(x[4*i:4*i+4]) for i in range(N-1)] + [Fb]
def energy(x):
    F = curve(x); return sum(np.sum((F[n-1]-F[n])**2) for n in range(1, N+1))
x0 = np.concatenate([a + (n/N)*(b-a) for n in range(1, N)])
r = minimize(energy, x0, method='BFGS', options=dict(gtol=1e-11, maxiter=10000))
F = curve(r.x)
print('%.17g %.17g %.17g' % (r.fun, sum(np.linalg.norm(F[n-1]-F[n]) for n in range(1, N+1)), energy(x0)))
)";
  std::istringstream out(test::run_python(script));
  double energy = 0, length = 0, line_energy = 0;
  ASSERT_TRUE(out >> energy >> length >> line_energy);
  EXPECT_NEAR(line_energy, g.summary.line_energy, 1e-12 * line_energy);  // the same FK
  EXPECT_NEAR(g.summary.energy, energy, 1e-8 * energy);
  EXPECT_NEAR(g.summary.length, length, 1e-6 * length);
}

}  // namespace
}  // namespace posegeo
