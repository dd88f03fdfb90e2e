// posegeo matrix: the distance matrix over the selected frames of many motions.
#include <charconv>
#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/pairwise.hpp"
#include "progress.hpp"

namespace posegeo::cli {

namespace {

struct MatrixArgs {
  std::string asf, metric, frames, out, labels;
  std::vector<std::string> motions;
  int segments = 10, stride = 0, threads = 0;
  double fps = 0, source_fps = 120;
  bool limits = false, json = false;
};

// "A:B", "A:" or ":B" -> [A, B); B defaults to the end.
std::pair<long, long> parse_range(const std::string& text) {
  auto colon = text.find(':');
  auto bad = [&] { return UsageError("--frames: '" + text + "' is not a range A:B of 0-based indices"); };
  if (colon == std::string::npos) throw bad();
  auto number = [&](std::string_view s, long fallback) {
    if (s.empty()) return fallback;
    long v = -1;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0) throw bad();
    return v;
  };
  std::string_view all(text);
  long a = number(all.substr(0, colon), 0);
  long b = number(all.substr(colon + 1), std::numeric_limits<long>::max());
  if (b < a) throw bad();
  return {a, b};
}

void run_matrix(const MatrixArgs& args) {
  Metric metric = parse_metric(args.metric);
  if (args.fps > 0 && args.stride > 0) throw UsageError("give --fps or --stride, not both");
  if (args.out.size() < 4 || args.out.compare(args.out.size() - 4, 4, ".npy") != 0)
    throw UsageError("--out " + args.out + ": expected a .npy path");
  check_output_path(args.out);
  if (!args.labels.empty()) check_output_path(args.labels);
  long begin = 0, end = std::numeric_limits<long>::max();
  if (!args.frames.empty()) std::tie(begin, end) = parse_range(args.frames);

  MotionSet set(args.asf, args.source_fps);
  const Skeleton& s = set.skeleton(args.motions.front());
  struct Row {
    std::size_t motion;
    int index;
  };
  std::vector<Row> rows;
  for (std::size_t k = 0; k < args.motions.size(); ++k) {
    const Motion& m = set.motion(args.motions[k]);
    if (begin >= m.frames())
      throw UsageError("--frames " + args.frames + ": start is past the end of " + args.motions[k] + " (" +
                       std::to_string(m.frames()) + " frames)");
    int step = args.stride > 0 ? args.stride : args.fps > 0 ? fps_step(m.fps, args.fps) : 1;
    for (int i : select_frames(m.frames(), static_cast<int>(begin),
                               static_cast<int>(std::min<long>(end, m.frames())), step))
      rows.push_back({k, i});
  }
  RowMatrixXd thetas(rows.size(), s.dofs);
  for (std::size_t r = 0; r < rows.size(); ++r)
    thetas.row(r) = set.motion(args.motions[rows[r].motion]).theta.row(rows[r].index);

  const std::size_t n = rows.size();
  const std::size_t pairs = n * (n - 1) / 2;
  Progress progress("matrix " + std::string(metric_name(metric)), pairs);
  PairwiseOptions o;
  o.metric = metric;
  o.segments = args.segments;
  o.limits = args.limits;
  o.threads = resolve_threads(args.threads);
  o.progress = [&](std::size_t done, std::size_t) { progress.update(done); };
  auto t0 = std::chrono::steady_clock::now();
  Eigen::MatrixXd D = pairwise_distances(s, thetas, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();

  // D is symmetric, so its column-major storage is also its C-order layout.
  write_npy(args.out, Eigen::Map<const RowMatrixXd>(D.data(), D.rows(), D.cols()));
  if (!args.labels.empty()) {
    std::string tsv = "row\tfile\tindex\n";
    for (std::size_t r = 0; r < n; ++r)
      tsv += std::to_string(r) + "\t" + args.motions[rows[r].motion] + "\t" + std::to_string(rows[r].index) + "\n";
    write_file_atomic(args.labels, tsv);
  }
  Json out = {{"n", n},
              {"metric", metric_name(metric)},
              {"segments", args.segments},
              {"pairs", pairs},
              {"seconds", seconds},
              {"pairs_per_second", seconds > 0 ? static_cast<double>(pairs) / seconds : 0.0},
              {"threads", o.threads},
              {"out", args.out}};
  if (!args.labels.empty()) out["labels"] = args.labels;
  if (args.json) {
    print_json(out);
    return;
  }
  std::cout << "wrote " << n << "x" << n << " " << metric_name(metric) << " matrix to " << args.out << " ("
            << pairs << " pairs in " << seconds << " s, " << out["pairs_per_second"].get<double>()
            << " pairs/s, " << o.threads << " threads)\n";
}

}  // namespace

void add_matrix(CLI::App& app) {
  auto a = std::make_shared<MatrixArgs>();
  auto* cmd = app.add_subcommand("matrix", "Distance matrix over the frames of motions (.npy)");
  cmd->add_option("--asf", a->asf, "Reference ASF skeleton (default: the .asf beside the first motion)");
  cmd->add_option("motions", a->motions, "Motion files (.amc, .amc.gz)")->required();
  cmd->add_option("--metric", a->metric, "angle, position, spheres, geodesic-approx or geodesic")->required();
  add_segments_option(cmd, a->segments);
  cmd->add_option("--frames", a->frames, "Keep 0-based indices A <= i < B of each motion (A:B)");
  auto* fps = cmd->add_option("--fps", a->fps, "Down-sample to this rate (every source_fps/F-th frame)")
                  ->check(CLI::PositiveNumber);
  cmd->add_option("--stride", a->stride, "Keep every K-th frame")->check(CLI::PositiveNumber)->excludes(fps);
  cmd->add_option("--source-fps", a->source_fps, "Frame rate of AMC files (default 120)");
  cmd->add_option("--out", a->out, "Output matrix, float64 .npy")->required();
  cmd->add_option("--labels", a->labels, "Also write row,file,index of every row (.tsv)");
  cmd->add_flag("--limits", a->limits, "Geodesic inside the ASF joint limits");
  add_threads_option(cmd, a->threads);
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->callback([a] { run_matrix(*a); });
}

}  // namespace posegeo::cli
