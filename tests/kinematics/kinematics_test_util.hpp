#pragma once
// Shared by the kinematics tests: hand-made skeletons, an independent reference
// FK written straight from conventions.md with Eigen's AngleAxis, random poses,
// and the CMU skeletons and trials.
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cmu_data.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::test {

inline constexpr double kDeg = std::numbers::pi / 180;

inline std::vector<Axis> axes_of(const std::string& letters) {
  std::vector<Axis> out;
  for (char ch : letters) {
    if (ch == 'x' || ch == 'X') out.push_back(Axis::X);
    if (ch == 'y' || ch == 'Y') out.push_back(Axis::Y);
    if (ch == 'z' || ch == 'Z') out.push_back(Axis::Z);
  }
  return out;
}

// A bone as an ASF would give it: axis angles in degrees, e.g. order "ZXY",
// dofs "rz rx".
inline Bone make_bone(const std::string& name, int parent, Eigen::Vector3d direction, double length,
                      Eigen::Vector3d axis_deg, const std::string& order, const std::string& dofs) {
  Bone b;
  b.name = name;
  b.parent = parent;
  b.direction = direction;
  b.length = length;
  b.axis_angles = axis_deg * kDeg;
  b.axis_order = axes_of(order);
  b.dofs = axes_of(dofs);
  const double inf = std::numeric_limits<double>::infinity();
  b.limits.assign(b.dofs.size(), {-inf, inf});
  return b;
}

inline Skeleton make_skeleton(std::vector<Bone> bones, const std::string& name = "hand-made") {
  Skeleton s;
  s.name = name;
  s.source = name;
  s.bones = std::move(bones);
  for (int i = 0; i < s.num_bones(); ++i) s.bones[i].id = i + 1;
  s.finalize();
  return s;
}

// A branching skeleton with every kind of bone the kinematics special-cases:
// axis orders other than XYZ, dof orders like "rz rx", bones without dofs at the
// root and in mid-chain, a zero-length bone, a direction that is not unit length,
// several leaves, and a :bonedata order that is not depth-first.
inline Skeleton hand_skeleton() {
  using V = Eigen::Vector3d;
  std::vector<Bone> b;
  b.push_back(make_bone("hip", -1, V(0.6, -0.7, 0.3).normalized(), 2.5, V(0, 0, 15), "XYZ", ""));          // 0
  b.push_back(make_bone("thigh", 0, V(0.34, -0.94, 0).normalized(), 7.0, V(10, -20, 30), "ZYX", "rz rx"));  // 1
  b.push_back(make_bone("shin", 1, V(0.3, -0.9, 0.1).normalized(), 7.5, V(10, -20, 30), "ZYX", "ry"));      // 2
  b.push_back(make_bone("foot", 2, V(0.1, -0.2, 0.97), 2.2, V(-90, 5, 20), "YZX", "rx ry rz"));            // 3 (|d| ≠ 1)
  b.push_back(make_bone("spine", -1, V(0, 1, 0), 2.0, V(0, 0, 0), "XYZ", "rz ry rx"));                      // 4
  b.push_back(make_bone("chest", 4, V(0.1, 0.99, 0).normalized(), 2.1, V(5, 0, -3), "XZY", "ry rz"));     // 5
  b.push_back(make_bone("neck", 5, V(0, 1, 0.1).normalized(), 1.5, V(5, 0, -3), "XZY", ""));              // 6 (no dofs, mid-chain)
  b.push_back(make_bone("head", 6, V(0, 1, 0), 1.7, V(0, 40, 0), "XYZ", "rx rz ry"));                     // 7
  b.push_back(make_bone("shoulder", 5, V(1, 0.2, -0.2).normalized(), 0.0, V(180, -30, -90), "XYZ", "rz"));  // 8 (length 0)
  b.push_back(make_bone("arm", 8, V(1, 0, 0), 5.0, V(180, -30, -90), "ZXY", "rx ry rz"));                  // 9
  b.push_back(make_bone("hand", 9, V(1, 0, 0.01), 0.5, V(-1, 90, 90), "XYZ", "rz"));                       // 10 (leaf)
  b.push_back(make_bone("thumb", 9, V(0.7071, 0, 0.7071), 0.6, V(-90, 45, 0), "XYZ", ""));                 // 11 (leaf, no dofs)
  b.push_back(make_bone("toe", 3, V(0, 0, 1), 1.1, V(-90, 5, 20), "YZX", "rx"));                           // 12 (after its siblings' subtree)
  return make_skeleton(std::move(b));
}

// Euler rotation with AngleAxis, first letter applied first.
inline Eigen::Matrix3d ref_rotation(const std::vector<Axis>& axes, const double* angles) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < axes.size(); ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[static_cast<int>(axes[i])] = 1;
    R = Eigen::AngleAxisd(angles[i], e).toRotationMatrix() * R;
  }
  return R;
}

struct RefPose {
  std::vector<Eigen::Matrix3d> R;  // per bone
  Eigen::VectorXd F;               // 3·joints
};

// conventions.md, literally: R_b = R_parent·C_b·M_b·C_b⁻¹, p_b = p_parent + l_b·R_b·d_b,
// parents evaluated first by recursion (not by Skeleton::order).
inline RefPose reference_fk(const Skeleton& s, const Eigen::VectorXd& theta,
                            const Eigen::Matrix3d& R_root = Eigen::Matrix3d::Identity(),
                            const Eigen::Vector3d& p_root = Eigen::Vector3d::Zero()) {
  const int n = s.num_bones();
  RefPose out;
  out.R.assign(n, Eigen::Matrix3d::Identity());
  out.F.setZero(3 * s.joints());
  out.F.head<3>() = p_root;
  std::vector<bool> done(n, false);
  int offset = 0;
  std::vector<int> offsets(n);
  for (int b = 0; b < n; ++b) {
    offsets[b] = offset;
    offset += static_cast<int>(s.bones[b].dofs.size());
  }
  std::function<void(int)> eval = [&](int b) {
    if (done[b]) return;
    const Bone& B = s.bones[b];
    if (B.parent >= 0) eval(B.parent);
    const Eigen::Matrix3d Rp = B.parent >= 0 ? out.R[B.parent] : R_root;
    const Eigen::Vector3d pp = out.F.segment<3>(3 * (B.parent + 1));
    const Eigen::Matrix3d C = ref_rotation(B.axis_order, B.axis_angles.data());
    const Eigen::Matrix3d M = ref_rotation(B.dofs, theta.data() + offsets[b]);
    out.R[b] = Rp * C * M * C.transpose();
    out.F.segment<3>(3 * (b + 1)) = pp + B.length * out.R[b] * B.direction;
    done[b] = true;
  };
  for (int b = 0; b < n; ++b) eval(b);
  return out;
}

inline Eigen::VectorXd random_pose(const Skeleton& s, std::mt19937_64& rng, double range = std::numbers::pi) {
  std::uniform_real_distribution<double> u(-range, range);
  Eigen::VectorXd t(s.dofs);
  for (int i = 0; i < s.dofs; ++i) t[i] = u(rng);
  return t;
}

inline double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

// Skeletons of the CMU subjects, read once per test program.
inline const Skeleton& cmu_skeleton(const std::string& subject) {
  static std::map<std::string, Skeleton> cache;
  auto it = cache.find(subject);
  if (it == cache.end())
    it = cache.emplace(subject, read_asf(cmu("subjects/" + subject + "/" + subject + ".asf"))).first;
  return it->second;
}

inline Motion cmu_trial(const std::string& trial) {
  const std::string subject = trial.substr(0, trial.find('_'));
  return read_amc(cmu("subjects/" + subject + "/" + trial + ".amc.gz"), cmu_skeleton(subject));
}

}  // namespace posegeo::test
