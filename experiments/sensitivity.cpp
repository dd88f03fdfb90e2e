// Beyond the paper: how much experiments 3 and 4 depend on which 10 + 10 trials
// are drawn. The same code on the selections of seeds S+1 … S+K.
#include <chrono>

#include "experiments.hpp"

namespace posegeo::experiments {

nlohmann::json run_seed_sensitivity(Context& ctx, int seeds) {
  const int k = ctx.options.quick ? 4 : 10;
  const std::vector<Metric> metrics{Metric::Angle, Metric::Position, Metric::Spheres, Metric::GeodesicApprox};
  std::map<Metric, std::vector<double>> seq, frame, clu, bal;
  std::vector<unsigned> used;
  nlohmann::json selections = nlohmann::json::array();
  int geo_better = 0, geo_same = 0, geo_worse = 0;
  for (int i = 1; i <= seeds; ++i) {
    const unsigned seed = ctx.options.seed + static_cast<unsigned>(i);
    const WalkRunSelection sel = select_walk_run(ctx.data->manifest(), seed, k, k);
    if (!sel.skipped.empty()) return skipped(sel.skipped);
    std::vector<int> rows = sel.walks, classes(sel.walks.size(), 0);
    rows.insert(rows.end(), sel.runs.begin(), sel.runs.end());
    classes.resize(rows.size(), 1);
    const FrameSet set = frame_set_at_fps(ctx, rows, classes, 12);
    const Matrices D = distance_matrices(ctx, set, metrics);
    const nlohmann::json c = run_classification(ctx, set, D);
    const nlohmann::json u = run_clustering(ctx, set, D);
    for (Metric m : metrics) {
      const std::string name(metric_name(m));
      seq[m].push_back(c[name]["sequence_accuracy"].get<double>());
      frame[m].push_back(c[name]["frame_accuracy"].get<double>());
      if (u[name]["mean_accuracy"].is_number()) {
        clu[m].push_back(u[name]["mean_accuracy"].get<double>());
        bal[m].push_back(u[name]["mean_balanced_accuracy"].get<double>());
      }
    }
    const double g = seq[Metric::GeodesicApprox].back(), a = seq[Metric::Angle].back();
    (g > a ? geo_better : g < a ? geo_worse : geo_same) += 1;
    used.push_back(seed);
    selections.push_back({{"seed", seed},
                          {"walk_trials", trial_ids(*ctx.data, sel.walks)},
                          {"run_trials", trial_ids(*ctx.data, sel.runs)}});
    ctx.say("  seed " + std::to_string(seed) + " done");
  }
  auto stats = [](const std::vector<double>& v) -> nlohmann::json {
    if (v.empty()) return nullptr;
    return {{"mean", mean(v)}, {"min", quantile(v, 0)}, {"max", quantile(v, 1)}, {"values", v}};
  };
  nlohmann::json out = {{"seeds", used},
                        {"selections", selections},
                        {"walk", k},
                        {"run", k},
                        {"sequence_accuracy_geodesic_vs_angle",
                         {{"higher", geo_better}, {"equal", geo_same}, {"lower", geo_worse}}}};
  for (Metric m : metrics)
    out[std::string(metric_name(m))] = {{"sequence_accuracy", stats(seq[m])},
                                        {"frame_accuracy", stats(frame[m])},
                                        {"clustering_mean_accuracy", stats(clu[m])},
                                        {"clustering_balanced_accuracy", stats(bal[m])}};
  return out;
}

}  // namespace posegeo::experiments
