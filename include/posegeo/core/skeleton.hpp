#pragma once
// The kinematic model: a tree of joints with fixed placements and 0-3 rotational
// dofs each, shared const between threads (Pinocchio's Model). Every format
// builds it: the ASF reader (io/asf.hpp) and the BVH reader (io/bvh.hpp,
// bvh_skeleton). finalize() checks it, fills the summaries below and builds the
// private evaluation plan that the kinematics kernels run on.
//
// World rotation and position of the joint at the end of bone b (conventions.md):
//   R_b = R_parent · C_b · M_b(θ) · C_b⁻¹,
//   p_b = p_parent + R_parent·C_parent·offset_b + l_b · R_b · d_b,
// with M_b the product of the bone's dof rotations (DofProduct) and C_parent = I
// at the root. ASF bones have offset 0 (the bone hangs from its parent's end);
// BVH joints have l_b = 0 and offset = OFFSET (the joint sits at its offset in
// its parent's frame), so both formats are the same model.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace posegeo {

enum class Axis : unsigned char { X = 0, Y = 1, Z = 2 };

// How a joint's dof rotations compose, listed order R_1 … R_n:
//   FirstAppliedFirst: M = R_n ⋯ R_1 (ASF `dof` lines: the first-listed turns a vector first);
//   AsListed:          M = R_1 ⋯ R_n (BVH CHANNELS: the matrices multiply in listed order).
enum class DofProduct : unsigned char { FirstAppliedFirst, AsListed };

// Where a model came from, so writers can give it back in its own shape.
enum class ModelFormat : unsigned char { Asf, Bvh };

namespace detail {
struct KinematicPlan;
}

// A rotation about a coordinate axis, as one letter of an Euler order.
Eigen::Matrix3d axis_rotation(Axis axis, double radians);

// Euler rotation in the given order, first letter applied first: for "XYZ",
// R = Rz(c)·Ry(b)·Rx(a) with angles = (a, b, c) in the order's letters.
Eigen::Matrix3d euler_rotation(const std::vector<Axis>& order, const double* radians);

struct Bone {
  std::string name;
  int id = 0;                        // the ASF id (informational)
  int parent = -1;                   // index of the parent bone; -1 = the root
  Eigen::Vector3d direction{0, 0, 0};  // rest direction, global frame, as written (not renormalised)
  double length = 0;                 // ASF length unit; BVH: |offset| (the segment length of `spheres`)
  // Fixed placement in the parent's own axes (R_parent·C_parent), applied before
  // this bone's rotation: BVH OFFSET, or the position channels' (constant) values in
  // its place on the axes that have one (Blender's reading); ASF: 0.
  Eigen::Vector3d offset{0, 0, 0};
  Eigen::Vector3d axis_angles{0, 0, 0};  // the `axis` line, radians, in axis_order's letters
  std::vector<Axis> axis_order{Axis::X, Axis::Y, Axis::Z};
  std::vector<Axis> dofs;            // rotational dofs in θ order (`dof` line, CHANNELS)
  DofProduct product = DofProduct::FirstAppliedFirst;
  std::vector<std::array<double, 2>> limits;  // per dof, radians (lo, hi); ±inf when absent
  long source_line = 0;              // where the bone's `begin` (BVH: JOINT) was (for messages)
  // BVH models: the joint's CHANNELS as in the file (0-5 = X/Y/Z position, X/Y/Z
  // rotation) and its OFFSET as written, so a written BVH keeps the rig.
  std::vector<int> bvh_channels;
  Eigen::Vector3d bvh_offset{0, 0, 0};

  // Derived by finalize():
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // rotation of the axis line (BVH: I)
  int dof_offset = 0;                // index of this bone's first dof in θ
};

// BVH models: a joint above the root (conventions.md, "BVH as a kinematic model"):
// constant channels, so part of the frame the root moves in, not a point of F. Kept
// as in the file so that a written BVH keeps the hierarchy.
struct BvhFrameJoint {
  std::string name;
  Eigen::Vector3d offset{0, 0, 0};  // OFFSET as written
  std::vector<int> channels;        // CHANNELS as in the file (0-5 = X/Y/Z position, X/Y/Z rotation)
  std::vector<double> values;       // their constant values (the first frame's)
};

struct Root {
  std::string name = "root";  // joint 0's name (BVH: the root joint's, below any frame joints)
  // Channel order of AMC root lines: indices into {TX,TY,TZ,RX,RY,RZ} = 0..5.
  std::vector<int> order{0, 1, 2, 3, 4, 5};
  std::vector<Axis> axis_order{Axis::X, Axis::Y, Axis::Z};
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Vector3d orientation{0, 0, 0};  // radians
  DofProduct product = DofProduct::FirstAppliedFirst;  // of the rotation channels in `order`
  // Added to the translation channels. BVH: the root's OFFSET on the axes without a
  // position channel (the channels replace it, Blender's reading), moved by the frame joints.
  Eigen::Vector3d offset{0, 0, 0};
  std::vector<int> bvh_channels;    // BVH models: the root's CHANNELS as in the file
  Eigen::Vector3d bvh_offset{0, 0, 0};     // BVH models: the root's OFFSET as written
  std::vector<BvhFrameJoint> bvh_frame;    // BVH models: the joints above the root, top first
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // derived by finalize()
};

struct Skeleton {
  std::string name;
  std::string source;        // file it was read from
  ModelFormat format = ModelFormat::Asf;
  double length_unit = 1.0;  // `:units length` (CMU: 0.45)
  double mass = 1.0;
  bool degrees = true;       // `:units angle deg`
  Root root;
  std::vector<Bone> bones;   // `:bonedata` order; joint b+1 is the end of bone b

  // Summaries of the model, derived by finalize() (like Pinocchio's nv, idx_v):
  int dofs = 0;              // size of θ
  std::vector<int> order;    // bones, depth-first, parents before children
  std::vector<int> dof_bone; // per dof: the bone it belongs to
  std::vector<Axis> dof_axis;  // per dof: its local axis

  // The points of F(θ) (conventions.md, "Joints and F(θ)"): each distinct place
  // once, in joint order. ASF: every joint. BVH: a joint that sits where an
  // earlier one does for every θ (a zero OFFSET, or a sibling's OFFSET under the
  // same parent frame) is not a second point. F has 3·points() entries.
  std::vector<int> point_joints;  // per point: its joint, the first at that place
  std::vector<int> joint_point;   // per joint: the point it sits at
  // Per bone: the radius of its `spheres` term, l_b where the bone ends at a
  // point of its own and l_b > 0, else 0 (no sphere, or a segment counted already).
  std::vector<double> sphere_lengths;

  int joints() const { return static_cast<int>(bones.size()) + 1; }
  int points() const { return static_cast<int>(point_joints.size()); }
  bool is_point(int joint) const { return point_joints[joint_point[joint]] == joint; }
  int num_bones() const { return static_cast<int>(bones.size()); }
  std::vector<std::string> joint_names() const;  // "root", then bone names
  std::vector<std::string> point_names() const;  // per point: its joint's name
  int find_bone(const std::string& name) const;   // -1 when absent
  // Per dof, radians: (lo, hi), ±inf where the ASF gives no limits.
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  // Names of θ's entries, "bone.rx" etc.
  std::vector<std::string> dof_names() const;

  // Checks the model (parents exist, no cycle, unique names, finite numbers) and
  // fills the derived fields and the evaluation plan. Throws InputError naming
  // `source`. Call it again after changing the model.
  void finalize();
  bool finalized() const { return plan_ != nullptr; }

 private:
  // The kernels' tables (src/core/kinematic_plan.hpp), built once by finalize()
  // and shared by copies; never part of the model's data.
  std::shared_ptr<const detail::KinematicPlan> plan_;
  friend const detail::KinematicPlan& detail_plan(const Skeleton& s);
};

// True when both skeletons have the same bones (by name, same parents by name)
// with the same dof layout: the condition for reading one's angles onto the other.
// *why then lists every missing, extra or different joint.
bool same_topology(const Skeleton& a, const Skeleton& b, std::string* why = nullptr);

}  // namespace posegeo
