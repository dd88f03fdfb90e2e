#pragma once
// §3.3 over many draws of the trials: how likely is the paper's 90 % vs 100 %?
// One distance matrix per measure over the frames of EVERY walk and run trial
// (the pool) is reduced once to a table: for each frame, its smallest distance to
// each trial. A draw of 10 + 10 trials then costs a lookup per (frame, trial), not
// a new matrix, so hundreds of draws are cheap.
#include <Eigen/Core>
#include <vector>

namespace posegeo::experiments {

// nearest[i, t] = min over frames j of trial t of D(i, j) (the first such j on ties).
class NearestTrialTable {
 public:
  // D: frames × frames; frame_trial[i]: the trial of frame i, trials numbered 0..T−1
  // with the frames of each trial contiguous and trials in increasing order.
  NearestTrialTable(const Eigen::MatrixXd& D, const std::vector<int>& frame_trial, int trials);

  // The trial of the nearest neighbour of `frame` among the frames of `trials`
  // (ascending) other than its own: the same choice as nearest_neighbours on the
  // submatrix of those trials' frames (ties to the smaller frame index).
  int nearest_trial(int frame, const std::vector<int>& trials) const;

 private:
  int trials_;
  std::vector<int> frame_trial_;
  Eigen::MatrixXd nearest_;  // trials × frames (a frame's row of minima is contiguous)
};

// Leave-one-trial-out 1-NN on the trials `trials` (ascending) of the table, with a
// class per trial: per trial, how many of its frames vote for its own class.
struct DrawVotes {
  std::vector<int> frames;   // per selected trial: its frames
  std::vector<int> correct;  // per selected trial: frames whose neighbour has its class
};
DrawVotes draw_votes(const NearestTrialTable& table, const std::vector<int>& begin, const std::vector<int>& trial_class,
                     const std::vector<int>& trials);

}  // namespace posegeo::experiments
