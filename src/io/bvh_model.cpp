// BVH as a kinematic model: the BVH hierarchy as a Skeleton, its frames as a
// Motion, and a BVH written back from a BVH model with the same rig.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "posegeo/error.hpp"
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

Skeleton bvh_skeleton(const BvhMotion& bvh) {
  Skeleton s;
  s.format = ModelFormat::Bvh;
  s.source = bvh.source;
  s.name = bvh.joints.empty() ? std::string() : bvh.joints[0].name;
  s.length_unit = 1.0;  // BVH lengths are in the file's own unit
  s.degrees = true;
  if (bvh.joints.empty()) throw InputError(bvh.source, 0, "BVH has no joints");
  const BvhJoint& r = bvh.joints[0];
  s.root.order.clear();
  for (BvhChannel c : r.channels) {
    s.root.order.push_back(static_cast<int>(c));
    s.root.bvh_channels.push_back(static_cast<int>(c));
  }
  s.root.product = DofProduct::AsListed;
  s.root.name = r.name;
  s.root.offset = r.offset;

  const Eigen::Index frames = bvh.values.rows();
  for (std::size_t j = 1; j < bvh.joints.size(); ++j) {
    const BvhJoint& jt = bvh.joints[j];
    Bone b;
    b.name = jt.name;
    b.parent = jt.parent <= 0 ? -1 : jt.parent - 1;  // bone index = joint index − 1
    b.source_line = jt.line;
    b.offset = jt.offset;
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
      // A position channel of a non-root joint: part of the placement when it
      // is the same in every frame.
      const Eigen::Index col = jt.channel_offset + static_cast<Eigen::Index>(k);
      const double v0 = frames > 0 ? bvh.values(0, col) : 0.0;
      for (Eigen::Index f = 1; f < frames; ++f)
        if (bvh.values(f, col) != v0)
          throw InputError(bvh.source, jt.line,
                           "joint '" + jt.name + "' has a " + kChannelNames[static_cast<int>(c)] +
                               " channel that varies over the frames (" + number(v0) + " at frame 0, " +
                               number(bvh.values(f, col)) + " at frame " + std::to_string(f) +
                               "): the motion is not a pose of a rigid skeleton, so posegeo cannot measure it");
      b.offset[static_cast<int>(c)] += v0;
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
  int dof = 0;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& jt = bvh.joints[j];
    for (std::size_t k = 0; k < jt.channels.size(); ++k) {
      const int c = static_cast<int>(jt.channels[k]);
      if (j > 0 && c >= 3 && dof >= model.dofs)
        throw InputError(bvh.source, jt.line, "BVH has more rotation channels than its model");
      if (frames == 0) {  // (no columns to copy: Eigen's col() of an empty matrix offsets a null pointer)
        dof += j > 0 && c >= 3;
        continue;
      }
      const auto col = bvh.values.col(jt.channel_offset + static_cast<Eigen::Index>(k));
      if (j == 0) {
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
  BvhJoint root;
  root.name = model.root.name;
  root.offset = model.root.offset;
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
    j.parent = b.parent + 1;
    j.offset = b.bvh_offset;
    for (int c : b.bvh_channels) j.channels.push_back(static_cast<BvhChannel>(c));
    j.end_site = j.channels.empty() && children[i] == 0 && b.bvh_channels.empty();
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
        if (j == 0) {
          v = has_root ? (c < 3 ? motion.root(f, c) : motion.root(f, c) * kRadToDeg) : 0.0;
        } else if (c < 3) {
          const Bone& b = model.bones[j - 1];
          v = b.offset[c] - b.bvh_offset[c];  // the constant position channel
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
