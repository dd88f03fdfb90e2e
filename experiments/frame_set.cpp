#include "frame_set.hpp"

#include "posegeo/pairwise.hpp"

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
                         const std::function<int(int row)>& step) {
  DataSet& data = *ctx.data;
  data.load(rows, ctx.threads);
  FrameSet set;
  set.rows = rows;
  set.trial_class = classes;
  set.begin.push_back(0);
  std::vector<RowMatrixXd> parts;
  for (std::size_t t = 0; t < rows.size(); ++t) {
    const Motion& m = data.motion(rows[t]);
    const std::vector<int> idx = select_frames(m.frames(), 0, m.frames(), step(rows[t]));
    parts.push_back(frames_on(m, data.skeleton_of(rows[t]), *ctx.reference, idx));
    for (int i : idx) {
      set.frame_index.push_back(i);
      set.frame_trial.push_back(static_cast<int>(t));
    }
    set.begin.push_back(set.begin.back() + static_cast<int>(idx.size()));
  }
  set.theta.resize(set.begin.back(), ctx.reference->dofs);
  for (std::size_t t = 0; t < parts.size(); ++t)
    set.theta.middleRows(set.begin[t], parts[t].rows()) = parts[t];
  return set;
}

FrameSet frame_set_at_fps(Context& ctx, const std::vector<int>& rows, const std::vector<int>& classes,
                          double fps) {
  return build_frame_set(ctx, rows, classes,
                         [&](int row) { return fps_step(ctx.data->entry(row).fps, fps); });
}

FrameSet frame_set_with_stride(Context& ctx, const std::vector<int>& rows,
                               const std::vector<int>& classes, int stride) {
  return build_frame_set(ctx, rows, classes, [stride](int) { return stride; });
}

Matrices distance_matrices(const Context& ctx, const FrameSet& set, const std::vector<Metric>& metrics) {
  Matrices out;
  for (Metric m : metrics) {
    // The exact geodesic takes long: show progress within it.
    out[m] = pairwise_distances(*ctx.reference, set.theta, ctx.pairwise(m, m == Metric::Geodesic));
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
