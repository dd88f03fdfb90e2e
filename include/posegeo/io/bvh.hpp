#pragma once
// Biovision Hierarchy reader and writer. A BVH carries its own skeleton; posegeo
// keeps it in this plain form (joints with offsets and channels).
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "posegeo/motion.hpp"
#include "posegeo/skeleton.hpp"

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
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> positions(int frame) const;
};

BvhMotion read_bvh(const std::string& path);
BvhMotion parse_bvh(std::string_view text, const std::string& name);

// BVH as a kinematic model (conventions.md, "BVH as a kinematic model"): the
// root is the BVH ROOT, every other JOINT and End Site a bone in file order
// (offset = OFFSET, no ASF direction), θ = the rotation channels of every
// non-root joint in file order, in radians, composed as listed. Non-root
// position channels that are constant over the frames join the OFFSET; ones
// that vary are an InputError naming the joint and channel (the motion is not a
// pose of a rigid skeleton).
Skeleton bvh_skeleton(const BvhMotion& bvh);
// The motion on that model: θ (radians) and the root's channels (TX TY TZ RX RY RZ).
Motion bvh_motion(const BvhMotion& bvh, const Skeleton& model);

// BVH of a motion on any model: a BVH model keeps its hierarchy, OFFSETs and
// channel order (the same rig re-imports in Blender or three.js); an ASF model
// goes through to_bvh.
BvhMotion make_bvh(const Motion& motion, const Skeleton& model);

// Converts an ASF skeleton and its motion to BVH: one JOINT per bone at the bone's
// start, ZXY rotation channels, End Sites at leaf bone ends, so the BVH's joint
// positions are exactly the ASF joint positions of F(θ).
BvhMotion to_bvh(const Motion& motion, const Skeleton& skeleton);
void write_bvh(const std::string& path, const BvhMotion& bvh);
std::string format_bvh(const BvhMotion& bvh);

}  // namespace posegeo
