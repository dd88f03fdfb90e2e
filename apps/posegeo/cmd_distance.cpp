// posegeo distance: every measure between two poses.
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/error.hpp"
#include "posegeo/geodesic.hpp"
#include "posegeo/measures.hpp"
#include "posegeo/pose_ref.hpp"

namespace posegeo::cli {

namespace {

struct DistanceArgs {
  std::string asf, a, b, metrics = "all";
  int segments = 10;
  double source_fps = 120;
  bool limits = false, json = false;
};

void run_distance(const DistanceArgs& args) {
  std::vector<Metric> metrics = parse_metric_list(args.metrics);
  if (args.segments < 1) throw UsageError("--segments must be at least 1");
  MotionSet set(args.asf, args.source_fps);
  const Skeleton& s = set.skeleton(parse_pose_ref(args.a).file);
  Eigen::VectorXd a = set.pose(args.a), b = set.pose(args.b);

  Json distances = Json::object();
  std::optional<GeodesicSummary> summary;
  for (Metric m : metrics) {
    double d;
    if (m == Metric::Geodesic) {
      GeodesicOptions o;
      o.segments = args.segments;
      o.limits = args.limits;
      Geodesic g = geodesic(s, a, b, o);
      summary = g.summary;
      d = g.summary.length;
    } else {
      d = distance(s, m, a, b, {args.segments, args.limits});
    }
    distances[std::string(metric_name(m))] = d;
  }
  Json out = {{"segments", args.segments}, {"limits", args.limits}, {"distances", distances}};
  if (summary) out["geodesic"] = summary_json(*summary);
  if (args.json) {
    print_json(out);
    return;
  }
  std::cout << std::setprecision(10);
  for (auto& [name, value] : distances.items()) std::cout << std::left << std::setw(16) << name << value << '\n';
  if (summary)
    std::cout << "geodesic: ratio " << summary->ratio << ", energy " << summary->energy << " (line "
              << summary->line_energy << "), " << summary->iterations << " iterations, "
              << summary->status << '\n';
}

}  // namespace

void add_distance(CLI::App& app) {
  auto a = std::make_shared<DistanceArgs>();
  auto* cmd = app.add_subcommand("distance", "Distances between two poses FILE@INDEX");
  cmd->add_option("--asf", a->asf, "Reference ASF skeleton (default: the .asf beside POSE_A's motion)");
  cmd->add_option("pose_a", a->a, "First pose, FILE@INDEX (0-based)")->required();
  cmd->add_option("pose_b", a->b, "Second pose, FILE@INDEX")->required();
  cmd->add_option("--metric", a->metrics,
                  "Comma list of angle,position,spheres,geodesic-approx,geodesic or all (default)");
  add_segments_option(cmd, a->segments);
  cmd->add_option("--source-fps", a->source_fps, "Frame rate of AMC files (default 120)");
  cmd->add_flag("--limits", a->limits, "Keep the geodesic inside the ASF joint limits");
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->callback([a] { run_distance(*a); });
}

}  // namespace posegeo::cli
