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

void add_load_options(CLI::App* cmd, LoadArgs& args, const std::string& asf_help) {
  cmd->add_option("--asf", args.asf, asf_help);
  cmd->add_option("--source-fps", args.source_fps, "Frame rate of AMC files (default 120; BVH has its own)");
}

MotionLoader make_loader(const LoadArgs& args) {
  LoadOptions o;
  o.reference = args.asf;
  o.source_fps = args.source_fps;
  return MotionLoader(o);
}

void add_frame_options(CLI::App* cmd, FrameArgs& args, bool rates) {
  cmd->add_option("--frames", args.frames,
                  "Frames: 0-based indices \"0,10,20\" or a range A:B (negative counts from the end)");
  if (!rates) return;
  cmd->add_option("--fps", args.fps, "Down-sample to this rate (every source_fps/F-th frame)");
  cmd->add_option("--stride", args.stride, "Keep every K-th frame");
}

FrameSelection frame_selection(const FrameArgs& args) {
  FrameSelection sel;
  if (!args.frames.empty()) sel = parse_frames(args.frames);
  set_rate(sel, args.fps, args.stride);
  return sel;
}

void add_threads_option(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads, "Threads to use (default: $OMP_NUM_THREADS, else all cores)")
      ->check(CLI::Range(0, kMaxThreads));
}


std::string json_text(const Json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
}

void print_json(const Json& j) { std::cout << json_text(j); }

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
