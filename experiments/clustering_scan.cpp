// §3.4 measured further (experiments.hpp, run_clustering_analyses): for every
// (walk, run) task and every measure whose matrix is given,
//  - the whole range of bandwidths that give two clusters, scanned on a grid;
//  - the same tasks with equal class sizes (the longer trial cut to the shorter's
//    first frames), where putting all frames in one cluster scores 50 %;
//  - the angle measure without the extremity dofs (clustering_scan.hpp);
//  - what the two clusters follow: the gait phase (which thigh is further
//    forward, lfemur.rx > rfemur.rx) beside walk/run.
#include "clustering_scan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cluster_scores.hpp"
#include "experiments.hpp"
#include "posegeo/learn/cluster_accuracy.hpp"
#include "posegeo/measures/pairwise.hpp"

namespace posegeo::experiments {

TwoClusterRange two_cluster_range(const Eigen::MatrixXd& D, double inside, int points, int steps) {
  const Eigen::Index n = D.rows();
  double d_min = std::numeric_limits<double>::infinity(), d_max = 0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (i != j && D(i, j) > 0) d_min = std::min(d_min, D(i, j)), d_max = std::max(d_max, D(i, j));
  auto count = [&](double h) { return medoid_shift(D, h).clusters; };
  // Bisection in log h between a (pred false) and b (pred true): the smallest h
  // where pred holds, to a factor exp(log(b/a) / 2^steps).
  auto bisect = [&](double a, double b, auto pred) {
    for (int s = 0; s < steps; ++s) {
      const double mid = std::sqrt(a * b);
      if (!(mid > a && mid < b)) break;
      (pred(mid) ? b : a) = mid;
    }
    return std::make_pair(a, b);
  };
  TwoClusterRange r;
  // Below: the bandwidth_for_clusters lower bracket (every distinct point its own mode).
  const double lo = d_min / std::sqrt(2.0 * std::log(static_cast<double>(n)) + 20.0);
  r.low = count(lo) > 2 ? bisect(lo, inside, [&](double h) { return count(h) <= 2; }).second : lo;
  // Above: doubled until one cluster (all kernel weights → 1 as h grows).
  double hi = 4.0 * d_max;
  for (int i = 0; i < 64 && count(hi) > 1; ++i) hi *= 2.0;
  r.high = count(hi) == 1 ? bisect(inside, hi, [&](double h) { return count(h) < 2; }).first : hi;
  for (int p = 0; p < points; ++p) {
    const double t = points > 1 ? static_cast<double>(p) / (points - 1) : 0.5;
    const double h = std::exp(std::log(r.low) + t * (std::log(r.high) - std::log(r.low)));
    r.bandwidths.push_back(h);
    MedoidShiftResult m = medoid_shift(D, h);
    r.at.push_back(m.clusters == 2 ? std::optional<MedoidShiftResult>(std::move(m)) : std::nullopt);
  }
  return r;
}

std::vector<int> extremity_dofs(const Skeleton& s) {
  static const char* ends[] = {"wrist", "hand", "fingers", "thumb", "toes"};
  std::vector<int> dofs;
  for (const Bone& b : s.bones) {
    const std::string side_less = b.name.size() > 1 && (b.name[0] == 'l' || b.name[0] == 'r') ? b.name.substr(1) : "";
    bool end = false;
    for (const char* e : ends) end |= side_less == e;
    if (end)
      for (std::size_t k = 0; k < b.dofs.size(); ++k) dofs.push_back(b.dof_offset + static_cast<int>(k));
  }
  std::sort(dofs.begin(), dofs.end());
  return dofs;
}

namespace {

constexpr int kGridPoints = 17;

// One task under one measure.
struct TaskResult {
  bool scored = false;
  double accuracy = 0, balanced = 0;             // first bandwidth found (the §3.4 rule)
  double phase = 0, phase_balanced = 0, phase_baseline = 0;
  double low = 0, high = 0;
  std::vector<std::optional<double>> grid;       // accuracy at each grid bandwidth
  std::vector<double> bandwidths;
  bool eq_scored = false;
  double eq_accuracy = 0, eq_balanced = 0, eq_min = 0, eq_max = 0;
};

std::pair<double, double> min_max(const std::vector<std::optional<double>>& v) {
  double lo = 2, hi = -1;
  for (const auto& x : v)
    if (x) lo = std::min(lo, *x), hi = std::max(hi, *x);
  return {lo, hi};
}

TaskResult analyse_task(const Eigen::MatrixXd& M, const std::vector<int>& index, const std::vector<int>& classes,
                        const std::vector<int>& phase, const std::vector<int>& eq_index,
                        const std::vector<int>& eq_classes) {
  TaskResult t;
  const Eigen::MatrixXd S = submatrix(M, index);
  const auto search = bandwidth_for_clusters(S, 2);
  if (search && search->result.clusters == 2) {
    t.scored = true;
    const std::vector<int>& labels = search->result.labels;
    t.accuracy = cluster_accuracy(labels, classes);
    t.balanced = balanced_accuracy(labels, classes).first;
    if (!phase.empty()) {
      t.phase = cluster_accuracy(labels, phase);
      t.phase_balanced = balanced_accuracy(labels, phase).first;
      t.phase_baseline = cluster_accuracy(std::vector<int>(phase.size(), 0), phase);
    }
    const TwoClusterRange range = two_cluster_range(S, search->bandwidth, kGridPoints);
    t.low = range.low;
    t.high = range.high;
    t.bandwidths = range.bandwidths;
    for (const auto& r : range.at)
      t.grid.push_back(r ? std::optional<double>(cluster_accuracy(r->labels, classes)) : std::nullopt);
  }
  const Eigen::MatrixXd E = submatrix(M, eq_index);
  const auto eq = bandwidth_for_clusters(E, 2);
  if (eq && eq->result.clusters == 2) {
    t.eq_scored = true;
    t.eq_accuracy = cluster_accuracy(eq->result.labels, eq_classes);
    t.eq_balanced = balanced_accuracy(eq->result.labels, eq_classes).first;
    const TwoClusterRange range = two_cluster_range(E, eq->bandwidth, kGridPoints);
    std::vector<std::optional<double>> g;
    for (const auto& r : range.at)
      g.push_back(r ? std::optional<double>(cluster_accuracy(r->labels, eq_classes)) : std::nullopt);
    std::tie(t.eq_min, t.eq_max) = min_max(g);
  }
  return t;
}

}  // namespace

nlohmann::json run_clustering_analyses(const Context& ctx, const FrameSet& set, const Matrices& D,
                                       const std::string& figure_name) {
  const Skeleton& s = *ctx.reference;
  const std::vector<std::array<int, 2>> tasks = walk_run_tasks(set);
  const int n = static_cast<int>(tasks.size());

  // Gait phase per frame: which thigh is further forward.
  const std::vector<std::string> names = s.dof_names();
  const auto left = std::find(names.begin(), names.end(), "lfemur.rx"), right = std::find(names.begin(), names.end(), "rfemur.rx");
  const bool has_phase = left != names.end() && right != names.end();
  std::vector<int> frame_phase(set.frames(), 0);
  if (has_phase)
    for (int i = 0; i < set.frames(); ++i)
      frame_phase[i] = set.theta(i, left - names.begin()) > set.theta(i, right - names.begin()) ? 1 : 0;

  std::vector<std::vector<int>> index(n), classes(n), phase(n), eq_index(n), eq_classes(n);
  for (int k = 0; k < n; ++k) {
    const std::vector<int> w = set.frames_of(tasks[k][0]), r = set.frames_of(tasks[k][1]);
    const std::size_t m = std::min(w.size(), r.size());
    for (int side = 0; side < 2; ++side) {
      const std::vector<int>& f = side == 0 ? w : r;
      for (std::size_t i = 0; i < f.size(); ++i) {
        index[k].push_back(f[i]);
        classes[k].push_back(side);
        if (has_phase) phase[k].push_back(frame_phase[f[i]]);
        if (i < m) eq_index[k].push_back(f[i]), eq_classes[k].push_back(side);
      }
    }
  }

  // The measures given, and angle without the extremity dofs (zeroed columns: the
  // angle distance over the other dofs).
  const std::vector<int> ext = extremity_dofs(s);
  std::vector<std::pair<std::string, const Eigen::MatrixXd*>> measures;
  for (const auto& [m, M] : D) measures.push_back({std::string(metric_name(m)), &M});
  Eigen::MatrixXd without;
  double ext_share = std::nan("");
  if (!ext.empty()) {
    RowMatrixXd theta = set.theta;
    for (int d : ext) theta.col(d).setZero();
    without = pairwise_distances(s, theta, ctx.pairwise(Metric::Angle));
    measures.push_back({"angle-without-extremities", &without});
    if (D.count(Metric::Angle)) {
      const Eigen::MatrixXd& A = D.at(Metric::Angle);
      ext_share = (A.array().square() - without.array().square()).sum() / A.array().square().sum();
    }
  }

  nlohmann::json scan = nlohmann::json::object(), equal = nlohmann::json::object(), phases = nlohmann::json::object(),
                 details = nlohmann::json::object(), fig = {{"tasks", n}, {"grid_points", kGridPoints}};
  for (const auto& [name, Mp] : measures) {
    const Eigen::MatrixXd& M = *Mp;
    std::vector<TaskResult> res(n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
    for (int k = 0; k < n; ++k) res[k] = analyse_task(M, index[k], classes[k], phase[k], eq_index[k], eq_classes[k]);

    std::vector<double> acc, bal, mins, maxs, means, ph, ph_bal, ph_base, ratio, lows, highs, eq, eq_bal, eq_min, eq_max;
    std::vector<std::vector<double>> by_point(kGridPoints);
    int off_grid = 0;
    nlohmann::json fig_tasks = nlohmann::json::array();
    for (const TaskResult& t : res) {
      if (t.eq_scored) eq.push_back(t.eq_accuracy), eq_bal.push_back(t.eq_balanced), eq_min.push_back(t.eq_min),
          eq_max.push_back(t.eq_max);
      if (!t.scored) continue;
      acc.push_back(t.accuracy);
      bal.push_back(t.balanced);
      ph.push_back(t.phase);
      ph_bal.push_back(t.phase_balanced);
      ph_base.push_back(t.phase_baseline);
      const auto [lo, hi] = min_max(t.grid);
      if (hi >= 0) mins.push_back(lo), maxs.push_back(hi);
      std::vector<double> scored;
      nlohmann::json g = nlohmann::json::array();
      for (int p = 0; p < kGridPoints; ++p) {
        if (t.grid[p]) scored.push_back(*t.grid[p]), by_point[p].push_back(*t.grid[p]);
        else ++off_grid;
        g.push_back(t.grid[p] ? nlohmann::json(*t.grid[p]) : nlohmann::json(nullptr));
      }
      if (!scored.empty()) means.push_back(mean(scored));
      ratio.push_back(t.high / t.low);
      lows.push_back(t.low);
      highs.push_back(t.high);
      fig_tasks.push_back({{"bandwidths", t.bandwidths}, {"accuracies", g}});
    }
    std::vector<double> mean_by_point;
    for (const auto& v : by_point) mean_by_point.push_back(mean(v));
    auto or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    scan[name] = {{"min", or_null(mean(mins))},
                  {"max", or_null(mean(maxs))},
                  {"mean", or_null(mean(means))},
                  {"first_found", or_null(mean(acc))},
                  {"low_end", or_null(mean_by_point.front())},
                  {"high_end", or_null(mean_by_point.back())},
                  {"best_task_max", or_null(quantile(maxs, 1))},
                  {"tasks", static_cast<int>(acc.size())},
                  {"grid_points_without_two_clusters", off_grid},
                  {"median_low", or_null(quantile(lows, 0.5))},
                  {"median_high", or_null(quantile(highs, 0.5))},
                  {"median_high_over_low", or_null(quantile(ratio, 0.5))}};
    equal[name] = or_null(mean(eq));
    phases[name] = has_phase ? or_null(mean(ph)) : nlohmann::json(nullptr);
    details[name] = {{"equal_length", {{"mean_accuracy", or_null(mean(eq))},
                                       {"mean_balanced_accuracy", or_null(mean(eq_bal))},
                                       {"scan_min", or_null(mean(eq_min))},
                                       {"scan_max", or_null(mean(eq_max))},
                                       {"tasks_with_two_clusters", static_cast<int>(eq.size())}}},
                     {"phase", {{"share", has_phase ? or_null(mean(ph)) : nlohmann::json(nullptr)},
                                {"balanced", has_phase ? or_null(mean(ph_bal)) : nlohmann::json(nullptr)},
                                {"baseline", has_phase ? or_null(mean(ph_base)) : nlohmann::json(nullptr)}}},
                     {"walk_run", {{"share", or_null(mean(acc))}, {"balanced", or_null(mean(bal))}}}};
    fig[name] = {{"tasks", fig_tasks}, {"mean_by_position", mean_by_point}, {"first_found", or_null(mean(acc))}};
  }
  nlohmann::json without_ext = {{"angle", scan.contains("angle-without-extremities")
                                              ? scan["angle-without-extremities"]["first_found"]
                                              : nlohmann::json(nullptr)}};
  std::vector<std::string> ext_names;
  for (int d : ext) ext_names.push_back(names[d]);
  int equal_frames = 0;
  for (const auto& e : eq_index) equal_frames += static_cast<int>(e.size());
  // The one-cluster baseline over every task (the scan figure's reference line).
  std::vector<double> one_cluster;
  for (const auto& c : classes) one_cluster.push_back(cluster_accuracy(std::vector<int>(c.size(), 0), c));
  fig["baseline"] = mean(one_cluster);
  write_figure_data(ctx, figure_name, fig);
  // What the clusters follow: walk/run against the gait phase, per measure.
  nlohmann::json follows = {{"tasks", n}, {"walk_run", nlohmann::json::object()}, {"phase", phases},
                            {"walk_run_baseline", mean(one_cluster)}, {"phase_baseline", nullptr}};
  std::vector<double> phase_base;
  for (const auto& [name, d] : details.items()) {
    follows["walk_run"][name] = d["walk_run"]["share"];
    if (d["phase"]["baseline"].is_number()) phase_base.push_back(d["phase"]["baseline"].get<double>());
  }
  if (!phase_base.empty()) follows["phase_baseline"] = mean(phase_base);
  std::string follows_name = figure_name;
  if (follows_name.rfind("clustering_scan", 0) == 0) follows_name.replace(0, 15, "clustering_follows");
  write_figure_data(ctx, follows_name, follows);
  return {{"bandwidth_scan", scan},
          {"equal_length", equal},
          {"phase_agreement", phases},
          {"without_extremities", without_ext},
          {"analyses",
           {{"grid_points", kGridPoints},
            {"scan_rule", "per task: the bandwidths giving two clusters lie between `low` (just below it more than two) "
                          "and `high` (just above it one), found by bisection in log h; medoid-shift at " +
                              std::to_string(kGridPoints) +
                              " log-spaced bandwidths from low to high; per task the worst and best accuracy over "
                              "the grid points with two clusters, then the mean over tasks"},
            {"equal_length_rule", "each task's longer trial cut to its first frames, as many as the shorter has"},
            {"equal_length_mean_frames_per_class", n ? 0.5 * equal_frames / n : 0.0},
            {"phase_rule", has_phase ? "phase = lfemur.rx > rfemur.rx (which thigh is further forward); agreement of "
                                       "the first-found two clusters with it under the better matching"
                                     : "no lfemur.rx / rfemur.rx in the reference skeleton"},
            {"extremity_dofs", ext_names},
            {"extremity_share_of_squared_angle_distance", std::isfinite(ext_share) ? nlohmann::json(ext_share)
                                                                                   : nlohmann::json(nullptr)},
            {"measures", details}}}};
}

}  // namespace posegeo::experiments
