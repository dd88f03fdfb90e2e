// The draws of §3.3 look up each frame's nearest trial in a table (one pass over
// the pool's matrix) instead of classifying each draw anew. Checked against
// nearest_neighbours on each draw's own submatrix, with ties planted.
#include "experiments/classification_draws.hpp"

#include <gtest/gtest.h>

#include <random>

#include "posegeo/learn/nearest_neighbour.hpp"

namespace posegeo::experiments {
namespace {

TEST(ClassificationDraws, VotesMatchNearestNeighboursOnTheDrawsSubmatrix) {
  std::mt19937 rng(7);
  const int trials = 7;
  std::vector<int> begin{0}, frame_trial, trial_class;
  for (int t = 0; t < trials; ++t) {
    const int frames = 2 + static_cast<int>(rng() % 5);
    for (int i = 0; i < frames; ++i) frame_trial.push_back(t);
    begin.push_back(begin.back() + frames);
    trial_class.push_back(t % 2);
  }
  const int n = begin.back();
  // Integer distances: many exact ties, the case where the rule matters.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) D(i, j) = D(j, i) = static_cast<double>(1 + rng() % 4);
  const NearestTrialTable table(D, frame_trial, trials);

  for (const std::vector<int>& draw : std::vector<std::vector<int>>{{0, 1, 2, 3}, {1, 2, 5, 6}, {0, 3, 4, 5, 6}, {0, 1, 2, 3, 4, 5, 6}}) {
    const DrawVotes v = draw_votes(table, begin, trial_class, draw);
    // The draw's own frames, in pool order, and leave-one-trial-out 1-NN on them.
    std::vector<int> frames;
    for (int t : draw)
      for (int i = begin[t]; i < begin[t + 1]; ++i) frames.push_back(i);
    for (std::size_t k = 0; k < draw.size(); ++k) {
      const int t = draw[k];
      std::vector<int> queries, refs;
      for (int f : frames) (frame_trial[f] == t ? queries : refs).push_back(f);
      const std::vector<int> nn = nearest_neighbours(D, queries, refs);
      int correct = 0;
      for (int r : nn) correct += trial_class[frame_trial[r]] == trial_class[t] ? 1 : 0;
      EXPECT_EQ(v.frames[k], static_cast<int>(queries.size()));
      EXPECT_EQ(v.correct[k], correct) << "trial " << t << " of a draw of " << draw.size();
    }
  }
}

}  // namespace
}  // namespace posegeo::experiments
