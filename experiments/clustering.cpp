// Experiment 4 (§3.4): unsupervised walk/run separation. For every (walk, run)
// pair of trials, medoid-shift (Gaussian kernel) on the frames of the two, with
// the bandwidth searched so that exactly two clusters result; the score is the
// share of frames in the right cluster under the best matching of clusters to
// classes. Tasks where no bandwidth gives two clusters are counted, not scored.
#include <optional>
#include <tuple>
#include <utility>

#include "cluster_scores.hpp"
#include "experiments.hpp"
#include "posegeo/learn/cluster_accuracy.hpp"
#include "posegeo/learn/medoid_shift.hpp"

namespace posegeo::experiments {

nlohmann::json run_clustering(const Context& ctx, const FrameSet& set, const Matrices& D) {
  const std::vector<std::array<int, 2>> tasks = walk_run_tasks(set);
  const int n = static_cast<int>(tasks.size());

  std::vector<std::vector<int>> index(n), classes(n);
  std::vector<double> baseline(n);
  nlohmann::json task_list = nlohmann::json::array();
  for (int k = 0; k < n; ++k) {
    for (int side = 0; side < 2; ++side)
      for (int f : set.frames_of(tasks[k][side])) {
        index[k].push_back(f);
        classes[k].push_back(side);
      }
    // All frames in one cluster: the share of the larger trial.
    baseline[k] = cluster_accuracy(std::vector<int>(index[k].size(), 0), classes[k]);
    task_list.push_back({ctx.data->entry(set.rows[tasks[k][0]]).trial,
                         ctx.data->entry(set.rows[tasks[k][1]]).trial});
  }

  nlohmann::json out = {{"tasks", n},
                        {"task_trials", task_list},
                        {"bandwidth_rule", "bandwidth_for_clusters(D, 2): searched until exactly 2 clusters"},
                        {"baseline", {{"rule", "all frames in one cluster"}, {"mean_accuracy", mean(baseline)},
                                      {"accuracies", baseline}}}};
  for (const auto& entry : D) {
    // Named references, not a structured binding: OpenMP's outlined loop body must
    // capture M, which clang 14 cannot do for a binding.
    const auto& metric = entry.first;
    const auto& M = entry.second;
    std::vector<std::optional<double>> acc(n), bandwidth(n), balanced(n), smaller(n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
    for (int k = 0; k < n; ++k) {
      const std::optional<BandwidthSearch> search = bandwidth_for_clusters(submatrix(M, index[k]), 2);
      if (search && search->result.clusters == 2) {
        acc[k] = cluster_accuracy(search->result.labels, classes[k]);
        bandwidth[k] = search->bandwidth;
        std::tie(balanced[k], smaller[k]) = balanced_accuracy(search->result.labels, classes[k]);
      }
    }
    std::vector<double> scored, base_same, bal, small;
    nlohmann::json accuracies = nlohmann::json::array(), bandwidths = nlohmann::json::array();
    for (int k = 0; k < n; ++k) {
      accuracies.push_back(acc[k] ? nlohmann::json(*acc[k]) : nlohmann::json(nullptr));
      bandwidths.push_back(bandwidth[k] ? nlohmann::json(*bandwidth[k]) : nlohmann::json(nullptr));
      if (acc[k]) {
        scored.push_back(*acc[k]);
        base_same.push_back(baseline[k]);
        bal.push_back(*balanced[k]);
        small.push_back(*smaller[k]);
      }
    }
    nlohmann::json r = {{"tasks_with_two_clusters", static_cast<int>(scored.size())},
                        {"tasks_without_two_clusters", n - static_cast<int>(scored.size())},
                        {"accuracies", accuracies},
                        {"bandwidths", bandwidths}};
    if (!scored.empty()) {
      r["mean_accuracy"] = mean(scored);
      r["median_accuracy"] = quantile(scored, 0.5);
      r["baseline_same_tasks"] = mean(base_same);
      r["mean_balanced_accuracy"] = mean(bal);
      r["mean_smaller_cluster_share"] = mean(small);
      r["median_smaller_cluster_share"] = quantile(small, 0.5);
    } else {
      r["mean_accuracy"] = nullptr;
    }
    out[std::string(metric_name(metric))] = r;
  }
  return out;
}

}  // namespace posegeo::experiments
