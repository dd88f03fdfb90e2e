#include "posegeo/dataset/pose_set.hpp"

#include <charconv>
#include <cstring>
#include <filesystem>
#include <map>

#include "posegeo/dataset/rows_tsv.hpp"
#include "posegeo/core/error.hpp"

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

namespace posegeo {

PoseSet load_pose_set(MotionLoader& loader, const std::vector<RowLabel>& rows, int threads) {
  if (rows.empty()) throw UsageError("no rows given");
  std::vector<std::string> files;
  std::map<std::string, int> motion_of;
  for (const RowLabel& r : rows)
    if (motion_of.emplace(r.file, static_cast<int>(files.size())).second) files.push_back(r.file);
  PoseSet set;
  set.model = loader.shared_model(files.front());
  loader.load(files, threads);
  set.files = files;
  set.labels.assign(files.size(), "");
  for (const std::string& f : files) {
    set.trials.push_back(trial_name(f));
    set.fps.push_back(loader.motion(f).fps);
  }
  set.theta.resize(static_cast<Eigen::Index>(rows.size()), set.model->dofs);
  set.root.resize(static_cast<Eigen::Index>(rows.size()), 6);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RowLabel& r = rows[i];
    const int m = motion_of.at(r.file);
    const Motion& motion = loader.motion(r.file);
    if (r.index >= motion.frames())
      throw InputError(r.file, 0, "row " + std::to_string(i) + " asks for frame " + std::to_string(r.index) + " of " +
                                      std::to_string(motion.frames()));
    if (set.labels[m].empty()) set.labels[m] = r.label;
    set.rows.push_back({m, static_cast<int>(r.index), r.index / motion.fps});
    set.theta.row(static_cast<Eigen::Index>(i)) = motion.theta.row(r.index);
    const bool has_root = motion.root.rows() == motion.frames() && motion.root.cols() == 6;
    if (has_root) set.root.row(static_cast<Eigen::Index>(i)) = motion.root.row(r.index);
    else set.root.row(static_cast<Eigen::Index>(i)).setZero();
  }
  return set;
}

}  // namespace posegeo
