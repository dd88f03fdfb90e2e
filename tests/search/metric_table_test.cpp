// The table of measures (metric_table.hpp): a measure registered in one place is found by
// name, in the help text, by distance(), by the matrices and by exact k-NN. (ctest runs each
// test in its own process, so the registered measure stays in this one.)
#include "posegeo/measures/metric_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "posegeo/core/error.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/search/knn.hpp"
#include "posegeo/measures/pairwise.hpp"
#include "cmu_data.hpp"

namespace posegeo {
namespace {

TEST(MetricTable, TheFiveOfTheConventionsInOrder) {
  std::vector<std::string> names;
  for (Metric m : all_metrics()) names.emplace_back(metric_name(m));
  ASSERT_GE(names.size(), 5u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 5),
            (std::vector<std::string>{"angle", "position", "spheres", "geodesic-approx", "geodesic"}));
  EXPECT_TRUE(metric_definition(Metric::Angle).angle_based);
  EXPECT_TRUE(metric_definition(Metric::GeodesicApprox).uses_segments);
  EXPECT_EQ(metric_definition(Metric::Spheres).bound, BoundFeatures::BoneVectors);
  EXPECT_THROW(metric_definition(static_cast<Metric>(1000)), UsageError);
}

TEST(MetricTable, ARegisteredMeasureIsFoundEverywhere) {
  // Twice the position distance: ‖F₁ − F₂‖ is a lower bound of it, so knn stays exact.
  MetricDefinition def;
  def.name = "test-double-position";
  def.help = "2 |F(theta_1) - F(theta_2)| (a test measure)";
  def.bound = BoundFeatures::Positions;
  def.pair = [](const Skeleton& s, PoseRef_ a, PoseRef_ b, const MeasureSpec&) {
    return 2.0 * position_distance(s, a, b);
  };
  const Metric m = register_metric(def);
  EXPECT_EQ(parse_metric("test-double-position"), m);
  EXPECT_EQ(metric_name(m), "test-double-position");
  EXPECT_NE(std::find(all_metrics().begin(), all_metrics().end(), m), all_metrics().end());
  EXPECT_NE(metric_names_text().find("test-double-position"), std::string::npos);  // the CLI's --metric help
  EXPECT_EQ(parse_metric_list("all").back(), m);
  EXPECT_THROW(register_metric(def), UsageError);  // a name is taken once
  MetricDefinition bad = def;
  bad.name = "a,b";
  EXPECT_THROW(register_metric(bad), UsageError);

  const Skeleton s = read_asf(test::cmu("subjects/16/16.asf"));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  RowMatrixXd X(23, s.dofs);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  PairwiseOptions po;
  po.metric = Metric::Position;
  const Eigen::MatrixXd P = pairwise_distances(s, X, po);
  po.metric = m;
  for (int threads : {1, 2}) {
    po.threads = threads;
    const Eigen::MatrixXd D = pairwise_distances(s, X, po);
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      for (Eigen::Index j = 0; j < X.rows(); ++j) {
        // The matrix entry is distance()'s, bit for bit; against position's own kernel (another
        // code path) to rounding.
        ASSERT_EQ(D(i, j), distance(s, m, X.row(i).transpose(), X.row(j).transpose())) << i << "," << j;
        ASSERT_NEAR(D(i, j), 2 * P(i, j), 1e-12 * (1 + P(i, j)));
      }
    const Eigen::MatrixXd C = cross_distances(s, X.topRows(5), X, po);
    ASSERT_EQ(Eigen::MatrixXd(C), Eigen::MatrixXd(D.topRows(5)));
  }
  // Exact k-NN under it: the matrix's neighbours and bits (ties by the smaller index).
  po.threads = 1;
  const Eigen::MatrixXd D = pairwise_distances(s, X, po);
  KnnOptions ko;
  ko.metric = m;
  ko.k = 4;
  const KnnResult r = knn_graph(s, X, ko);
  for (Eigen::Index q = 0; q < X.rows(); ++q) {
    std::vector<Eigen::Index> order;
    for (Eigen::Index j = 0; j < X.rows(); ++j)
      if (j != q) order.push_back(j);
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index x, Eigen::Index y) { return D(q, x) < D(q, y); });
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(r.indices(q, k), order[k]) << q;
      EXPECT_EQ(r.distances(q, k), D(q, order[k])) << q;
    }
  }
}

}  // namespace
}  // namespace posegeo
