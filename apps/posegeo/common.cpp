#include "common.hpp"

#include <filesystem>
#include <iostream>
#include <thread>

#include "posegeo/error.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/pose_ref.hpp"

namespace fs = std::filesystem;

namespace posegeo::cli {

bool is_bvh(const std::string& path) {
  auto ends = [&](const char* s) {
    std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  return ends(".bvh") || ends(".BVH") || ends(".bvh.gz");
}

std::optional<std::string> own_asf(const std::string& motion_path) {
  std::error_code ec;
  fs::path p(motion_path);
  fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::string stem = p.filename().string();
  // CMU naming: SUBJECT_TRIAL.amc beside SUBJECT.asf (digits only, so other
  // files that merely share a prefix are not taken for a skeleton).
  auto us = stem.find('_');
  if (us != std::string::npos && us > 0 &&
      stem.find_first_not_of("0123456789") == us) {
    fs::path candidate = dir / (stem.substr(0, us) + ".asf");
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  std::optional<std::string> only;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".asf") {
      if (only) return std::nullopt;  // several: none is "its own"
      only = it->path().string();
    }
  }
  return only;
}

MotionSet::MotionSet(std::string asf, double source_fps) : asf_(std::move(asf)), fps_(source_fps) {
  if (!(source_fps > 0)) throw UsageError("--source-fps must be a positive number");
}

const Skeleton& MotionSet::skeleton(const std::string& first_motion) {
  if (!reference_) {
    std::string path = asf_;
    if (path.empty() && !first_motion.empty()) {
      if (auto own = own_asf(first_motion)) path = *own;
    }
    if (path.empty())
      throw UsageError("no skeleton: give --asf S.asf (no .asf file found beside the motion)");
    reference_ = std::make_unique<Skeleton>(read_asf(path));
  }
  return *reference_;
}

const Motion& MotionSet::motion(const std::string& path) {
  auto it = motions_.find(path);
  if (it != motions_.end()) return it->second;
  if (is_bvh(path))
    throw UsageError(path + ": measures need an ASF skeleton; BVH motions work with info and fk");
  const Skeleton& ref = skeleton(path);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, 0, "no such file");
  Motion m;
  auto own = own_asf(path);
  if (own && !fs::equivalent(*own, ref.source, ec)) {
    auto sk = own_.find(*own);
    if (sk == own_.end()) sk = own_.emplace(*own, read_asf(*own)).first;
    m = retarget(read_amc(path, sk->second, fps_), sk->second, ref);
  } else {
    m = read_amc(path, ref, fps_);
  }
  return motions_.emplace(path, std::move(m)).first->second;
}

Eigen::VectorXd MotionSet::pose(const std::string& text) {
  PoseRef ref = parse_pose_ref(text);
  const Motion& m = motion(ref.file);
  if (ref.index < 0 || ref.index >= m.frames())
    throw UsageError("pose " + text + ": index " + std::to_string(ref.index) + " is past the end of " +
                     ref.file + " (" + std::to_string(m.frames()) + " frames, indices 0.." +
                     std::to_string(m.frames() - 1) + ")");
  return m.theta.row(ref.index).transpose();
}

void add_threads_option(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads, "Threads to use (default: all cores)")->check(CLI::NonNegativeNumber);
}

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void print_json(const Json& j) {
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

}  // namespace posegeo::cli

#include "posegeo/geodesic.hpp"

namespace posegeo::cli {

Json summary_json(const GeodesicSummary& s) {
  return {{"length", s.length},         {"line_length", s.line_length}, {"ratio", s.ratio},
          {"energy", s.energy},         {"line_energy", s.line_energy}, {"iterations", s.iterations},
          {"converged", s.converged},   {"status", s.status},           {"seconds", s.seconds}};
}

void add_segments_option(CLI::App* cmd, int& segments) {
  cmd->add_option("--segments", segments, "Segments N of the discrete curve (default 10)")
      ->check(CLI::PositiveNumber);
}

}  // namespace posegeo::cli

#include <unistd.h>

namespace posegeo::cli {

void check_output_path(const std::string& path) {
  if (path.empty()) throw UsageError("empty output path");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(path, ec)) throw UsageError(path + ": is a folder");
  if (::access(dir.c_str(), W_OK) != 0) throw UsageError(path + ": folder " + dir.string() + " is not writable");
}

}  // namespace posegeo::cli
