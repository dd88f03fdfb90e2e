// Experiment 3 (§3.3): walk/run classification. Leave one trial out; each of its
// frames takes the class of its nearest neighbour among the frames of all other
// trials; a trial takes the class most of its frames get (a tie counts as wrong).
#include <algorithm>

#include "experiments.hpp"
#include "posegeo/learn/nearest_neighbour.hpp"

namespace posegeo::experiments {

nlohmann::json run_classification(const Context& ctx, const FrameSet& set, const Matrices& D) {
  const std::vector<int> frame_class = set.frame_classes();
  const int n = set.frames();
  int trials_of[2] = {0, 0}, frames_of_class[2] = {0, 0};
  for (int t = 0; t < set.trials(); ++t) ++trials_of[set.trial_class[t]];
  for (int c : frame_class) ++frames_of_class[c];

  std::vector<int> walk_rows, run_rows;
  for (int t = 0; t < set.trials(); ++t)
    (set.trial_class[t] == 0 ? walk_rows : run_rows).push_back(set.rows[t]);

  nlohmann::json out = {
      {"frames", n},
      {"walk", trials_of[0]},
      {"run", trials_of[1]},
      {"walk_trials", trial_ids(*ctx.data, walk_rows)},
      {"run_trials", trial_ids(*ctx.data, run_rows)},
      {"walk_frames", frames_of_class[0]},
      {"run_frames", frames_of_class[1]},
      {"baseline",
       {{"rule", "always the class with more frames (frames) or more trials (sequences)"},
        {"frame_accuracy", static_cast<double>(std::max(frames_of_class[0], frames_of_class[1])) / n},
        {"sequence_accuracy",
         static_cast<double>(std::max(trials_of[0], trials_of[1])) / set.trials()}}}};

  for (const auto& [metric, M] : D) {
    int correct_frames = 0, correct_trials = 0, ties = 0;
    // The paper's protocol: only the walking trials are tested (each against the 19 others).
    int walk_correct_frames = 0, walk_correct_trials = 0;
    std::vector<double> per_trial;
    std::vector<std::string> wrong;
    for (int t = 0; t < set.trials(); ++t) {
      const std::vector<int> queries = set.frames_of(t);
      std::vector<int> refs;
      refs.reserve(n - queries.size());
      for (int i = 0; i < n; ++i)
        if (set.frame_trial[i] != t) refs.push_back(i);
      const std::vector<int> nn = nearest_neighbours(M, queries, refs);
      int votes[2] = {0, 0};
      for (int r : nn) ++votes[frame_class[r]];
      const int truth = set.trial_class[t];
      correct_frames += votes[truth];
      per_trial.push_back(static_cast<double>(votes[truth]) / static_cast<double>(queries.size()));
      if (votes[0] == votes[1]) ++ties;
      if (votes[truth] > votes[1 - truth]) ++correct_trials;
      else wrong.push_back(ctx.data->entry(set.rows[t]).trial);
      if (truth == 0) walk_correct_frames += votes[0], walk_correct_trials += votes[0] > votes[1] ? 1 : 0;
    }
    out[std::string(metric_name(metric))] = {
        {"frame_accuracy", static_cast<double>(correct_frames) / n},
        {"sequence_accuracy", static_cast<double>(correct_trials) / set.trials()},
        {"ties", ties},
        {"misclassified_trials", wrong},
        {"per_trial_frame_accuracy", per_trial},
        {"walking_only",
         {{"frame_accuracy", frames_of_class[0] ? static_cast<double>(walk_correct_frames) / frames_of_class[0] : 0.0},
          {"sequence_accuracy", trials_of[0] ? static_cast<double>(walk_correct_trials) / trials_of[0] : 0.0}}}};
  }
  return out;
}

}  // namespace posegeo::experiments
