#include "measure_args.hpp"

#include "common.hpp"
#include "posegeo/core/error.hpp"

namespace posegeo::cli {

void add_measure_options(CLI::App* cmd, MeasureArgs& args, Metrics metrics, const std::string& default_metric,
                         const std::string& metric_help) {
  args.metric = default_metric;
  if (metrics != Metrics::None) {
    // The names come from the table of measures (metric_table.hpp).
    std::string help = metrics == Metrics::One ? "The measure: " + metric_names_text()
                                               : "Measures: a comma list of " + metric_names_text() + ", or all";
    if (!default_metric.empty()) help += " (default " + default_metric + ")";
    if (!metric_help.empty()) help += ". " + metric_help;
    auto* opt = cmd->add_option("--metric", args.metric, help);
    if (default_metric.empty()) opt->required();
  }
  add_segments_option(cmd, args.segments);
  cmd->add_flag("--limits", args.limits, "Geodesic: keep the interior points inside the ASF joint limits");
  add_regularization_option(cmd, args.regularization);
  add_max_seconds_option(cmd, args.max_seconds);
}

Metric one_metric(const MeasureArgs& args) {
  if (args.metric.find(',') != std::string::npos || args.metric == "all")
    throw UsageError("--metric " + args.metric + ": this command measures one metric, not a list");
  return parse_metric(args.metric);
}

std::vector<Metric> metric_list(const MeasureArgs& args) { return parse_metric_list(args.metric); }

MeasureSpec measure_spec(const MeasureArgs& args, Metric metric) {
  MeasureSpec spec;
  spec.metric = metric;
  spec.segments = args.segments;
  spec.limits = args.limits;
  spec.geodesic.regularization = args.regularization;
  spec.geodesic.max_seconds = args.max_seconds;
  check_measure_spec(spec);
  return spec;
}

}  // namespace posegeo::cli
