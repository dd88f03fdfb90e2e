// posegeo fk: joint positions F(θ) of chosen frames, as JSON or CSV.
#include <charconv>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/error.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/kinematics.hpp"

namespace posegeo::cli {

namespace {

struct FkArgs {
  std::string asf, motion, frames;
  double source_fps = 120;
  bool global = false, json = false;
};

std::vector<long> parse_frames(const std::string& text, long count) {
  std::vector<long> out;
  if (text.empty()) {
    for (long i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t comma = text.find(',', pos);
    if (comma == std::string::npos) comma = text.size();
    std::string item = text.substr(pos, comma - pos);
    long v = -1;
    auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || v < 0)
      throw UsageError("--frames: '" + item + "' is not a frame index (expected e.g. 0,10,20)");
    if (v >= count)
      throw UsageError("--frames: index " + item + " is past the end of the motion (" +
                       std::to_string(count) + " frames)");
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Rows of positions (joints × 3) per selected frame.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

void emit(const FkArgs& a, const std::vector<std::string>& names, const std::vector<long>& idx,
          const std::vector<Positions>& pos) {
  if (a.json) {
    Json frames = Json::array();
    for (std::size_t f = 0; f < idx.size(); ++f) {
      Json p = Json::array();
      for (int j = 0; j < pos[f].rows(); ++j) p.push_back({pos[f](j, 0), pos[f](j, 1), pos[f](j, 2)});
      frames.push_back({{"index", idx[f]}, {"positions", std::move(p)}});
    }
    print_json({{"joints", names}, {"frames", std::move(frames)}});
    return;
  }
  std::string line = "index";
  for (const auto& n : names)
    for (const char* axis : {"_x", "_y", "_z"}) line.append(",").append(n).append(axis);
  std::cout << line << '\n';
  for (std::size_t f = 0; f < idx.size(); ++f) {
    line = std::to_string(idx[f]);
    for (int j = 0; j < pos[f].rows(); ++j)
      for (int c = 0; c < 3; ++c) line.append(",").append(num(pos[f](j, c)));
    std::cout << line << '\n';
  }
}

void run_fk(const FkArgs& a) {
  std::vector<std::string> names;
  std::vector<long> idx;
  std::vector<Positions> pos;
  if (is_bvh(a.motion)) {
    BvhMotion bvh = read_bvh(a.motion);
    idx = parse_frames(a.frames, bvh.frames());
    if (!a.global && !bvh.joints.empty()) {
      // Pose only: the root's own channels (position and orientation) set to zero.
      const auto& root = bvh.joints[0];
      for (std::size_t c = 0; c < root.channels.size(); ++c) bvh.values.col(root.channel_offset + c).setZero();
    }
    for (const auto& j : bvh.joints) names.push_back(j.name);
    for (long f : idx) pos.push_back(bvh.positions(static_cast<int>(f)));
  } else {
    MotionSet set(a.asf, a.source_fps);
    const Skeleton& s = set.skeleton(a.motion);
    const Motion& m = set.motion(a.motion);
    idx = parse_frames(a.frames, m.frames());
    names = s.joint_names();
    for (long f : idx) {
      Eigen::VectorXd theta = m.theta.row(f).transpose();
      Eigen::VectorXd F = a.global ? forward_kinematics_global(s, theta, m.root.row(f).transpose())
                                   : forward_kinematics(s, theta);
      pos.push_back(Eigen::Map<const Positions>(F.data(), s.joints(), 3));
    }
  }
  emit(a, names, idx, pos);
}

}  // namespace

void add_fk(CLI::App& app) {
  auto a = std::make_shared<FkArgs>();
  auto* cmd = app.add_subcommand("fk", "Joint positions F(θ) of frames of a motion");
  cmd->add_option("--asf", a->asf, "ASF skeleton file (default: the .asf beside the motion)");
  cmd->add_option("motion", a->motion, "Motion file (.amc, .amc.gz or .bvh)")->required();
  cmd->add_option("--frames", a->frames, "Comma list of 0-based frame indices (default: all)");
  cmd->add_option("--source-fps", a->source_fps, "Frame rate of AMC files (default 120)");
  cmd->add_flag("--global", a->global, "Keep the root's position and orientation");
  cmd->add_flag("--json", a->json, "Print one JSON object instead of CSV");
  cmd->callback([a] { run_fk(*a); });
}

}  // namespace posegeo::cli
