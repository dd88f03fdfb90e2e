#pragma once
// The shared measure flags (docs/cli.md, "Shared measure options"): --metric,
// --segments, --limits, --regularization, --max-seconds, each with one
// definition and one help text, parsed into the library's one MeasureSpec.
// Every command that measures adds them with add_measure_options.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "posegeo/measures/measures.hpp"

namespace posegeo::cli {

struct MeasureArgs {
  std::string metric;  // one name, or (where the command takes several) a comma list or "all"
  int segments = MeasureSpec{}.segments;
  bool limits = false;
  double regularization = GeodesicOptions{}.regularization;
  double max_seconds = 0;
};

enum class Metrics { One, List, None };

// Adds the flags. `metrics`: One (a command that measures one metric refuses a
// list, exit 2), List (a comma list or `all`), None (no --metric: the command
// is about the geodesic). `default_metric` empty: --metric is required;
// `metric_help` adds the command's own sentence (its default, what it costs).
void add_measure_options(CLI::App* cmd, MeasureArgs& args, Metrics metrics, const std::string& default_metric = {},
                         const std::string& metric_help = {});

// The one metric of a One command (UsageError for a list).
Metric one_metric(const MeasureArgs& args);
// The metrics of a List command.
std::vector<Metric> metric_list(const MeasureArgs& args);
// The specification of `metric` with the flags' options, checked (UsageError).
MeasureSpec measure_spec(const MeasureArgs& args, Metric metric);
// For the geodesic commands (no --metric).
inline MeasureSpec geodesic_spec(const MeasureArgs& args) { return measure_spec(args, Metric::Geodesic); }

}  // namespace posegeo::cli
