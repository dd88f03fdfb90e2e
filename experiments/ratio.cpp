// Experiment 1 (§3.1, fig. 3): how close the straight line in angle space comes to
// the geodesic. r = L(geodesic) / L(line), both with the same N segments.
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>

#include "experiments.hpp"
#include "posegeo/geodesic.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/kinematics.hpp"

namespace posegeo::experiments {
namespace {

constexpr int kSegments = 10;
constexpr int kGrid = 61;  // fig. 3a background: kGrid × kGrid evaluations of trace(JᵀJ)

// Fig. 3a: both curves projected onto the first two principal components of
// their sample points, over trace(JᵀJ) on that plane.
nlohmann::json fig3a_data(const Context& ctx, const Skeleton& s, const RowMatrixXd& line,
                          const RowMatrixXd& geo) {
  const Eigen::Index n = line.rows() + geo.rows();
  Eigen::MatrixXd P(n, line.cols());
  P << line, geo;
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
  write_npy(ctx.figures_data_dir + "/fig3a_trace.npy", trace);

  auto points = [&](Eigen::Index from, Eigen::Index count) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index i = from; i < from + count; ++i) a.push_back({Y(i, 0), Y(i, 1)});
    return a;
  };
  return {{"x", gx},
          {"y", gy},
          {"trace_npy", "fig3a_trace.npy"},
          {"line", points(0, line.rows())},
          {"geodesic", points(line.rows(), geo.rows())},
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
  std::vector<std::array<int, 2>> pair(pairs);
  for (auto& p : pair) {
    p[0] = static_cast<int>(uniform_below(rng, m.frames()));
    p[1] = static_cast<int>(uniform_below(rng, m.frames() - 1));
    if (p[1] >= p[0]) ++p[1];  // two different frames
  }
  ctx.say("  " + std::to_string(pairs) + " geodesics (N = " + std::to_string(kSegments) + ") in " +
          data.entry(row).trial);

  GeodesicOptions go;
  go.segments = kSegments;
  std::vector<Geodesic> geo(pairs);
#pragma omp parallel for schedule(dynamic, 1) num_threads(ctx.threads)
  for (int k = 0; k < pairs; ++k)
    geo[k] = geodesic(s, m.theta.row(pair[k][0]).transpose(), m.theta.row(pair[k][1]).transpose(), go);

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
                        {"segments", kSegments},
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
                        {"frame_pairs", pairs_list},
                        {"ratios", ratios}};

  const RowMatrixXd line = straight_line(m.theta.row(pair[pick][0]).transpose(),
                                         m.theta.row(pair[pick][1]).transpose(), kSegments);
  nlohmann::json f3a = fig3a_data(ctx, s, line, geo[pick].curve);
  f3a["trial"] = data.entry(row).trial;
  f3a["pair"] = pair[pick];
  f3a["ratio"] = ratios[pick];
  write_figure_data(ctx, "fig3a.json", f3a);
  write_figure_data(ctx, "fig3b.json",
                    {{"trial", data.entry(row).trial}, {"segments", kSegments}, {"ratios", ratios}});
  return out;
}

}  // namespace posegeo::experiments
