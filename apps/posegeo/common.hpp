#pragma once
// What the subcommands share: the options of the library's one loading path
// (MotionLoader, FrameSelection), thread counts and JSON output.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "posegeo/frame_selection.hpp"
#include "posegeo/motion.hpp"
#include "posegeo/motion_loader.hpp"
#include "posegeo/skeleton.hpp"
#include "posegeo/threads.hpp"

namespace posegeo::cli {

using Json = nlohmann::ordered_json;

// --asf and --source-fps: the reference model and the AMC frame rate.
struct LoadArgs {
  std::string asf;
  std::optional<double> source_fps;
};
void add_load_options(CLI::App* cmd, LoadArgs& args, const std::string& asf_help =
                      "Reference model, .asf or .bvh (default: the first motion's own)");
MotionLoader make_loader(const LoadArgs& args);

// --frames, --fps, --stride (conventions.md), checked once.
struct FrameArgs {
  std::string frames;
  std::optional<double> fps;
  std::optional<long> stride;
};
void add_frame_options(CLI::App* cmd, FrameArgs& args, bool rates = true);
FrameSelection frame_selection(const FrameArgs& args);

// --threads T (default: $OMP_NUM_THREADS, else all cores: thread_count()).
void add_threads_option(CLI::App* cmd, int& threads);
inline int resolve_threads(int threads) { return thread_count(threads); }

// Prints one JSON object on stdout (NaN/inf as null).
void print_json(const Json& j);
// The same text, with its line end.
std::string json_text(const Json& j);

}  // namespace posegeo::cli

namespace posegeo {
struct GeodesicSummary;
}
namespace posegeo::cli {
// The `geodesic` object of cli.md.
Json summary_json(const GeodesicSummary& s);
// --segments N, checked to be at least 1.
void add_segments_option(CLI::App* cmd, int& segments);
}  // namespace posegeo::cli
namespace posegeo::cli {
// Fails early (UsageError) when `path`'s folder does not exist or cannot be written,
// so a long computation does not end in a write error.
void check_output_path(const std::string& path);
}  // namespace posegeo::cli
