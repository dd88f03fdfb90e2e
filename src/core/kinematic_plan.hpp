#pragma once
// The evaluation plan of a kinematic model (private to posegeo's kernels): the
// derived tables that forward kinematics, the Jacobian and the straight-line
// kernel run on, built once by Skeleton::finalize() and shared const.
//
// With Q_b = R_b·C_b (the bone's own axes in world; skeleton.hpp's
// R_b = R_parent·C_b·M_b·C_b⁻¹), the recursion needs no C_b⁻¹ at run time:
//   Q_b = Q_parent·K_b·M_b,          K_b = C_parent⁻¹·C_b,
//   s_b = p_parent + Q_parent·t_b    (the joint's pivot; t_b = offset, BVH),
//   p_b = s_b + Q_b·e_b,             e_b = l_b·C_b⁻¹·d_b (ASF).
// M_b is applied as elementary rotations, right-multiplied onto Q in the order
// `steps` lists them (ASF: last-listed dof first, as M = R_n⋯R_1; BVH: first).
#include <Eigen/Core>
#include <vector>

#include "posegeo/core/skeleton.hpp"

namespace posegeo::detail {

struct JointPlan {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // C_parent⁻¹·C_b (C_parent = I at the root)
  bool K_identity = true;    // C_b == C_parent exactly (the product is skipped)
  bool fixed_parent = true;  // no dof between the root and this bone: pose-only Q_parent ≡ C_parent
  bool leaf = true;          // no bone has this one as its parent
  bool has_offset = false;   // t_b ≠ 0
  Eigen::Vector3d end{0, 0, 0};        // e_b = l_b·C_b⁻¹·d_b
  Eigen::Vector3d direction{0, 0, 0};  // C_b⁻¹·d_b (bone_directions)
  Eigen::Vector3d offset{0, 0, 0};     // t_b, in the parent's own axes
  Eigen::Vector3d fixed_offset{0, 0, 0};  // C_parent·t_b: the world t_b when fixed_parent
  Eigen::Vector3d offset_direction{0, 0, 0};  // t_b / |t_b| (0 when t_b = 0)
  // Dof indices of this bone (0..n-1) in the order they right-multiply Q.
  std::vector<int> steps;
};

// One bone as the forward-kinematics pass (src/kinematics/fk_pass.hpp) reads it,
// packed, so that the pass's tables stay in L1 beside its frames and positions
// (read from Bone and JointPlan, the line kernel ran 15% slower).
struct PassBone {
  int bone = 0, parent = -1;
  int dof_offset = 0, ndof = 0;
  int first_step = 0;  // this bone's steps in KinematicPlan::step_dof / step_axis
  bool leaf = true, fixed_parent = true, K_identity = true, has_offset = false;
  double A[9]{};       // column-major: C_b when fixed_parent, else K_b
  double end[3]{};     // e_b
  double t[3]{};       // the placement: C_parent·t_b (world) when fixed_parent, else t_b
};

struct KinematicPlan {
  std::vector<JointPlan> bones;    // per bone
  std::vector<int> subtree_end;    // per entry i of Skeleton::order: one past the last descendant of order[i]
  std::vector<int> breadth_order;  // bones level by level (parents first): independent chains interleave
  std::vector<PassBone> pass;      // the bones of breadth_order, packed for the pass
  std::vector<int> step_dof;       // per step of pass: the dof within its bone (JointPlan::steps)
  std::vector<Axis> step_axis;     // and its axis
};

}  // namespace posegeo::detail

namespace posegeo {
// The evaluation plan of a finalized skeleton (Skeleton's friend; throws
// std::logic_error when the skeleton was not finalized).
const detail::KinematicPlan& detail_plan(const Skeleton& s);
}  // namespace posegeo

namespace posegeo::detail {
inline const KinematicPlan& plan(const Skeleton& s) { return detail_plan(s); }

}  // namespace posegeo::detail
