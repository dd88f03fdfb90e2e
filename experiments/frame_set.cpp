#include "frame_set.hpp"

#include <chrono>

#include "posegeo/measures/pairwise.hpp"
#include "posegeo/dataset/pose_set.hpp"

namespace posegeo::experiments {

std::vector<int> FrameSet::frames_of(int trial) const {
  std::vector<int> f;
  for (int i = begin[trial]; i < begin[trial + 1]; ++i) f.push_back(i);
  return f;
}

std::vector<int> FrameSet::frame_classes() const {
  std::vector<int> c(frame_trial.size());
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = trial_class[frame_trial[i]];
  return c;
}

FrameSet build_frame_set(Context& ctx, const std::vector<int>& rows, const std::vector<int>& classes,
                         const FrameSelection& frames) {
  DataSet& data = *ctx.data;
  data.load(rows, ctx.threads);
  FrameSet set;
  set.rows = rows;
  set.trial_class = classes;
  // The library's one rule for "these trials, this reference, these frames".
  std::vector<MotionOnModel> motions;
  for (int r : rows) motions.push_back({data.entry(r).file, &data.motion(r), &data.skeleton_of(r), data.entry(r).label});
  const std::shared_ptr<const Skeleton> reference(std::shared_ptr<const Skeleton>(), ctx.reference);  // not owned
  PoseSet poses = make_pose_set(reference, motions, frames);
  set.begin.assign(1, 0);
  for (const PoseRow& row : poses.rows) {
    set.frame_index.push_back(row.frame);
    set.frame_trial.push_back(row.motion);
    while (static_cast<int>(set.begin.size()) <= row.motion + 1) set.begin.push_back(set.begin.back());
    ++set.begin[row.motion + 1];
  }
  while (set.begin.size() < rows.size() + 1) set.begin.push_back(set.begin.back());
  set.theta = std::move(poses.theta);
  return set;
}

FrameSet frame_set_at_fps(Context& ctx, const std::vector<int>& rows, const std::vector<int>& classes,
                          double fps) {
  FrameSelection sel;
  sel.fps = fps;
  return build_frame_set(ctx, rows, classes, sel);
}

FrameSet frame_set_with_stride(Context& ctx, const std::vector<int>& rows,
                               const std::vector<int>& classes, int stride) {
  FrameSelection sel;
  sel.stride = stride;
  return build_frame_set(ctx, rows, classes, sel);
}

nlohmann::json source_frame_rates(const Context& ctx, const FrameSet& set) {
  std::map<double, std::pair<int, int>> by_fps;  // fps -> (stride, trials); stride 0 where a trial has < 2 frames
  for (int t = 0; t < set.trials(); ++t) {
    auto& slot = by_fps[ctx.data->entry(set.rows[t]).fps];
    if (set.begin[t + 1] - set.begin[t] >= 2 && slot.first == 0)
      slot.first = set.frame_index[set.begin[t] + 1] - set.frame_index[set.begin[t]];
    ++slot.second;
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [fps, st] : by_fps) out.push_back({{"fps", fps}, {"stride", st.first}, {"trials", st.second}});
  return out;
}

std::vector<std::array<int, 2>> walk_run_tasks(const FrameSet& set) {
  std::vector<std::array<int, 2>> tasks;
  for (int w = 0; w < set.trials(); ++w)
    if (set.trial_class[w] == 0)
      for (int r = 0; r < set.trials(); ++r)
        if (set.trial_class[r] == 1) tasks.push_back({w, r});
  return tasks;
}

Matrices distance_matrices(const Context& ctx, const FrameSet& set, const std::vector<Metric>& metrics) {
  Matrices out;
  for (Metric m : metrics) {
    // The exact geodesic takes long: show progress within it.
    const auto t = std::chrono::steady_clock::now();
    out[m] = pairwise_distances(*ctx.reference, set.theta, ctx.pairwise(m, m == Metric::Geodesic));
    if (m == Metric::Geodesic && ctx.geodesic_seconds) *ctx.geodesic_seconds += seconds_since(t);
  }
  return out;
}

Eigen::MatrixXd submatrix(const Eigen::MatrixXd& D, const std::vector<int>& index) {
  const Eigen::Index n = static_cast<Eigen::Index>(index.size());
  Eigen::MatrixXd S(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) S(i, j) = D(index[i], index[j]);
  return S;
}

}  // namespace posegeo::experiments
