// posegeo distance: every measure between two poses.
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "measure_args.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/measures/measures.hpp"
#include "posegeo/core/pose_ref.hpp"

namespace posegeo::cli {

namespace {

struct DistanceArgs {
  LoadArgs load;
  MeasureArgs measure;
  std::string a, b;
  bool json = false;
};

void run_distance(const DistanceArgs& args) {
  const std::vector<Metric> metrics = metric_list(args.measure);
  std::vector<MeasureSpec> specs;  // every option checked before any work
  for (Metric m : metrics) specs.push_back(measure_spec(args.measure, m));
  MotionLoader loader = make_loader(args.load);
  const Skeleton& s = loader.model(parse_pose_ref(args.a).file);
  const Eigen::VectorXd a = loader.pose(args.a), b = loader.pose(args.b);

  Json distances = Json::object();
  std::optional<GeodesicSummary> summary;
  for (const MeasureSpec& spec : specs) {
    const Metric m = spec.metric;
    // The library's report: the pair in the direction every measure takes it (a matrix entry's bits).
    DistanceReport r = distance_report(s, a, b, spec);
    if (r.geodesic) summary = std::move(r.geodesic);
    require_finite(r.value, "the " + std::string(metric_name(m)) + " distance", {s.source, args.a, args.b});
    distances[std::string(metric_name(m))] = r.value;
  }
  Json out = {{"segments", args.measure.segments}, {"limits", args.measure.limits}, {"distances", distances}};
  if (summary) {
    out["geodesic"] = summary_json(*summary);
    out["regularization"] = args.measure.regularization;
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
              << geodesic_status_name(summary->status) << '\n';
}

}  // namespace

void add_distance(CLI::App& app) {
  auto a = std::make_shared<DistanceArgs>();
  auto* cmd = app.add_subcommand("distance", "Distances between two poses FILE@INDEX");
  add_load_options(cmd, a->load, "Reference model, .asf or .bvh (default: POSE_A's own)");
  cmd->add_option("pose_a", a->a, "First pose, FILE@INDEX (0-based; negative from the end)")->required();
  cmd->add_option("pose_b", a->b, "Second pose, FILE@INDEX")->required();
  add_measure_options(cmd, a->measure, Metrics::List, "all",
                      "All but geodesic take microseconds; the default includes the exact geodesic, a solve that "
                      "grows with dofs^2 x segments (milliseconds for CMU, minutes for 900 dofs; memory-checked, "
                      "docs/limits.md)");
  add_json_option(cmd, a->json);
  cmd->callback([a] { run_distance(*a); });
}

}  // namespace posegeo::cli
