#pragma once
// The kinematic skeleton: a const model shared between threads (Pinocchio's
// Model). Built by the ASF reader (io/asf.hpp), then finalize()d, which checks it
// and fills the derived tables that kinematics uses.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace posegeo {

enum class Axis : unsigned char { X = 0, Y = 1, Z = 2 };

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
  double length = 0;                 // ASF length unit
  Eigen::Vector3d axis_angles{0, 0, 0};  // the `axis` line, radians, in axis_order's letters
  std::vector<Axis> axis_order{Axis::X, Axis::Y, Axis::Z};
  std::vector<Axis> dofs;            // rotational dofs in `dof` line order
  std::vector<std::array<double, 2>> limits;  // per dof, radians (lo, hi); ±inf when absent
  long source_line = 0;              // where the bone's `begin` was (for messages)

  // Derived by finalize():
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // rotation of the axis line
  int dof_offset = 0;                // index of this bone's first dof in θ
  // For kinematics: with Q_b = R_b·C_b (the bone's own axes in world),
  // Q_b = Q_parent·K·M_b and p_b = p_parent + length·Q_b·local_direction.
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // C_parent⁻¹·C_b (C_parent = I at the root)
  bool K_identity = true;            // C_b == C_parent exactly (K is I, the product is skipped)
  bool fixed_parent = true;          // no dof between the root and this bone: pose-only R_parent ≡ I
  bool leaf = true;                  // no bone has this one as its parent
  Eigen::Vector3d local_direction{0, 0, 0};  // C_b⁻¹·d_b
};

struct Root {
  // Channel order of AMC root lines: indices into {TX,TY,TZ,RX,RY,RZ} = 0..5.
  std::vector<int> order{0, 1, 2, 3, 4, 5};
  std::vector<Axis> axis_order{Axis::X, Axis::Y, Axis::Z};
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Vector3d orientation{0, 0, 0};  // radians
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  // derived by finalize()
};

struct Skeleton {
  std::string name;
  std::string source;        // file it was read from
  double length_unit = 1.0;  // `:units length` (CMU: 0.45)
  double mass = 1.0;
  bool degrees = true;       // `:units angle deg`
  Root root;
  std::vector<Bone> bones;   // `:bonedata` order; joint b+1 is the end of bone b

  // Derived by finalize():
  int dofs = 0;              // size of θ
  std::vector<int> order;    // bones, parents before children (evaluation order)
  std::vector<int> dof_bone; // per dof: the bone it belongs to
  std::vector<Axis> dof_axis;  // per dof: its local axis
  std::vector<int> subtree_end;  // per entry i of order: one past the last descendant of order[i]
  std::vector<int> breadth_order;  // bones level by level (parents first): independent chains interleave

  int joints() const { return static_cast<int>(bones.size()) + 1; }
  int num_bones() const { return static_cast<int>(bones.size()); }
  std::vector<std::string> joint_names() const;  // "root", then bone names
  int find_bone(const std::string& name) const;   // -1 when absent
  // Per dof, radians: (lo, hi), ±inf where the ASF gives no limits.
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  // Names of θ's entries, "bone.rx" etc.
  std::vector<std::string> dof_names() const;

  // Checks the model (parents exist, no cycle, unique names, finite numbers) and
  // fills the derived fields. Throws InputError naming `source`.
  void finalize();
};

// True when both skeletons have the same bones (by name, same parents by name)
// with the same dof layout: the condition for reading one's angles onto the other.
bool same_topology(const Skeleton& a, const Skeleton& b, std::string* why = nullptr);

}  // namespace posegeo
