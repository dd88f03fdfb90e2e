#include "posegeo/core/skeleton.hpp"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <unordered_map>

#include "kinematic_plan.hpp"
#include "posegeo/core/error.hpp"
#include <stdexcept>

namespace posegeo {
namespace {

// The points of F (skeleton.hpp). Joint b+1 sits at p_b = p_parent + Q_parent·t_b
// + Q_b·e_b, so two joints are at one place for every θ when both have e_b = 0
// (BVH) and either t_b = 0 (the parent's place) or they share the parent's place
// and frame and t_b. A joint without rotation dofs whose C_b is its parent's
// turns with its parent: it shares the parent's frame. Exact comparisons: equal
// numbers are the same place, anything else is another one. ASF models keep
// every joint a point, so their F does not change.
void derive_points(Skeleton& s) {
  const int n = s.num_bones();
  s.joint_point.assign(n + 1, 0);
  s.point_joints.assign(1, 0);
  std::vector<int> frame(n + 1, 0);  // per joint: the first joint with the same frame
  std::vector<int> place(n + 1, 0);  // per joint: the first joint at the same place
  // (parent's place, parent's frame, t_b) -> the first joint placed there.
  std::map<std::tuple<int, int, double, double, double>, int> placed;
  for (int b : s.order) {
    const Bone& bone = s.bones[b];
    const int j = b + 1, pj = bone.parent + 1;
    const Eigen::Matrix3d Cp = bone.parent < 0 ? Eigen::Matrix3d::Identity() : s.bones[bone.parent].C;
    frame[j] = bone.dofs.empty() && bone.C == Cp ? frame[pj] : j;
    place[j] = j;
    if (s.format != ModelFormat::Bvh || !(bone.length * bone.direction).isZero(0.0)) continue;
    const Eigen::Vector3d& t = bone.offset;
    if (t.isZero(0.0)) place[j] = place[pj];
    else place[j] = placed.try_emplace({place[pj], frame[pj], t[0], t[1], t[2]}, j).first->second;
  }
  // Points in joint order; a joint's place is its first joint in `order`, which
  // visits parents first, so map places to the first in joint order.
  std::vector<int> lowest(n + 1, n + 1);
  for (int j = 0; j <= n; ++j) lowest[place[j]] = std::min(lowest[place[j]], j);
  std::vector<int> point_of(n + 1, -1);
  for (int j = 1; j <= n; ++j)
    if (lowest[place[j]] == j) {
      point_of[j] = static_cast<int>(s.point_joints.size());
      s.point_joints.push_back(j);
    }
  point_of[0] = 0;
  for (int j = 0; j <= n; ++j) s.joint_point[j] = point_of[lowest[place[j]]];
  s.sphere_lengths.assign(n, 0.0);
  for (int b = 0; b < n; ++b)
    if (s.bones[b].length > 0 && s.is_point(b + 1)) s.sphere_lengths[b] = s.bones[b].length;
}

}  // namespace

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
  std::vector<std::string> names{root.name};
  for (const auto& b : bones) names.push_back(b.name);
  return names;
}

std::vector<std::string> Skeleton::point_names() const {
  const std::vector<std::string> joint = joint_names();
  std::vector<std::string> names;
  for (int j : point_joints) names.push_back(joint[j]);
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
    if (b.name.empty() || b.name == root.name) fail(b.source_line, "bad bone name '" + b.name + "'");
    if (!by_name.emplace(b.name, i).second) fail(b.source_line, "duplicate bone '" + b.name + "'");
    if (!b.direction.allFinite() || !std::isfinite(b.length) || !b.axis_angles.allFinite() || !b.offset.allFinite())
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
  // The evaluation plan (order visits parents first, so theirs are already set).
  // order is depth-first, so a bone's subtree is the run of order that starts at it.
  auto plan = std::make_shared<detail::KinematicPlan>();
  plan->bones.resize(n);
  std::vector<int> subtree_size(n, 1);
  for (int i = n - 1; i >= 0; --i)
    if (bones[order[i]].parent >= 0) subtree_size[bones[order[i]].parent] += subtree_size[order[i]];
  plan->subtree_end.resize(n);
  for (int i = 0; i < n; ++i) plan->subtree_end[i] = i + subtree_size[order[i]];
  plan->breadth_order.assign(children[0].begin(), children[0].end());
  for (std::size_t head = 0; head < plan->breadth_order.size(); ++head)
    for (int c : children[plan->breadth_order[head] + 1]) plan->breadth_order.push_back(c);
  for (int b : order) {
    const Bone& bone = bones[b];
    detail::JointPlan& jp = plan->bones[b];
    jp.leaf = children[b + 1].empty();
    const Bone* p = bone.parent < 0 ? nullptr : &bones[bone.parent];
    const Eigen::Matrix3d Cp = p ? p->C : Eigen::Matrix3d::Identity();
    jp.K_identity = bone.C == Cp;
    jp.K = jp.K_identity ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(Cp.transpose() * bone.C);
    jp.fixed_parent = !p || (plan->bones[bone.parent].fixed_parent && p->dofs.empty());
    jp.direction = bone.C.transpose() * bone.direction;
    jp.end = bone.length * jp.direction;
    jp.has_offset = !bone.offset.isZero(0.0);
    jp.offset = bone.offset;
    jp.fixed_offset = Cp * bone.offset;
    const double t = bone.offset.norm();
    if (t > 0) jp.offset_direction = bone.offset / t;
    const int nd = static_cast<int>(bone.dofs.size());
    jp.steps.resize(nd);
    for (int i = 0; i < nd; ++i) jp.steps[i] = bone.product == DofProduct::FirstAppliedFirst ? nd - 1 - i : i;
  }
  for (int b : plan->breadth_order) {
    const Bone& bone = bones[b];
    const detail::JointPlan& jp = plan->bones[b];
    detail::PassBone& pb = plan->pass.emplace_back();
    pb.bone = b;
    pb.parent = bone.parent;
    pb.dof_offset = bone.dof_offset;
    pb.ndof = static_cast<int>(bone.dofs.size());
    pb.first_step = static_cast<int>(plan->step_dof.size());
    for (int k : jp.steps) {
      plan->step_dof.push_back(k);
      plan->step_axis.push_back(bone.dofs[k]);
    }
    pb.leaf = jp.leaf;
    pb.fixed_parent = jp.fixed_parent;
    pb.K_identity = jp.K_identity;
    pb.has_offset = jp.has_offset;
    const Eigen::Matrix3d& A = jp.fixed_parent ? bone.C : jp.K;
    for (int e = 0; e < 9; ++e) pb.A[e] = A.data()[e];
    const Eigen::Vector3d& t = jp.fixed_parent ? jp.fixed_offset : jp.offset;
    for (int r = 0; r < 3; ++r) {
      pb.end[r] = jp.end[r];
      pb.t[r] = t[r];
    }
  }
  derive_points(*this);
  if (!root.position.allFinite() || !root.orientation.allFinite() || !root.offset.allFinite())
    fail(0, "root has a non-finite number");
  root.C = euler_rotation(root.axis_order, root.orientation.data());
  plan_ = std::move(plan);
}

const detail::KinematicPlan& detail_plan(const Skeleton& s) {
  if (!s.plan_) throw std::logic_error("skeleton '" + s.source + "' is not finalized");
  return *s.plan_;
}

bool same_topology(const Skeleton& a, const Skeleton& b, std::string* why) {
  // Every difference, so that a user sees the whole mismatch at once.
  std::vector<std::string> missing, extra, differ;
  auto parent_name = [](const Skeleton& s, const Bone& x) {
    return x.parent < 0 ? std::string("root") : s.bones[x.parent].name;
  };
  for (const Bone& x : a.bones) {
    const int j = b.find_bone(x.name);
    if (j < 0) {
      missing.push_back(x.name);
      continue;
    }
    const Bone& y = b.bones[j];
    if (parent_name(a, x) != parent_name(b, y))
      differ.push_back(x.name + " (parent " + parent_name(a, x) + " vs. " + parent_name(b, y) + ")");
    else if (x.dofs != y.dofs || x.product != y.product)
      differ.push_back(x.name + " (" + std::to_string(x.dofs.size()) + " vs. " + std::to_string(y.dofs.size()) +
                       " dofs or another axis order)");
  }
  for (const Bone& y : b.bones)
    if (a.find_bone(y.name) < 0) extra.push_back(y.name);
  if (missing.empty() && extra.empty() && differ.empty()) return true;
  if (why) {
    auto list = [](const std::vector<std::string>& v) {
      std::string out;
      const std::size_t shown = std::min<std::size_t>(v.size(), 12);
      for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + v[i];
      if (v.size() > shown) out += ", … (" + std::to_string(v.size()) + " in all)";
      return out;
    };
    std::string w;
    if (!missing.empty()) w += "joints missing from the second: " + list(missing);
    if (!extra.empty()) w += std::string(w.empty() ? "" : "; ") + "joints only in the second: " + list(extra);
    if (!differ.empty()) w += std::string(w.empty() ? "" : "; ") + "joints that differ: " + list(differ);
    *why = w;
  }
  return false;
}

}  // namespace posegeo
