#pragma once
// Frames of several trials on the reference skeleton, with a class per trial and
// one distance matrix per measure over all of them (experiments 2ab, 3, 4 index
// into these matrices instead of recomputing distances).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <vector>

#include "context.hpp"
#include "posegeo/dataset/frame_selection.hpp"

namespace posegeo::experiments {

struct FrameSet {
  std::vector<int> rows;         // manifest rows of the trials
  std::vector<int> trial_class;  // per trial (e.g. 0 = walk, 1 = run)
  std::vector<int> begin;        // trial t owns frames begin[t] .. begin[t+1]−1
  std::vector<int> frame_index;  // per frame: its 0-based index in its trial
  std::vector<int> frame_trial;  // per frame: its trial (index into rows)
  RowMatrixXd theta;             // frames × dofs, on the reference skeleton

  int trials() const { return static_cast<int>(rows.size()); }
  int frames() const { return static_cast<int>(theta.rows()); }
  std::vector<int> frames_of(int trial) const;
  std::vector<int> frame_classes() const;  // per frame: the class of its trial
};

// The selected frames of each trial on the reference skeleton (loads what is
// missing), by the library's pose-set rule (pose_set.hpp).
FrameSet build_frame_set(Context& ctx, const std::vector<int>& rows, const std::vector<int>& classes,
                         const FrameSelection& frames);

// The same, every round(trial fps / fps)-th frame (conventions.md's --fps).
FrameSet frame_set_at_fps(Context& ctx, const std::vector<int>& rows, const std::vector<int>& classes,
                          double fps);
FrameSet frame_set_with_stride(Context& ctx, const std::vector<int>& rows,
                               const std::vector<int>& classes, int stride);

// The recordings' own frame rates behind the set: per distinct manifest fps, the
// stride between the set's frames of a trial and how many trials ([{fps, stride, trials}]).
nlohmann::json source_frame_rates(const Context& ctx, const FrameSet& set);

// Every (walk, run) pair of trials of the set (class 0, class 1), walks outer: the
// tasks of §3.4.
std::vector<std::array<int, 2>> walk_run_tasks(const FrameSet& set);

using Matrices = std::map<Metric, Eigen::MatrixXd>;
// One pairwise matrix per measure over all frames of the set.
Matrices distance_matrices(const Context& ctx, const FrameSet& set, const std::vector<Metric>& metrics);

// The submatrix of `D` at `index` × `index`.
Eigen::MatrixXd submatrix(const Eigen::MatrixXd& D, const std::vector<int>& index);

}  // namespace posegeo::experiments
