// Numerical edge cases of the kinematics: angles far beyond ±180° and poses at
// gimbal lock give the right F (against a plain Eigen AngleAxis FK written from
// conventions.md, numerics_reference.hpp) and the right J (against central
// differences), on CMU, hand-written and zero-length-bone skeletons. The
// measures' edge cases (identical poses, zero-length bones in spheres, flat and
// singular geodesics) are in tests/measures/measure_numerics_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "numerics_reference.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo {
namespace {

using namespace numerics;

// Angles far outside ±180° (no wrapping, conventions.md), both sides of the
// fast sin/cos range (1e5), and Euler poses at gimbal lock (middle angle ±90°).
std::vector<Eigen::VectorXd> hard_poses(const Skeleton& s) {
  std::mt19937_64 rng(5);
  std::vector<Eigen::VectorXd> out;
  for (double v : {1000.0, -1000.0, 12345.678, 99999.9, 100000.5, -3.5e6, 1e9}) {
    Eigen::VectorXd t = random_pose(s.dofs, rng, 1.0);
    for (int i = 0; i < s.dofs; i += 2) t[i] += v;
    out.push_back(t);
  }
  for (double eps : {0.0, 1e-9, -1e-7}) {
    for (double sign : {1.0, -1.0}) {
      Eigen::VectorXd t = random_pose(s.dofs, rng, 1.0);
      for (const Bone& b : s.bones)
        if (b.dofs.size() == 3) t[b.dof_offset + 1] = sign * (kPi / 2 + eps);
      // The same lock reached with a large multiple of 2π on top.
      out.push_back(t);
      for (const Bone& b : s.bones)
        if (b.dofs.size() == 3) t[b.dof_offset + 1] += 2 * kPi * 159;
      out.push_back(t);
    }
  }
  // Bones' own axes at the lock: ZYX-ordered axes with middle 90°, etc. come
  // from the hand-written skeletons; add the all-π/2 pose too.
  out.push_back(Eigen::VectorXd::Constant(s.dofs, kPi / 2));
  return out;
}

TEST(KinematicsNumerics, LargeAnglesAndGimbalLockGiveTheReferenceFk) {
  for (const Skeleton& s : skeletons()) {
    SCOPED_TRACE(s.source);
    double scale = 1;
    for (const Bone& b : s.bones) scale += b.length;
    for (const Eigen::VectorXd& t : hard_poses(s)) {
      SCOPED_TRACE("theta[0] = " + std::to_string(t[0]));
      const Eigen::VectorXd F = forward_kinematics(s, t);
      ASSERT_TRUE(F.allFinite());
      const RefPose ref = reference_fk(s, t);
      EXPECT_LE((F - ref.F).cwiseAbs().maxCoeff(), 1e-12 * scale);
      // The batch path gives the same bits as the single pose.
      RowMatrixXd many(3, s.dofs), out(3, 3 * s.joints());
      for (int r = 0; r < 3; ++r) many.row(r) = t.transpose();
      forward_kinematics_batch(s, many, out);
      for (int r = 0; r < 3; ++r) EXPECT_TRUE(out.row(r) == F.transpose()) << "batch row " << r;
      // Bone directions u_b = R_b·d_b.
      Eigen::Matrix3Xd u(3, s.num_bones());
      bone_directions(s, t, u);
      for (int b = 0; b < s.num_bones(); ++b)
        EXPECT_LE((u.col(b) - ref.R[b] * s.bones[b].direction).norm(), 1e-12) << s.bones[b].name;
    }
  }
}

TEST(KinematicsNumerics, LargeAnglesAndGimbalLockGiveTheFiniteDifferenceJacobian) {
  for (const Skeleton& s : skeletons()) {
    SCOPED_TRACE(s.source);
    double scale = 1;
    for (const Bone& b : s.bones) scale += b.length;
    for (const Eigen::VectorXd& t : hard_poses(s)) {
      SCOPED_TRACE("theta[0] = " + std::to_string(t[0]));
      Eigen::MatrixXd J(3 * s.joints(), s.dofs);
      Eigen::VectorXd F;
      jacobian(s, t, J, &F);
      ASSERT_TRUE(J.allFinite());
      EXPECT_LE((F - reference_fk(s, t).F).cwiseAbs().maxCoeff(), 1e-12 * scale);
      // h = 1e-5 is ≫ ulp(θ) even at 1e9 rad, and the quotient divides by the
      // step as represented: truncation ~h²·L, rounding ~ε·L/h, both ≪ 1e-7·L.
      const Eigen::MatrixXd fd = central_differences(s, t, 1e-5);
      EXPECT_LE((J - fd).cwiseAbs().maxCoeff(), 1e-7 * scale);
      // G = JᵀJ and its trace.
      const Eigen::MatrixXd G = metric_tensor(s, t);
      EXPECT_LE((G - J.transpose() * J).cwiseAbs().maxCoeff(), 1e-9 * scale * scale);
      EXPECT_NEAR(metric_trace(s, t), J.squaredNorm(), 1e-9 * scale * scale);
    }
  }
}

TEST(KinematicsNumerics, GimbalLockJacobianLosesRankButStaysExact) {
  // One XYZ bone along x at ry = 90°: the rx and rz columns are parallel.
  const Skeleton s = build({{"arm", -1, {1, 0, 0}, 2.0, {0, 0, 0}, XYZ, {A::X, A::Y, A::Z}},
                            {"hand", 0, {0, 1, 0}, 1.0, {0, 0, 0}, XYZ, {}}});
  Eigen::VectorXd t(3);
  t << 0.3, kPi / 2, -0.2;
  const Eigen::MatrixXd J = jacobian(s, t);
  EXPECT_LE((J - central_differences(s, t, 1e-6)).cwiseAbs().maxCoeff(), 1e-8);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  EXPECT_LT(svd.singularValues()[2], 1e-12 * svd.singularValues()[0]);
  EXPECT_TRUE(metric_tensor(s, t).allFinite());
}

}  // namespace
}  // namespace posegeo
