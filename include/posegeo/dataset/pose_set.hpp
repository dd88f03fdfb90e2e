#pragma once
// "These files, on this reference model, these frames, these labels": the rows
// of a distance matrix, a k-NN database or an experiment, built by one rule.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "posegeo/dataset/frame_selection.hpp"
#include "posegeo/core/motion.hpp"
#include "posegeo/dataset/motion_loader.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

struct PoseRow {
  int motion = 0;   // index into PoseSet::files
  int frame = 0;    // 0-based index in that motion as stored
  double time = 0;  // seconds: frame / the motion's fps
};

struct PoseSet {
  std::shared_ptr<const Skeleton> model;  // every row's θ is on this model
  std::vector<std::string> files;         // per motion, as given
  std::vector<std::string> trials;        // per motion: the file name without folder and extensions (16_35)
  std::vector<std::string> labels;        // per motion: a class label where the caller knows one, else ""
  std::vector<double> fps;                // per motion
  std::vector<PoseRow> rows;
  RowMatrixXd theta;  // rows × dofs, radians
  RowMatrixXd root;   // rows × 6: TX TY TZ RX RY RZ (global pose)

  int size() const { return static_cast<int>(rows.size()); }
  // Per row: its motion's index (e.g. exclusion groups, per-trial folds).
  std::vector<int> row_motions() const;
  // Its rows file (row, file, index, time, trial, label): rows_tsv.hpp.
};

// A motion on its own model, to be put into a pose set.
struct MotionOnModel {
  std::string file;
  const Motion* motion = nullptr;
  const Skeleton* model = nullptr;  // the model the motion's θ is on
  std::string label;                // a class label, or ""
};

// The rule every pose set is made by: the selected frames of each motion, in the
// order given, read by joint name onto `reference` (InputError listing the
// joints that differ when they do not match); labels trial/frame/time.
PoseSet make_pose_set(std::shared_ptr<const Skeleton> reference, const std::vector<MotionOnModel>& motions,
                      const FrameSelection& frames);

// The selected frames of every file, in the order given, on the loader's model.
// Motions are read in parallel (`threads`, 0: thread_count()). A selection that
// cannot be met names the file (UsageError).
PoseSet load_pose_set(MotionLoader& loader, const std::vector<std::string>& files, const FrameSelection& frames,
                      int threads = 0);

struct RowLabel;
// The rows of a rows file (rows_tsv.hpp, read_rows_tsv), in its order, on the
// loader's model: the set that `matrix --labels` or knn described.
PoseSet load_pose_set(MotionLoader& loader, const std::vector<RowLabel>& rows, int threads = 0);

// The trial name of a path: "data/16_35.amc.gz" -> "16_35".
std::string trial_name(const std::string& path);

}  // namespace posegeo
