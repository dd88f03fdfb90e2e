#pragma once
// Shared by the numerics tests of kinematics and measures: conventions.md's
// forward kinematics written straight from its formulas with Eigen AngleAxis
// (the independent reference), central differences of it, and skeletons built
// in code (zero-length bones, zero Jacobian columns).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::numerics {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------
// The reference: conventions.md's FK, straight from the formulas.
//   C_b = Euler(axis, ORDER) (first letter applied first), M_b = dofs in order,
//   R_b = R_parent·C_b·M_b·C_b⁻¹, p_b = p_parent + l_b·R_b·d_b; pose only.

inline Eigen::Matrix3d rot(Axis a, double t) {
  const Eigen::Vector3d e = a == Axis::X ? Eigen::Vector3d::UnitX()
                            : a == Axis::Y ? Eigen::Vector3d::UnitY()
                                           : Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(t, e).toRotationMatrix();
}

struct RefPose {
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> p;
  Eigen::VectorXd F;
};

inline RefPose reference_fk(const Skeleton& s, const Eigen::VectorXd& theta) {
  const int n = s.num_bones();
  std::vector<int> offset(n, 0);  // θ layout: bones in :bonedata order, dofs in dof-line order
  for (int b = 1; b < n; ++b) offset[b] = offset[b - 1] + static_cast<int>(s.bones[b - 1].dofs.size());
  RefPose r;
  r.R.assign(n, Eigen::Matrix3d::Identity());
  r.p.assign(n, Eigen::Vector3d::Zero());
  std::vector<bool> done(n, false);
  for (int pass = 0; pass < n; ++pass)
    for (int b = 0; b < n; ++b) {
      const Bone& bone = s.bones[b];
      if (done[b] || (bone.parent >= 0 && !done[bone.parent])) continue;
      Eigen::Matrix3d C = Eigen::Matrix3d::Identity(), M = Eigen::Matrix3d::Identity();
      for (int k = 0; k < 3; ++k) C = rot(bone.axis_order[k], bone.axis_angles[k]) * C;
      for (std::size_t k = 0; k < bone.dofs.size(); ++k) M = rot(bone.dofs[k], theta[offset[b] + k]) * M;
      const Eigen::Matrix3d Rp = bone.parent < 0 ? Eigen::Matrix3d::Identity() : r.R[bone.parent];
      const Eigen::Vector3d pp = bone.parent < 0 ? Eigen::Vector3d::Zero() : r.p[bone.parent];
      r.R[b] = Rp * C * M * C.transpose();
      r.p[b] = pp + bone.length * r.R[b] * bone.direction;
      done[b] = true;
    }
  r.F = Eigen::VectorXd::Zero(3 * (n + 1));
  for (int b = 0; b < n; ++b) r.F.segment<3>(3 * (b + 1)) = r.p[b];
  return r;
}

inline Eigen::MatrixXd central_differences(const Skeleton& s, const Eigen::VectorXd& theta, double h) {
  Eigen::MatrixXd J(3 * s.joints(), s.dofs);
  for (int k = 0; k < s.dofs; ++k) {
    Eigen::VectorXd up = theta, down = theta;
    up[k] += h;
    down[k] -= h;
    J.col(k) = (reference_fk(s, up).F - reference_fk(s, down).F) / (up[k] - down[k]);
  }
  return J;
}

// A skeleton built in code (ASF conventions, lengths and angles as given).
struct BoneSpec {
  const char* name;
  int parent;
  Eigen::Vector3d direction;
  double length;
  Eigen::Vector3d axis_deg;
  std::vector<Axis> order;
  std::vector<Axis> dofs;
};

inline Skeleton build(const std::vector<BoneSpec>& specs) {
  Skeleton s;
  s.name = s.source = "built-in-test";
  for (const BoneSpec& b : specs) {
    Bone bone;
    bone.name = b.name;
    bone.parent = b.parent;
    bone.direction = b.direction;
    bone.length = b.length;
    bone.axis_angles = b.axis_deg * (kPi / 180);
    bone.axis_order = b.order;
    bone.dofs = b.dofs;
    bone.limits.assign(b.dofs.size(), {-HUGE_VAL, HUGE_VAL});
    s.bones.push_back(bone);
  }
  s.finalize();
  return s;
}

using A = Axis;
inline const std::vector<Axis> XYZ{A::X, A::Y, A::Z}, ZYX{A::Z, A::Y, A::X}, YZX{A::Y, A::Z, A::X};

// A chain and a branch, all three kinds of dof lines, tilted axes; bone "z0" has
// zero length and dofs in the middle of a chain, "z1" is a zero-length leaf with
// dofs (J has zero columns there), "z2" a zero-length leaf with a zero direction.
inline Skeleton zero_length_skeleton() {
  return build({
      {"a", -1, {0, -1, 0}, 2.0, {0, 0, 20}, XYZ, {A::X, A::Y, A::Z}},
      {"z0", 0, {0.6, 0.8, 0}, 0.0, {10, 20, 30}, ZYX, {A::Z, A::X}},
      {"b", 1, {0, 0, 1}, 1.5, {-90, 0, 45}, YZX, {A::Y}},
      {"z1", 2, {1, 0, 0}, 0.0, {5, -15, 25}, XYZ, {A::Z, A::Y, A::X}},
      {"c", -1, {0, 1, 0}, 1.0, {0, 0, 0}, XYZ, {A::X, A::Z}},
      {"z2", 4, {0, 0, 0}, 0.0, {0, 0, 0}, XYZ, {A::Y}},
  });
}

inline std::vector<Skeleton> skeletons() {
  std::vector<Skeleton> out;
  out.push_back(read_asf(test::cmu("subjects/16/16.asf")));
  out.push_back(read_asf(std::string(POSEGEO_TEST_DATA) + "/mini.asf"));
  out.push_back(zero_length_skeleton());
  return out;
}

inline Eigen::VectorXd random_pose(int dofs, std::mt19937_64& rng, double range) {
  std::uniform_real_distribution<double> u(-range, range);
  Eigen::VectorXd t(dofs);
  for (int i = 0; i < dofs; ++i) t[i] = u(rng);
  return t;
}

}  // namespace posegeo::numerics
