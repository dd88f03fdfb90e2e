#pragma once
// Biovision Hierarchy reader and writer. A BVH carries its own skeleton; posegeo
// keeps it in this plain form (joints with offsets and channels).
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

enum class BvhChannel : unsigned char { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;          // End Sites are named "<parent>_end"
  int parent = -1;
  bool end_site = false;
  Eigen::Vector3d offset{0, 0, 0};
  std::vector<BvhChannel> channels;
  int channel_offset = 0;    // index of the first channel in a frame row
  long line = 0;             // where the joint was declared (for messages)
};

struct BvhMotion {
  std::string source;
  std::vector<BvhJoint> joints;  // file order, End Sites included
  int channels = 0;              // values per frame
  double frame_time = 1.0 / 120.0;
  RowMatrixXd values;            // frames × channels, as in the file (degrees, lengths)

  int frames() const { return static_cast<int>(values.rows()); }
  double fps() const { return 1.0 / frame_time; }
  int num_joints() const { return static_cast<int>(joints.size()); }
  // Rotation channels of every joint but the root (conventions.md, `info`).
  int rotation_dofs() const;
  // Numbers the joints' channels in joint order (channel_offset, channels) and sizes
  // `values` for `frames` frames: what a writer does once the joints are set.
  void lay_out_channels(int frames);
  // Global positions of every joint (End Sites included) of one frame: joints × 3.
  // A joint's position channels are its local translation in place of OFFSET on
  // their axes (Blender's reading; three.js adds them to OFFSET).
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> positions(int frame) const;
};

BvhMotion read_bvh(const std::string& path);
BvhMotion parse_bvh(std::string_view text, const std::string& name);

// How a BVH's position channels are read (conventions.md, "BVH as a kinematic model").
struct BvhReading {
  // Below the root, position channels that stay within this many times the
  // skeleton's height (bvh_height) of their first frame's value are placement.
  double position_tolerance = 1e-9;
  // --position-channels ignore: rotations only; every joint below the root is placed
  // by its first frame's position channels, however they vary.
  bool ignore_positions = false;
};
// The reading, in the words `info` prints.
inline constexpr const char* kBvhPositionReading =
    "local translation in place of OFFSET (Blender); three.js adds them to OFFSET";

// The extent of the skeleton in the first frame: the largest side of the box around
// every joint's global position (End Sites included); 0 without frames.
double bvh_height(const BvhMotion& bvh);
// The file index of the root: the topmost joint with a channel that changes between
// frames, found down the chain of joints that have one child each; the top joint when
// nothing changes. The joints above it are the frame it moves in.
int bvh_root_joint(const BvhMotion& bvh);

// BVH as a kinematic model (conventions.md, "BVH as a kinematic model"): the
// root is bvh_root_joint (its channels the global pose; the joints above it, with
// constant channels, kept in root.bvh_frame), every JOINT and End Site below it a
// bone in file order (no ASF direction), θ = the rotation channels of every joint
// below the root in file order, in radians, composed as listed. A joint's position
// channels replace its OFFSET on their axes (Blender's reading): the first frame's
// values, when they stay within `reading.position_tolerance` of the skeleton's
// height; ones that vary more are an InputError naming the joint, the channel and
// --position-channels ignore, unless `reading.ignore_positions`.
Skeleton bvh_skeleton(const BvhMotion& bvh, const BvhReading& reading = {});
// The motion on that model: θ (radians) and the root's channels (TX TY TZ RX RY RZ).
Motion bvh_motion(const BvhMotion& bvh, const Skeleton& model);

// BVH of a motion on any model: a BVH model keeps its hierarchy (the frame joints
// above the root included), OFFSETs and channel order (the same rig re-imports in Blender or three.js); an ASF model
// goes through to_bvh.
BvhMotion make_bvh(const Motion& motion, const Skeleton& model);

// Converts an ASF skeleton and its motion to BVH: one JOINT per bone at the bone's
// start, ZXY rotation channels, End Sites at leaf bone ends, so the BVH's joint
// positions are exactly the ASF joint positions of F(θ).
BvhMotion to_bvh(const Motion& motion, const Skeleton& skeleton);
void write_bvh(const std::string& path, const BvhMotion& bvh);
std::string format_bvh(const BvhMotion& bvh);

}  // namespace posegeo
