#include "posegeo/skeleton.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "posegeo/error.hpp"

namespace posegeo {

Eigen::Matrix3d axis_rotation(Axis axis, double radians) {
  static const Eigen::Vector3d e[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitZ()};
  return Eigen::AngleAxisd(radians, e[static_cast<int>(axis)]).toRotationMatrix();
}

Eigen::Matrix3d euler_rotation(const std::vector<Axis>& order, const double* radians) {
  // First letter applied first: left-multiply each successive rotation.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < order.size(); ++i) R = axis_rotation(order[i], radians[i]) * R;
  return R;
}

std::vector<std::string> Skeleton::joint_names() const {
  std::vector<std::string> names{"root"};
  for (const auto& b : bones) names.push_back(b.name);
  return names;
}

int Skeleton::find_bone(const std::string& n) const {
  for (int i = 0; i < num_bones(); ++i)
    if (bones[i].name == n) return i;
  return -1;
}

Eigen::VectorXd Skeleton::lower_limits() const {
  Eigen::VectorXd lo(dofs);
  for (const auto& b : bones)
    for (std::size_t k = 0; k < b.dofs.size(); ++k) lo[b.dof_offset + k] = b.limits[k][0];
  return lo;
}

Eigen::VectorXd Skeleton::upper_limits() const {
  Eigen::VectorXd hi(dofs);
  for (const auto& b : bones)
    for (std::size_t k = 0; k < b.dofs.size(); ++k) hi[b.dof_offset + k] = b.limits[k][1];
  return hi;
}

std::vector<std::string> Skeleton::dof_names() const {
  static const char* axis_name[3] = {"rx", "ry", "rz"};
  std::vector<std::string> names;
  for (const auto& b : bones)
    for (Axis a : b.dofs) names.push_back(b.name + "." + axis_name[static_cast<int>(a)]);
  return names;
}

void Skeleton::finalize() {
  const int n = num_bones();
  auto fail = [&](long line, const std::string& msg) { throw InputError(source, line, msg); };
  if (n == 0) fail(0, "skeleton has no bones");
  if (!(std::isfinite(length_unit) && length_unit > 0)) fail(0, "length unit must be a positive number");

  std::unordered_map<std::string, int> by_name;
  for (int i = 0; i < n; ++i) {
    const Bone& b = bones[i];
    if (b.name.empty() || b.name == "root") fail(b.source_line, "bad bone name '" + b.name + "'");
    if (!by_name.emplace(b.name, i).second) fail(b.source_line, "duplicate bone '" + b.name + "'");
    if (!b.direction.allFinite() || !std::isfinite(b.length) || !b.axis_angles.allFinite())
      fail(b.source_line, "bone '" + b.name + "' has a non-finite number");
    if (b.length < 0) fail(b.source_line, "bone '" + b.name + "' has a negative length");
    if (b.parent < -1 || b.parent >= n || b.parent == i)
      fail(b.source_line, "bone '" + b.name + "' has no valid parent");
    if (b.limits.size() != b.dofs.size())
      fail(b.source_line, "bone '" + b.name + "' has " + std::to_string(b.limits.size()) +
                              " limits for " + std::to_string(b.dofs.size()) + " dofs");
    if (b.axis_order.size() != 3) fail(b.source_line, "bone '" + b.name + "' has a bad axis order");
  }

  // Evaluation order: parents before children (depth-first from the root);
  // a bone never reached hangs in a cycle.
  std::vector<std::vector<int>> children(n + 1);
  for (int i = 0; i < n; ++i) children[bones[i].parent + 1].push_back(i);
  order.clear();
  std::vector<int> stack(children[0].rbegin(), children[0].rend());
  while (!stack.empty()) {
    int b = stack.back();
    stack.pop_back();
    order.push_back(b);
    for (auto it = children[b + 1].rbegin(); it != children[b + 1].rend(); ++it) stack.push_back(*it);
  }
  if (static_cast<int>(order.size()) != n) {
    std::vector<bool> seen(n, false);
    for (int b : order) seen[b] = true;
    for (int i = 0; i < n; ++i)
      if (!seen[i]) fail(bones[i].source_line, "bone '" + bones[i].name + "' is part of a cycle in the hierarchy");
  }

  dofs = 0;
  dof_bone.clear();
  dof_axis.clear();
  for (int i = 0; i < n; ++i) {
    Bone& b = bones[i];
    b.C = euler_rotation(b.axis_order, b.axis_angles.data());
    b.dof_offset = dofs;
    for (Axis a : b.dofs) {
      dof_bone.push_back(i);
      dof_axis.push_back(a);
    }
    dofs += static_cast<int>(b.dofs.size());
  }
  // Kinematics tables (order visits parents first, so theirs are already set).
  // order is depth-first, so a bone's subtree is the run of order that starts at it.
  std::vector<int> subtree_size(n, 1);
  for (int i = n - 1; i >= 0; --i)
    if (bones[order[i]].parent >= 0) subtree_size[bones[order[i]].parent] += subtree_size[order[i]];
  subtree_end.resize(n);
  for (int i = 0; i < n; ++i) subtree_end[i] = i + subtree_size[order[i]];
  breadth_order.assign(children[0].begin(), children[0].end());
  for (std::size_t head = 0; head < breadth_order.size(); ++head)
    for (int c : children[breadth_order[head] + 1]) breadth_order.push_back(c);
  for (int b : order) {
    Bone& bone = bones[b];
    bone.leaf = children[b + 1].empty();
    const Bone* p = bone.parent < 0 ? nullptr : &bones[bone.parent];
    const Eigen::Matrix3d Cp = p ? p->C : Eigen::Matrix3d::Identity();
    bone.K_identity = bone.C == Cp;
    bone.K = bone.K_identity ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(Cp.transpose() * bone.C);
    bone.fixed_parent = !p || (p->fixed_parent && p->dofs.empty());
    bone.local_direction = bone.C.transpose() * bone.direction;
  }
  if (!root.position.allFinite() || !root.orientation.allFinite())
    fail(0, "root has a non-finite number");
  root.C = euler_rotation(root.axis_order, root.orientation.data());
}

bool same_topology(const Skeleton& a, const Skeleton& b, std::string* why) {
  auto say = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (a.num_bones() != b.num_bones())
    return say(std::to_string(a.num_bones()) + " bones vs. " + std::to_string(b.num_bones()));
  for (int i = 0; i < a.num_bones(); ++i) {
    const Bone& x = a.bones[i];
    int j = b.find_bone(x.name);
    if (j < 0) return say("bone '" + x.name + "' is missing");
    const Bone& y = b.bones[j];
    std::string px = x.parent < 0 ? "root" : a.bones[x.parent].name;
    std::string py = y.parent < 0 ? "root" : b.bones[y.parent].name;
    if (px != py) return say("bone '" + x.name + "' has parent '" + px + "' vs. '" + py + "'");
    if (x.dofs != y.dofs) return say("bone '" + x.name + "' has different dofs");
  }
  return true;
}

}  // namespace posegeo
