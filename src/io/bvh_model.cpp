// BVH as a kinematic model: the BVH hierarchy as a Skeleton, its frames as a
// Motion, and a BVH written back from a BVH model with the same rig.
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "posegeo/core/error.hpp"
#include "posegeo/io/bvh.hpp"

namespace posegeo {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
const char* const kChannelNames[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

bool is_rotation(BvhChannel c) { return static_cast<int>(c) >= 3; }
Axis rotation_axis(BvhChannel c) { return static_cast<Axis>(static_cast<int>(c) - 3); }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

double bvh_height(const BvhMotion& bvh) {
  if (bvh.frames() == 0 || bvh.joints.empty()) return 0.0;
  const auto P = bvh.positions(0);
  return (P.colwise().maxCoeff() - P.colwise().minCoeff()).maxCoeff();
}

int bvh_root_joint(const BvhMotion& bvh) {
  const int n = bvh.num_joints();
  std::vector<bool> varies(n, false);
  std::vector<int> children(n, 0), child(n, -1);
  bool any = false;
  for (int j = 0; j < n; ++j) {
    const BvhJoint& jt = bvh.joints[j];
    if (jt.parent >= 0) {
      ++children[jt.parent];
      child[jt.parent] = j;
    }
    for (std::size_t k = 0; k < jt.channels.size() && !varies[j] && bvh.frames() > 0; ++k) {
      const auto col = bvh.values.col(jt.channel_offset + static_cast<Eigen::Index>(k));
      varies[j] = (col.array() != col[0]).any();
    }
    any = any || varies[j];
  }
  int r = 0;
  if (!any) return r;  // a single frame, or a still one: the file's top joint
  // Down the chain while the joint holds still and hands on to its one child joint.
  while (!varies[r] && children[r] == 1 && !bvh.joints[child[r]].end_site) r = child[r];
  return r;
}

Skeleton bvh_skeleton(const BvhMotion& bvh, const BvhReading& reading) {
  if (bvh.joints.empty()) throw InputError(bvh.source, 0, "BVH has no joints");
  Skeleton s;
  s.format = ModelFormat::Bvh;
  s.source = bvh.source;
  s.name = bvh.joints[0].name;
  s.length_unit = 1.0;  // BVH lengths are in the file's own unit
  s.degrees = true;
  const Eigen::Index frames = bvh.values.rows();
  auto first = [&](const BvhJoint& jt, std::size_t k) {
    return frames > 0 ? bvh.values(0, jt.channel_offset + static_cast<Eigen::Index>(k)) : 0.0;
  };
  // A joint's local translation, Blender's reading: its position channels (here the
  // first frame's) in place of OFFSET on their axes.
  auto placement = [&](const BvhJoint& jt) {
    Eigen::Vector3d t = jt.offset;
    for (std::size_t k = 0; k < jt.channels.size(); ++k)
      if (!is_rotation(jt.channels[k])) t[static_cast<int>(jt.channels[k])] = first(jt, k);
    return t;
  };

  // The joints above the root: their constant channels place the frame the root moves in.
  const int r = bvh_root_joint(bvh);
  Eigen::Vector3d frame_t = Eigen::Vector3d::Zero();
  for (int j = 0; j < r; ++j) {
    const BvhJoint& jt = bvh.joints[j];
    BvhFrameJoint fj;
    fj.name = jt.name;
    fj.offset = jt.offset;
    for (std::size_t k = 0; k < jt.channels.size(); ++k) {
      fj.channels.push_back(static_cast<int>(jt.channels[k]));
      fj.values.push_back(first(jt, k));
      // posegeo's root carries no fixed turn in front of its own (forward_kinematics_global).
      if (is_rotation(jt.channels[k]) && fj.values.back() != 0)
        throw InputError(bvh.source, jt.line,
                         "joint '" + jt.name + "' above the root '" + bvh.joints[r].name +
                             "' turns the frame the root moves in (" + kChannelNames[static_cast<int>(jt.channels[k])] +
                             " " + number(fj.values.back()) +
                             "): posegeo reads frame joints only with rotation channels 0");
    }
    frame_t += placement(jt);
    s.root.bvh_frame.push_back(std::move(fj));
  }

  const BvhJoint& rj = bvh.joints[r];
  s.root.order.clear();
  s.root.offset = frame_t + rj.offset;
  for (BvhChannel c : rj.channels) {
    s.root.order.push_back(static_cast<int>(c));
    s.root.bvh_channels.push_back(static_cast<int>(c));
    if (!is_rotation(c)) s.root.offset[static_cast<int>(c)] = frame_t[static_cast<int>(c)];  // the channel replaces OFFSET
  }
  s.root.product = DofProduct::AsListed;
  s.root.name = rj.name;
  s.root.bvh_offset = rj.offset;

  const double height = bvh_height(bvh);
  const double tolerance = reading.position_tolerance * height;
  for (std::size_t j = static_cast<std::size_t>(r) + 1; j < bvh.joints.size(); ++j) {
    const BvhJoint& jt = bvh.joints[j];
    Bone b;
    b.name = jt.name;
    b.parent = jt.parent - r - 1;  // bone index = joint index − r − 1; the root's children: −1
    b.source_line = jt.line;
    b.offset = placement(jt);
    b.bvh_offset = jt.offset;
    b.product = DofProduct::AsListed;
    for (std::size_t k = 0; k < jt.channels.size(); ++k) {
      const BvhChannel c = jt.channels[k];
      b.bvh_channels.push_back(static_cast<int>(c));
      if (is_rotation(c)) {
        b.dofs.push_back(rotation_axis(c));
        b.limits.push_back({-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
        continue;
      }
      if (reading.ignore_positions) continue;
      // A position channel below the root is placement when it holds still (to the tolerance).
      const Eigen::Index col = jt.channel_offset + static_cast<Eigen::Index>(k);
      const double v0 = first(jt, k);
      for (Eigen::Index f = 1; f < frames; ++f)
        if (!(std::abs(bvh.values(f, col) - v0) <= tolerance))
          throw InputError(bvh.source, jt.line,
                           "joint '" + jt.name + "' has a " + kChannelNames[static_cast<int>(c)] +
                               " channel that varies over the frames (" + number(v0) + " at frame 0, " +
                               number(bvh.values(f, col)) + " at frame " + std::to_string(f) + ", more than " +
                               number(reading.position_tolerance) + " of the skeleton's height " + number(height) +
                               "): the motion is not a pose of a rigid skeleton. --position-channels ignore reads "
                               "its rotations only, each joint placed by its first frame's position channels "
                               "(the joints' own translations over time are dropped)");
    }
    b.length = b.offset.norm();
    s.bones.push_back(std::move(b));
  }
  s.finalize();
  return s;
}

Motion bvh_motion(const BvhMotion& bvh, const Skeleton& model) {
  Motion m;
  m.source = bvh.source;
  m.fps = bvh.fps();
  const int frames = bvh.frames();
  m.theta.resize(frames, model.dofs);
  m.root = RowMatrixXd::Zero(frames, 6);
  m.frame_numbers.resize(frames);
  for (int f = 0; f < frames; ++f) m.frame_numbers[f] = f + 1;
  // The joints above the root are the model's frame: no channels of the motion.
  const std::size_t r = model.root.bvh_frame.size();
  if (r >= bvh.joints.size() || bvh.joints[r].name != model.root.name)
    throw InputError(bvh.source, 0, "BVH has no root joint '" + model.root.name + "' below " + std::to_string(r) +
                                        " frame joints, as its model has");
  int dof = 0;
  for (std::size_t j = r; j < bvh.joints.size(); ++j) {
    const BvhJoint& jt = bvh.joints[j];
    for (std::size_t k = 0; k < jt.channels.size(); ++k) {
      const int c = static_cast<int>(jt.channels[k]);
      if (j > r && c >= 3 && dof >= model.dofs)
        throw InputError(bvh.source, jt.line, "BVH has more rotation channels than its model");
      if (frames == 0) {  // (no columns to copy: Eigen's col() of an empty matrix offsets a null pointer)
        dof += j > r && c >= 3;
        continue;
      }
      const auto col = bvh.values.col(jt.channel_offset + static_cast<Eigen::Index>(k));
      if (j == r) {
        m.root.col(c) = c < 3 ? Eigen::VectorXd(col) : Eigen::VectorXd(col * kDegToRad);
      } else if (c >= 3) {
        m.theta.col(dof++) = col * kDegToRad;
      }
    }
  }
  if (dof != model.dofs)
    throw InputError(bvh.source, 0, "BVH has " + std::to_string(dof) + " rotation channels, its model " +
                                        std::to_string(model.dofs) + " dofs");
  return m;
}

BvhMotion make_bvh(const Motion& motion, const Skeleton& model) {
  if (model.format != ModelFormat::Bvh) return to_bvh(motion, model);
  if (motion.dofs() != model.dofs)
    throw InputError(motion.source, 0, "motion has " + std::to_string(motion.dofs()) + " dofs, the model " +
                                           std::to_string(model.dofs));
  const bool has_root = motion.root.rows() == motion.frames() && motion.root.cols() == 6;
  BvhMotion bvh;
  bvh.source = motion.source;
  bvh.frame_time = 1.0 / motion.fps;
  // The frame joints above the root, a chain from the top, then the root and its bones.
  const int r = static_cast<int>(model.root.bvh_frame.size());
  for (int k = 0; k < r; ++k) {
    const BvhFrameJoint& fj = model.root.bvh_frame[k];
    BvhJoint j;
    j.name = fj.name;
    j.parent = k - 1;
    j.offset = fj.offset;
    for (int c : fj.channels) j.channels.push_back(static_cast<BvhChannel>(c));
    bvh.joints.push_back(std::move(j));
  }
  BvhJoint root;
  root.name = model.root.name;
  root.parent = r - 1;
  root.offset = model.root.bvh_offset;
  for (int c : model.root.bvh_channels) root.channels.push_back(static_cast<BvhChannel>(c));
  bvh.joints.push_back(root);
  // Every bone is a JOINT, or an End Site when it has no channels and no children.
  std::vector<int> children(model.num_bones(), 0);
  for (const Bone& b : model.bones)
    if (b.parent >= 0) ++children[b.parent];
  for (int i = 0; i < model.num_bones(); ++i) {
    const Bone& b = model.bones[i];
    BvhJoint j;
    j.name = b.name;
    j.parent = b.parent + r + 1;
    j.offset = b.bvh_offset;
    for (int c : b.bvh_channels) j.channels.push_back(static_cast<BvhChannel>(c));
    // An End Site reads back named "<parent>_end": a leaf with no channels is written as one
    // only under that name; any other (a leaf JOINT with CHANNELS 0) stays a JOINT, so the
    // written file reads back as the same skeleton, names included.
    const std::string& parent_name = b.parent >= 0 ? model.bones[b.parent].name : model.root.name;
    j.end_site = j.channels.empty() && children[i] == 0 && b.bvh_channels.empty() && b.name == parent_name + "_end";
    bvh.joints.push_back(std::move(j));
  }
  bvh.lay_out_channels(motion.frames());
  for (int f = 0; f < motion.frames(); ++f) {
    int dof = 0;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
      const BvhJoint& jt = bvh.joints[j];
      for (std::size_t k = 0; k < jt.channels.size(); ++k) {
        const int c = static_cast<int>(jt.channels[k]);
        double v = 0;
        if (static_cast<int>(j) < r) {
          v = model.root.bvh_frame[j].values[k];
        } else if (static_cast<int>(j) == r) {
          v = has_root ? (c < 3 ? motion.root(f, c) : motion.root(f, c) * kRadToDeg) : 0.0;
        } else if (c < 3) {
          v = model.bones[j - r - 1].offset[c];  // the position channel is the placement (Blender's reading)
        } else {
          v = motion.theta(f, dof++) * kRadToDeg;
        }
        bvh.values(f, jt.channel_offset + static_cast<Eigen::Index>(k)) = v;
      }
    }
  }
  return bvh;
}

}  // namespace posegeo
