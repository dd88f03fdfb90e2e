// Experiment 1 (§3.1, fig. 3): how close the straight line in angle space comes to
// the geodesic. r = L(geodesic) / L(line), both with the same N segments.
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <tuple>

#include "experiments.hpp"
#include "ratio_common.hpp"
#include "posegeo/measures/geodesic.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/kinematics/kinematics.hpp"

namespace posegeo::experiments {
namespace {

constexpr int kGrid = 61;  // fig. 3a background: kGrid × kGrid evaluations of trace(JᵀJ)

// Fig. 3a: both curves projected onto the first two principal components of
// their sample points, over trace(JᵀJ) on that plane.
// `reg`: the regularised geodesic, drawn beside the bare one `geo`.
nlohmann::json fig3a_data(const Context& ctx, const Skeleton& s, const RowMatrixXd& line, const RowMatrixXd& geo,
                          const RowMatrixXd& reg, const std::string& trace_name) {
  const Eigen::Index n = line.rows() + geo.rows() + reg.rows();
  Eigen::MatrixXd P(n, line.cols());
  P << line, geo, reg;
  const Eigen::RowVectorXd centre = P.colwise().mean();
  const Eigen::MatrixXd X = P.rowwise() - centre;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinV);
  Eigen::MatrixXd V = svd.matrixV().leftCols(2);
  // A fixed sign: each component's largest entry is positive.
  for (int c = 0; c < 2; ++c) {
    Eigen::Index k;
    V.col(c).cwiseAbs().maxCoeff(&k);
    if (V(k, c) < 0) V.col(c) *= -1;
  }
  const Eigen::MatrixXd Y = X * V;  // n × 2
  const Eigen::VectorXd sv = svd.singularValues();
  const double total = sv.squaredNorm();

  Eigen::Vector2d lo = Y.colwise().minCoeff(), hi = Y.colwise().maxCoeff();
  for (int c = 0; c < 2; ++c) {
    const double pad = std::max(0.25 * (hi[c] - lo[c]), 1e-3);
    lo[c] -= pad;
    hi[c] += pad;
  }
  std::vector<double> gx(kGrid), gy(kGrid);
  for (int i = 0; i < kGrid; ++i) {
    gx[i] = lo[0] + (hi[0] - lo[0]) * i / (kGrid - 1);
    gy[i] = lo[1] + (hi[1] - lo[1]) * i / (kGrid - 1);
  }
  RowMatrixXd trace(kGrid, kGrid);  // rows: y, columns: x
#pragma omp parallel for schedule(static) num_threads(ctx.threads)
  for (int r = 0; r < kGrid; ++r)
    for (int c = 0; c < kGrid; ++c) {
      const Eigen::VectorXd theta = centre.transpose() + gx[c] * V.col(0) + gy[r] * V.col(1);
      trace(r, c) = metric_trace(s, theta);
    }
  write_npy(ctx.figures_data_dir + "/" + trace_name, trace);

  auto points = [&](Eigen::Index from, Eigen::Index count) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index i = from; i < from + count; ++i) a.push_back({Y(i, 0), Y(i, 1)});
    return a;
  };
  return {{"x", gx},
          {"y", gy},
          {"trace_npy", trace_name},
          {"line", points(0, line.rows())},
          {"geodesic", points(line.rows(), geo.rows())},
          {"geodesic_regularized", points(line.rows() + geo.rows(), reg.rows())},
          {"epsilon", GeodesicOptions{}.regularization},
          {"explained", {sv[0] * sv[0] / total, sv.size() > 1 ? sv[1] * sv[1] / total : 0.0}}};
}

}  // namespace

nlohmann::json run_ratio(Context& ctx) {
  DataSet& data = *ctx.data;
  std::vector<int> walks;
  for (int r : rows_with_label(data.manifest(), "walk"))
    if (data.entry(r).frames >= 2) walks.push_back(r);
  if (walks.empty()) return skipped("needs a walking trial (label walk) with at least 2 frames");

  std::mt19937 rng = make_stream(ctx.options.seed, kRatioStream);
  const int row = walks[uniform_below(rng, static_cast<std::uint32_t>(walks.size()))];
  data.load({row}, ctx.threads);
  const Motion& m = data.motion(row);
  const Skeleton& s = data.skeleton_of(row);
  if (m.frames() < 2) return skipped(data.entry(row).trial + " has fewer than 2 frames");

  const int pairs = ctx.options.quick ? 20 : 100;
  const std::vector<std::array<int, 2>> pair = draw_pairs(rng, m.frames(), pairs);
  ctx.say("  " + std::to_string(pairs) + " geodesics (N = " + std::to_string(kRatioSegments) + ") in " +
          data.entry(row).trial + ", with and without the regularisation");
  const std::vector<Geodesic> geo = solve_pairs(ctx, s, m, pair);
  GeodesicOptions bare_options;
  bare_options.regularization = 0;
  const std::vector<Geodesic> bare = solve_pairs(ctx, s, m, pair, bare_options);

  std::vector<double> ratios, lengths, line_lengths;
  int converged = 0, iterations_max = 0;
  nlohmann::json pairs_list = nlohmann::json::array();
  for (int k = 0; k < pairs; ++k) {
    ratios.push_back(geo[k].summary.ratio);
    lengths.push_back(geo[k].summary.length);
    line_lengths.push_back(geo[k].summary.line_length);
    converged += geo[k].summary.converged ? 1 : 0;
    iterations_max = std::max(iterations_max, geo[k].summary.iterations);
    pairs_list.push_back({pair[k][0], pair[k][1]});
  }
  const int pick = static_cast<int>(std::min_element(ratios.begin(), ratios.end()) - ratios.begin());
  int below_099 = 0;
  for (double r : ratios) below_099 += r < 0.99 ? 1 : 0;

  nlohmann::json out = {{"trial", data.entry(row).trial},
                        {"trials", {data.entry(row).trial}},
                        {"pairs", pairs},
                        {"segments", kRatioSegments},
                        {"min", *std::min_element(ratios.begin(), ratios.end())},
                        {"median", quantile(ratios, 0.5)},
                        {"max", *std::max_element(ratios.begin(), ratios.end())},
                        {"mean", mean(ratios)},
                        {"q05", quantile(ratios, 0.05)},
                        {"below_0_99", below_099},
                        {"converged", converged},
                        {"max_iterations_used", iterations_max},
                        {"median_line_length", quantile(line_lengths, 0.5)},
                        {"figure_pair", pair[pick]},
                        {"worst_pair_largest_turns", largest_turns(s, m, pair[pick], 4)},
                        {"frame_pairs", pairs_list},
                        {"ratios", ratios}};

  // Beyond the paper: how much r depends on the trial. A few other walking trials,
  // fewer pairs each, from the same stream.
  std::vector<int> others;
  for (int r : walks)
    if (r != row) others.push_back(r);
  others = choose_sorted(rng, others, std::min<int>(ctx.options.quick ? 2 : 8, static_cast<int>(others.size())));
  const int other_pairs = ctx.options.quick ? 5 : 25;
  if (!others.empty()) {
    ctx.say("  " + std::to_string(others.size() * other_pairs) + " more in " + std::to_string(others.size()) +
            " other walking trials");
    data.load(others, ctx.threads);
  }
  nlohmann::json other = nlohmann::json::array();
  std::vector<double> other_min;
  for (int r : others) {
    const Motion& mo = data.motion(r);
    if (mo.frames() < 2) continue;
    const Skeleton& so = data.skeleton_of(r);
    const std::vector<std::array<int, 2>> po = draw_pairs(rng, mo.frames(), other_pairs);
    const std::vector<Geodesic> go = solve_pairs(ctx, so, mo, po);
    std::vector<double> ro;
    for (const Geodesic& g : go) ro.push_back(g.summary.ratio);
    const int worst = static_cast<int>(std::min_element(ro.begin(), ro.end()) - ro.begin());
    other_min.push_back(ro[worst]);
    other.push_back({{"trial", data.entry(r).trial},
                     {"pairs", other_pairs},
                     {"min", ro[worst]},
                     {"median", quantile(ro, 0.5)},
                     {"worst_pair", po[worst]},
                     {"worst_pair_largest_turns", largest_turns(so, mo, po[worst], 3)}});
  }
  out["other_trials"] = other;
  out["trials"] = trial_ids(data, [&] {
    std::vector<int> all{row};
    all.insert(all.end(), others.begin(), others.end());
    return all;
  }());

  // Fig. 3a: the first pair drawn (the paper shows a random pair); and the worst.
  for (const auto& [k, name, which] : {std::tuple<int, const char*, const char*>{0, "fig3a", "first pair drawn"},
                                       {pick, "fig3a_worst", "pair with the smallest r"}}) {
    const RowMatrixXd line = straight_line(m.theta.row(pair[k][0]).transpose(), m.theta.row(pair[k][1]).transpose(),
                                           kRatioSegments);
    nlohmann::json f = fig3a_data(ctx, s, line, bare[k].curve, geo[k].curve, std::string(name) + "_trace.npy");
    f["trial"] = data.entry(row).trial;
    f["pair"] = pair[k];
    f["ratio"] = ratios[k];
    f["which"] = which;
    write_figure_data(ctx, std::string(name) + ".json", f);
  }
  write_figure_data(ctx, "fig3b.json",
                    {{"trial", data.entry(row).trial}, {"segments", kRatioSegments}, {"ratios", ratios}});

  // Why r differs from the paper's: every walking trial, solver effort, held dofs.
  out.update(ratio_per_trial(ctx, row, ratios, pairs));
  ctx.say("  the same pairs by gradient descent (5 to 200 iterations)");
  out["solver_effort"] = ratio_solver_effort(ctx, s, m, pair, ratios);
  write_figure_data(ctx, "solver_effort.json",
                    {{"effort", out["solver_effort"]}, {"trial", data.entry(row).trial}, {"pairs", pairs}});
  out["held_dofs"] = ratio_held_dofs(s, m, pair, geo);
  out["first_pair"] = pair[0];
  out["geodesic_regularization"] = regularization_effect(s, m, pair, bare, geo);
  return out;
}

}  // namespace posegeo::experiments
