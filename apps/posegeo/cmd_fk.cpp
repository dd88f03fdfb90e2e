// posegeo fk: joint positions F(θ) of chosen frames, as JSON or CSV.
#include <charconv>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/kinematics/kinematics.hpp"
#include "posegeo/core/limits.hpp"

namespace posegeo::cli {

namespace {

struct FkArgs {
  LoadArgs load;
  FrameArgs frames;
  std::string motion, out;
  bool global = false, json = false;
};

std::string num(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Rows of positions (joints × 3) per selected frame.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& f) {
  if (f.find_first_of(",\"\r\n") == std::string::npos) return f;
  std::string q = "\"";
  for (char c : f) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void emit(const FkArgs& a, const std::vector<std::string>& names, const std::vector<long>& idx,
          const std::vector<Positions>& pos) {
  std::string text;
  if (a.json) {
    Json frames = Json::array();
    for (std::size_t f = 0; f < idx.size(); ++f) {
      Json p = Json::array();
      for (int j = 0; j < pos[f].rows(); ++j) p.push_back({pos[f](j, 0), pos[f](j, 1), pos[f](j, 2)});
      frames.push_back({{"index", idx[f]}, {"positions", std::move(p)}});
    }
    text = json_text({{"joints", names}, {"frames", std::move(frames)}});
  } else {
    text = "index";
    for (const auto& n : names)
      for (const char* axis : {"_x", "_y", "_z"}) text.append(",").append(csv_field(n + axis));
    text += '\n';
    // Room for every row at once (counted in run_fk), so the text never regrows.
    text.reserve(text.size() + idx.size() * (21 + 25 * static_cast<std::size_t>(3 * names.size())));
    for (std::size_t f = 0; f < idx.size(); ++f) {
      text += std::to_string(idx[f]);
      for (int j = 0; j < pos[f].rows(); ++j)
        for (int c = 0; c < 3; ++c) text.append(",").append(num(pos[f](j, c)));
      text += '\n';
    }
  }
  if (a.out.empty()) std::cout << text;
  else write_file_atomic(a.out, text);
}

void run_fk(const FkArgs& a) {
  if (!a.out.empty()) check_outputs({a.out}, {a.motion}, a.load);
  MotionLoader loader = make_loader(a.load);
  const Skeleton& s = loader.model(a.motion);
  const Motion& m = loader.motion(a.motion);
  const std::vector<int> picked = frame_selection(a.frames).apply(m.frames(), m.fps, a.motion);
  const std::vector<long> idx(picked.begin(), picked.end());
  // What fk holds besides the motion: the positions (8 bytes a number, 64 a frame),
  // their text (at most 25 bytes a number: a shortest round trip and a comma) and
  // for --json its tree (about 100 bytes a number, measured).
  const double frames = static_cast<double>(idx.size()), numbers = frames * s.joints() * 3;
  check_memory(numbers * (8 + 25 + (a.json ? 100 : 0)) + frames * 64,
               "the positions of " + std::to_string(idx.size()) + " frames", a.motion);
  std::vector<Positions> pos;
  for (long f : idx) {
    Eigen::VectorXd theta = m.theta.row(f).transpose();
    Eigen::VectorXd F = a.global ? forward_kinematics_global(s, theta, m.root.row(f).transpose())
                                 : forward_kinematics(s, theta);
    require_finite(F, "the joint positions of frame " + std::to_string(f), {s.source, a.motion});
    pos.push_back(Eigen::Map<const Positions>(F.data(), s.points(), 3));
  }
  emit(a, s.point_names(), idx, pos);
}

}  // namespace

void add_fk(CLI::App& app) {
  auto a = std::make_shared<FkArgs>();
  auto* cmd = app.add_subcommand("fk", "Joint positions F(θ) of frames of a motion");
  add_load_options(cmd, a->load, "Model file, .asf or .bvh (default: the motion's own)");
  cmd->add_option("motion", a->motion, "Motion file (.amc, .amc.gz, .bvh)")->required();
  add_frame_options(cmd, a->frames);
  cmd->add_option("--out", a->out, "Write the CSV (or with --json the JSON) to this file instead of stdout");
  cmd->add_flag("--global", a->global, "Keep the root's position and orientation");
  add_json_option(cmd, a->json, "one JSON object instead of CSV");
  cmd->callback([a] { run_fk(*a); });
}

}  // namespace posegeo::cli
