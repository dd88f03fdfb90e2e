#include "common.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "posegeo/core/error.hpp"
#include "posegeo/core/limits.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/core/pose_ref.hpp"

namespace fs = std::filesystem;

namespace posegeo::cli {

void add_load_options(CLI::App* cmd, LoadArgs& args, const std::string& asf_help) {
  cmd->add_option("--asf", args.asf, asf_help);
  cmd->add_option("--source-fps", args.source_fps, "Frame rate of AMC files (default 120; BVH has its own)");
  cmd->add_option("--position-tolerance", args.position_tolerance,
                  "BVH: position channels below the root that stay within REL x the skeleton's height "
                  "(its first frame's extent) are placement, the first frame's values (default 1e-9)")
      ->type_name("REL")
      ->check(non_negative());
  cmd->add_option("--position-channels", args.position_channels,
                  "ignore: BVH rotations only, every joint below the root placed by its first frame's "
                  "position channels even where they vary (their motion is dropped)")
      ->check(CLI::IsMember({"ignore"}));
  cmd->add_option("--max-memory", args.max_memory,
                  "Memory posegeo may take for frames, matrices and geodesic solves, e.g. 64G "
                  "(default: $POSEGEO_MAX_MEMORY, else 3/4 of the available memory; docs/limits.md)");
}

MotionLoader make_loader(const LoadArgs& args) {
  if (args.max_memory) set_memory_limit(parse_size(*args.max_memory));
  LoadOptions o;
  o.reference = args.asf;
  o.source_fps = args.source_fps;
  o.bvh.position_tolerance = args.position_tolerance;
  o.bvh.ignore_positions = args.position_channels == "ignore";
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

CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& text) {
        // Decimal only (no hex, as files); an underflow (1e-310, 1e-400) is a tiny
        // finite number, not an error: from_chars leaves v 0 then.
        double v = 0;
        const char* const end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v, std::chars_format::general);
        const bool underflow =
            ec == std::errc::result_out_of_range && std::isfinite(std::strtod(text.c_str(), nullptr));
        return p == end && !text.empty() && (ec == std::errc() || underflow) && std::isfinite(v) && v >= 0 &&
                       text[0] != '-'
                   ? std::string()
                   : "must be a finite number >= 0, not '" + text + "'";
      },
      "NUMBER >= 0");
}

void add_max_seconds_option(CLI::App* cmd, double& seconds) {
  cmd->add_option("--max-seconds", seconds,
                  "Stop each exact-geodesic solve after S seconds (status time_limit; results then depend on the "
                  "machine's speed). Default 0: no limit, and a skeleton whose solve could run for minutes is "
                  "refused (docs/limits.md)")
      ->check(non_negative());
}

void add_json_option(CLI::App* cmd, bool& json, const std::string& what) {
  cmd->add_flag("--json", json, "Print " + what + " on stdout");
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

#include "posegeo/measures/geodesic.hpp"

namespace posegeo::cli {

Json summary_json(const GeodesicSummary& s) {
  return {{"length", s.length},         {"line_length", s.line_length}, {"ratio", s.ratio},
          {"energy", s.energy},         {"line_energy", s.line_energy}, {"iterations", s.iterations},
          {"converged", s.converged},   {"status", geodesic_status_name(s.status)},           {"seconds", s.seconds},
          {"regularization_weight", s.regularization_weight}};
}

void add_segments_option(CLI::App* cmd, int& segments) {
  cmd->add_option("--segments", segments, "Segments N of the discrete curve (default 10)")
      ->check(CLI::PositiveNumber);
}

void add_regularization_option(CLI::App* cmd, double& regularization) {
  cmd->add_option("--regularization", regularization,
                  "Geodesic: eps of the term eps*s*sum_n |theta_n - theta_n-1|^2 added to the energy, which keeps "
                  "dofs that barely move F (thumbs, toes) near the straight line; s = the line's energy / "
                  "sum_n |theta_n - theta_n-1|^2. Lengths stay those of F alone (default 1e-7: they change by "
                  "< 2e-7 relative on CMU pairs; 0 = the bare energy)")
      ->check(non_negative());
}

}  // namespace posegeo::cli

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>

#include "posegeo/io/output_files.hpp"

namespace posegeo::cli {

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
                   const LoadArgs& load) {
  std::vector<std::string> files;
  if (!load.asf.empty()) files.push_back(load.asf);
  for (const std::string& in : inputs) {
    std::string file = in;
    if (in.find('@') != std::string::npos) try {
        file = parse_pose_ref(in).file;
        files.push_back(in);  // a file whose name holds '@' counts too
      } catch (const std::exception&) {  // not a pose reference: the name itself counts
      }
    files.push_back(file);
    // The skeleton an AMC is read with when no --asf is given is an input too.
    if (load.asf.empty() && !is_bvh_path(file) && !is_asf_path(file))
      if (auto asf = own_asf(file)) files.push_back(*asf);
  }
  posegeo::check_outputs(outputs, files);
}

namespace {
std::string joined(const std::vector<std::string>& inputs) {
  std::string s;
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    if (s.size() > 200) return s + ", ...";
    if (!s.empty()) s += ", ";
    s += in;
  }
  return s;
}
}  // namespace

void not_finite(const std::string& what, const std::vector<std::string>& inputs) {
  throw InputError(joined(inputs), 0,
                   what + " is not finite (NaN or infinite): the input's numbers are too large for the "
                          "computation in double precision (e.g. a bone length or an angle near 1e308)");
}

namespace {
// Silent, as a process killed by the signal would be (under mpirun the job's
// SIGTERM reaches ranks that have already printed the job's one message).
extern "C" void on_signal(int sig) {
  remove_temporary_files();
  ::_exit(128 + sig);
}
}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal ignored by the caller (nohup, a background job) stays ignored.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(sig, &sa, nullptr);
  }
  // A reader that goes away (a FIFO, `| head`) and a file past `ulimit -f` would
  // kill posegeo with its temporaries in place: ignored, write() fails with EPIPE
  // or EFBIG instead, which OutputFiles reports (exit 3) after removing them.
  ::signal(SIGPIPE, SIG_IGN);
  ::signal(SIGXFSZ, SIG_IGN);
}

bool stdout_reader_gone() {
  // The write end of a pipe or socket whose reader closed polls as an error.
  struct pollfd p {STDOUT_FILENO, POLLOUT, 0};
  return ::poll(&p, 1, 0) == 1 && (p.revents & POLLERR) != 0;
}

void end_as_by_sigpipe() {
  std::fflush(nullptr);
  remove_temporary_files();
  ::signal(SIGPIPE, SIG_DFL);
  ::raise(SIGPIPE);
  ::_exit(128 + SIGPIPE);
}

}  // namespace posegeo::cli
