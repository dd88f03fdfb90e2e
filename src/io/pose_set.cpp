#include "posegeo/pose_set.hpp"

#include <charconv>
#include <cstring>
#include <filesystem>

#include "posegeo/error.hpp"

namespace posegeo {

std::string trial_name(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* ext : {".gz", ".amc", ".AMC", ".bvh", ".BVH"})
    if (name.size() > std::strlen(ext) && name.compare(name.size() - std::strlen(ext), std::strlen(ext), ext) == 0)
      name.resize(name.size() - std::strlen(ext));
  return name;
}

std::vector<int> PoseSet::row_motions() const {
  std::vector<int> m(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) m[r] = rows[r].motion;
  return m;
}

std::string PoseSet::labels_tsv() const {
  std::string tsv = "row\tfile\tindex\ttime\ttrial\tlabel\n";
  char buf[32];
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const PoseRow& row = rows[r];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, row.time);
    tsv += std::to_string(r) + "\t" + files[row.motion] + "\t" + std::to_string(row.frame) + "\t" +
           std::string(buf, end) + "\t" + trials[row.motion] + "\t" + labels[row.motion] + "\n";
  }
  return tsv;
}

PoseSet make_pose_set(std::shared_ptr<const Skeleton> reference, const std::vector<MotionOnModel>& motions,
                      const FrameSelection& frames) {
  PoseSet set;
  set.model = std::move(reference);
  std::vector<std::vector<int>> picked(motions.size());
  std::size_t n = 0;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const MotionOnModel& mm = motions[k];
    picked[k] = frames.apply(mm.motion->frames(), mm.motion->fps, mm.file);
    n += picked[k].size();
    set.files.push_back(mm.file);
    set.trials.push_back(trial_name(mm.file));
    set.labels.push_back(mm.label);
    set.fps.push_back(mm.motion->fps);
  }
  set.theta.resize(static_cast<Eigen::Index>(n), set.model->dofs);
  set.root.resize(static_cast<Eigen::Index>(n), 6);
  set.rows.reserve(n);
  Eigen::Index r = 0;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const MotionOnModel& mm = motions[k];
    // Only the picked frames, then by joint name onto the reference.
    Motion part;
    part.source = mm.motion->source;
    part.fps = mm.motion->fps;
    const auto count = static_cast<Eigen::Index>(picked[k].size());
    part.theta.resize(count, mm.motion->dofs());
    part.root = RowMatrixXd::Zero(count, 6);
    const bool has_root = mm.motion->root.rows() == mm.motion->frames() && mm.motion->root.cols() == 6;
    for (Eigen::Index i = 0; i < count; ++i) {
      part.theta.row(i) = mm.motion->theta.row(picked[k][i]);
      if (has_root) part.root.row(i) = mm.motion->root.row(picked[k][i]);
    }
    if (mm.model != set.model.get()) part = retarget(part, *mm.model, *set.model);
    for (Eigen::Index i = 0; i < count; ++i, ++r) {
      const int f = picked[k][i];
      set.rows.push_back({static_cast<int>(k), f, f / mm.motion->fps});
      set.theta.row(r) = part.theta.row(i);
      set.root.row(r) = part.root.row(i);
    }
  }
  return set;
}

PoseSet load_pose_set(MotionLoader& loader, const std::vector<std::string>& files, const FrameSelection& frames,
                      int threads) {
  if (files.empty()) throw UsageError("no motion files given");
  std::shared_ptr<const Skeleton> model = loader.shared_model(files.front());
  loader.load(files, threads);
  std::vector<MotionOnModel> motions;
  for (const std::string& f : files) motions.push_back({f, &loader.motion(f), model.get(), ""});
  return make_pose_set(std::move(model), motions, frames);
}

}  // namespace posegeo
