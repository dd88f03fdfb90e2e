// Numerical edge cases of the measures: identical poses give exactly 0 for every
// measure (single pair and matrix); spheres ignore zero-length bones; the
// geodesic solvers on flat (all-zero-length skeleton), singular (zero Jacobian
// columns) and gimbal-locked problems stop with a clear status and finite
// numbers. The reference FK is tests/kinematics/numerics_reference.hpp.
#include <gtest/gtest.h>

#include "kinematics/numerics_reference.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/measures/pairwise.hpp"

namespace posegeo {
namespace {

using namespace numerics;

const GeodesicSolver kSolvers[] = {GeodesicSolver::BlockTridiagonal, GeodesicSolver::Ceres,
                                   GeodesicSolver::GradientDescent};

TEST(MeasureNumerics, IdenticalPosesGiveExactlyZeroForEveryMeasure) {
  std::mt19937_64 rng(11);
  for (const Skeleton& s : skeletons()) {
    SCOPED_TRACE(s.source);
    std::vector<Eigen::VectorXd> poses{Eigen::VectorXd::Zero(s.dofs), random_pose(s.dofs, rng, kPi),
                                       random_pose(s.dofs, rng, 1000.0), Eigen::VectorXd::Constant(s.dofs, 1e6)};
    for (const Eigen::VectorXd& p : poses) {
      RowMatrixXd twice(2, s.dofs);
      twice.row(0) = p.transpose();
      twice.row(1) = p.transpose();
      for (Metric m : all_metrics()) {
        SCOPED_TRACE(std::string(metric_name(m)));
        EXPECT_EQ(distance(s, m, p, p), 0.0);
        const Eigen::VectorXd copy = p;  // another buffer, same values
        EXPECT_EQ(distance(s, m, p, copy), 0.0);
        PairwiseOptions o;
        o.metric = m;
        o.threads = 1;
        EXPECT_EQ(pairwise_distances(s, twice, o)(0, 1), 0.0) << "distance matrix";
      }
      const Geodesic g = geodesic(s, p, p);
      EXPECT_EQ(geodesic_status_name(g.summary.status), "identical_poses");
      EXPECT_EQ(g.summary.length, 0.0);
      EXPECT_EQ(g.summary.ratio, 1.0);
    }
  }
}

// ---------------------------------------------------------------------------

TEST(MeasureNumerics, SpheresIgnoreZeroLengthBones) {
  const Skeleton s = zero_length_skeleton();
  std::mt19937_64 rng(3);
  // The formula of conventions.md over bones with l_b > 0, from the reference FK.
  auto expected = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    const RefPose rx = reference_fk(s, x), ry = reference_fk(s, y);
    double sum = 0;
    for (int b = 0; b < s.num_bones(); ++b) {
      if (!(s.bones[b].length > 0)) continue;
      const Eigen::Vector3d u = rx.R[b] * s.bones[b].direction, v = ry.R[b] * s.bones[b].direction;
      const double ang = std::atan2(u.cross(v).norm(), u.dot(v));
      sum += std::pow(s.bones[b].length * ang, 2);
    }
    return std::sqrt(sum);
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = random_pose(s.dofs, rng, 3.0), y = random_pose(s.dofs, rng, 3.0);
    const double d = spheres_distance(s, x, y);
    ASSERT_TRUE(std::isfinite(d));
    EXPECT_NEAR(d, expected(x, y), 1e-12 * (1 + d));
    // Moving only the dofs of the zero-length leaves changes nothing.
    Eigen::VectorXd x2 = x;
    for (const char* leaf : {"z1", "z2"}) {
      const Bone& b = s.bones[s.find_bone(leaf)];
      for (std::size_t k = 0; k < b.dofs.size(); ++k) x2[b.dof_offset + k] += 1.234 * (k + 1);
    }
    // (Exactly 0 is the identical-poses test's business; here: nothing counted.)
    EXPECT_LE(spheres_distance(s, x, x2), 1e-14);
    EXPECT_EQ(position_distance(s, x, x2), 0.0);
    {
      RowMatrixXd same(2, s.dofs);
      same.row(0) = x.transpose();
      same.row(1) = x2.transpose();
      PairwiseOptions o;
      o.metric = Metric::Spheres;
      o.threads = 1;
      EXPECT_EQ(pairwise_distances(s, same, o)(0, 1), 0.0);
    }
    // Pairwise agrees and stays finite.
    RowMatrixXd two(2, s.dofs);
    two.row(0) = x.transpose();
    two.row(1) = y.transpose();
    PairwiseOptions o;
    o.metric = Metric::Spheres;
    o.threads = 1;
    const Eigen::MatrixXd D = pairwise_distances(s, two, o);
    EXPECT_TRUE(D.allFinite());
    EXPECT_NEAR(D(0, 1), d, 1e-12 * (1 + d));
  }
  // Every measure is finite with zero-length bones.
  const Eigen::VectorXd x = random_pose(s.dofs, rng, 2.0), y = random_pose(s.dofs, rng, 2.0);
  for (Metric m : all_metrics()) EXPECT_TRUE(std::isfinite(distance(s, m, x, y))) << metric_name(m);
  // A skeleton whose bones all have zero length has spheres distance 0.
  const Skeleton flat = build({{"p", -1, {1, 0, 0}, 0.0, {0, 0, 0}, XYZ, {A::X, A::Y, A::Z}},
                               {"q", 0, {0, 0, 0}, 0.0, {0, 0, 0}, XYZ, {A::Z}}});
  EXPECT_EQ(spheres_distance(flat, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)), 0.0);
}

// ---------------------------------------------------------------------------

// The trust-region solvers stop within 200 steps here; gradient descent may use its whole budget.
void expect_clear_finite(const Skeleton& s, const Geodesic& g, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                         const GeodesicOptions& o) {
  const int N = o.segments;
  const GeodesicSummary& m = g.summary;
  EXPECT_TRUE(geodesic_status_name(m.status) == "converged" || geodesic_status_name(m.status) == "max_iterations" || geodesic_status_name(m.status) == "identical_poses")
      << "status '" << geodesic_status_name(m.status) << "': " << m.message;
  EXPECT_FALSE(m.message.empty());
  ASSERT_EQ(g.curve.rows(), N + 1);
  EXPECT_TRUE(g.curve.allFinite());
  EXPECT_TRUE(g.curve.row(0) == a.transpose());
  EXPECT_TRUE(g.curve.row(N) == b.transpose());
  for (double v : {m.length, m.line_length, m.ratio, m.energy, m.line_energy, m.seconds})
    EXPECT_TRUE(std::isfinite(v)) << geodesic_status_name(m.status);
  EXPECT_LE(m.energy, m.line_energy);
  EXPECT_NEAR(m.length, curve_length(s, g.curve), 1e-12 * (1 + m.length));
  EXPECT_LE(m.iterations, o.solver == GeodesicSolver::GradientDescent ? o.max_iterations : 200);
}

TEST(MeasureNumerics, GeodesicOnAnAllZeroLengthSkeletonStopsAtOnce) {
  // F(θ) ≡ 0: nothing to minimise, J ≡ 0.
  const Skeleton flat = build({{"p", -1, {1, 0, 0}, 0.0, {0, 0, 0}, XYZ, {A::X, A::Y, A::Z}},
                               {"q", 0, {0, 1, 0}, 0.0, {10, 0, 0}, XYZ, {A::Z, A::X}},
                               {"r", 1, {0, 0, 0}, 0.0, {0, 0, 0}, XYZ, {A::Y}}});
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(flat.dofs, -1, 2), b = Eigen::VectorXd::Constant(flat.dofs, 3);
  EXPECT_TRUE(jacobian(flat, a).isZero(0));
  for (GeodesicSolver solver : kSolvers) {
    SCOPED_TRACE(std::string(geodesic_solver_name(solver)));
    GeodesicOptions o;
    o.solver = solver;
    const Geodesic g = geodesic(flat, a, b, o);
    expect_clear_finite(flat, g, a, b, o);
    EXPECT_EQ(geodesic_status_name(g.summary.status), "converged");
    EXPECT_EQ(g.summary.length, 0.0);
    EXPECT_EQ(g.summary.ratio, 1.0);
    EXPECT_TRUE(g.curve == straight_line(a, b, o.segments));
    EXPECT_EQ(distance(flat, Metric::Geodesic, a, b), 0.0);
  }
}

TEST(MeasureNumerics, GeodesicWithZeroJacobianColumnsConverges) {
  const Skeleton s = zero_length_skeleton();
  // The dofs of z1 and z2 move no joint: their columns of J are zero.
  std::vector<int> dead;
  for (const char* leaf : {"z1", "z2"}) {
    const Bone& b = s.bones[s.find_bone(leaf)];
    for (std::size_t k = 0; k < b.dofs.size(); ++k) dead.push_back(b.dof_offset + static_cast<int>(k));
  }
  std::mt19937_64 rng(9);
  const Eigen::VectorXd a = random_pose(s.dofs, rng, 1.5), b = random_pose(s.dofs, rng, 1.5);
  const Eigen::MatrixXd J = jacobian(s, a);
  for (int k : dead) EXPECT_TRUE(J.col(k).isZero(0)) << "dof " << k;
  for (GeodesicSolver solver : kSolvers) {
    for (bool limits : {false, true}) {
      SCOPED_TRACE(std::string(geodesic_solver_name(solver)) + (limits ? " with limits" : ""));
      GeodesicOptions o;
      o.solver = solver;
      o.limits = limits;
      const Geodesic g = geodesic(s, a, b, o);
      expect_clear_finite(s, g, a, b, o);
      EXPECT_LT(g.summary.energy, g.summary.line_energy);
      // Nothing pulls the dead dofs off the straight line.
      const RowMatrixXd line = straight_line(a, b, o.segments);
      for (int k : dead) EXPECT_LE((g.curve.col(k) - line.col(k)).cwiseAbs().maxCoeff(), 1e-9) << "dof " << k;
    }
  }
  // End poses that differ only in dead dofs: F is the same all along the line.
  Eigen::VectorXd c = a;
  for (int k : dead) c[k] += 2.0;
  for (GeodesicSolver solver : kSolvers) {
    GeodesicOptions o;
    o.solver = solver;
    const Geodesic g = geodesic(s, a, c, o);
    expect_clear_finite(s, g, a, c, o);
    EXPECT_EQ(geodesic_status_name(g.summary.status), "converged") << g.summary.message;
    EXPECT_EQ(g.summary.length, 0.0);
  }
}

TEST(MeasureNumerics, GeodesicThroughGimbalLockIsFinite) {
  const Skeleton s = build({{"arm", -1, {1, 0, 0}, 2.0, {0, 0, 0}, XYZ, {A::X, A::Y, A::Z}},
                            {"fore", 0, {1, 0, 0}, 1.5, {0, 0, 0}, XYZ, {A::X, A::Y, A::Z}},
                            {"hand", 1, {0, 1, 0}, 0.5, {0, 0, 0}, XYZ, {}}});
  Eigen::VectorXd a(6), b(6);
  a << 0.5, kPi / 2, -0.5, 0, kPi / 2, 0;  // both bones locked at the start
  b << -0.5, kPi / 2, 0.5, 1, -kPi / 2, 1;
  for (GeodesicSolver solver : kSolvers) {
    SCOPED_TRACE(std::string(geodesic_solver_name(solver)));
    GeodesicOptions o;
    o.solver = solver;
    o.segments = 12;
    const Geodesic g = geodesic(s, a, b, o);
    expect_clear_finite(s, g, a, b, o);
  }
}

}  // namespace
}  // namespace posegeo
