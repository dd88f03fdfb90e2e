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
  LoadArgs load;
  std::string a, b, metrics = "all";
  int segments = 10;
  double max_seconds = 0;
  double regularization = GeodesicOptions{}.regularization;
  bool limits = false, json = false;
};

void run_distance(const DistanceArgs& args) {
  std::vector<Metric> metrics = parse_metric_list(args.metrics);
  if (args.segments < 1) throw UsageError("--segments must be at least 1");
  MotionLoader loader = make_loader(args.load);
  const Skeleton& s = loader.model(parse_pose_ref(args.a).file);
  const Eigen::VectorXd a = loader.pose(args.a), b = loader.pose(args.b);
  MeasureOptions mo;
  mo.segments = args.segments;
  mo.limits = args.limits;
  mo.geodesic.max_seconds = args.max_seconds;
  mo.geodesic.regularization = args.regularization;
  // The pair in the direction every measure takes it (a matrix entry's bits).
  const bool forward = evaluated_from_first(a, b);

  Json distances = Json::object();
  std::optional<GeodesicSummary> summary;
  for (Metric m : metrics) {
    double d;
    if (m == Metric::Geodesic) {
      Geodesic g = forward ? geodesic(s, a, b, geodesic_options(mo)) : geodesic(s, b, a, geodesic_options(mo));
      summary = g.summary;
      d = g.summary.length;
    } else {
      d = distance(s, m, a, b, mo);
    }
    require_finite(d, "the " + std::string(metric_name(m)) + " distance", {s.source, args.a, args.b});
    distances[std::string(metric_name(m))] = d;
  }
  Json out = {{"segments", args.segments}, {"limits", args.limits}, {"distances", distances}};
  if (summary) {
    out["geodesic"] = summary_json(*summary);
    out["regularization"] = args.regularization;
  }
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
  add_load_options(cmd, a->load, "Reference model, .asf or .bvh (default: POSE_A's own)");
  cmd->add_option("pose_a", a->a, "First pose, FILE@INDEX (0-based; negative from the end)")->required();
  cmd->add_option("pose_b", a->b, "Second pose, FILE@INDEX")->required();
  cmd->add_option("--metric", a->metrics,
                  "Comma list of angle,position,spheres,geodesic-approx,geodesic or all (default). All "
                  "but geodesic take microseconds; the default includes the exact geodesic, a solve that "
                  "grows with dofs^2 x segments (milliseconds for CMU, minutes for 900 dofs; memory-checked, "
                  "docs/limits.md)");
  add_segments_option(cmd, a->segments);
  cmd->add_flag("--limits", a->limits, "Keep the geodesic inside the ASF joint limits");
  add_max_seconds_option(cmd, a->max_seconds);
  add_regularization_option(cmd, a->regularization);
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->callback([a] { run_distance(*a); });
}

}  // namespace posegeo::cli
