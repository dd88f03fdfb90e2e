#pragma once
// What the subcommands share: the options of the library's one loading path
// (MotionLoader, FrameSelection), thread counts and JSON output.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "posegeo/dataset/frame_selection.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/dataset/motion_loader.hpp"
#include "posegeo/core/skeleton.hpp"
#include "posegeo/core/threads.hpp"

namespace posegeo::cli {

using Json = nlohmann::ordered_json;

// --asf and --source-fps: the reference model and the AMC frame rate;
// --position-tolerance and --position-channels: how BVH position channels are read.
struct LoadArgs {
  std::string asf;
  std::optional<double> source_fps;
  double position_tolerance = BvhReading{}.position_tolerance;
  std::string position_channels;  // "" or "ignore"
  std::optional<std::string> max_memory;  // --max-memory SIZE (limits.hpp), applied by make_loader ("" is no size)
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

// --json: print one JSON object on stdout (`what` says which, e.g. "results.json").
void add_json_option(CLI::App* cmd, bool& json, const std::string& what = "one JSON object");
// --threads T (default: $OMP_NUM_THREADS, else all cores: thread_count()).
void add_threads_option(CLI::App* cmd, int& threads);
// A finite number ≥ 0 (CLI11's NonNegativeNumber would print the range up to DBL_MAX).
CLI::Validator non_negative();
// --max-seconds: the exact geodesic's time limit per solve (GeodesicOptions::max_seconds).
void add_max_seconds_option(CLI::App* cmd, double& seconds);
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
// --regularization EPS (GeodesicOptions::regularization; default its default, >= 0).
void add_regularization_option(CLI::App* cmd, double& regularization);
}  // namespace posegeo::cli
namespace posegeo::cli {
// Fails early (UsageError, exit 2), before any work, when an output cannot be
// written or would replace an input or another output (output_files.hpp):
// `inputs` are files or FILE@INDEX pose references, plus the --asf of `load`.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
                   const LoadArgs& load);

// The one finite-result check of the CLI: a NaN or infinite result (a distance,
// a position, a curve) is bad input, InputError (exit 3) naming the inputs it
// came from, never a silent null. `what` names the result ("the position distance").
[[noreturn]] void not_finite(const std::string& what, const std::vector<std::string>& inputs);
inline void require_finite(double value, const std::string& what, const std::vector<std::string>& inputs) {
  if (!std::isfinite(value)) not_finite(what, inputs);
}
template <class Derived>
void require_finite(const Eigen::DenseBase<Derived>& values, const std::string& what,
                    const std::vector<std::string>& inputs) {
  if (!values.allFinite()) not_finite(what, inputs);
}

// SIGINT, SIGTERM, SIGHUP: every temporary output is deleted and posegeo exits at
// once with 128 + the signal (130, 143, 129). SIGPIPE and SIGXFSZ are ignored, so
// a write fails instead (exit 3). main() installs it first.
void install_signal_handlers();
// True when stdout is a pipe or socket whose reader has gone (`| head`).
bool stdout_reader_gone();
// Ends posegeo as SIGPIPE ends Unix tools (quietly, status 128 + 13), temporaries removed.
[[noreturn]] void end_as_by_sigpipe();
}  // namespace posegeo::cli
