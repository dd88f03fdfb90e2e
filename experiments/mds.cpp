// Experiment 2 (§3.2, fig. 4): classical MDS under the angle measure and the
// geodesic approximation.
#include <algorithm>
#include <cmath>

#include "posegeo/dataset/frame_selection.hpp"
#include "experiments.hpp"
#include "posegeo/learn/mds.hpp"
#include "posegeo/learn/silhouette.hpp"
#include "posegeo/measures/pairwise.hpp"
#include "posegeo/stats/mann_whitney.hpp"

namespace posegeo::experiments {
namespace {

const std::vector<Metric> kMetrics{Metric::Angle, Metric::GeodesicApprox};

Eigen::MatrixXd euclidean_distances(const Eigen::MatrixXd& X) {
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd D(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) D(i, j) = (X.row(i) - X.row(j)).norm();
  return D;
}

// Two-sided exact sign test: P(|K − n/2| ≥ |k − n/2|), K ~ Binomial(n, 1/2).
double sign_test_p(int k, int n) {
  if (n == 0) return 1.0;
  const int tail = std::min(k, n - k);
  double p = 0;
  for (int i = 0; i <= tail; ++i)
    p += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2 * p);
}

// Centre of the fullest of 20 equal bins on [0, 1] (the first on ties): where the
// histogram of fig. 4c peaks, the paper's "mode".
double histogram_mode(const std::vector<double>& v) {
  int count[20] = {0};
  for (double x : v) ++count[std::clamp(static_cast<int>(x * 20), 0, 19)];
  const int best = static_cast<int>(std::max_element(count, count + 20) - count);
  return (best + 0.5) / 20;
}

nlohmann::json summary(const std::vector<double>& v) {
  return {{"median", quantile(v, 0.5)}, {"q1", quantile(v, 0.25)}, {"q3", quantile(v, 0.75)},
          {"mean", mean(v)},            {"histogram_mode", histogram_mode(v)}, {"values", v}};
}

}  // namespace

nlohmann::json run_mds_two_persons(Context& ctx) {
  const TwoPersonsSelection sel = select_two_persons(ctx.data->manifest(), ctx.options.seed);
  if (!sel.skipped.empty()) return skipped(sel.skipped);
  const int stride = ctx.options.quick ? 8 : 4;
  const FrameSet set = frame_set_with_stride(ctx, sel.rows, {0, 1}, stride);
  const std::vector<int> labels = set.frame_classes();
  const Matrices D = distance_matrices(ctx, set, kMetrics);

  const DataSet& data = *ctx.data;
  nlohmann::json out = {{"persons", {data.entry(sel.rows[0]).subject, data.entry(sel.rows[1]).subject}},
                        {"trials", trial_ids(data, sel.rows)},
                        {"stride", stride},
                        {"fps", data.entry(sel.rows[0]).fps / stride},
                        {"frames", {set.begin[1], set.begin[2] - set.begin[1]}},
                        {"skeleton", ctx.reference_asf}};
  nlohmann::json fig = {{"persons", out["persons"]}, {"trials", out["trials"]}, {"labels", labels}};
  for (Metric m : kMetrics) {
    const std::string name(metric_name(m));
    const MdsResult mds = classical_mds(D.at(m), 2);
    const double s_full = silhouette_score(D.at(m), labels);
    const double s_2d = silhouette_score(euclidean_distances(mds.coordinates), labels);
    out[name] = {{"person_silhouette", s_full},
                 {"person_silhouette_2d", s_2d},
                 {"first_component_share", mds.first_component_share}};
    nlohmann::json coords = nlohmann::json::array();
    for (Eigen::Index i = 0; i < mds.coordinates.rows(); ++i)
      coords.push_back({mds.coordinates(i, 0), mds.coordinates.cols() > 1 ? mds.coordinates(i, 1) : 0.0});
    fig[name] = {{"coordinates", coords}, {"person_silhouette", s_full}};
  }
  write_figure_data(ctx, "fig4ab.json", fig);
  return out;
}

nlohmann::json run_mds_first_component(Context& ctx) {
  DataSet& data = *ctx.data;
  std::vector<int> rows;
  for (int r = 0; r < data.size(); ++r)
    if (data.entry(r).frames >= 3) rows.push_back(r);
  if (rows.size() < 2) return skipped("needs at least 2 trials with 3 or more frames");
  if (ctx.options.quick) {
    std::mt19937 rng = make_stream(ctx.options.seed, kFirstComponentStream);
    rows = choose_sorted(rng, rows, std::min<int>(24, static_cast<int>(rows.size())));
  }
  const int max_frames = ctx.options.quick ? 60 : 200;
  data.load(rows, ctx.threads);
  ctx.say("  " + std::to_string(rows.size()) + " trials, at most " + std::to_string(max_frames) +
          " frames each");

  const int n = static_cast<int>(rows.size());
  std::vector<double> share_angle(n), share_geo(n);
  std::vector<int> used_frames(n);
  // One trial per thread; each trial's matrices on one thread (the same bits for
  // any thread count).
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
  for (int t = 0; t < n; ++t) {
    const Motion& m = data.motion(rows[t]);
    const int stride = (m.frames() + max_frames - 1) / max_frames;
    FrameSelection every;
    every.stride = stride;
    const std::vector<int> idx = every.apply(m.frames(), m.fps, data.entry(rows[t]).file);
    RowMatrixXd theta(static_cast<Eigen::Index>(idx.size()), m.dofs());
    for (std::size_t i = 0; i < idx.size(); ++i) theta.row(i) = m.theta.row(idx[i]);
    used_frames[t] = static_cast<int>(idx.size());
    const Skeleton& s = data.skeleton_of_loaded(rows[t]);
    PairwiseOptions p = ctx.pairwise(Metric::Angle);
    p.threads = 1;
    share_angle[t] = first_component_share(pairwise_distances(s, theta, p));
    p.metric = Metric::GeodesicApprox;
    share_geo[t] = first_component_share(pairwise_distances(s, theta, p));
  }

  std::vector<double> a, g;
  std::vector<int> kept;
  std::vector<std::string> degenerate;
  int geo_larger = 0;
  for (int t = 0; t < n; ++t) {
    if (!std::isfinite(share_angle[t]) || !std::isfinite(share_geo[t])) {
      degenerate.push_back(data.entry(rows[t]).trial);
      continue;
    }
    kept.push_back(rows[t]);
    a.push_back(share_angle[t]);
    g.push_back(share_geo[t]);
    geo_larger += share_geo[t] > share_angle[t] ? 1 : 0;
  }
  if (a.size() < 2) return skipped("fewer than 2 trials with a non-degenerate distance matrix");
  const MannWhitneyResult mw = mann_whitney_u(a, g);
  std::vector<int> frames_used;
  for (int t = 0; t < n; ++t)
    if (std::isfinite(share_angle[t]) && std::isfinite(share_geo[t])) frames_used.push_back(used_frames[t]);

  nlohmann::json out = {{"sequences", static_cast<int>(a.size())},
                        {"max_frames", max_frames},
                        {"trials", trial_ids(data, kept)},
                        {"frames_used", frames_used},
                        {"angle", summary(a)},
                        {"geodesic-approx", summary(g)},
                        {"mann_whitney_p", mw.p},
                        {"mann_whitney_u", mw.u},
                        {"mann_whitney_z", mw.z},
                        {"mann_whitney_exact", mw.exact},
                        {"geodesic_larger", geo_larger},
                        {"sign_test_p", sign_test_p(geo_larger, static_cast<int>(a.size()))}};
  if (!degenerate.empty()) out["degenerate_trials"] = degenerate;
  write_figure_data(ctx, "fig4c.json", {{"angle", a}, {"geodesic-approx", g}, {"mann_whitney_p", mw.p}});
  return out;
}

}  // namespace posegeo::experiments
